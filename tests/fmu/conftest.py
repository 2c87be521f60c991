import pytest

from fmu_helpers import MODELS, Unpacked, build_fmus, esc_binary


@pytest.fixture(scope="session")
def fmus():
    """Builds the four .fmu files (cargo is a no-op when they are current) and the esc CLI."""
    paths = build_fmus()
    esc_binary()
    return paths


@pytest.fixture(scope="session")
def unpacked(fmus):
    return {m: Unpacked(fmus[m]) for m in MODELS}
