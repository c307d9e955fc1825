"""The mobile camera platform: screw against finite differences of the camera frame's motion."""

import math

import numpy as np
import pytest

from vgnav import camera_screw, inputs_from_screw, platform_jacobian
from vgnav.platform import base_R_camera, unicycle_step, world_T_camera
from vgnav.geometry.se3 import se3_inverse

H = 1e-5


def camera_pose_at(t, pose, u, pan, tilt, offset):
    """wTc after t seconds of constant (v, w, pan rate) from the base pose, exact arcs."""
    v, w, wc = u
    x, y, th = unicycle_step(*pose, v, w, t)
    return world_T_camera(x, y, th, pan + wc * t, tilt, offset)


def fd_screw(pose, u, pan, tilt, offset):
    """The camera screw in the camera frame by central differences of cTc(t) = inv(wTc(0)) wTc(t)."""
    c0 = se3_inverse(camera_pose_at(0.0, pose, u, pan, tilt, offset))
    plus = c0 @ camera_pose_at(H, pose, u, pan, tilt, offset)
    minus = c0 @ camera_pose_at(-H, pose, u, pan, tilt, offset)
    v = (plus[:3, 3] - minus[:3, 3]) / (2 * H)
    dR = (plus[:3, :3] - minus[:3, :3]) / (2 * H)  # = [w]x
    return np.concatenate([v, [dR[2, 1], dR[0, 2], dR[1, 0]]])


def test_camera_axes_are_a_rotation():
    for pan, tilt in [(0, 0), (0.3, 0.35), (-2.0, -0.2)]:
        R = base_R_camera(pan, tilt)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
    R = base_R_camera(0.0, 0.0)
    np.testing.assert_allclose(R[:, 2], [1, 0, 0])   # optical axis forward
    np.testing.assert_allclose(R[:, 0], [0, -1, 0])  # image x to the right
    np.testing.assert_allclose(R[:, 1], [0, 0, -1])  # image y down


def test_platform_screw_finite_differences(rng):
    worst = 0.0
    for _ in range(300):
        pose = (*rng.uniform(-5, 5, 2), rng.uniform(-np.pi, np.pi))
        u = (rng.uniform(-0.5, 0.5), rng.uniform(-1.5, 1.5), rng.uniform(-2, 2))
        pan, tilt = rng.uniform(-3, 3), rng.uniform(-0.6, 0.6)
        offset = rng.uniform([-0.3, -0.3, 0.2], [0.3, 0.3, 1.0])
        T = camera_screw(*u, pan, tilt, offset)
        fd = fd_screw(pose, u, pan, tilt, offset)
        worst = max(worst, np.linalg.norm(fd - T) / np.linalg.norm(T))
    assert worst < 1e-5


def test_screw_special_case_of_the_model():
    """psi = 0, dy = 0: T = [-dx w, -v sin(phi), v cos(phi), 0, -w cos(phi), -w sin(phi)]."""
    v, w, phi, dx = 0.3, 0.7, 0.35, 0.12
    T = camera_screw(v, w, 0.0, 0.0, phi, (dx, 0.0, 0.5))
    np.testing.assert_allclose(T, [-dx * w, -v * math.sin(phi), v * math.cos(phi), 0, -w * math.cos(phi), -w * math.sin(phi)])


def test_height_drops_out():
    a = camera_screw(0.3, 0.4, 0.2, 0.5, 0.3, (0.1, 0.05, 0.2))
    b = camera_screw(0.3, 0.4, 0.2, 0.5, 0.3, (0.1, 0.05, 1.7))
    np.testing.assert_array_equal(a, b)


def test_inverse_recovers_reachable_screws(rng):
    for _ in range(50):
        pan, tilt = rng.uniform(-3, 3), rng.uniform(-0.6, 0.6)
        offset = rng.uniform(-0.3, 0.3, 3)
        J = platform_jacobian(pan, tilt, offset)
        u = rng.normal(size=3)
        np.testing.assert_allclose(inputs_from_screw(J @ u, J), u, atol=1e-10)


def test_inverse_of_an_unreachable_screw_is_its_projection():
    J = platform_jacobian(0.0, 0.0, (0.0, 0.0, 0.5))
    # a sideways camera translation (vx) is not reachable with the camera on the base axis
    u = inputs_from_screw([1.0, 0, 0, 0, 0, 0], J)
    np.testing.assert_allclose(u, 0, atol=1e-12)
    # a forward screw plus an unreachable roll keeps the reachable forward speed
    u = inputs_from_screw([0, 0, 0.3, 0.5, 0, 0], J)
    np.testing.assert_allclose(u, [0.3, 0, 0], atol=1e-12)


