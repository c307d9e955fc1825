"""Interaction matrices against finite differences of our own projection."""

import numpy as np
import pytest

from vgnav import LineFeature, PointFeature, VgnavError, line_interaction_matrix, point_interaction_matrix
from vgnav.geometry.se3 import se3_exp, se3_inverse, transform_points
from vgnav.vision.features import stack_interaction_matrices
from vgnav.vision.lines import nearest_line_representation, plane_through_line, project_line

H = 1e-5  # step of the central differences


def moved(P_cam, T, h):
    """Camera-frame coordinates of static points after the camera moved with screw T for h seconds."""
    return transform_points(se3_inverse(se3_exp(np.asarray(T) * h)), P_cam)


def project(P):
    return P[..., :2] / P[..., 2:3]


def random_screw(rng):
    return np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)])


def test_point_matrix_matches_model(rng):
    x, y, Z = 0.2, -0.1, 2.0
    L = point_interaction_matrix(x, y, Z)
    np.testing.assert_allclose(L[0], [-1 / Z, 0, x / Z, x * y, -(1 + x * x), y])
    np.testing.assert_allclose(L[1], [0, -1 / Z, y / Z, 1 + y * y, -x * y, -x])


def test_point_matrix_finite_differences(rng):
    worst = 0.0
    for _ in range(300):
        P = rng.uniform([-2, -2, 0.5], [2, 2, 6])
        T = random_screw(rng)
        fd = (project(moved(P, T, H)) - project(moved(P, T, -H))) / (2 * H)
        x, y = P[:2] / P[2]
        pred = point_interaction_matrix(x, y, P[2]) @ T
        worst = max(worst, np.linalg.norm(fd - pred) / np.linalg.norm(pred))
    assert worst < 1e-5


def test_point_matrix_first_order(rng):
    """The prediction error shrinks like the step squared (second order), so L is the true derivative."""
    P, T = np.array([0.3, -0.4, 1.5]), random_screw(rng)
    x, y = P[:2] / P[2]
    pred = point_interaction_matrix(x, y, P[2]) @ T
    errs = [np.linalg.norm((project(moved(P, T, h)) - project(P)) / h - pred) for h in (1e-3, 1e-4)]
    assert errs[1] < errs[0] / 5  # forward differences: error O(h)
    assert errs[1] / np.linalg.norm(pred) < 1e-3


def line_params(P1, P2, ref=None):
    rho, theta, ok = project_line(P1, P2)
    assert ok
    return np.array(nearest_line_representation(rho, theta, *ref)) if ref is not None else np.array([rho, theta])


def test_line_matrix_finite_differences(rng):
    worst, n = 0.0, 0
    while n < 300:
        P1 = rng.uniform([-2, -2, 1], [2, 2, 6])
        P2 = rng.uniform([-2, -2, 1], [2, 2, 6])
        T = random_screw(rng)
        s0 = line_params(P1, P2)
        plus = line_params(*moved(np.array([P1, P2]), T, H), ref=s0)
        minus = line_params(*moved(np.array([P1, P2]), T, -H), ref=s0)
        fd = (plus - minus) / (2 * H)
        pred = line_interaction_matrix(s0[0], s0[1], plane_through_line(P1, P2)) @ T
        if np.linalg.norm(pred) < 1e-2:
            continue
        worst = max(worst, np.linalg.norm(fd - pred) / np.linalg.norm(pred))
        n += 1
    assert worst < 1e-5


