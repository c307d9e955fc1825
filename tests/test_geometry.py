import math

import numpy as np
import pytest
from scipy.linalg import expm

from vgnav.geometry import rot_x, rot_y, rot_z, se3_exp, se3_inverse, skew, transform_points, wrap_angle


def twist_matrix(xi):
    M = np.zeros((4, 4))
    M[:3, :3] = skew(xi[3:])
    M[:3, 3] = xi[:3]
    return M


@pytest.mark.parametrize("scale", [0.0, 1e-9, 5e-7, 1.001e-3, 0.999e-2, 1.001e-2, 0.05, 1.0, 3.0])
def test_se3_exp_matches_the_matrix_exponential(rng, scale):
    for _ in range(20):
        xi = rng.normal(size=6)
        xi[3:] *= scale / max(np.linalg.norm(xi[3:]), 1e-300)
        np.testing.assert_allclose(se3_exp(xi), expm(twist_matrix(xi)), atol=2e-14, rtol=1e-12)


def test_se3_inverse_and_transform(rng):
    T = se3_exp(rng.normal(size=6))
    np.testing.assert_allclose(se3_inverse(T) @ T, np.eye(4), atol=1e-14)
    p = rng.normal(size=(5, 3))
    np.testing.assert_allclose(transform_points(se3_inverse(T), transform_points(T, p)), p, atol=1e-13)


def test_elementary_rotations():
    np.testing.assert_allclose(rot_z(math.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(rot_x(math.pi / 2) @ [0, 1, 0], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(rot_y(math.pi / 2) @ [0, 0, 1], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(skew([1, 2, 3]) @ [4, 5, 6], np.cross([1, 2, 3], [4, 5, 6]))


@pytest.mark.parametrize("a, expected", [(0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi), (3 * math.pi, math.pi),
                                         (2 * math.pi + 0.1, 0.1), (-0.1, -0.1), (-2 * math.pi - 0.1, -0.1)])
def test_wrap_angle(a, expected):
    assert wrap_angle(a) == pytest.approx(expected, abs=1e-12)


def test_wrap_angle_arrays(rng):
    a = rng.uniform(-50, 50, 1000)
    w = wrap_angle(a)
    assert np.all((w > -math.pi) & (w <= math.pi))
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-12)
    np.testing.assert_allclose(np.sin(w), np.sin(a), atol=1e-12)
