"""Landmark geometry from image features, for any sensor: posts, doorways, poses (MODEL.md 5, 6).

Pure functions of normalized image coordinates and the camera's pose on
the base (pan ``psi``, tilt ``phi``, optical centre ``P = offset_m``). The
floor's own back-projection (wall/floor lines, floor points) is
:mod:`vgnav.platform.floor`; here are the features *above* the floor.

A post at height ``dh`` above the optical centre, imaged at normalized
``(x, y)``, lies along the ray ``d_c = (x, y, 1)``; the ray rises by
``u . d_c`` per unit depth, ``u = cRb e_z`` the vertical in the camera
frame (the pan turns about the vertical, so ``u`` depends on the tilt
only), so its depth is ``Z = dh / (u . d_c)`` (tilt 0: ``Z = -dh / y``)
and its base-frame position ``P + bRc d_c Z``. A post at camera height
(``dh = 0``), or one whose ray rises the wrong way, gives no depth.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.geometry.se2 import rot2
from vgnav.platform.frames import base_R_camera

__all__ = ["elevated_point_depths", "elevated_points_in_base", "doorway_frame", "pose_from_point_pair"]


def elevated_point_depths(xy, height_above_camera_m: float, tilt_rad: float) -> np.ndarray:
    """Camera-frame depths ``Z = dh / (u . (x, y, 1))`` (N,) of points ``dh`` above the optical centre; NaN where
    the ray never reaches that height (at camera height, or on the wrong side of the horizon)."""
    xy = np.atleast_2d(np.asarray(xy, float))
    up = base_R_camera(0.0, tilt_rad).T @ np.array([0.0, 0.0, 1.0])
    rise = xy @ up[:2] + up[2]
    dh = float(height_above_camera_m)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((dh != 0.0) & (rise * dh > 0.0), dh / rise, np.nan)


def elevated_points_in_base(xy, height_above_camera_m: float, pan_rad: float, tilt_rad: float, offset_m):
    """Base-frame floor positions (N, 2) of points ``dh`` above the optical centre imaged at ``xy`` (N, 2), and
    their depths (N,); None when any has no depth."""
    xy = np.atleast_2d(np.asarray(xy, float))
    Z = elevated_point_depths(xy, height_above_camera_m, tilt_rad)
    if not np.all(np.isfinite(Z)):
        return None
    rays = np.column_stack([xy, np.ones(len(xy))]) * Z[:, None]
    P_b = np.asarray(offset_m, float) + rays @ base_R_camera(pan_rad, tilt_rad).T
    return P_b[:, :2], Z


def doorway_frame(a, b, robot_xy=(0.0, 0.0)):
    """Midpoint ``m``, unit normal ``n`` towards ``robot_xy``'s side, unit direction ``d`` from post a to b.

    The door's axis through the doorway from that side is ``-n``; the
    robot is at ``(robot_xy - m) . n >= 0`` in front of it.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    m = 0.5 * (a + b)
    d = (b - a) / np.linalg.norm(b - a)
    n = np.array([-d[1], d[0]])
    if (np.asarray(robot_xy, float) - m) @ n < 0:
        n = -n
    return m, n, d


def pose_from_point_pair(a_local, b_local, a_world, b_world) -> tuple[float, float, float]:
    """The pose ``(x, y, theta)`` of the frame in which two points are seen at ``a_local``, ``b_local``, given
    where they are in the world: the rigid motion taking the local pair onto the world pair (direction of
    ``b - a`` matched exactly, ``a`` onto ``a_world``)."""
    a_l, b_l = np.asarray(a_local, float)[:2], np.asarray(b_local, float)[:2]
    a_w, b_w = np.asarray(a_world, float)[:2], np.asarray(b_world, float)[:2]
    dl, dw = b_l - a_l, b_w - a_w
    theta = math.atan2(dw[1], dw[0]) - math.atan2(dl[1], dl[0])
    t = a_w - rot2(theta) @ a_l
    return float(t[0]), float(t[1]), theta