def test_wall_floor_line_finite_differences(rng):
    """The wall-following case: the floor plane below a tilted camera."""
    tilt = np.radians(20)
    # camera 0.5 m above the floor, pitched down: "down" in the camera frame is (0, cos, sin)
    n_cam = np.array([0.0, np.cos(tilt), np.sin(tilt)])
    plane = np.array([*n_cam, -0.5])  # floor points satisfy n_cam . P = 0.5
    # two floor points (a wall/floor line 1.5 m to the right, running ahead)
    d_ahead = np.array([0.0, -np.sin(tilt), np.cos(tilt)])
    right = np.array([1.0, 0.0, 0.0])
    foot = 0.5 * n_cam  # the floor point straight below the camera
    P1, P2 = foot + 1.5 * right + 2 * d_ahead, foot + 1.5 * right + 6 * d_ahead
    assert np.allclose([plane[:3] @ P1 + plane[3], plane[:3] @ P2 + plane[3]], 0)
    s0 = line_params(P1, P2)
    for _ in range(50):
        T = random_screw(rng)
        fd = (line_params(*moved(np.array([P1, P2]), T, H), ref=s0) - line_params(*moved(np.array([P1, P2]), T, -H), ref=s0)) / (2 * H)
        pred = line_interaction_matrix(s0[0], s0[1], plane) @ T
        assert np.linalg.norm(fd - pred) < 1e-5 * np.linalg.norm(pred)


def test_any_plane_through_the_line_gives_the_same_matrix(rng):
    for _ in range(100):
        P1 = rng.uniform([-2, -2, 1], [2, 2, 6])
        P2 = rng.uniform([-2, -2, 1], [2, 2, 6])
        rho, theta, _ = project_line(P1, P2)
        ref = line_interaction_matrix(rho, theta, plane_through_line(P1, P2))
        for _ in range(5):
            plane = plane_through_line(P1, P2, normal_hint=rng.normal(size=3))
            if abs(plane[3]) < 1e-3:
                continue  # nearly through the optical centre: ill-posed
            np.testing.assert_allclose(line_interaction_matrix(rho, theta, plane), ref, atol=1e-8)
            np.testing.assert_allclose(line_interaction_matrix(rho, theta, 3.7 * plane), ref, atol=1e-8)


def test_line_matrix_of_the_other_representation(rng):
    """(-rho, theta + pi) is the same line: its rho row flips sign, its theta row does not."""
    plane = np.array([0.1, 0.9, 0.3, -0.7])
    L = line_interaction_matrix(0.4, 0.3, plane)
    L2 = line_interaction_matrix(-0.4, 0.3 + np.pi, plane)
    np.testing.assert_allclose(L2[0], -L[0], atol=1e-12)
    np.testing.assert_allclose(L2[1], L[1], atol=1e-12)


def test_plane_through_optical_centre_is_refused():
    with pytest.raises(VgnavError):
        line_interaction_matrix(0.1, 0.2, (0.0, 1.0, 0.0, 0.0))


def test_nonpositive_depth_is_refused():
    with pytest.raises(VgnavError):
        point_interaction_matrix(0.1, 0.2, -1.0)


def test_vectorized_forms_match_scalar(rng):
    x, y, Z = rng.normal(size=7), rng.normal(size=7), rng.uniform(0.5, 3, 7)
    L = point_interaction_matrix(x, y, Z)
    assert L.shape == (7, 2, 6)
    for i in range(7):
        np.testing.assert_array_equal(L[i], point_interaction_matrix(x[i], y[i], Z[i]))
    stacked = stack_interaction_matrices(L)
    assert stacked.shape == (14, 6)
    np.testing.assert_array_equal(stacked[2:4], L[1])
    rho, theta = rng.normal(size=5), rng.normal(size=5)
    planes = np.column_stack([rng.normal(size=(5, 3)), rng.uniform(0.5, 2, 5)])
    Ll = line_interaction_matrix(rho, theta, planes)
    assert Ll.shape == (5, 2, 6)
    for i in range(5):
        np.testing.assert_array_equal(Ll[i], line_interaction_matrix(rho[i], theta[i], planes[i]))


