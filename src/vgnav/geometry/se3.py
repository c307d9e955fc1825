"""Rotations and rigid transforms as 3x3 / 4x4 numpy arrays.

Frame-pair names follow the ``aTb`` habit: ``aTb`` maps coordinates in frame
b to frame a, ``p_a = aTb @ p_b``. A velocity screw is
``xi = [vx, vy, vz, wx, wy, wz]`` (m/s, rad/s) expressed in the moving frame.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["rot_x", "rot_y", "rot_z", "skew", "se3_exp", "se3_inverse", "transform_points"]


def rot_x(angle_rad: float) -> np.ndarray:
    """Rotation about x: ``[[1,0,0],[0,c,-s],[0,s,c]]``."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle_rad: float) -> np.ndarray:
    """Rotation about y: ``[[c,0,s],[0,1,0],[-s,0,c]]``."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle_rad: float) -> np.ndarray:
    """Rotation about z: ``[[c,-s,0],[s,c,0],[0,0,1]]``."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def skew(w) -> np.ndarray:
    """The cross-product matrix ``[w]x`` with ``[w]x p = w x p``."""
    wx, wy, wz = np.asarray(w, dtype=float)
    return np.array([[0.0, -wz, wy], [wz, 0.0, -wx], [-wy, wx, 0.0]])


def se3_exp(xi) -> np.ndarray:
    """The rigid motion after moving with the constant screw ``xi`` for unit time.

    ``exp([xi]^) = [[R, V v], [0, 1]]`` with Rodrigues'
    ``R = I + sin(t)/t K + (1-cos t)/t^2 K^2`` and
    ``V = I + (1-cos t)/t^2 K + (t - sin t)/t^3 K^2``, ``K = [w]x``, ``t = |w|``.
    Multiply ``xi`` by ``dt`` for a step of ``dt`` seconds; the result is
    ``aTa'``, the pose after the step in the frame before it.
    """
    return np.array(se3_exp_elements(*np.asarray(xi, dtype=float).reshape(6).tolist()) + (0.0, 0.0, 0.0, 1.0)).reshape(4, 4)


def se3_exp_elements(vx: float, vy: float, vz: float, wx: float, wy: float, wz: float) -> tuple:
    """The top three rows of :func:`se3_exp` of the screw ``(v, w)``, row by row (12 floats), from scalars alone
    (a few scalars beat a dozen small array operations; numba compiles it as it is for the compiled kernels)."""
    t2 = wx * wx + wy * wy + wz * wz
    t = math.sqrt(t2)
    if t < 1e-2:  # Taylor series (avoids the cancellation in t - sin t); next terms < 1e-20
        t4 = t2 * t2
        A = 1.0 - t2 / 6.0 + t4 / 120.0 - t4 * t2 / 5040.0
        B = 0.5 - t2 / 24.0 + t4 / 720.0 - t4 * t2 / 40320.0
        C = 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t4 * t2 / 362880.0
    else:
        A = math.sin(t) / t
        B = (1.0 - math.cos(t)) / t2
        C = (t - math.sin(t)) / (t2 * t)
    # K^2 = w w^T - t^2 I
    xx, yy, zz, xy, xz, yz = wx * wx - t2, wy * wy - t2, wz * wz - t2, wx * wy, wx * wz, wy * wz
    return (1.0 + B * xx, -A * wz + B * xy, A * wy + B * xz,
            (1.0 + C * xx) * vx + (-B * wz + C * xy) * vy + (B * wy + C * xz) * vz,
            A * wz + B * xy, 1.0 + B * yy, -A * wx + B * yz,
            (B * wz + C * xy) * vx + (1.0 + C * yy) * vy + (-B * wx + C * yz) * vz,
            -A * wy + B * xz, A * wx + B * yz, 1.0 + B * zz,
            (-B * wy + C * xz) * vx + (B * wx + C * yz) * vy + (1.0 + C * zz) * vz)


def se3_inverse(aTb: np.ndarray) -> np.ndarray:
    """``bTa = inv(aTb) = [[R^T, -R^T t], [0, 1]]``."""
    R, t = aTb[:3, :3], aTb[:3, 3]
    out = np.empty((4, 4))
    out[:3, :3] = R.T
    out[:3, 3] = -R.T @ t
    out[3] = 0.0, 0.0, 0.0, 1.0
    return out


def transform_points(aTb: np.ndarray, p_b) -> np.ndarray:
    """Map points (N, 3) or (3,) from frame b to frame a: ``p_a = R p_b + t``."""
    p_b = np.asarray(p_b, dtype=float)
    return p_b @ aTb[:3, :3].T + aTb[:3, 3]
