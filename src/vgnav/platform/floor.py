"""The floor seen by the platform's camera: back-projection of image points, projection of floor points.

A normalized image point ``(x, y)`` is the ray ``d_c = (x, y, 1)`` from the
optical centre ``P = (dx, dy, dz)``; in the base frame ``d_b = bRc d_c``
(:func:`~vgnav.platform.frames.base_R_camera`). It meets the floor
``z = 0`` at ``P + lambda d_b`` with ``lambda = -dz / d_b,z``, in front of
the camera when ``d_b,z < 0`` (the ray points down).
"""

from __future__ import annotations

import numpy as np

from vgnav.platform.frames import base_R_camera
from vgnav.vision.lines import line_through_image_points

__all__ = [
    "floor_plane_in_camera",
    "floor_points_from_image",
    "floor_line_from_image_line",
    "image_of_floor_points",
    "image_line_of_floor_line",
    "virtual_pan_rotation",
]


def floor_plane_in_camera(tilt_rad: float, offset_m, pan_rad: float = 0.0) -> tuple[float, float, float, float]:
    """The floor ``z = 0`` as the plane ``A X + B Y + C Z + D = 0`` of the camera: ``(A, B, C) = cRb e_z``,
    ``D = dz`` (a floor point ``X_b = P + bRc X_c`` has ``e_z . X_b = 0``)."""
    n = base_R_camera(pan_rad, tilt_rad).T @ np.array([0.0, 0.0, 1.0])
    return float(n[0]), float(n[1]), float(n[2]), float(np.asarray(offset_m, float)[2])


def floor_points_from_image(xy, pan_rad: float, tilt_rad: float, offset_m) -> np.ndarray:
    """Floor points (N, 2) in the base frame under normalized image points ``xy`` (N, 2); NaN above the horizon."""
    xy = np.atleast_2d(np.asarray(xy, float))
    R = base_R_camera(pan_rad, tilt_rad)
    d = xy @ R[:, :2].T + R[:, 2]  # (x, y, 1) @ R^T
    P = np.asarray(offset_m, float)
    down = d[:, 2] < -1e-12
    lam = np.full(len(d), np.nan)
    lam[down] = -P[2] / d[down, 2]
    return P[:2] + lam[:, None] * d[:, :2]


def floor_line_from_image_line(rho: float, theta: float, pan_rad: float, tilt_rad: float, offset_m):
    """The floor line under the image line ``(rho, theta)``: unit normal ``n`` and ``c`` with ``n . q = c`` (base frame).

    The image line's interpretation plane through the optical centre ``P``
    has camera-frame normal ``(cos theta, sin theta, -rho)``, ``N = bRc`` of
    it in the base frame; it meets the floor where ``N_x X + N_y Y = N . P``.
    Returns ``None`` when the plane is horizontal (the line is the horizon).
    """
    N = base_R_camera(pan_rad, tilt_rad) @ np.array([np.cos(theta), np.sin(theta), -rho])
    k = float(np.hypot(N[0], N[1]))
    if k < 1e-12:
        return None
    return N[:2] / k, float(N @ np.asarray(offset_m, float)) / k


def image_of_floor_points(points_b, pan_rad: float, tilt_rad: float, offset_m) -> np.ndarray:
    """Camera-frame 3-D coordinates (N, 3) of floor points ``points_b`` (N, 2) given in the base frame."""
    pts = np.atleast_2d(np.asarray(points_b, float))
    P = np.column_stack([pts, np.zeros(len(pts))]) - np.asarray(offset_m, float)
    return P @ base_R_camera(pan_rad, tilt_rad)  # rows: R^T p


def image_line_of_floor_line(a_b, b_b, pan_rad: float, tilt_rad: float, offset_m):
    """Canonical ``(rho, theta)`` of the infinite floor line through base-frame points ``a_b``, ``b_b``."""
    P = image_of_floor_points([a_b, b_b], pan_rad, tilt_rad, offset_m)
    return line_through_image_points(P[0, :2] / P[0, 2], P[1, :2] / P[1, 2])


def virtual_pan_rotation(pan_rad: float, tilt_rad: float, virtual_pan_rad: float = 0.0) -> np.ndarray:
    """``vRc``: rotation from the real camera (at ``pan_rad``) to a virtual one at ``virtual_pan_rad``.

    Both share the optical centre (the pan axis passes through it), so
    image points map by ``x_v ~ vRc x`` and image lines (homogeneous
    ``l = (cos theta, sin theta, -rho)``) by ``l_v = vRc l``, exactly and
    without depth.
    """
    return base_R_camera(virtual_pan_rad, tilt_rad).T @ base_R_camera(pan_rad, tilt_rad)
