import ctypes.util
import os
import subprocess
import sys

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


# ecospy's library links Debian's libtbb12 (oneTBB), which pip cannot install.
ECOS_DEBIAN_PACKAGES = ["libtbb12"]


@pytest.fixture(scope="session")
def ecos():
    """Ecos (ecospy) importable: its Debian dependencies installed with apt-get when root (as
    tests/run.sh installs cmake), otherwise the test is skipped saying what is missing."""
    if ctypes.util.find_library("tbb") is None:
        if os.geteuid() != 0:
            pytest.skip(f"Ecos needs {' '.join(ECOS_DEBIAN_PACKAGES)}: apt-get install it (not root here)")
        install = ["apt-get", "install", "-y", "--no-install-recommends", *ECOS_DEBIAN_PACKAGES]
        if subprocess.run(install, capture_output=True).returncode != 0:
            subprocess.run(["apt-get", "update", "-qq"], check=True, capture_output=True)
            subprocess.run(install, check=True, capture_output=True)
    probe = subprocess.run([sys.executable, "-c", "import ecospy"], capture_output=True, text=True)
    assert probe.returncode == 0, f"ecospy does not load: {probe.stderr[-2000:]}"
