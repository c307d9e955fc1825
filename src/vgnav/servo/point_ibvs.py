"""Point IBVS in arrays: one iteration of the classical law on N points, as one function (MODEL.md 2).

An iteration of a free camera servoing on N points of known world position (true depths):

- project: ``P_c = R^T (P_w - t)``, ``s = (X / Z, Y / Z)`` per point;
- interaction: ``L`` (2N x 6) stacked from :func:`~vgnav.vision.features.point_interaction_matrix` at the
  current features;
- control law: ``T = -lambda L^+ (s - s*)`` (``L^+`` by the normal equations, ``L`` of full column rank);
- pose update with the screw held for ``dt``: ``wTc <- wTc exp(dt [T]^)``
  (:func:`~vgnav.geometry.se3.se3_exp`).

This is :class:`~vgnav.servo.ServoTask`'s law with ``interaction="current"`` and a constant gain, without its
generality (feature objects, gains, Jacobians), for loops that run it many times. :func:`point_ibvs_step` runs
a compiled kernel (numba) when numba is importable and numpy otherwise; both give the same step to rounding.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.errors import UnderconstrainedTaskError
from vgnav.geometry.se3 import se3_exp, se3_exp_elements

__all__ = ["point_ibvs_step", "point_ibvs_step_numpy", "run_point_ibvs", "HAVE_COMPILED"]


def _monomial_map() -> np.ndarray:
    """(16, 12): the rows ``L_x``, ``L_y`` of a point's interaction matrix (:func:`~vgnav.vision.features.
    point_interaction_matrix`) as combinations of the products ``v_i v_j`` of ``v = (x, y, 1, 1/Z)``:
    ``L_x = [-1/Z, 0, x/Z, x y, -(1 + x^2), y]``, ``L_y = [0, -1/Z, y/Z, 1 + y^2, -x y, -x]``."""
    X, Y, ONE, IZ = range(4)
    C = np.zeros((16, 12))
    for (i, j), col, c in (((ONE, IZ), 0, -1.0), ((X, IZ), 2, 1.0), ((X, Y), 3, 1.0), ((ONE, ONE), 4, -1.0),
                           ((X, X), 4, -1.0), ((ONE, Y), 5, 1.0),
                           ((ONE, IZ), 7, -1.0), ((Y, IZ), 8, 1.0), ((ONE, ONE), 9, 1.0), ((Y, Y), 9, 1.0),
                           ((X, Y), 10, -1.0), ((ONE, X), 11, -1.0)):
        C[4 * i + j, col] = c
    return C


_MONOMIALS_TO_L = _monomial_map()


def point_ibvs_step_numpy(wTc: np.ndarray, points_w: np.ndarray, s_star: np.ndarray, gain: float,
                          dt: float = 1.0) -> tuple[np.ndarray, float]:
    """One iteration (module docstring) in numpy: the next ``wTc`` (4 x 4) and ``|s - s*|`` before the step.
    ``points_w`` (N, 3) world points, ``s_star`` (N, 2) their desired normalized image points (float arrays). Each point's
    ``v = (x, y, 1, 1/Z) = (X, Y, Z, 1) / Z``; ``L`` (2N x 6) is the products ``v_i v_j`` mapped by a constant
    matrix (:func:`_monomial_map`), so that a few array operations build it whatever N."""
    P = (points_w - wTc[:3, 3]) @ wTc[:3]  # (X, Y, Z, junk): R^T (P_w - t), then 1 below
    P[:, 3] = 1.0
    if not min(P[:, 2].tolist()) > 0:
        raise UnderconstrainedTaskError("a point is behind the camera: it has no image")
    v = P / P[:, 2:3]
    n = len(v)
    L = ((v[:, :, None] * v[:, None, :]).reshape(n, 16) @ _MONOMIALS_TO_L).reshape(2 * n, 6)
    e = (v[:, :2] - s_star).ravel()
    try:
        u = np.linalg.solve(L.T @ L, L.T @ e) * (-gain * dt)
    except np.linalg.LinAlgError as err:
        raise UnderconstrainedTaskError("the points' interaction matrix has not full column rank") from err
    return wTc @ se3_exp(u), math.sqrt(e @ e)


try:
    from numba import njit
except ImportError:  # the compiled kernel is optional
    njit = None


if njit is not None:
    _exp_elements = njit(cache=True)(se3_exp_elements)

    @njit(cache=True)
    def _step_compiled(wTc, points_w, s_star, gain, dt, out):  # pragma: no cover - compiled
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

HAVE_COMPILED = njit is not None


def point_ibvs_step(wTc: np.ndarray, points_w: np.ndarray, s_star: np.ndarray, gain: float, dt: float = 1.0,
                    compiled: bool = True) -> tuple[np.ndarray, float]:
    """One iteration (module docstring): the compiled kernel when ``compiled`` and numba is there, else
    :func:`point_ibvs_step_numpy`."""
    if not (compiled and HAVE_COMPILED):
        return point_ibvs_step_numpy(wTc, points_w, s_star, gain, dt)
    out = np.empty((4, 4))
    e = _step_compiled(np.ascontiguousarray(wTc, float), np.ascontiguousarray(points_w, float),
                       np.ascontiguousarray(s_star, float), float(gain), float(dt), out)
    if e < 0:
        raise UnderconstrainedTaskError("the points' interaction matrix has not full column rank")
    return out, e


def run_point_ibvs(wTc: np.ndarray, points_w: np.ndarray, s_star: np.ndarray, gain: float, dt: float = 1.0,
                   tol: float = 1e-6, max_steps: int = 1000, compiled: bool = True) -> tuple[np.ndarray, int, float]:
    """Iterate :func:`point_ibvs_step` until ``|s - s*| < tol`` (normalized) or ``max_steps``: the last pose,
    the steps taken and the last error norm."""
    wTc = np.array(wTc, float)
    points_w, s_star = np.asarray(points_w, float), np.asarray(s_star, float)
    e = math.inf
    for k in range(max_steps):
        nxt, e = point_ibvs_step(wTc, points_w, s_star, gain, dt, compiled)
        if e < tol:
            return wTc, k, e
        wTc = nxt
    return wTc, max_steps, e
