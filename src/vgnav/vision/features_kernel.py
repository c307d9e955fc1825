"""The point rows' law compiled (numba): :func:`vgnav.vision.point_laws.point_x_row` and ``point_y_row`` as they
are, for :class:`~vgnav.vision.features.PointFeatures` and the strategies' kernels (the pan's centring law).

:mod:`vgnav.vision.features` imports it on first use, so that ``import vgnav.vision`` loads no numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from vgnav.vision import point_laws

__all__ = ["point_x_row", "point_y_row", "point_set_interaction"]

point_x_row = njit(cache=True)(point_laws.point_x_row)
""":func:`vgnav.vision.point_laws.point_x_row`, compiled."""

point_y_row = njit(cache=True)(point_laws.point_y_row)
""":func:`vgnav.vision.point_laws.point_y_row`, compiled."""


@njit(cache=True)
def point_set_interaction(xy, Z):
    """The stacked interaction matrix ``[L_x1; L_y1; ...; L_xN; L_yN]`` (2N x 6) of the points ``xy`` (N, 2) at
    depths ``Z`` (N,), and whether every depth is positive (the matrix is unfinished when not)."""
    n = xy.shape[0]
    L = np.zeros((2 * n, 6))
    for i in range(n):
        if not Z[i] > 0:
            return L, False
        rx = point_x_row(xy[i, 0], xy[i, 1], Z[i])
        ry = point_y_row(xy[i, 0], xy[i, 1], Z[i])
        for j in range(6):
            L[2 * i, j] = rx[j]
            L[2 * i + 1, j] = ry[j]
    return L, True
