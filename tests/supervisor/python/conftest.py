"""Fixtures of the Python API's tests (run by ctest's python_api: PYTHONPATH has the built
package, ARMLOOP_BIN the launcher, ARMLOOP_SOURCE_DIR the tree, ARMLOOP_TEST_DOMAIN a DDS domain
no other test uses)."""

import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("ARMLOOP_SOURCE_DIR", pathlib.Path(__file__).parents[3]))
SCENARIOS = SOURCE / "supervisor" / "scenarios"


@pytest.fixture(scope="session")
def scenarios():
    return SCENARIOS


@pytest.fixture
def cli():
    """Runs the armloop CLI (the launcher this package was built with); returns CompletedProcess."""
    binary = os.environ.get("ARMLOOP_BIN")
    if not binary:
        import armloop

        binary = armloop.launcher_path()

    def run(*args, check=True, **kwargs):
        p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, **kwargs)
        if check and p.returncode not in (0, 1, 3):
            raise AssertionError(f"armloop {' '.join(map(str, args))}: exit {p.returncode}: "
                                 f"{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def domain():
    return int(os.environ.get("ARMLOOP_TEST_DOMAIN", "132"))
