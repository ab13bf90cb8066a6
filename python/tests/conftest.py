"""Fixtures of the skyplan Python tests: the data folder, the skyplan tool, the city25 map.

ctest (python.pytest) sets PYTHONPATH to the built package (build/python), SKYPLAN_DATA_DIR and
SKYPLAN_TOOL (build/apps/skyplan/skyplan); run by hand:
    PYTHONPATH=build/python SKYPLAN_TOOL=build/apps/skyplan/skyplan python3 -m pytest python/tests
"""
import os
import subprocess

import pytest

import skyplan

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="session")
def data_dir():
    return os.environ.get("SKYPLAN_DATA_DIR", os.path.join(ROOT, "data"))


@pytest.fixture(scope="session")
def city25_cfg(data_dir):
    return os.path.join(data_dir, "city25.cfg")


@pytest.fixture(scope="session")
def city25(city25_cfg):
    return skyplan.Map.from_config(city25_cfg)


@pytest.fixture(scope="session")
def tool():
    """Runs the skyplan tool: tool(args...) -> CompletedProcess (text)."""
    path = os.environ.get("SKYPLAN_TOOL")
    if path is None:  # a build without the apps (SKYPLAN_BUILD_APPS=OFF): ctest sets none
        path = os.path.join(ROOT, "build", "apps", "skyplan", "skyplan")
        if not os.path.exists(path):
            pytest.skip("no skyplan tool to compare with (set SKYPLAN_TOOL)")
    if not os.path.exists(path):
        pytest.fail("SKYPLAN_TOOL=%s does not exist" % path)

    def run(*args):
        return subprocess.run([path] + [str(a) for a in args], capture_output=True, text=True,
                              timeout=120)
    return run
