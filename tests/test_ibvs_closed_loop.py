"""Closed-loop 4-point IBVS of a free-flying 6-DOF camera, for the three interaction-matrix choices.

Start poses are drawn (seeded) around the desired pose, the camera 1 m in
front of a 0.3 m square: translation +-0.25 m, depth -0.5 / +0.3 m,
rotation +-20 deg about x and y and +-90 deg about the optical axis, true
depths; draws whose points do not start 20 px inside the image are
redrawn. Known failure, documented here: the desired-L law advances the
camera towards the target while it turns about the optical axis, and at
large rotations (from about 65 deg in our sweeps) the points leave the
image; current-L and mean-L converge from every start.
"""

import math

import numpy as np
import pytest

from vgnav import ConstantGain, ServoTask
from vgnav.sim import (
    StartOffset,
    desired_pose_facing,
    perturbed_pose,
    point_features,
    run_free_camera_ibvs,
    sample_start_offsets,
    square_target,
)

LAMBDA, N_STARTS = 1.0, 24
DESIRED_L_SAFE_ROLL_DEG = 60.0


@pytest.fixture(scope="module")
def setup(intrinsics):
    points = square_target(0.3)
    wTc_d = desired_pose_facing(1.0)
    _, desired = point_features(wTc_d, points, intrinsics)
    starts = sample_start_offsets(np.random.default_rng(2026), N_STARTS, intrinsics, points, wTc_d)
    return points, wTc_d, desired, starts


def run(setup, intrinsics, choice, offset, dt):
    points, wTc_d, desired, _ = setup
    task = ServoTask(desired, gain=ConstantGain(LAMBDA), interaction=choice)
    return run_free_camera_ibvs(task, points, perturbed_pose(wTc_d, offset), intrinsics, dt)


def test_the_starts_cover_the_ranges(setup):
    starts = setup[3]
    assert len(starts) == N_STARTS
    a = np.array([s.as_list() for s in starts])
    assert np.abs(a[:, :2]).max() <= 0.25 and a[:, 2].min() >= -0.5 and a[:, 2].max() <= 0.3
    assert np.abs(a[:, 3:5]).max() <= 20 and np.abs(a[:, 5]).max() <= 90
    assert np.abs(a[:, 5]).max() > 70 and a[:, 2].min() < -0.3  # large rolls and close starts are in the sample


@pytest.mark.parametrize("choice", ["desired", "current", "mean"])
def test_converges_from_every_start(setup, intrinsics, robot, choice):
    dt = robot.camera.frame_period_s
    expected_ratio = 1 - LAMBDA * dt
    failures = []
    for offset in setup[3]:
        r = run(setup, intrinsics, choice, offset, dt)
        roll = abs(math.degrees(offset.rz_rad))
        if not r.succeeded:
            failures.append((roll, r.reason))
            continue
        # converged: error below 1e-6 of its start, the points always in the image
        assert r.error_norms[-1] <= 1e-6 * r.error_norms[0]
        assert r.min_margin_px >= 0
        uv = intrinsics.to_pixels(r.image_xy)
        assert np.all((uv >= 0) & (uv <= [intrinsics.width_px, intrinsics.height_px]))
        # near the goal the error decays geometrically at 1 - lambda dt per step
        near = r.error_norms[1:] < 1e-3 * r.error_norms[0]
        ratios = r.error_ratios()[near]
        assert ratios.size > 50
        assert np.max(np.abs(ratios - expected_ratio)) < 1e-3
        # and the camera is back at the desired pose
        np.testing.assert_allclose(r.poses[-1], setup[1], atol=1e-5)
    if choice == "desired":
        # documented failure: only at large rotations about the optical axis, by losing the points
        assert all(roll > DESIRED_L_SAFE_ROLL_DEG and reason == "features_lost" for roll, reason in failures), failures
        assert len(failures) < N_STARTS // 4
    else:
        assert failures == []


def test_desired_L_loses_the_points_at_a_large_roll(setup, intrinsics, robot):
    """The known failure, pinned down: a 79 deg roll with a small offset."""
    offset = StartOffset(0.128, -0.167, 0.236, *np.radians([3.866, -6.823, 78.596]))
    dt = robot.camera.frame_period_s
    r = run(setup, intrinsics, "desired", offset, dt)
    assert r.status == "failed" and r.reason == "features_lost"
    # it moved towards the target before losing them: the depth shrank
    assert r.poses[-1][2, 3] > r.poses[0][2, 3]
    for choice in ("current", "mean"):
        assert run(setup, intrinsics, choice, offset, dt).succeeded


