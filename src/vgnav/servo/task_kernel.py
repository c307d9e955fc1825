"""The servo law's linear algebra, compiled (numba): :class:`~vgnav.servo.ServoTask`'s command and the
positivity condition (MODEL.md 3, paper eq. 2).

The matrices are small (k feature values by m <= 6 inputs), so the loops are written out: a one-sided Jacobi
SVD (Hestenes; Demmel and Veselic 1992) gives the singular values, ``V`` and the pseudo-inverse, whose
cut-off is numpy's (``sigma > 1e-15 sigma_max``). LAPACK's calls cost more than the work at this size.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["jacobi_svd", "pinv", "positivity", "interaction_used", "pinv_law", "DESIRED", "CURRENT", "MEAN"]

PINV_RCOND = 1e-15  # numpy.linalg.pinv's: singular values at most this times the largest count as zero
_JACOBI_TOL = 1e-15  # two columns count as orthogonal when |a_p . a_q| <= tol |a_p| |a_q|
_MAX_SWEEPS = 60
_ROUTH_MARGIN = 1e4  # a Routh entry within this many times its polynomial's rounding of 0 leaves it undecided


@njit(cache=True)
def _matmul(A, B):  # pragma: no cover - compiled
    n, p, m = A.shape[0], A.shape[1], B.shape[1]
    out = np.zeros((n, m))
    for i in range(n):
        for k in range(p):
            a = A[i, k]
            for j in range(m):
                out[i, j] += a * B[k, j]
    return out


@njit(cache=True)
def _matvec(A, x):  # pragma: no cover - compiled
    out = np.zeros(A.shape[0])
    for i in range(A.shape[0]):
        acc = 0.0
        for j in range(A.shape[1]):
            acc += A[i, j] * x[j]
        out[i] = acc
    return out


@njit(cache=True)
def _rotate_rows(M, p, q, c, s):  # pragma: no cover - compiled
    """Rows ``p, q`` of ``M`` <- ``(c M_p - s M_q, s M_p + c M_q)``."""
    for i in range(M.shape[1]):
        a, b = M[p, i], M[q, i]
        M[p, i] = c * a - s * b
        M[q, i] = s * a + c * b


@njit(cache=True)
def _orthogonalize(Bt, Vt):  # pragma: no cover - compiled
    """Rotate pairs of rows of ``Bt`` (and of ``Vt`` alike) until every pair is orthogonal: ``Bt = (A V)^T``,
    ``Vt = V^T`` (the columns of ``A V`` kept as rows, contiguous).

    A rotation by ``t = tan`` zeroes ``b_p . b_q = gamma`` and moves ``t gamma`` of ``|b_p|^2`` to ``|b_q|^2``
    (the squared norms are kept so, and computed afresh each sweep)."""
    m, k = Bt.shape
    d = np.empty(m)
    for _ in range(_MAX_SWEEPS):
        for j in range(m):
            acc = 0.0
            for i in range(k):
                acc += Bt[j, i] * Bt[j, i]
            d[j] = acc
        rotated = False
        for p in range(m - 1):
            for q in range(p + 1, m):
                gamma = 0.0
                for i in range(k):
                    gamma += Bt[p, i] * Bt[q, i]
                if gamma == 0.0 or abs(gamma) <= _JACOBI_TOL * math.sqrt(d[p] * d[q]):
                    continue
                rotated = True
                zeta = (d[q] - d[p]) / (2.0 * gamma)
                if abs(zeta) > 1e150:  # (1 + zeta^2 would overflow)
                    t = 0.5 / zeta
                else:
                    t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                _rotate_rows(Bt, p, q, c, c * t)
                _rotate_rows(Vt, p, q, c, c * t)
                d[p] -= t * gamma
                d[q] += t * gamma
        if not rotated:
            return


@njit(cache=True)
def jacobi_svd(A):  # pragma: no cover - compiled
    """``A`` (k x m) = ``U diag(s) V^T``: ``(s, V, B)`` with the m column norms ``s`` of ``B = A V = U diag(s)``
    in descending order, ``V`` (m x m) orthogonal, its columns in the same order (the first ``min(k, m)`` of
    ``s`` are ``A``'s singular values, the rest 0 to rounding)."""
    k, m = A.shape
    Bt = A.T.copy()
    Vt = np.eye(m)
    _orthogonalize(Bt, Vt)
    norms = np.empty(m)
    for j in range(m):
        acc = 0.0
        for i in range(k):
            acc += Bt[j, i] * Bt[j, i]
        norms[j] = math.sqrt(acc)
    order = np.argsort(-norms)
    s, V, B = np.empty(m), np.empty((m, m)), np.empty((k, m))
    for jj in range(m):
        j = order[jj]
        s[jj] = norms[j]
        for i in range(m):
            V[i, jj] = Vt[j, i]
        for i in range(k):
            B[i, jj] = Bt[j, i]
    return s, V, B


@njit(cache=True)
def _pinv_from(s, V, B):  # pragma: no cover - compiled
    """``A^+ = sum_j v_j u_j^T / s_j`` over ``s_j > 1e-15 s_max``, ``u_j = b_j / s_j``: (m x k)."""
    m, k = V.shape[0], B.shape[0]
    out = np.zeros((m, k))
    cut = PINV_RCOND * s[0] if m > 0 else 0.0
    for j in range(m):
        if not s[j] > cut:
            continue
        for a in range(m):
            va = V[a, j] / s[j]
            for i in range(k):
                out[a, i] += va * (B[i, j] / s[j])
    return out


@njit(cache=True)
def pinv(A):  # pragma: no cover - compiled
    """The pseudo-inverse ``A^+`` (m x k) of ``A`` (k x m), by :func:`jacobi_svd`."""
    s, V, B = jacobi_svd(A)
    return _pinv_from(s, V, B)


@njit(cache=True)
def _symmetric_part_positive(M):  # pragma: no cover - compiled
    """Whether ``M + M^T`` is positive definite (its Cholesky factor exists)."""
    m = M.shape[0]
    Lc = np.zeros((m, m))
    for j in range(m):
        for i in range(j, m):
            acc = M[i, j] + M[j, i]
            for q in range(j):
                acc -= Lc[i, q] * Lc[j, q]
            if i == j:
                if not acc > 0.0:
                    return False
                Lc[j, j] = math.sqrt(acc)
            else:
                Lc[i, j] = acc / Lc[j, j]
    return True


@njit(cache=True)
def _routh_hurwitz(M):  # pragma: no cover - compiled
    """Whether every eigenvalue of ``M`` (m x m) has a positive real part, by the Routh-Hurwitz criterion on
    ``det(mu I + M)``: 1 yes, 0 no, -1 undecided.

    The real parts sum to ``tr M``: none is positive when it is not. Else the polynomial's coefficients come
    from Faddeev and LeVerrier's recurrence on ``B = -M / mu_0`` (``mu_0 = tr M / m``, the eigenvalues' mean
    real part: ``B``'s polynomial has coefficients of order one; ``N_0 = I``, ``c_k = -tr(B N_(k-1)) / k``,
    ``N_k = B N_(k-1) + c_k I``). Its roots ``-lambda_i / mu_0`` are all in the left half-plane exactly when
    every entry of the Routh table's first column is positive; an entry within the coefficients' rounding
    of 0 (``eps (|M|_F / mu_0)^m``, times a margin) leaves it undecided."""
    m = M.shape[0]
    tr, norm2 = 0.0, 0.0
    for i in range(m):
        tr += M[i, i]
        for j in range(m):
            norm2 += M[i, j] * M[i, j]
    if not tr > 0.0:
        return 0
    mu0 = tr / m
    tol = _ROUTH_MARGIN * 2.220446049250313e-16 * (math.sqrt(norm2) / mu0) ** m
    if not tol < 1e-3:
        return -1
    B = M * (-1.0 / mu0)
    coef = np.zeros(m + 1)  # mu^m + coef[1] mu^(m-1) + ... + coef[m]
    coef[0] = 1.0
    N = np.eye(m)
    for k in range(1, m + 1):
        BN = _matmul(B, N)
        t = 0.0
        for i in range(m):
            t += BN[i, i]
        coef[k] = -t / k
        N = BN
        for i in range(m):
            N[i, i] += coef[k]
    width = m // 2 + 1
    rows = np.zeros((m + 1, width + 1))  # row r + 2: row r less row r + 1 times their first entries' ratio
    for j in range(m + 1):
        rows[j % 2, j // 2] = coef[j]
    for r in range(m + 1):
        if r >= 2:
            for j in range(width):
                rows[r, j] = rows[r - 2, j + 1] - rows[r - 2, 0] * rows[r - 1, j + 1] / rows[r - 1, 0]
        if not rows[r, 0] > tol:
            return -1 if rows[r, 0] >= -tol else 0
    return 1


@njit(cache=True)
def _positive_eigenvalues(M):  # pragma: no cover - compiled
    """Whether every eigenvalue of ``M`` (m x m) has a positive real part: yes at once when ``M + M^T`` is
    positive definite (``Re lambda >= lambda_min((M + M^T) / 2)``; near the goal ``M`` is close to the
    identity), else the Routh-Hurwitz criterion's answer, else (undecided: an eigenvalue within rounding of the
    imaginary axis) the eigenvalues' (LAPACK's, complex: a real matrix may have complex ones)."""
    if _symmetric_part_positive(M):
        return True
    verdict = _routh_hurwitz(M)  # (a quarter of the book's iterations come here: LAPACK costs 15 us)
    if verdict >= 0:
        return verdict == 1
    return bool(np.all(np.linalg.eigvals(M.astype(np.complex128)).real > 0))


@njit(cache=True)
def positivity(CLJ, CLJ_used):  # pragma: no cover - compiled
    """The positivity condition: every eigenvalue of ``M = C L(s) J (C L^ J)^+`` has a positive real part.

    One input: the two scalars agree in sign; else :func:`_positive_eigenvalues`."""
    if CLJ.shape[0] == 1 and CLJ.shape[1] == 1:
        return CLJ[0, 0] * CLJ_used[0, 0] > 0
    return _positive_eigenvalues(_matmul(CLJ, pinv(CLJ_used)))


DESIRED, CURRENT, MEAN = 0, 1, 2  # where L is evaluated (vgnav.servo.InteractionChoice, in its order)


@njit(cache=True)
def interaction_used(L_now, L_desired, choice):  # pragma: no cover - compiled
    """The interaction matrix the law uses: ``L(s_d)``, ``L(s)`` or ``(L(s) + L(s_d)) / 2``."""
    if choice == DESIRED:
        return L_desired
    if choice == CURRENT:
        return L_now
    return 0.5 * (L_now + L_desired)


@njit(cache=True)
def pinv_law(L_now, L_desired, choice, J, err, weights, lam, T_ff):  # pragma: no cover - compiled
    """The default law (ViSP's ``C = (L J)^+``): ``u = (L J)^+ (-lambda W (s - s_d) - L T_ff)``.

    ``L_now`` = ``L(s)`` and ``L_desired`` = ``L(s_d)`` (k x 6), ``choice`` where ``L`` is evaluated
    (:func:`interaction_used`), ``J`` (6 x m), ``err = s - s_d``, ``weights`` ``W`` (k,), ``lam`` lambda,
    ``T_ff`` the fed-forward screw (6,). Returns ``(out, positive)``, the positivity condition and the
    numbers in the rows of one array (3 + k + 3 m, m) (one array crosses back to Python faster than seven):
    ``u``, ``e = C (s - s_d)``, the ``min(k, m)`` singular values of ``L J`` (then zeros), ``L J`` (k rows),
    its right singular vectors ``V`` (m rows, columns in their order), ``C L(s) J`` and ``C L J`` (m rows
    each)."""
    L = interaction_used(L_now, L_desired, choice)
    LJ = _matmul(L, J)
    k, m = LJ.shape
    out = np.zeros((3 + k + 3 * m, m))
    s, V, B = jacobi_svd(LJ)
    C = _pinv_from(s, V, B)
    ff = _matvec(L, T_ff)
    g = np.empty(k)
    for i in range(k):
        g[i] = -lam * weights[i] * err[i] - ff[i]
    out[0] = _matvec(C, g)
    out[1] = _matvec(C, err)
    out[2, :min(k, m)] = s[:min(k, m)]
    out[3:3 + k] = LJ
    out[3 + k:3 + k + m] = V
    CLJ = _matmul(_matmul(C, L_now), J)
    CLJ_used = _matmul(C, LJ)
    out[3 + k + m:3 + k + 2 * m] = CLJ
    out[3 + k + 2 * m:] = CLJ_used
    if m == 1:
        return out, CLJ[0, 0] * CLJ_used[0, 0] > 0
    # C L J = V diag(s_j > cut) V^T, a projector, is its own pseudo-inverse: C L(s) J (C L J)^+ = CLJ CLJ_used
    return out, _positive_eigenvalues(_matmul(CLJ, CLJ_used))
