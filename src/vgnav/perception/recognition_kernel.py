"""Recognition's per-frame geometry, compiled (numba): the doorways near the believed camera, and a doorway's
predicted image points (:mod:`vgnav.perception.recognition`)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.vision.association_kernel import pinhole_project

__all__ = ["doors_near", "door_points_image"]


@njit(cache=True)
def doors_near(mid, reach, ex, ey, ax, ay, max_range_m):
    """Indices of the doorways (midpoints ``mid`` (D, 2), ``reach`` (D,) m: the width and a margin) within range of
    the eye ``(ex, ey)`` and not wholly behind it (along the optical axis' horizontal part ``(ax, ay)``)."""
    behind = max(math.hypot(ax, ay), 1e-9)
    out = np.empty(mid.shape[0], np.int64)
    n = 0
    for k in range(mid.shape[0]):
        rx, ry = mid[k, 0] - ex, mid[k, 1] - ey
        if math.hypot(rx, ry) <= max_range_m + reach[k] and rx * ax + ry * ay >= -reach[k] * behind:
            out[n] = k
            n += 1
    return out[:n]


@njit(cache=True)
def door_points_image(posts, wTc, fx, fy, cx, cy):
    """:func:`_door_prediction`'s eight points (contacts, tops, 0.05 m and 0.6 m out along the doorway) imaged
    (:func:`~vgnav.vision.association.image_of`'s pinhole, NaN behind the camera), (8, 2)."""
    ax, ay, bx, by = posts[0, 0], posts[0, 1], posts[1, 0], posts[1, 1]
    dx, dy = bx - ax, by - ay
    n = math.sqrt(dx * dx + dy * dy)
    ux, uy = dx / n, dy / n
    pts = np.array([[ax, ay, 0.0], [bx, by, 0.0], [ax, ay, 0.5], [bx, by, 0.5],
                    [ax - 0.05 * ux, ay - 0.05 * uy, 0.0], [bx + 0.05 * ux, by + 0.05 * uy, 0.0],
                    [ax - 0.6 * ux, ay - 0.6 * uy, 0.0], [bx + 0.6 * ux, by + 0.6 * uy, 0.0]])
    out = np.empty((8, 2))
    pinhole_project(pts, wTc, fx, fy, cx, cy, out)
    return out
