"""The zenoh tests' fixtures (helpers live in zenoh_helpers.py)."""

from zenoh_helpers import processes  # noqa: F401  (a fixture)
