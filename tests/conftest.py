"""Shared fixtures."""

import numpy as np
import pytest

from vgnav.io import default_robot_config


@pytest.fixture(scope="session")
def robot():
    return default_robot_config()


@pytest.fixture(scope="session")
def intrinsics(robot):
    return robot.camera.intrinsics


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)
