import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vgnav.vision.lines import (
    clip_segment_to_rectangle,
    line_through_image_points,
    nearest_line_representation,
    normalize_line,
    project_line,
    project_segments,
)

finite = st.floats(-50, 50, allow_nan=False)
angles = st.floats(-20, 20, allow_nan=False)


def on_line(xy, rho, theta):
    return xy[..., 0] * np.cos(theta) + xy[..., 1] * np.sin(theta) - rho


@settings(deadline=None, max_examples=300)
@given(finite, angles)
def test_normalize_line_is_canonical_and_the_same_line(rho, theta):
    r, t = normalize_line(rho, theta)
    assert r >= 0 and -math.pi < t <= math.pi
    # two points of the original line lie on the normalized one
    for s in (-3.0, 4.0):
        p = np.array([rho * math.cos(theta) - s * math.sin(theta), rho * math.sin(theta) + s * math.cos(theta)])
        assert abs(on_line(p, r, t)) < 1e-9 * (1 + abs(rho) + abs(s))
    # (rho, theta) and (-rho, theta + pi) normalize alike
    r2, t2 = normalize_line(-rho, theta + math.pi)
    assert r2 == pytest.approx(r, abs=1e-12)
    assert math.cos(t2 - t) == pytest.approx(1.0, abs=1e-9)


def test_normalize_line_through_centre():
    assert normalize_line(0.0, math.radians(120))[1] == pytest.approx(math.radians(-60))


def test_nearest_representation_is_continuous():
    # a line crossing the principal point: canonical theta jumps by pi, the nearest one does not
    r, t = nearest_line_representation(0.01, math.pi / 2 + math.pi, -0.01, math.pi / 2)
    assert r == pytest.approx(-0.01) and t == pytest.approx(math.pi / 2)


def test_project_line_contains_projected_points(rng):
    for _ in range(100):
        P1, P2 = rng.normal(size=3) + [0, 0, 4], rng.normal(size=3) + [0, 0, 4]
        rho, theta, ok = project_line(P1, P2)
        assert ok and rho >= 0
        for P in (P1, P2, 0.3 * P1 + 0.7 * P2):
            assert abs(on_line(P[:2] / P[2], rho, theta)) < 1e-9


def test_project_line_degenerate_through_optical_centre():
    rho, theta, ok = project_line(np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 3.0]))
    assert not ok and math.isnan(rho)


def test_project_line_wholly_behind_the_camera():
    rho, theta, ok = project_line(np.array([-1.0, 0.5, -2.0]), np.array([1.0, 0.5, -2.0]))
    assert not ok and math.isnan(rho) and math.isnan(theta)
    # the same line in front is fine
    assert project_line(np.array([-1.0, 0.5, 2.0]), np.array([1.0, 0.5, 2.0]))[2]


def test_normalize_line_has_no_negative_zero():
    assert math.copysign(1.0, normalize_line(-0.0, 0.3)[0]) == 1.0


def test_line_through_image_points():
    rho, theta = line_through_image_points([0.0, 0.2], [1.0, 0.2])  # y = 0.2
    assert rho == pytest.approx(0.2) and theta == pytest.approx(math.pi / 2)


def test_liang_barsky():
    a = np.array([[-2.0, 0.0], [0.5, 0.5], [2.0, 2.0]])
    b = np.array([[2.0, 0.0], [0.6, 0.6], [3.0, 3.0]])
    ac, bc, inside = clip_segment_to_rectangle(a, b, (-1, 1, -1, 1))
    assert inside.tolist() == [True, True, False]
    np.testing.assert_allclose(ac[0], [-1, 0])
    np.testing.assert_allclose(bc[0], [1, 0])
    np.testing.assert_allclose(ac[1], [0.5, 0.5])
    np.testing.assert_allclose(bc[1], [0.6, 0.6])
    assert np.isnan(ac[2]).all() and np.isnan(bc[2]).all()


def test_segment_partly_behind_and_partly_outside(intrinsics):
    # a floor line 0.5 m below the camera running from behind it to far ahead
    P1, P2 = np.array([0.3, 0.5, -2.0]), np.array([0.3, 0.5, 20.0])
    seg = project_segments(P1, P2, intrinsics)
    assert seg.status[0] == "visible"
    ends = seg.ends_xy[0]
    assert np.all(intrinsics.in_image(ends))
    # the near end is cut by the image border, not the camera plane: y = 0.5 / Z = y_max
    y_max = intrinsics.normalized_bounds[3]
    assert ends[:, 1].max() == pytest.approx(y_max)
    # the 3-D ends lie on the segment and image onto the 2-D ends
    cam = seg.ends_cam[0]
    np.testing.assert_allclose(cam[:, :2] / cam[:, 2:3], ends, atol=1e-12)
    np.testing.assert_allclose(cam[:, 0], 0.3)
    np.testing.assert_allclose(cam[:, 1], 0.5)
    assert abs(on_line(ends, seg.rho[0], seg.theta[0])).max() < 1e-12


def test_segment_status(intrinsics):
    P1 = np.array([[0, 0.5, -3.0], [10, 0.5, 2.0], [0, 0, 1.0], [-1, 0.1, 2.0]])
    P2 = np.array([[0, 0.5, -1.0], [11, 0.5, 3.0], [0, 0, 2.0], [1, 0.1, 2.0]])
    seg = project_segments(P1, P2, intrinsics)
    assert seg.status.tolist() == ["behind", "outside_image", "degenerate", "visible"]
    assert np.isnan(seg.rho[:3]).all() and not np.isnan(seg.rho[3])