def test_adaptive_gain_converges_faster(setup, intrinsics, robot):
    from vgnav import AdaptiveGain

    points, wTc_d, desired, starts = setup
    dt = robot.camera.frame_period_s
    constant = run(setup, intrinsics, "mean", starts[1], dt)
    task = ServoTask(desired, gain=AdaptiveGain(4.0, 1.0, 30.0), interaction="mean")
    adaptive = run_free_camera_ibvs(task, points, perturbed_pose(wTc_d, starts[1]), intrinsics, dt)
    assert adaptive.succeeded and adaptive.steps < 0.5 * constant.steps


def test_step_budget_is_a_timeout(setup, intrinsics, robot):
    points, wTc_d, desired, starts = setup
    task = ServoTask(desired, gain=ConstantGain(LAMBDA), interaction="mean")
    r = run_free_camera_ibvs(task, points, perturbed_pose(wTc_d, starts[0]), intrinsics, robot.camera.frame_period_s,
                             max_steps=20)
    assert r.status == "failed" and r.reason == "timeout" and r.steps == 20


def test_the_compiled_view_and_motion_are_the_projection_and_the_exponential(intrinsics):
    """free_camera_kernel.view gives point_features' projection (NaN behind the camera, the same points in the
    image), moved gives wTc exp(dt [T]^), both to rounding."""
    from vgnav.geometry.se3 import se3_exp
    from vgnav.sim.free_camera_kernel import moved, view

    rng = np.random.default_rng(7)
    K = intrinsics
    for _ in range(300):
        wTc = perturbed_pose(desired_pose_facing(rng.uniform(0.3, 3)),
                             StartOffset(*rng.uniform(-0.5, 0.5, 3), *rng.uniform(-1.5, 1.5, 3)))
        points = rng.uniform([-1, -1, -0.5], [1, 1, 0.5], (6, 3))
        proj, (features,) = point_features(wTc, points, K)
        xy, Z, n_in = view(wTc, points, K.fx_px, K.fy_px, K.cx_px, K.cy_px, float(K.width_px), float(K.height_px))
        np.testing.assert_allclose(xy, proj.xy, rtol=1e-13, atol=1e-13)
        assert np.array_equal(np.isnan(xy), np.isnan(proj.xy)) and n_in == proj.in_image.sum()
        np.testing.assert_allclose(Z, proj.depth_m, atol=1e-14)
        np.testing.assert_array_equal(features.s, proj.xy.ravel())
        T, dt = rng.normal(0, 1, 6), rng.uniform(0.01, 0.5)
        np.testing.assert_allclose(moved(wTc, T, dt), wTc @ se3_exp(T * dt), atol=1e-14)


@pytest.mark.parametrize("choice", ["desired", "current", "mean"])
def test_the_points_as_one_feature_servo_as_the_points_one_by_one(setup, intrinsics, robot, choice):
    """The run of vgnav servo ibvs (the points as one PointFeatures) and the same task on four PointFeature
    objects (the general path: one matrix a feature, stacked): the same run to rounding."""
    from vgnav.vision.features import PointFeature

    points, wTc_d, desired, starts = setup
    one_by_one = [PointFeature(float(x), float(y), float(z)) for (x, y), z in zip(desired[0].xy, desired[0].Z)]
    for offset in starts[:4]:
        start, dt = perturbed_pose(wTc_d, offset), robot.camera.frame_period_s
        a = run_free_camera_ibvs(ServoTask(desired, ConstantGain(LAMBDA), choice), points, start, intrinsics, dt)
        b = run_free_camera_ibvs(ServoTask(one_by_one, ConstantGain(LAMBDA), choice), points, start, intrinsics, dt)
        assert (a.status, a.reason, a.steps) == (b.status, b.reason, b.steps)
        for name in ("error_norms", "image_xy", "screws", "poses", "gains", "desired_xy"):
            np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-12, atol=1e-12, err_msg=name)
        margins = intrinsics.margin_px(a.image_xy)
        assert a.min_margin_px == pytest.approx(b.min_margin_px, abs=1e-9) and a.min_margin_px == margins.min()
