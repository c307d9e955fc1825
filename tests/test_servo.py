"""The servo task: control law, interaction choices, gains, rank checks."""

import math

import numpy as np
import pytest

from vgnav import AdaptiveGain, ConstantGain, LineFeature, PointFeature, ServoTask, UnderconstrainedTaskError, VgnavError
from vgnav.servo import check_rank
from vgnav.strategies.wall_following import WallFollowing


def square(z=1.0, h=0.15, dx=0.0):
    return [PointFeature((x + dx) / z, y / z, z) for x, y in [(-h, -h), (h, -h), (h, h), (-h, h)]]


def test_control_law_is_minus_lambda_pinv_L_e():
    desired, current = square(), square(1.2, dx=0.05)
    task = ServoTask(desired, gain=ConstantGain(0.7), interaction="current")
    cmd = task.command(current)
    L = np.vstack([f.interaction_matrix() for f in current])
    e = np.concatenate([c.s - d.s for c, d in zip(current, desired)])
    np.testing.assert_allclose(cmd.u, -0.7 * np.linalg.pinv(L) @ e, atol=1e-12)
    assert np.linalg.norm(cmd.u) > 0.01
    np.testing.assert_allclose(cmd.error, e)
    assert cmd.gain == 0.7 and cmd.rank.ok


@pytest.mark.parametrize("choice", ["desired", "current", "mean"])
def test_interaction_choices(choice):
    desired, current = square(), square(1.3, dx=0.1)
    task = ServoTask(desired, interaction=choice)
    Ls = np.vstack([f.interaction_matrix() for f in current])
    Ld = np.vstack([f.interaction_matrix() for f in desired])
    expected = {"desired": Ld, "current": Ls, "mean": 0.5 * (Ls + Ld)}[choice]
    np.testing.assert_allclose(task.interaction_matrix(current), expected)
    assert task.is_locally_stable(current)


def test_unknown_interaction_choice():
    with pytest.raises(VgnavError, match="desired, current or mean"):
        ServoTask(square(), interaction="average")


def test_zero_error_gives_zero_command():
    task = ServoTask(square())
    np.testing.assert_allclose(task.command(square()).u, 0, atol=1e-15)


def test_one_point_cannot_constrain_six_dof():
    with pytest.raises(UnderconstrainedTaskError, match="rank 2, which cannot constrain 6 degrees of freedom"):
        ServoTask([PointFeature(0.1, 0.0, 1.0)])


def test_one_point_constrains_two_rotations():
    task = ServoTask([PointFeature(0.1, 0.0, 1.0)], dof=["wx", "wy"])
    cmd = task.command([PointFeature(0.2, 0.05, 1.0)])
    assert cmd.u.shape == (2,) and cmd.rank.full_rank


def test_three_points_constrain_six_dof_but_not_when_collinear():
    ok = [PointFeature(0.1, 0.0, 1.0), PointFeature(-0.1, 0.1, 1.0), PointFeature(0.0, -0.1, 1.2)]
    assert ServoTask(ok).desired_rank.full_rank
    collinear = [PointFeature(x, 0.0, 1.0) for x in (-0.1, 0.0, 0.1)]  # the 3-D points are collinear too
    with pytest.raises(UnderconstrainedTaskError):
        ServoTask(collinear)


def test_one_line_cannot_constrain_a_free_camera():
    plane = (0.0, 0.94, 0.34, -0.5)
    with pytest.raises(UnderconstrainedTaskError):
        ServoTask([LineFeature(0.3, math.pi / 2, plane)])
    # but it constrains two inputs, e.g. vy and wz
    ServoTask([LineFeature(0.3, math.pi / 2, plane)], dof=["vy", "wz"])


def test_rank_report_names_an_unconstrained_motion():
    L = np.vstack([PointFeature(0.0, 0.0, 1.0).interaction_matrix()])
    report = check_rank(L)
    assert report.rank == 2 and not report.full_rank and report.condition == math.inf
    text = report.describe(("vx", "vy", "vz", "wx", "wy", "wz"))
    assert "changes no feature" in text
    # the reported motion really leaves the feature unchanged
    np.testing.assert_allclose(L @ report.unconstrained, 0, atol=1e-12)
    assert report.unconstrained.shape == (6, 4)


