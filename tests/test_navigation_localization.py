"""OdometryLocalization (navigation.localization): dead reckoning from an anchor, which fixes it takes (the outlier
gate growing with the odometry since the last full fix, over the square root of the fix's weight), how far a fix
moves the belief (across its line only for a wall line's), and the uncertainty's growth and restart."""

import math

import numpy as np
import pytest

from vgnav.interfaces import PoseFix, Proprioception
from vgnav.navigation.localization import FIX_GATE_M, FIX_GATE_PER_M, OdometryLocalization, PoseUncertainty
from vgnav.platform.frames import world_T_camera


def odometry(x=0.0, y=0.0, th=0.0, travel=None, pan=0.0):
    return Proprioception(0.0, x, y, th, pan, 0.0, 0.0, math.hypot(x, y) if travel is None else travel)


def test_dead_reckoning_turns_the_odometry_into_the_map_frame():
    """Started at (1, 2) facing +y: 1 m forward and 0.5 m left in odometry is 0.5 m in -x and 1 m in +y."""
    loc = OdometryLocalization((1.0, 2.0, math.pi / 2))
    loc.predict(odometry(1.0, 0.5, 0.3))
    x, y, th = loc.pose
    assert (x, y, th) == pytest.approx((0.5, 3.0, math.pi / 2 + 0.3), abs=1e-12)


def test_anchored_at_an_odometry_reading_it_counts_only_the_odometry_since():
    loc = OdometryLocalization((5.0, 5.0, 0.0), odometry(2.0, 1.0, math.pi / 2, travel=3.0))
    loc.predict(odometry(2.0, 2.0, math.pi / 2, travel=4.0))  # 1 m on, facing odometry's +y: the map's +x
    assert loc.pose == pytest.approx((6.0, 5.0, 0.0), abs=1e-12)
    assert loc.travel_m == 4.0 and loc.travel_at_fix == 3.0


def test_a_full_fix_moves_the_belief_its_gain_times_its_weight_of_the_way():
    loc = OdometryLocalization((0.0, 0.0, 0.0), fix_gain=0.5)
    loc.predict(odometry())
    assert loc.update(PoseFix(np.array([0.08, -0.04]), 0.2, 0.5))
    xy, th = loc.estimate()
    np.testing.assert_allclose(xy, [0.25 * 0.08, 0.25 * -0.04], atol=1e-15)
    assert th == pytest.approx(0.25 * 0.2) and loc.fixes == 1 and loc.rejected == 0


def test_a_line_fix_moves_the_belief_across_the_line_only():
    loc = OdometryLocalization((0.0, 0.0, 0.0), fix_gain=1.0)
    loc.predict(odometry(3.0, 0.0))  # 3 m driven: a gate of 0.4 m
    n = np.array([0.0, 1.0])  # a wall along x
    before = loc.travel_at_fix
    assert loc.update(PoseFix(np.array([3.3, 0.2]), 0.0, 1.0, n))
    assert loc.pose[:2] == pytest.approx((3.0, 0.2), abs=1e-12)  # along the line: not fixed
    assert loc.travel_at_fix == before and loc.travel_at_heading_fix == 3.0  # the heading restarts, not the position


@pytest.mark.parametrize("weight", [1.0, 0.25])
def test_the_gate_grows_with_the_odometry_since_the_last_full_fix_and_falls_with_the_weight(weight):
    loc = OdometryLocalization((0.0, 0.0, 0.0))
    loc.predict(odometry(2.0, 0.0))
    gate = (FIX_GATE_M + FIX_GATE_PER_M * 2.0) / math.sqrt(weight)
    assert loc.gate_m(weight) == pytest.approx(gate)
    assert not loc.update(PoseFix(np.array([2.0, gate + 1e-3]), 0.0, weight))  # just outside: left out
    assert loc.rejected == 1 and loc.fixes == 0 and loc.pose[:2] == pytest.approx((2.0, 0.0))
    assert loc.update(PoseFix(np.array([2.0, gate - 1e-3]), 0.0, weight))  # just inside: taken
    assert loc.pose[1] > 0 and loc.fixes == 1
    assert loc.gate_m(weight) == pytest.approx(FIX_GATE_M / math.sqrt(weight))  # a full fix restarts it


def test_a_line_fix_is_gated_across_its_line_only():
    loc = OdometryLocalization((0.0, 0.0, 0.0))
    loc.predict(odometry())
    n = np.array([1.0, 0.0])
    assert loc.update(PoseFix(np.array([0.05, 5.0]), 0.0, 1.0, n))  # 5 m along the line: no matter
    assert not loc.update(PoseFix(np.array([0.5, 0.0]), 0.0, 1.0, n))


def test_a_confirmation_moves_nothing_and_restarts_the_uncertainty():
    u = PoseUncertainty()
    loc = OdometryLocalization((1.0, 1.0, 0.0), uncertainty=u)
    loc.predict(odometry(10.0, 0.0))
    sxy, sth = u.after(10.0)
    np.testing.assert_allclose(np.diag(loc.covariance), [sxy ** 2, sxy ** 2, sth ** 2])
    assert loc.update(PoseFix(np.array([50.0, 50.0]), 1.0, 0.0))  # weight 0: no outlier, nothing blended
    assert loc.pose == pytest.approx((11.0, 1.0, 0.0))
    np.testing.assert_allclose(np.diag(loc.covariance), [u.sigma_xy_m ** 2, u.sigma_xy_m ** 2, u.sigma_theta_rad ** 2])


def test_a_covariance_sets_the_weight():
    """A fix whose variance across what it fixes is four times a near fix's weighs a quarter."""
    loc = OdometryLocalization((0.0, 0.0, 0.0), fix_gain=1.0)
    loc.predict(odometry())
    var = 4.0 * loc.uncertainty.sigma_xy_m ** 2
    assert loc.update(PoseFix(np.array([0.04, 0.0]), 0.0, 1.0), covariance=np.diag([var, var, 1e-4]))
    assert loc.pose[0] == pytest.approx(0.25 * 0.04)


def test_the_camera_pose_is_the_believed_pose_at_the_pan_and_tilt():
    loc = OdometryLocalization((1.0, -2.0, 0.4), odometry(0.3, 0.1, 0.2, travel=0.5))
    loc.predict(odometry(1.3, -0.4, 0.9, travel=2.0, pan=0.25))
    x, y, th = loc.pose
    np.testing.assert_allclose(loc.camera_pose(0.1, (0.05, 0.0, 0.5)),
                               world_T_camera(x, y, th, 0.25, 0.1, (0.05, 0.0, 0.5)), atol=1e-12)
