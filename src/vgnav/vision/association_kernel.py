"""Association's projections, compiled (numba): points through the pinhole, and the image displacements a pose's
uncertainty makes (:mod:`vgnav.vision.association`'s gates)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["pinhole_project", "sigma_displacements"]


@njit(cache=True)
def pinhole_project(P, wTc, fx, fy, cx, cy, out):
    """:func:`image_of` into ``out`` (N, 2): ``p_c = wRc^T (p_w - e)``, ``u = fx x / z + cx``, ``v = fy y / z + cy``
    (NaN for ``z <= 1e-6``)."""
    for i in range(P.shape[0]):
        dx, dy, dz = P[i, 0] - wTc[0, 3], P[i, 1] - wTc[1, 3], P[i, 2] - wTc[2, 3]
        x = dx * wTc[0, 0] + dy * wTc[1, 0] + dz * wTc[2, 0]
        y = dx * wTc[0, 1] + dy * wTc[1, 1] + dz * wTc[2, 1]
        z = dx * wTc[0, 2] + dy * wTc[1, 2] + dz * wTc[2, 2]
        if z > 1e-6:
            out[i, 0], out[i, 1] = fx * x / z + cx, fy * y / z + cy
        else:
            out[i, 0] = out[i, 1] = np.nan


@njit(cache=True)
def sigma_displacements(P, wTc, fx, fy, cx, cy, sigma_xy_m, sigma_theta_rad, k):
    """:func:`gate_from_uncertainty`'s sums: ``(ok, px, deg)``, ``ok`` False when a point is behind the camera from
    one of the poses. The poses: the believed one, then x, y moved by ``+-k sigma_xy``, then the heading turned by
    ``+-k sigma_theta`` about the vertical through the optical centre."""
    n = P.shape[0]
    uv = np.empty((7, n, 2))
    ex, ey, ez = wTc[0, 3], wTc[1, 3], wTc[2, 3]
    for q in range(7):
        dx = dy = turn = 0.0
        if q == 1:
            dx = k * sigma_xy_m
        elif q == 2:
            dx = -k * sigma_xy_m
        elif q == 3:
            dy = k * sigma_xy_m
        elif q == 4:
            dy = -k * sigma_xy_m
        elif q == 5:
            turn = k * sigma_theta_rad
        elif q == 6:
            turn = -k * sigma_theta_rad
        c, s = math.cos(turn), math.sin(turn)
        for i in range(n):
            rx, ry, rz = P[i, 0] - ex - dx, P[i, 1] - ey - dy, P[i, 2] - ez
            x, y = c * rx + s * ry, -s * rx + c * ry  # camera coordinates: (Rz R)^T rel = R^T Rz^T rel
            X = x * wTc[0, 0] + y * wTc[1, 0] + rz * wTc[2, 0]
            Y = x * wTc[0, 1] + y * wTc[1, 1] + rz * wTc[2, 1]
            Z = x * wTc[0, 2] + y * wTc[1, 2] + rz * wTc[2, 2]
            if Z <= 1e-6:
                return False, 0.0, 0.0
            uv[q, i, 0] = fx * X / Z + cx
            uv[q, i, 1] = fy * Y / Z + cy
    px = 0.0
    deg = 0.0
    for axis in range(3):  # per axis the larger of the two sigma poses' displacements, summed over the axes
        worst = 0.0
        worst_rot = 0.0
        for q in (1 + 2 * axis, 2 + 2 * axis):
            for i in range(n):
                worst = max(worst, math.hypot(uv[q, i, 0] - uv[0, i, 0], uv[q, i, 1] - uv[0, i, 1]))
            if n > 1:
                a0 = math.atan2(uv[0, 1, 1] - uv[0, 0, 1], uv[0, 1, 0] - uv[0, 0, 0])
                a = math.atan2(uv[q, 1, 1] - uv[q, 0, 1], uv[q, 1, 0] - uv[q, 0, 0])
                r = (a - a0 + math.pi / 2) % math.pi - math.pi / 2
                worst_rot = max(worst_rot, math.degrees(abs(r)))
        px += worst
        deg += worst_rot
    return True, px, deg