def test_line_matrix_is_the_one_line_law(rng):
    """One line's matrix is line_interaction_rows as it is (the law the kernels compile), to the bit, compiled or
    not; N lines' matrices are the same law on arrays."""
    from vgnav.geometry.kernels import compiled
    from vgnav.vision.line_interaction import line_interaction_rows

    fast = compiled(line_interaction_rows)
    rho, theta = rng.normal(size=6), rng.normal(size=6)
    planes = np.column_stack([rng.normal(size=(6, 3)), rng.uniform(0.5, 2, 6)])
    many = line_interaction_matrix(rho, theta, planes)
    for i in range(6):
        args = (float(rho[i]), float(theta[i]), *(float(v) for v in planes[i]))
        one = line_interaction_matrix(args[0], args[1], tuple(args[2:]))
        np.testing.assert_array_equal(one, line_interaction_rows(*args))
        np.testing.assert_array_equal(one, fast(*args))
        np.testing.assert_allclose(many[i], one, rtol=1e-14, atol=1e-15)  # numpy's cos and sin against math's


def test_feature_objects():
    p, pd = PointFeature(0.1, 0.2, 1.0), PointFeature(0.0, 0.25, 1.0)
    np.testing.assert_allclose(p.error(pd), [0.1, -0.05])
    np.testing.assert_array_equal(p.interaction_matrix(), point_interaction_matrix(0.1, 0.2, 1.0))
    plane = (0.0, 1.0, 0.0, -0.5)
    line, line_d = LineFeature(0.3, np.pi - 0.01, plane), LineFeature(0.3, -np.pi + 0.01, plane)
    np.testing.assert_allclose(line.error(line_d), [0.0, -0.02], atol=1e-12)  # theta error wrapped
    flipped = LineFeature(-0.3, 0.01, plane)  # the same line as (0.3, pi + 0.01)
    np.testing.assert_allclose(flipped.error(line_d), [0.0, 0.0], atol=1e-12)


def test_points_as_one_feature_stack_the_point_rows_bit_for_bit(rng):
    """PointFeatures' matrix (the rows' law compiled) is the points' matrices stacked, to the bit; the rows'
    law is the one point_interaction_matrix and the mean abscissa use."""
    from vgnav.vision.features import MeanAbscissaFeature, PointFeatures, point_x_row, point_y_row

    xy, Z = rng.normal(0, 0.4, (5, 2)), rng.uniform(0.3, 6, 5)
    points = [PointFeature(float(x), float(y), float(z)) for (x, y), z in zip(xy, Z)]
    feature = PointFeatures(xy, Z)
    np.testing.assert_array_equal(feature.interaction_matrix(), np.vstack([p.interaction_matrix() for p in points]))
    np.testing.assert_array_equal(feature.s, xy.ravel())
    desired = PointFeatures(xy[::-1], Z)
    np.testing.assert_array_equal(feature.error(desired), (xy - xy[::-1]).ravel())
    assert feature.aligned_to(desired) is feature
    x, y, z = points[0].x, points[0].y, points[0].Z
    np.testing.assert_array_equal(point_interaction_matrix(x, y, z), [point_x_row(x, y, z), point_y_row(x, y, z)])
    mean = MeanAbscissaFeature(tuple(points)).interaction_matrix()
    np.testing.assert_allclose(mean[0], feature.interaction_matrix()[::2].mean(axis=0), rtol=1e-15, atol=1e-16)


def test_points_as_one_feature_refuse_a_point_behind_and_a_mismatch():
    from vgnav.vision.features import PointFeatures

    with pytest.raises(VgnavError, match="depth Z must be positive, got -1"):
        PointFeatures([[0.1, 0.2], [0.0, 0.0]], [1.0, -1.0]).interaction_matrix()
    with pytest.raises(VgnavError, match="shape"):
        PointFeatures([[0.1, 0.2]], [1.0, 2.0])
    with pytest.raises(VgnavError, match="2 points against 1 desired"):
        PointFeatures([[0.1, 0.2], [0.0, 0.0]], [1.0, 1.0]).error(PointFeatures([[0.1, 0.2]], [1.0]))
