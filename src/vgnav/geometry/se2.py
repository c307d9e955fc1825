"""Rigid motions of the floor, SE(2), on plain numpy arrays.

A pose ``(x, y, theta)`` is the frame ``F`` at ``(x, y)`` turned by
``theta`` in a parent frame ``P``; a point ``q_F`` of ``F`` is at
``q_P = R(theta) q_F + (x, y)`` in ``P`` (:func:`se2_apply`), and back by
``q_F = R(theta)^T (q_P - (x, y))`` (:func:`se2_apply_inverse`).
Composition ``pTq = pTa aTq`` is :func:`se2_compose`, the relative pose
``aTb = pTa^-1 pTb`` :func:`se2_relative`.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.geometry.angles import wrap_angle

__all__ = ["rot2", "se2_apply", "se2_apply_inverse", "se2_compose", "se2_relative"]


def rot2(theta_rad: float) -> np.ndarray:
    """``R(theta)``, the 2 x 2 rotation by ``theta`` (counter-clockwise)."""
    c, s = math.cos(theta_rad), math.sin(theta_rad)
    return np.array([[c, -s], [s, c]])


def se2_apply(pose, points) -> np.ndarray:
    """``R(theta) q + t``: points (N, 2) or one point (2,) of the frame at ``pose`` in its parent frame."""
    x, y, th = (float(v) for v in pose[:3])
    q = np.asarray(points, float)
    return q @ rot2(th).T + (x, y)


def se2_apply_inverse(pose, points) -> np.ndarray:
    """``R(theta)^T (q - t)``: parent-frame points (N, 2) or (2,) in the frame at ``pose``."""
    x, y, th = (float(v) for v in pose[:3])
    q = np.asarray(points, float)
    return (q - (x, y)) @ rot2(th)


def se2_compose(a, b) -> tuple[float, float, float]:
    """``pTa aTb``: the pose ``b`` (given in the frame at ``a``) in ``a``'s parent frame; theta not wrapped."""
    x, y = se2_apply(a, np.asarray(b[:2], float))
    return float(x), float(y), float(a[2]) + float(b[2])


def se2_relative(a, b) -> tuple[float, float, float]:
    """``aTb = pTa^-1 pTb``: the pose ``b`` in the frame at ``a`` (both in one parent frame); theta wrapped."""
    x, y = se2_apply_inverse(a, np.asarray(b[:2], float))
    return float(x), float(y), wrap_angle(float(b[2]) - float(a[2]))
