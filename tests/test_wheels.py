"""The motion model (vgnav.sim.wheels, compiled in vgnav.sim.robot_kernel): the wheels' systematic errors, their
random travel error per fixed increment of travel (so its statistics do not depend on the control rate), slip, sill
kicks, and the encoders the robot reads."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from vgnav.interfaces import Command
from vgnav.io import default_robot_config
from vgnav.robot import NO_ERRORS, ERROR_PRESETS
from vgnav.sim.robot import NO_SILLS, RobotState, SimulatedRobot, limits_of
from vgnav.sim.robot_kernel import drive
from vgnav.sim.run_errors import NO_RUN_ERRORS, RunErrors, draw_run_errors
from vgnav.sim.wheels import DRAW_L, DRAW_R, ENC_THETA, ENC_X, ENC_Y, WHEEL_STATE, straight_covariance

ROBOT = default_robot_config()
V = 0.4  # m/s: the base's top speed, driven from the first tick (no acceleration, no slip)


def _errors(**values) -> RunErrors:
    return RunErrors(replace(NO_ERRORS, wheel_scale=1e-9), **values)  # a model that is not none; the values as given


def _drive(errors: RunErrors, distance_m: float, rate_hz: float, w_cmd: float = 0.0, v: float = V, seed=0):
    """The true pose and the encoders' after ``distance_m`` (or ``distance_m`` rad turned on the spot when v = 0)."""
    dt = 1.0 / rate_hz
    n = int(round(distance_m / ((v if v else abs(w_cmd)) * dt)))
    enc = np.zeros(WHEEL_STATE)
    enc[[DRAW_R, DRAW_L]] = np.nan
    gens = [np.random.default_rng([seed, k]) for k in range(3)]
    x, y, th, _, _ = drive(0.0, 0.0, 0.0, v, w_cmd, v, w_cmd, n, limits_of(ROBOT), dt,
                           errors.motion_record(ROBOT.base), enc, NO_SILLS, *gens)
    return np.array([x, y, th]), enc[[ENC_X, ENC_Y, ENC_THETA]].copy()


def test_ideal_wheels_move_as_their_encoders_to_the_bit():
    robot = SimulatedRobot(ROBOT, RobotState(1.0, 2.0, 0.3))
    for k in range(200):
        robot.apply(Command(0.3, 0.5 * math.sin(k / 10), 0.1), 1 / 30)
    p = robot.proprioception()
    s = robot.state
    c, sn = math.cos(0.3), math.sin(0.3)
    assert (p.odom_x_m, p.odom_y_m) == (c * (s.x_m - 1.0) + sn * (s.y_m - 2.0), -sn * (s.x_m - 1.0) + c * (s.y_m - 2.0))
    assert p.odom_theta_rad == s.theta_rad - 0.3


def test_scale_error_stretches_the_distance_and_the_encoders_do_not_see_it():
    true, enc = _drive(_errors(scale=0.02), 10.0, 30)
    assert enc[0] == pytest.approx(10.0, abs=1e-9)
    assert true[0] == pytest.approx(10.2, abs=1e-6)
    assert true[1] == pytest.approx(0.0, abs=1e-9)


def test_wheel_ratio_drifts_the_heading_per_metre():
    drift = math.radians(1.0)
    true, enc = _drive(_errors(drift_rad_m=drift), 10.0, 30)
    assert enc[2] == 0.0
    assert true[2] == pytest.approx(10.0 * drift, rel=1e-6)
    assert true[1] == pytest.approx((1 - math.cos(10.0 * drift)) / drift, rel=1e-6)  # on the arc of radius 1 / drift


def test_track_width_scales_every_turn():
    true, enc = _drive(_errors(turn_scale=0.02), 2 * math.pi, 30, w_cmd=1.0, v=0.0)
    assert enc[2] == pytest.approx(188 / 30, abs=1e-9)  # 188 ticks of 1 rad/s
    assert true[2] == pytest.approx(enc[2] * 1.02, rel=1e-9)
    assert np.hypot(true[0], true[1]) < 1e-12  # on the spot


