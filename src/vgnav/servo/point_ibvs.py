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
from vgnav.geometry.se3 import se3_exp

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


HAVE_COMPILED = True  # numba is a dependency (the kernel: vgnav.servo.point_ibvs_kernel)


def point_ibvs_step(wTc: np.ndarray, points_w: np.ndarray, s_star: np.ndarray, gain: float, dt: float = 1.0,
                    compiled: bool = True) -> tuple[np.ndarray, float]:
    """One iteration (module docstring): the compiled kernel when ``compiled`` and numba is there, else
    :func:`point_ibvs_step_numpy`."""
    if not (compiled and HAVE_COMPILED):
        return point_ibvs_step_numpy(wTc, points_w, s_star, gain, dt)
    from vgnav.servo.point_ibvs_kernel import step_compiled

    out = np.empty((4, 4))
    e = step_compiled(np.ascontiguousarray(wTc, float), np.ascontiguousarray(points_w, float),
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
