#!/usr/bin/env bash
# The repository's one test command: formatting, lints, every Rust test (release build, so the
# workspace compiles once), then the cross-language tests in a pinned Python venv.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -- -D warnings
# Every crate with binaries has integration tests, so this also builds the release binaries
# the cross-language tests drive, with the same features (a separate `cargo build` resolves
# features without the dev-dependencies and would compile zenoh a second time).
cargo test --release --workspace

if [ -f tests/requirements.txt ]; then
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check -r tests/requirements.txt
  .venv/bin/python -m pytest -q tests
fi
