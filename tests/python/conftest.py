# The module, binary and test plugin of the build under test (set by tests/python/CMakeLists.txt;
# by hand: PYTHONPATH=build/release/python HSTSIM_BIN=build/release/server/hstsim ...).
import os

import pytest


@pytest.fixture
def hstsim_bin():
    return os.environ.get("HSTSIM_BIN", "build/release/server/hstsim")


@pytest.fixture
def discrete_pid():
    return os.environ.get("HSTSIM_DISCRETE_PID", "build/release/tests/plugins/libtest_discrete_pid.so")


@pytest.fixture
def sliding_mode():
    return os.environ.get("HSTSIM_SLIDING_MODE", "build/release/assets/controllers/libsliding_mode.so")
