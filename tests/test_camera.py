import math

import numpy as np
import pytest

from vgnav import CameraIntrinsics, ConfigError, project_points


def test_intrinsics_from_fov(intrinsics):
    # 640 x 480, 60 deg horizontal: fx = 320 / tan(30 deg)
    assert intrinsics.fx_px == pytest.approx(320 / math.tan(math.radians(30)))
    assert intrinsics.fy_px == intrinsics.fx_px
    assert (intrinsics.cx_px, intrinsics.cy_px) == (320, 240)
    assert math.degrees(intrinsics.hfov_rad) == pytest.approx(60)
    assert math.degrees(intrinsics.vfov_rad) == pytest.approx(2 * math.degrees(math.atan(240 / intrinsics.fy_px)))
    x0, x1, y0, y1 = intrinsics.normalized_bounds
    assert x1 == pytest.approx(math.tan(math.radians(30)))
    assert x0 == pytest.approx(-x1) and y0 == pytest.approx(-y1)


def test_pixel_normalized_round_trip(rng):
    K = CameraIntrinsics(800, 600, 700.0, 710.0, 390.0, 310.0)
    xy = rng.normal(size=(50, 2))
    np.testing.assert_allclose(K.to_normalized(K.to_pixels(xy)), xy, atol=1e-12)
    uv = K.to_pixels(xy)
    hom = (K.K @ np.column_stack([xy, np.ones(50)]).T).T
    np.testing.assert_allclose(uv, hom[:, :2], atol=1e-9)


def test_project_points_front_behind_outside(intrinsics):
    P = np.array([[0.0, 0.0, 2.0], [0.1, -0.2, 1.0], [0.0, 0.0, -1.0], [5.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    proj = project_points(P, intrinsics)
    np.testing.assert_allclose(proj.xy[0], [0, 0])
    np.testing.assert_allclose(proj.xy[1], [0.1, -0.2])
    np.testing.assert_allclose(proj.uv[0], [320, 240])
    assert proj.in_front.tolist() == [True, True, False, True, False]
    assert proj.in_image.tolist() == [True, True, False, False, False]
    assert np.all(np.isnan(proj.xy[2])) and np.all(np.isnan(proj.xy[4]))


def test_in_image_margin(intrinsics):
    xy = intrinsics.to_normalized(np.array([[5.0, 240.0], [320.0, 240.0]]))
    assert intrinsics.in_image(xy).tolist() == [True, True]
    assert intrinsics.in_image(xy, margin_px=10).tolist() == [False, True]


@pytest.mark.parametrize("hfov_deg", [0, 180, -5])
def test_bad_fov_is_a_config_error(hfov_deg):
    with pytest.raises(ConfigError):
        CameraIntrinsics.from_fov(640, 480, math.radians(hfov_deg))


def test_margin_px(intrinsics):
    xy = intrinsics.to_normalized(np.array([[5.0, 240.0], [320.0, 240.0], [-3.0, 100.0]]))
    xy = np.vstack([xy, [np.nan, np.nan]])
    np.testing.assert_allclose(intrinsics.margin_px(xy), [5.0, 240.0, -3.0, -np.inf])
