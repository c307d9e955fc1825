"""The simulated robot's limits and exact motion."""

import math

import pytest

from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.interfaces import Command


def test_speed_and_acceleration_limits(robot):
    r = SimulatedRobot(robot, RobotState(0.0, 0.0, 0.0))
    dt = robot.camera.frame_period_s
    r.apply(Command(5.0, 0.0, 0.0), dt)
    assert r.state.v_m_s == pytest.approx(robot.base.max_accel_m_s2 * dt)
    for _ in range(200):
        r.apply(Command(5.0, 0.0, 0.0), dt)
    assert r.state.v_m_s == pytest.approx(robot.base.max_speed_m_s)
    r.apply(Command(0.0, 10.0, 0.0), dt)
    assert r.state.w_rad_s == pytest.approx(robot.base.max_turn_accel_rad_s2 * dt)


def test_pan_limits(robot):
    r = SimulatedRobot(robot, RobotState(0.0, 0.0, 0.0))
    dt = robot.camera.frame_period_s
    r.apply(Command(0.0, 0.0, 100.0), dt)
    assert r.state.pan_rad == pytest.approx(robot.pan.max_rate_rad_s * dt)
    for _ in range(200):
        r.apply(Command(0.0, 0.0, 100.0), dt)
    assert r.state.pan_rad == pytest.approx(robot.pan.max_rad)
    assert r.state.pan_rate_rad_s == pytest.approx(0.0)


def test_circle_is_exact(robot):
    """A full circle at constant (v, w) returns to the start: arcs, not Euler steps."""
    r = SimulatedRobot(robot, RobotState(1.0, 2.0, 0.3, v_m_s=0.2, w_rad_s=0.5))
    dt = robot.camera.frame_period_s
    n = round(2 * math.pi / 0.5 / dt)
    dt = 2 * math.pi / 0.5 / n
    for _ in range(n):
        r.apply(Command(0.2, 0.5, 0.0), dt)
    assert (r.state.x_m, r.state.y_m) == pytest.approx((1.0, 2.0), abs=1e-9)
    assert r.travel_m == pytest.approx(0.2 * 2 * math.pi / 0.5)
    odo = r.proprioception()
    assert (odo.odom_x_m, odo.odom_y_m) == pytest.approx((0.0, 0.0), abs=1e-9)