def test_ill_conditioned_is_reported():
    L = np.diag([1.0, 1.0, 1e-8])
    report = check_rank(L, rtol=1e-12, condition_limit=1e6)
    assert report.full_rank and not report.ok
    assert "ill-conditioned" in report.describe()


def test_platform_jacobian_in_the_task():
    """Points at two depths tell w from the pan rate only when the camera is off the base axis (dx != 0)."""
    from vgnav import platform_jacobian

    points = [PointFeature(0.0, 0.0, 2.0), PointFeature(0.2, 0.0, 4.0)]
    J = platform_jacobian(0.0, 0.0, (0.2, 0.0, 0.5))[:, 1:]  # w, pan rate
    task = ServoTask(points, jacobian=J, input_names=("w", "pan_rate"))
    assert task.command([PointFeature(0.1, 0.0, 2.0), PointFeature(0.25, 0.0, 4.0)]).u.shape == (2,)
    J_axis = platform_jacobian(0.0, 0.0, (0.0, 0.0, 0.5))[:, 1:]
    with pytest.raises(UnderconstrainedTaskError, match=r"0.71 w -0.71 pan_rate changes no feature"):
        ServoTask(points, jacobian=J_axis, input_names=("w", "pan_rate"))


def test_adaptive_gain_grows_as_the_error_shrinks():
    g = AdaptiveGain(lambda_0=4.0, lambda_inf=0.4, slope_0=30.0)
    assert g(0.0) == pytest.approx(4.0)
    assert g(1e6) == pytest.approx(0.4)
    xs = np.linspace(0, 1, 50)
    values = [g(x) for x in xs]
    assert all(a > b for a, b in zip(values, values[1:]))
    h = 1e-7  # slope at zero
    assert (g(0) - g(h)) / h == pytest.approx(30.0, rel=1e-4)


def test_adaptive_gain_in_the_task_uses_the_inf_norm():
    g = AdaptiveGain(2.0, 0.5, 10.0)
    desired, current = square(), square(dx=0.05)
    cmd = ServoTask(desired, gain=g).command(current)
    assert cmd.gain == pytest.approx(g(0.05))


@pytest.mark.parametrize("bad", [dict(lambda_0=0.3, lambda_inf=0.4, slope_0=1.0), dict(lambda_0=1, lambda_inf=0, slope_0=1),
                                 dict(lambda_0=float("inf"), lambda_inf=1, slope_0=1)])
def test_bad_adaptive_gain(bad):
    with pytest.raises(VgnavError):
        AdaptiveGain(**bad)


def test_bad_constant_gain():
    with pytest.raises(VgnavError):
        ConstantGain(-1.0)


@pytest.mark.parametrize("dof, match", [(["vx", "yaw"], "unknown degree of freedom"), ([0, 0], "named twice"),
                                        ([], "at least one"), ([7], "index 0-5")])
def test_bad_dof(dof, match):
    with pytest.raises(VgnavError, match=match):
        ServoTask(square(), dof=dof)


def test_feedforward_and_weights():
    """u = pinv(L J) (-lambda W e - L T_ff): held inputs are compensated, values decay at their own rates."""
    desired = square()
    current = square(1.1, dx=0.03)
    J = np.eye(6)[:, 3:]  # control the three rotations, the translation is imposed
    T_ff = np.array([0.0, 0.0, 0.2, 0, 0, 0])
    W = np.array([1, 1, 1, 1, 2, 2, 2, 2.0])
    task = ServoTask(desired, gain=ConstantGain(0.5), interaction="current", jacobian=J, weights=W,
                     input_names=("wx", "wy", "wz"))
    cmd = task.command(current, feedforward_screw=T_ff)
    L = np.vstack([f.interaction_matrix() for f in current])
    e = cmd.error
    np.testing.assert_allclose(cmd.u, np.linalg.pinv(L @ J) @ (-0.5 * W * e - L @ T_ff), atol=1e-12)
    # the feed-forward changes the answer: the rotation compensates the imposed advance
    assert np.linalg.norm(cmd.u - task.command(current).u) > 1e-3
    with pytest.raises(VgnavError, match="weights"):
        ServoTask(desired, weights=[1, 2])


