"""GoTo (navigation.goto): the last stretch to a pose on odometry and fixes; it stops at its goal within its
tolerance (and its heading), keeps to the robot's limits, refuses what the odometry budget cannot reach, and
blends fixes in but not outliers."""

import math

import numpy as np
import pytest

from unicycle import drive
from vgnav.interfaces import PoseFix, Reason, Status
from vgnav.navigation.goto import GoTo
from vgnav.navigation.localization import OdometryLocalization


@pytest.mark.parametrize("goal, theta", [((1.2, 0.5), None), ((-0.8, 0.6), None), ((1.0, -0.4), math.radians(120.0))])
def test_stops_at_its_goal_and_heading_within_the_robots_limits(robot, goal, theta):
    go = GoTo(robot, (0.0, 0.0, 0.0), goal, theta, max_m=2.0)
    run = drive(go, (0.0, 0.0, 0.0))
    assert run.status == Status.SUCCEEDED, run.reason
    x, y, th = run.end
    assert math.dist((x, y), goal) <= go.tol
    if theta is not None:
        assert abs(math.remainder(th - theta, math.tau)) <= go.htol
    v, w = np.array(run.commands).T
    assert v.max() <= robot.base.max_speed_m_s + 1e-12 and v.min() >= 0.0  # forward only
    assert np.abs(w).max() <= robot.base.max_turn_rate_rad_s + 1e-12
    assert run.commands[-1] == (0.0, 0.0)
    assert go.fixes == 0 and go.odometry_m <= 2.0


def test_starts_from_the_pose_it_is_given_not_the_odometrys_origin(robot):
    """``origin`` is where the robot is at the odometry's origin: a believed start 0.5 m off in y is driven to
    the goal as the belief has it, 0.5 m off the true goal."""
    run = drive(GoTo(robot, (0.0, 0.5, 0.0), (1.0, 0.5), max_m=2.0), (0.0, 0.0, 0.0))
    assert run.status == Status.SUCCEEDED
    assert math.dist(run.end[:2], (1.0, 0.0)) <= 0.03


def test_starts_from_the_robots_own_localization(robot):
    """Given the robot's localization, GoTo starts where it believes the robot is now."""
    loc = OdometryLocalization((2.0, 1.0, math.pi / 2))
    run = drive(GoTo(robot, loc, (2.0, 2.0), max_m=2.0), (0.0, 0.0, math.pi / 2))
    assert run.status == Status.SUCCEEDED
    assert math.dist(run.end[:2], (0.0, 1.0)) <= 0.03  # one metre on, ahead of the true start


def test_a_goal_beyond_the_odometry_budget_is_refused_before_moving(robot):
    run = drive(GoTo(robot, (0.0, 0.0, 0.0), (2.5, 0.0), max_m=2.0), (0.0, 0.0, 0.0))
    assert run.status == Status.FAILED and run.reason == Reason.NO_FIX
    assert len(run.poses) == 1 and run.commands == [(0.0, 0.0)]


def test_a_detour_longer_than_the_budget_fails_once_the_rest_cannot_be_had(robot):
    """Through a waypoint the way is 2.5 m long, the goal 1.5 m off: it drives to the waypoint (the budget checked
    against what is left to it) and fails ``no_fix`` there, where what it drove plus what is left to the goal
    exceeds ``max_m``, without driving on."""
    go = GoTo(robot, (0.0, 0.0, 0.0), (1.5, 0.0), max_m=2.0, via=[(0.75, 1.0)])
    run = drive(go, (0.0, 0.0, 0.0))
    assert run.status == Status.FAILED and run.reason == Reason.NO_FIX and run.commands[-1] == (0.0, 0.0)
    travelled = float(np.sum(np.linalg.norm(np.diff(run.poses[:, :2], axis=0), axis=1)))
    assert math.dist(run.end[:2], (0.75, 1.0)) < 0.15
    assert travelled < 2.0 < travelled + math.dist(run.end[:2], (1.5, 0.0)) - go.tol


def test_fixes_pull_a_wrong_belief_to_the_truth_and_an_outlier_is_left_out(robot):
    """Believed 0.1 m off in x; a full fix at the true pose each frame: it arrives at the true goal. A fix 1 m off
    is an outlier: rejected, and the belief keeps to odometry."""
    truth = {}

    def true_fix(ctx, estimate):
        return PoseFix(np.array(truth["xy"]), truth["theta"], 1.0)

    def track(x, y, th):
        truth.update(xy=(x, y), theta=th)
        return {}
    goal = (1.5, 0.3)
    go = GoTo(robot, (0.1, 0.0, 0.0), goal, max_m=2.0, fix=true_fix)
    run = drive(go, (0.0, 0.0, 0.0), track)
    assert run.status == Status.SUCCEEDED and go.fixes > 20 and go.rejected == 0
    assert math.dist(run.end[:2], goal) < 0.03 + 0.01
    blind = drive(GoTo(robot, (0.1, 0.0, 0.0), goal, max_m=2.0), (0.0, 0.0, 0.0))
    assert math.dist(blind.end[:2], goal) > 0.07  # without the fixes: the belief's 0.1 m off

    def outlier(ctx, estimate):
        return PoseFix(np.asarray(estimate[0]) + [1.0, 0.0], estimate[1], 1.0)
    go = GoTo(robot, (0.1, 0.0, 0.0), goal, max_m=2.0, fix=outlier)
    run = drive(go, (0.0, 0.0, 0.0))
    assert run.status == Status.SUCCEEDED and go.fixes == 0 and go.rejected > 20
    np.testing.assert_allclose(run.end[:2], blind.end[:2], atol=1e-9)


def test_the_pan_looks_at_the_landmark_point_it_is_given(robot):
    """Driving along x with a point to look at on the left: the pan turns towards it (within the robot's pan
    rate), and at the goal points at it; with nothing to look at it stays straight ahead."""
    look = (1.5, 2.0)
    go = GoTo(robot, (0.0, 0.0, 0.0), (1.5, 0.0), max_m=2.0, fix=lambda ctx, estimate: None, look_at=[look])
    run = drive(go, (0.0, 0.0, 0.0))
    assert run.status == Status.SUCCEEDED, run.reason
    x, y, th = run.end
    assert run.pans[-1] == pytest.approx(math.remainder(math.atan2(look[1] - y, look[0] - x) - th, math.tau), abs=0.05)
    assert np.abs(np.diff(run.pans)).max() <= robot.pan.max_rate_rad_s * 0.05 + 1e-12
    ahead = drive(GoTo(robot, (0.0, 0.0, 0.0), (1.5, 0.0), max_m=2.0), (0.0, 0.0, 0.0))
    assert np.abs(ahead.pans).max() < 1e-9
