"""One point-IBVS iteration with explicit loops, compiled (numba): :func:`vgnav.servo.point_ibvs.point_ibvs_step`'s
kernel."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.geometry.se3 import se3_exp_elements

__all__ = ["step_compiled"]

_exp_elements = njit(cache=True)(se3_exp_elements)


@njit(cache=True)
def step_compiled(wTc, points_w, s_star, gain, dt, out):  # pragma: no cover - compiled
    """The iteration with explicit loops: ``out`` (4 x 4) the next pose; returns ``|e|``, or -1 when the
    normal equations are singular."""
    n = points_w.shape[0]
    A = np.zeros((6, 6))
    b = np.zeros(6)
    e2 = 0.0
    row = np.zeros(6)
    for i in range(n):
        dx = points_w[i, 0] - wTc[0, 3]
        dy = points_w[i, 1] - wTc[1, 3]
        dz = points_w[i, 2] - wTc[2, 3]
        X = wTc[0, 0] * dx + wTc[1, 0] * dy + wTc[2, 0] * dz
        Y = wTc[0, 1] * dx + wTc[1, 1] * dy + wTc[2, 1] * dz
        Z = wTc[0, 2] * dx + wTc[1, 2] * dy + wTc[2, 2] * dz
        iz = 1.0 / Z
        x, y = X * iz, Y * iz
        for k in range(2):
            if k == 0:
                row[0], row[1], row[2], row[3], row[4], row[5] = -iz, 0.0, x * iz, x * y, -(1.0 + x * x), y
                ek = x - s_star[i, 0]
            else:
                row[0], row[1], row[2], row[3], row[4], row[5] = 0.0, -iz, y * iz, 1.0 + y * y, -x * y, -x
                ek = y - s_star[i, 1]
            e2 += ek * ek
            for p in range(6):
                b[p] += row[p] * ek
                for q in range(6):
                    A[p, q] += row[p] * row[q]
    # Cholesky of A (6 x 6), then A u = -gain b
    Lc = np.zeros((6, 6))
    for p in range(6):
        for q in range(p + 1):
            acc = A[p, q]
            for k in range(q):
                acc -= Lc[p, k] * Lc[q, k]
            if p == q:
                if acc <= 1e-300:
                    return -1.0
                Lc[p, p] = math.sqrt(acc)
            else:
                Lc[p, q] = acc / Lc[q, q]
    z = np.zeros(6)
    for p in range(6):
        acc = -gain * b[p]
        for k in range(p):
            acc -= Lc[p, k] * z[k]
        z[p] = acc / Lc[p, p]
    u = np.zeros(6)
    for p in range(5, -1, -1):
        acc = z[p]
        for k in range(p + 1, 6):
            acc -= Lc[k, p] * u[k]
        u[p] = acc / Lc[p, p]
    # exp of the screw u dt (se3_exp's, compiled)
    el = _exp_elements(u[0] * dt, u[1] * dt, u[2] * dt, u[3] * dt, u[4] * dt, u[5] * dt)
    D = np.eye(4)
    for p in range(3):
        for q in range(4):
            D[p, q] = el[4 * p + q]
    for p in range(4):
        for q in range(4):
            acc = 0.0
            for k in range(4):
                acc += wTc[p, k] * D[k, q]
            out[p, q] = acc
    return math.sqrt(e2)