def test_task_is_read_only():
    task = ServoTask(square())
    with pytest.raises(AttributeError):
        task.desired = square(2.0)
    with pytest.raises(ValueError):
        task.s_d[0] = 1.0


def test_mismatched_features():
    task = ServoTask(square())
    with pytest.raises(VgnavError, match="do not match"):
        task.command(square()[:3])


def test_ill_conditioned_task_is_logged(caplog):
    # three points all but collinear constrain the task only barely (condition about 4e6)
    feats = [PointFeature(-0.1, 0.0, 1.0), PointFeature(0.0, 1e-3, 1.0), PointFeature(0.1, 0.0, 1.0)]
    with caplog.at_level("WARNING", logger="vgnav"):
        ServoTask(feats)
    assert "ill-conditioned" in caplog.text


def test_combination_matrix_task_function():
    """e = C (s - s_d) with a given C: de/dt = -lambda e on the linearised plant, and the positivity of
    C L(s) J (C L^ J)^-1 reported; a law whose L^ disagrees in sign with the plant's L(s) is reported non-positive."""
    from vgnav.servo import ConstantGain, ServoTask
    from vgnav.vision.features import PointFeature

    desired = [PointFeature(0.1, -0.2, 2.0), PointFeature(-0.3, 0.1, 3.0)]
    J = np.eye(6)[:, [0, 1]]  # vx, vy only: 2 inputs, 4 feature values
    L = np.vstack([f.interaction_matrix() for f in desired]) @ J
    C = np.linalg.pinv(L) * np.array([[2.0], [0.5]])  # a combination of our own (rows scaled)
    task = ServoTask(desired, gain=ConstantGain(0.8), interaction="desired", jacobian=J, combination=C)
    current = [PointFeature(0.12, -0.19, 2.0), PointFeature(-0.28, 0.11, 3.0)]
    cmd = task.command(current)
    e = C @ cmd.error
    np.testing.assert_allclose(cmd.task_error, e)
    np.testing.assert_allclose(C @ L @ cmd.u, -0.8 * e, atol=1e-12)  # the task decays at lambda
    assert cmd.positive
    # a rotation about the optical axis servoing a point half a turn away: L(s) J is the opposite of L(s_d) J,
    # so the desired-L law turns the wrong way, and positivity says so
    spin = ServoTask([PointFeature(0.1, 0.05, 2.0)], interaction="desired", dof=["wz"], combination=[[0.0, 1.0]])
    assert not spin.command([PointFeature(-0.1, -0.05, 2.0)]).positive
    assert spin.command([PointFeature(0.09, 0.06, 2.0)]).positive
    with pytest.raises(Exception, match="combination must be 2 x 4"):
        ServoTask(desired, jacobian=J, combination=np.ones((3, 4)))


def test_a_desired_interaction_task_reuses_its_matrix_and_commands_the_same(robot):
    """With ``interaction="desired"`` and the task's own Jacobian, ``C L J`` is the construction's: the command
    is the one computed afresh (the Jacobian passed in, which takes the general path)."""
    wf = WallFollowing("wall:W1", robot)
    rng = np.random.default_rng(4)
    for _ in range(200):
        s = wf.s_d + rng.normal(0, [0.05, 0.1])
        f = [LineFeature(float(s[0]), float(s[1]), wf.floor_plane)]
        ff = wf.J_vw[:, 0] * rng.uniform(0, 0.5)
        a = wf.task.command(f, feedforward_screw=ff)
        b = wf.task.command(f, jacobian=wf.task.jacobian, feedforward_screw=ff)
        np.testing.assert_array_equal(a.u, b.u)
        np.testing.assert_array_equal(a.CLJ, b.CLJ)
        assert a.positive == b.positive and a.rank.rank == b.rank.rank and a.gain == b.gain