def test_slip_loses_rotation_on_the_spot_and_travel_under_acceleration():
    true, enc = _drive(_errors(slip=0.01), 2 * math.pi, 30, w_cmd=1.0, v=0.0)
    assert true[2] == pytest.approx(enc[2] * 0.99, rel=1e-9)
    robot = SimulatedRobot(ROBOT, RobotState(0.0, 0.0, 0.0), errors=_errors(slip=0.05))
    for _ in range(30):  # 20 ticks at the acceleration limit (0.02 m/s a tick), then 10 at the top speed
        robot.apply(Command(0.4, 0.0, 0.0), 1 / 25)
    travel = robot.proprioception().odom_x_m
    ramp_m = sum(0.02 * k for k in range(1, 21)) / 25  # the encoders' travel while accelerating: 0.168 m
    assert travel - robot.state.x_m == pytest.approx(0.05 * ramp_m, rel=1e-9)


def test_sill_kick_only_where_the_base_crosses_a_sill():
    sills = np.array([[5.0, -1.0, 5.0, 1.0]])
    errors = replace(_errors(sill_kick_rad=math.radians(2.0)), seeds={s: np.random.SeedSequence(1) for s in
                                                                       ("wheel_right", "wheel_left", "sills")})
    kicked = SimulatedRobot(ROBOT, RobotState(0.0, 0.0, 0.0), errors=errors, sills=sills)
    for _ in range(500):  # 16.7 s: 6.5 m
        kicked.apply(Command(0.4, 0.0, 0.0), 1 / 30)
    assert kicked.state.x_m > 5.0
    kick = np.random.default_rng(np.random.SeedSequence(1)).normal(0.0, math.radians(2.0))
    assert kicked.state.theta_rad == pytest.approx(kick, abs=1e-12)
    assert kicked.proprioception().odom_theta_rad == 0.0  # the encoders feel nothing
    short = SimulatedRobot(ROBOT, RobotState(0.0, 0.0, 0.0), errors=errors, sills=sills)
    for _ in range(100):  # 4 m: short of the sill
        short.apply(Command(0.4, 0.0, 0.0), 1 / 30)
    assert short.state.theta_rad == 0.0


@pytest.fixture(scope="module")
def covariances():
    """The true pose's covariance after 10 m straight at 10, 30 and 100 Hz, over 2000 runs (seeded alike)."""
    errors = _errors(k_m=1e-5)
    out = {}
    for rate in (10, 30, 100):
        poses = np.array([_drive(errors, 10.0, rate, seed=i)[0] for i in range(2000)])
        out[rate] = np.cov((poses - [10.0, 0.0, 0.0]).T)
    return out


def test_travel_noise_covariance_does_not_depend_on_the_control_rate(covariances):
    for rate in (10, 100):
        for i, j in ((0, 0), (1, 1), (2, 2), (1, 2)):
            assert covariances[rate][i, j] == pytest.approx(covariances[30][i, j], rel=0.05), (rate, i, j)


def test_travel_noise_covariance_matches_its_closed_form(covariances):
    closed = straight_covariance(1e-5, ROBOT.base.track_width_m, 10.0)
    se = math.sqrt(2 / 2000)  # a variance's relative standard error over 2000 runs
    for i, j in ((0, 0), (1, 1), (2, 2), (1, 2)):
        assert covariances[30][i, j] == pytest.approx(closed[i, j], rel=4 * se), (i, j)
    assert abs(covariances[30][0, 1]) < 0.2 * math.sqrt(closed[0, 0] * closed[1, 1])


def test_draws_are_seeded_and_of_random_sign():
    model = ERROR_PRESETS["realistic"]
    a, b = draw_run_errors(model, [3, 32]), draw_run_errors(model, [3, 32])
    assert a.to_dict() == b.to_dict()
    scales = np.array([draw_run_errors(model, [s, 32]).scale for s in range(400)])
    assert (scales > 0).any() and (scales < 0).any()
    assert np.std(scales) == pytest.approx(model.wheel_scale, rel=0.15)
    assert all(draw_run_errors(model, [s, 32]).slip >= 0 for s in range(50))
    assert draw_run_errors(NO_ERRORS, 5) is NO_RUN_ERRORS
