"""The free camera's view and motion, compiled (numba): one control period of :func:`vgnav.sim.free_camera.
run_free_camera_ibvs` apart from the law.

- :func:`view`: the points in the camera's frame, ``P_c = R^T (P_w - t)`` (``wTc = [R, t]``), their normalized
  images ``x = X / Z, y = Y / Z`` (NaN for a point not in front: ``Z <= 1e-6``) and how many are in the image
  (``0 <= u <= width``, ``0 <= v <= height``, ``u = fx x + cx, v = fy y + cy``): what
  :func:`vgnav.vision.camera.project_points` gives (tested equal).
- :func:`moved`: the pose after the screw ``T`` held for ``dt``, ``wTc exp(dt [T]^)``
  (:func:`vgnav.geometry.se3.se3_exp_elements`, compiled).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.geometry.se3 import se3_exp_elements
from vgnav.vision.kernels import pinhole, to_pixels

__all__ = ["view", "moved"]

MIN_DEPTH_M = 1e-6  # project_points' default: nearer than this a point has no image

_exp_elements = njit(cache=True)(se3_exp_elements)


@njit(cache=True)
def view(wTc, points_w, fx, fy, cx, cy, width, height):  # pragma: no cover - compiled
    """``(xy, Z, n_in_image)`` of the points ``points_w`` (N, 3) seen from ``wTc`` (module docstring)."""
    n = points_w.shape[0]
    xy = np.empty((n, 2))
    Z = np.empty(n)
    n_in_image = 0
    rt = np.empty(3)  # -R^T t
    for c in range(3):
        rt[c] = -(wTc[0, c] * wTc[0, 3] + wTc[1, c] * wTc[1, 3] + wTc[2, c] * wTc[2, 3])
    for i in range(n):
        P = np.empty(3)
        for c in range(3):
            P[c] = points_w[i, 0] * wTc[0, c] + points_w[i, 1] * wTc[1, c] + points_w[i, 2] * wTc[2, c] + rt[c]
        Z[i] = P[2]
        if P[2] > MIN_DEPTH_M:
            xy[i, 0], xy[i, 1] = pinhole(P[0], P[1], P[2])
            u, v = to_pixels(xy[i, 0], xy[i, 1], fx, fy, cx, cy)
            if u >= 0.0 and u <= width and v >= 0.0 and v <= height:
                n_in_image += 1
        else:
            xy[i, 0] = xy[i, 1] = math.nan
    return xy, Z, n_in_image


@njit(cache=True)
def moved(wTc, T, dt):  # pragma: no cover - compiled
    """``wTc exp(dt [T]^)`` (4 x 4) for the screw ``T = (v, w)`` held ``dt`` seconds."""
    el = _exp_elements(T[0] * dt, T[1] * dt, T[2] * dt, T[3] * dt, T[4] * dt, T[5] * dt)
    D = np.eye(4)
    for p in range(3):
        for q in range(4):
            D[p, q] = el[4 * p + q]
    out = np.zeros((4, 4))
    for p in range(4):
        for q in range(4):
            acc = 0.0
            for k in range(4):
                acc += wTc[p, k] * D[k, q]
            out[p, q] = acc
    return out
