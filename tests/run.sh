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

# The bridge tests' harness (tests/bridge: zenoh-bridge-ros2dds's plugin crate) builds Cyclone
# DDS through cyclors, which needs cmake and libclang; its own workspace keeps the product's
# zenoh features, so this is its one extra compile (about ten minutes from scratch).
BRIDGE_BUILD_DEPS=(cmake clang libclang-dev)
if ! command -v cmake >/dev/null || ! command -v clang >/dev/null; then
  if [ "$(id -u)" != 0 ]; then
    echo "tests/run.sh: the bridge harness needs ${BRIDGE_BUILD_DEPS[*]}: install them" >&2
    exit 1
  fi
  install=(apt-get install -y --no-install-recommends "${BRIDGE_BUILD_DEPS[@]}")
  "${install[@]}" >/dev/null || { apt-get update -qq && "${install[@]}" >/dev/null; }
fi
cargo fmt --manifest-path tests/bridge/Cargo.toml -- --check
cargo build --release --locked --manifest-path tests/bridge/Cargo.toml --target-dir target

if [ -f tests/requirements.txt ]; then
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check -r tests/requirements.txt
  .venv/bin/python -m pytest -q tests
fi
