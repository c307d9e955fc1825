"""Can the features constrain the task? Rank and conditioning of ``L``.

The control law ``T = -lambda pinv(L) e`` controls exactly the directions
in the row space of ``L``: with ``rank(L) < m`` (m controlled degrees of
freedom) some motions leave every feature unchanged and are not
constrained (one image point fixes only 2 of the 6 DOF of a free camera).
A large condition number ``sigma_max / sigma_min`` means some directions
are barely observed and ``pinv(L)`` amplifies noise along them.
"""

from __future__ import annotations

from dataclasses import dataclass

import math

import numpy as np

from vgnav.errors import UnderconstrainedTaskError

__all__ = ["RankReport", "check_rank", "rank_report", "require_full_rank"]


@dataclass(frozen=True)
class RankReport:
    """Singular-value summary of an interaction matrix ``L`` (k x m).

    ``rank`` counts singular values above ``rtol * sigma_max``;
    ``condition`` is ``sigma_max / sigma_min`` over the m columns (inf when
    rank-deficient); ``ok`` is full column rank with
    ``condition <= condition_limit``.
    """

    n_features: int
    n_dof: int
    rank: int
    singular_values: np.ndarray
    condition: float
    condition_limit: float
    unconstrained: np.ndarray  # (m, m - rank): basis of motions no feature sees

    @property
    def full_rank(self) -> bool:
        return self.rank >= self.n_dof

    @property
    def ok(self) -> bool:
        return self.full_rank and self.condition <= self.condition_limit

    def describe(self, dof_names=None) -> str:
        """One line saying whether and why the features constrain the task."""
        if self.ok:
            return f"{self.n_features} feature values constrain {self.n_dof} DOF (condition {self.condition:.3g})"
        if not self.full_rank:
            text = (
                f"{self.n_features} feature values give an interaction matrix of rank {self.rank}, "
                f"which cannot constrain {self.n_dof} degrees of freedom"
            )
            if dof_names is not None and self.unconstrained.size:
                v = self.unconstrained[:, 0]
                v = v * np.sign(v[np.flatnonzero(np.abs(v) > 1e-6)[0]])  # sign-canonical: first term positive
                parts = [f"{c:+.2f} {n}" for c, n in zip(v, dof_names) if abs(c) > 1e-6]
                text += f"; e.g. the motion {' '.join(parts)} changes no feature"
            return text + "; add features or control fewer degrees of freedom"
        return (
            f"interaction matrix is ill-conditioned (condition {self.condition:.3g} > {self.condition_limit:.3g}): "
            "the features barely constrain some degrees of freedom"
        )


def check_rank(L, rtol: float = 1e-8, condition_limit: float = 1e6) -> RankReport:
    """Rank, singular values, condition number and unconstrained directions of ``L`` (k x m)."""
    L = np.atleast_2d(np.asarray(L, dtype=float))
    k, m = L.shape
    if m == 1:  # one column: its one singular value is its norm, V = [1]
        sv, Vt = np.array([math.sqrt(float(L[:, 0] @ L[:, 0]))]), np.ones((1, 1))
    else:
        _, sv, Vt = np.linalg.svd(L, full_matrices=True)
    return rank_report(sv, Vt.T, k, rtol, condition_limit)


def rank_report(sv: np.ndarray, V: np.ndarray, k: int, rtol: float = 1e-8,
                condition_limit: float = 1e6) -> RankReport:
    """The :class:`RankReport` of a k x m matrix from its singular values ``sv`` (descending, min(k, m) of
    them) and right singular vectors ``V`` (m x m, columns in their order): the rank counts those above
    ``rtol`` times the largest; the condition is the largest over the m-th (inf when there is none or it is
    0); the columns of ``V`` past the rank are the motions no feature sees."""
    m, values = V.shape[0], sv.tolist()
    s_max = values[0] if values else 0.0
    cut = rtol * s_max
    rank = len([v for v in values if v > cut]) if s_max > 0 else 0
    s_min = values[m - 1] if len(values) >= m else 0.0
    condition = s_max / s_min if s_min > 0 else math.inf
    return RankReport(k, m, rank, sv, condition, condition_limit, V[:, rank:])


def require_full_rank(L, dof_names=None, **kwargs) -> RankReport:
    """:func:`check_rank`, raising :class:`UnderconstrainedTaskError` when ``L`` lacks full column rank."""
    report = check_rank(L, **kwargs)
    if not report.full_rank:
        raise UnderconstrainedTaskError(report.describe(dof_names))
    return report