def test_servo_task_on_platform_inputs_with_fixed_speed(rng):
    """Wall following's shape through the task function: v held and fed forward, w and the pan rate servoed;
    the law realises the desired feature velocity -lambda (s - s_d) exactly when it is reachable."""
    from vgnav.servo import ConstantGain, ServoTask
    from vgnav.vision.features import PointFeature

    tilt, offset = 0.35, (0.15, 0.0, 0.5)  # camera ahead of the base axis: w and pan rate separable
    J = platform_jacobian(0.2, tilt, offset)
    desired = [PointFeature(0.1, -0.2, 2.0), PointFeature(-0.3, 0.1, 3.0)]
    lam = 0.7
    task = ServoTask(desired, gain=ConstantGain(lam), interaction="desired", jacobian=J[:, 1:],
                     input_names=("w", "pan_rate"))
    u_true = np.array([0.3, -0.4, 0.25])
    e = -(task.L_desired @ J @ u_true) / lam  # so that -lambda e is the feature velocity u_true causes
    current = [PointFeature(d.x + e[2 * i], d.y + e[2 * i + 1], d.Z) for i, d in enumerate(desired)]
    cmd = task.command(current, feedforward_screw=J[:, 0] * u_true[0])
    np.testing.assert_allclose(cmd.u, u_true[1:], atol=1e-10)


def test_unicycle_exact_arcs():
    x, y, th = unicycle_step(0.0, 0.0, 0.0, 1.0, math.pi / 2, 1.0)  # a quarter circle of radius 2/pi
    r = 2 / math.pi
    assert (x, y, th) == pytest.approx((r, r, math.pi / 2))
    # two half steps equal one step (exact, not Euler)
    half = unicycle_step(*unicycle_step(1.0, 2.0, 0.3, 0.4, 0.9, 0.5), 0.4, 0.9, 0.5)
    assert half == pytest.approx(unicycle_step(1.0, 2.0, 0.3, 0.4, 0.9, 1.0), abs=1e-12)
    # exact near w = 0 too: against the closed form in long double-free terms
    for w in (1.01e-9, 1e-7, 1e-4):
        x, y, th = unicycle_step(0.0, 0.0, 0.0, 0.5, w, 1.0)
        assert x == pytest.approx(math.sin(w) * 0.5 / w, abs=1e-15)
        assert y == pytest.approx(0.5 * w / 2, rel=1e-6)  # (1 - cos w) / w * 0.5 ~ 0.5 w / 2
    # continuous at w -> 0
    assert unicycle_step(0, 0, 0.4, 0.5, 1e-12, 2.0) == pytest.approx(unicycle_step(0, 0, 0.4, 0.5, 1e-8, 2.0), abs=1e-7)


def test_camera_on_the_base_axis_sees_only_the_total_turn_rate(rng):
    """With dx = dy = 0, w and the pan rate move the camera alike: only w + w_c is constrained, and a task over
    both is refused as underconstrained; over the pan rate alone, with w fed forward, it is unique again."""
    from vgnav.errors import UnderconstrainedTaskError
    from vgnav.servo import ConstantGain, ServoTask
    from vgnav.vision.features import PointFeature

    J = platform_jacobian(0.2, 0.35, (0.0, 0.0, 0.5))
    np.testing.assert_allclose(J[:, 1], J[:, 2])
    desired = [PointFeature(0.1, -0.2, 2.0), PointFeature(-0.3, 0.1, 3.0)]
    with pytest.raises(UnderconstrainedTaskError):
        ServoTask(desired, jacobian=J[:, 1:], input_names=("w", "pan_rate"))
    task = ServoTask(desired, gain=ConstantGain(1.0), jacobian=J[:, [2]], input_names=("pan_rate",))
    u_true = np.array([0.3, -0.4, 0.25])
    e = -(task.L_desired @ J @ u_true)
    current = [PointFeature(d.x + e[2 * i], d.y + e[2 * i + 1], d.Z) for i, d in enumerate(desired)]
    cmd = task.command(current, feedforward_screw=J[:, :2] @ u_true[:2])
    np.testing.assert_allclose(cmd.u, [0.25], atol=1e-10)
