"""The truth firewall: the robot's software never reads the simulator's truth.

The demo's run (R1 to R3 on the default office, the rendered camera and the realistic errors, and the geometric
camera) with the true world (``World``), the simulated robot's true state (``RobotState``, and the
``SimulatedRobot`` and ``SimulatedBody`` that hold the truth) and the robot file's ``errors`` made to raise when read
from any module but the simulator's (``vgnav.sim``) and the evaluation's: the robot (perception, places, strategies,
processes, the task language, navigation) gets through the whole run on its ports alone.
"""

from __future__ import annotations

import math
import sys
from contextlib import contextmanager

import pytest

from vgnav.figures import DEMO_GOAL, DEMO_START
from vgnav.robot import RobotConfig
from vgnav.sim.body import SimulatedBody
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.world import World

ALLOWED = ("vgnav.sim",)  # the simulator and its evaluation (vgnav.sim.evaluation, vgnav.sim.verdict)


class TruthRead(AssertionError):
    pass


def _guard(cls, names=None):
    """``cls.__getattribute__`` raising when an attribute (of ``names``, default any) is read from a vgnav module
    outside :data:`ALLOWED`; returns the original to restore."""
    original = cls.__getattribute__

    def guarded(self, name):
        if names is None or name in names:
            caller = sys._getframe(1).f_globals.get("__name__", "")
            if caller.startswith("vgnav") and not caller.startswith(ALLOWED):
                raise TruthRead(f"{caller} read {cls.__name__}.{name}")
        return original(self, name)

    cls.__getattribute__ = guarded
    return original


@contextmanager
def truth_firewall():
    guarded = {World: None, RobotState: None, SimulatedRobot: None, SimulatedBody: {"world", "robot", "rows"},
               RobotConfig: {"errors"}}
    originals = {cls: _guard(cls, names) for cls, names in guarded.items()}
    try:
        yield
    finally:
        for cls, original in originals.items():
            cls.__getattribute__ = original


def _demo(sensor: str, errors: str):
    from vgnav.io import default_robot_config
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor
    from vgnav.robot import ERROR_PRESETS
    from dataclasses import replace
    from vgnav.sim.setup import navigation_setup

    robot = robot_for_sensor(default_robot_config(), sensor)
    if sensor == "rendered":
        robot = rendered_camera(robot, 320, 240)
    robot = replace(robot, errors=ERROR_PRESETS[errors])
    x, y, th = (float(v) for v in DEMO_START.split(","))
    nav = navigation_setup("default", robot, seed=0)
    with truth_firewall():
        return nav.navigate((x, y, math.radians(th)), DEMO_GOAL)


def test_the_firewall_catches_a_read_of_the_truth():
    world = World.__new__(World)
    with truth_firewall():
        with pytest.raises(TruthRead):
            # a read from a robot module: compiled here as if it were one
            exec(compile("world.plan", "<robot>", "eval"), {"__name__": "vgnav.navigation.fake", "world": world})
        with pytest.raises(TruthRead):
            exec(compile("cfg.errors", "<robot>", "eval"), {"__name__": "vgnav.perception.fake",
                                                            "cfg": RobotConfig.__new__(RobotConfig)})


@pytest.mark.parametrize("sensor, errors", [("geometric", "realistic"), ("rendered", "realistic")])
def test_the_demo_runs_on_the_robots_ports_alone(sensor, errors):
    result = _demo(sensor, errors)
    assert len(result.trajectory) > 100 and result.executed  # it ran (whatever its outcome)
    assert result.outcome in ("success", "failure", "silent_failure", "false_failure")
