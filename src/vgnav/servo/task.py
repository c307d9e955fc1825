"""The servo task: task-function control ``e = C (s - s_d)``, ``u = -lambda (C L J)^+ e`` (MODEL.md 3, paper eq. 2).

A :class:`ServoTask` holds the desired features ``s_d``, a gain and the
choice of interaction matrix (as ViSP's ``vpServo``): at the desired value
``L(s_d)`` (``"desired"``), at the current value ``L(s)`` (``"current"``),
or their mean ``(L(s) + L(s_d)) / 2`` (``"mean"``). Given the current
features it returns the command; the task itself is immutable.

The controlled inputs ``u`` reach the camera screw through a Jacobian
``T = J u`` (6 x m): by default a column selection of the six screw
components (a free-flying camera), or (columns of) the mobile platform's
Jacobian, so that the law gives platform inputs directly. Inputs held at
known values (wall following's forward speed) enter as a feed-forward
screw ``T_ff``.

The task function (Samson, Le Borgne and Espiau; Espiau, Chaumette and
Rives 1992) is ``e = C (s - s_d)`` with a combination matrix ``C``
(m x k, one row per controlled input), so that ``de/dt = C L (J u + T_ff)``
and asking ``de/dt = -lambda e`` gives

``u = -(C L J)^-1 (lambda e + C L T_ff)``.

Without a given ``C`` it is ViSP's choice ``C = (L J)^+`` at the chosen
interaction value, and per-value gains ``W = diag(weights)`` shape the
decay: ``u = (L J)^+ (-lambda W (s - s_d) - L T_ff)``. Either way the law
converges while the positivity condition holds: ``C L(s) J`` (``L`` at the
current features, whatever the law used) has eigenvalues with positive real
parts. Every :class:`ServoCommand` carries that matrix and the verdict, so
a caller sees the condition checked on every tick instead of assuming it.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from enum import Enum
from typing import Sequence

import numpy as np

from vgnav.errors import UnderconstrainedTaskError, VgnavError
from vgnav.servo.gain import ConstantGain
from vgnav.servo.rank import RankReport, check_rank, require_full_rank
from vgnav.vision.features import Feature

log = logging.getLogger(__name__)

__all__ = ["DOF_NAMES", "InteractionChoice", "ServoCommand", "ServoTask"]

DOF_NAMES = ("vx", "vy", "vz", "wx", "wy", "wz")


class InteractionChoice(str, Enum):
    """Where the interaction matrix is evaluated."""

    DESIRED = "desired"
    CURRENT = "current"
    MEAN = "mean"


@dataclass(frozen=True)
class ServoCommand:
    """One evaluation of the control law.

    ``u``: the command for the controlled inputs (the camera screw
    components selected, or the platform inputs); ``error``: ``s - s_d``
    (angles wrapped); ``task_error``: ``e = C (s - s_d)``; ``L``: the
    matrix inverted (``L J``, or ``C L J`` with a given ``C``); ``gain``:
    the lambda used; ``rank``: its rank report (``rank.ok`` is false when
    it is ill-conditioned: the command is then unreliable along some
    directions); ``CLJ``: ``C L(s) J`` at the current features. The law
    makes ``de/dt = -lambda C L(s) J (C L^ J)^-1 e`` (``L^`` the matrix
    the law used), so it converges while that product's eigenvalues have
    positive real parts (``positive``); with ``L^ = L(s_d)`` and
    ``C L(s_d) J = I`` this is ``C L(s) J > 0`` itself.
    """

    u: np.ndarray
    error: np.ndarray
    L: np.ndarray
    gain: float
    rank: RankReport
    task_error: np.ndarray | None = None
    CLJ: np.ndarray | None = None
    CLJ_used: np.ndarray | None = None  # C L^ J, the matrix the law inverted (square)
    positive: bool = False  # the positivity condition, :func:`positivity`


def positivity(CLJ: np.ndarray, CLJ_used: np.ndarray) -> bool:
    """The positivity condition: every eigenvalue of ``C L(s) J (C L^ J)^-1`` has a positive real part."""
    if CLJ.shape == (1, 1):  # one input: the two scalars agree in sign
        return bool(CLJ[0, 0] * CLJ_used[0, 0] > 0)
    return bool(np.all(np.linalg.eigvals(CLJ @ np.linalg.pinv(CLJ_used)).real > 0))

    @property
    def error_norm(self) -> float:
        return float(np.linalg.norm(self.error))


def _stack(features: Sequence[Feature]) -> tuple[np.ndarray, np.ndarray]:
    s = np.concatenate([f.s for f in features])
    L = np.vstack([f.interaction_matrix() for f in features])
    return s, L


def _dof_columns(dof) -> tuple[list[int], tuple[str, ...]]:
    names = list(DOF_NAMES if dof is None else dof)
    if not names:
        raise VgnavError("dof must name at least one degree of freedom")
    idx = []
    for d in names:
        if isinstance(d, str):
            if d not in DOF_NAMES:
                raise VgnavError(f"unknown degree of freedom {d!r}; choose from {', '.join(DOF_NAMES)}")
            idx.append(DOF_NAMES.index(d))
        elif isinstance(d, (int, np.integer)) and 0 <= d < 6:
            idx.append(int(d))
        else:
            raise VgnavError(f"degree of freedom must be a name or an index 0-5, got {d!r}")
    if len(set(idx)) != len(idx):
        raise VgnavError(f"a degree of freedom is named twice in {names}")
    return idx, tuple(DOF_NAMES[i] for i in idx)


class ServoTask:
    """Features to reach, a gain and an interaction-matrix choice.

    Parameters
    ----------
    desired:
        The desired features ``s_d`` (computed by projecting the landmark
        from the desired pose, not typed in).
    gain:
        ``ConstantGain`` or ``AdaptiveGain`` (callable on ``|e|_inf``).
    interaction:
        ``"desired"``, ``"current"`` or ``"mean"``.
    dof:
        Names or indices of the camera-screw components to control (default
        all six); not used when ``jacobian`` is given.
    jacobian:
        A 6 x m matrix mapping the controlled inputs to the camera screw
        (e.g. columns of :func:`vgnav.platform.platform_jacobian`); it may
        be replaced at each :meth:`command` (the platform's depends on the pan).
    input_names:
        Names of the m inputs, for messages (with ``jacobian``).
    weights:
        Per-value gains ``W`` (length k, default ones): value i of the
        error is asked to decay at ``lambda W_i`` (not with ``combination``).
    combination:
        The combination matrix ``C`` (m x k) of the task function
        ``e = C (s - s_d)``; default ``(L J)^+`` at the interaction choice.

    Raises :class:`~vgnav.errors.UnderconstrainedTaskError` when ``L(s_d) J``
    lacks full column rank: the features cannot constrain the inputs.
    """

    def __init__(
        self,
        desired: Sequence[Feature],
        gain=None,
        interaction: str | InteractionChoice = InteractionChoice.DESIRED,
        dof: Sequence[str | int] | None = None,
        jacobian=None,
        input_names: Sequence[str] | None = None,
        weights=None,
        condition_limit: float = 1e6,
        combination=None,
    ):
        self._desired = tuple(desired)
        if not self._desired:
            raise VgnavError("a servo task needs at least one desired feature")
        self._gain = ConstantGain() if gain is None else gain
        try:
            self._interaction = InteractionChoice(interaction)
        except ValueError:
            raise VgnavError(f"interaction must be desired, current or mean, got {interaction!r}") from None
        self._condition_limit = float(condition_limit)
        if jacobian is not None:
            J = np.array(jacobian, dtype=float)
            if J.ndim != 2 or J.shape[0] != 6 or J.shape[1] < 1:
                raise VgnavError(f"jacobian must be 6 x m, got shape {J.shape}")
            names = tuple(input_names) if input_names is not None else tuple(f"u{i}" for i in range(J.shape[1]))
            if len(names) != J.shape[1]:
                raise VgnavError(f"{len(names)} input names for a jacobian of {J.shape[1]} columns")
        else:
            idx, names = _dof_columns(dof)
            J = np.eye(6)[:, idx]
        J.setflags(write=False)
        self._jacobian, self._input_names = J, names
        self._s_d, self._L_desired = _stack(self._desired)
        self._s_d.setflags(write=False)
        self._L_desired.setflags(write=False)
        k = len(self._s_d)
        W = np.ones(k) if weights is None else np.array(weights, dtype=float)
        if W.shape != (k,) or not np.all(np.isfinite(W) & (W > 0)):
            raise VgnavError(f"weights must be {k} positive numbers, got {weights!r}")
        W.setflags(write=False)
        self._weights = W
        self._C = None
        if combination is not None:
            C = np.array(combination, dtype=float)
            if C.shape != (J.shape[1], k):
                raise VgnavError(f"combination must be {J.shape[1]} x {k} (inputs x feature values), got {C.shape}")
            if weights is not None:
                raise VgnavError("weights shape ViSP's default combination; with a given combination matrix choose C instead")
            C.setflags(write=False)
            self._C = C
        self._LJ_desired = self._L_desired @ self._jacobian
        self._desired_rank = require_full_rank(self._LJ_desired, self._input_names, condition_limit=self._condition_limit)
        if self._C is not None:  # the law's matrix at the desired features (the "desired" choice inverts it each time)
            self._CLJ_desired = self._C @ self._LJ_desired
            self._CLJ_desired_rank = check_rank(self._CLJ_desired, condition_limit=self._condition_limit)
        if not self._desired_rank.ok:
            log.warning("servo task: %s", self._desired_rank.describe(self._input_names))

    # read-only views of the task
    desired = property(lambda self: self._desired, doc="The desired features.")
    gain = property(lambda self: self._gain, doc="The gain lambda(|e|_inf).")
    interaction = property(lambda self: self._interaction, doc="Where L is evaluated.")
    jacobian = property(lambda self: self._jacobian, doc="Default input Jacobian J (6 x m), read-only.")
    input_names = property(lambda self: self._input_names, doc="Names of the controlled inputs.")
    weights = property(lambda self: self._weights, doc="Per-value gains W, read-only.")
    s_d = property(lambda self: self._s_d, doc="Stacked desired values, read-only.")
    L_desired = property(lambda self: self._L_desired, doc="L(s_d) (k x 6), read-only.")
    desired_rank = property(lambda self: self._desired_rank, doc="Rank report of L(s_d) J.")
    combination = property(lambda self: self._C, doc="The given combination matrix C (m x k), or None for (L J)^+.")

    def error(self, current: Sequence[Feature]) -> np.ndarray:
        """``e = s - s_d``, feature by feature (line angles wrapped, representation matched)."""
        self._check_match(current)
        return np.concatenate([c.error(d) for c, d in zip(current, self._desired)])

    def interaction_matrix(self, current: Sequence[Feature], jacobian=None) -> np.ndarray:
        """The matrix the law inverts, ``L J``, for the task's interaction choice."""
        return self._matrix(current) @ self._J(jacobian)

    def command(self, current: Sequence[Feature], jacobian=None, feedforward_screw=None) -> ServoCommand:
        """The task-function law for the current features.

        With a given ``C``: ``u = -(C L J)^-1 (lambda(|e|_inf) e + C L T_ff)``,
        ``e = C (s - s_d)``; by default ``u = (L J)^+ (-lambda W (s - s_d) - L T_ff)``.
        ``feedforward_screw`` is the camera screw ``T_ff`` caused by inputs
        held outside the task (default none). The command carries
        ``C L(s) J`` for the positivity check. Raises
        :class:`~vgnav.errors.UnderconstrainedTaskError` when ``L J`` (or
        ``C L J``) has lost rank (a singular configuration).
        """
        err = self.error(current)
        fixed = self._interaction is InteractionChoice.DESIRED and jacobian is None  # L J the same every time
        L = self._matrix(current)
        J = self._J(jacobian)
        LJ = self._LJ_desired if fixed else L @ J
        L_now = L if self._interaction is InteractionChoice.CURRENT else self._current_matrix(current)
        ff = np.zeros(len(err)) if feedforward_screw is None else L @ np.asarray(feedforward_screw, dtype=float)
        if self._C is None:
            report = check_rank(LJ, condition_limit=self._condition_limit)
            if not report.full_rank:
                raise UnderconstrainedTaskError(report.describe(self._input_names))
            C = np.linalg.pinv(LJ)
            e = C @ err
            lam = float(self._gain(float(np.max(np.abs(err)))))
            u = C @ (-lam * self._weights * err - ff)
            CLJ, CLJ_used = C @ L_now @ J, C @ LJ
            return ServoCommand(u=u, error=err, L=LJ, gain=lam, rank=report, task_error=e, CLJ=CLJ,
                                CLJ_used=CLJ_used, positive=positivity(CLJ, CLJ_used))
        C = self._C
        e = C @ err
        if fixed:  # C L J and its rank, as at the construction
            CLJ_used, report = self._CLJ_desired, self._CLJ_desired_rank
        else:
            CLJ_used = C @ LJ
            report = check_rank(CLJ_used, condition_limit=self._condition_limit)
        if not report.full_rank:
            raise UnderconstrainedTaskError(report.describe(self._input_names))
        lam = float(self._gain(float(np.max(np.abs(e)))))
        rhs = -lam * e - C @ ff
        # (one input: LAPACK's LU of a 1 x 1 matrix is this division)
        u = rhs / CLJ_used[0, 0] if CLJ_used.shape == (1, 1) else np.linalg.solve(CLJ_used, rhs)
        CLJ = C @ L_now @ J
        return ServoCommand(u=u, error=err, L=CLJ_used, gain=lam, rank=report, task_error=e, CLJ=CLJ,
                            CLJ_used=CLJ_used, positive=positivity(CLJ, CLJ_used))

    def is_locally_stable(self, current: Sequence[Feature], jacobian=None) -> bool:
        """The convergence condition ``C L > 0``: every eigenvalue of ``pinv(L_used J) L(s) J W`` has a positive real part."""
        J = self._J(jacobian)
        _, L_s = _stack([c.aligned_to(d) for c, d in zip(current, self._desired)])
        M = np.linalg.pinv(self._matrix(current) @ J) @ (self._weights[:, None] * (L_s @ J))
        return bool(np.all(np.linalg.eigvals(M).real > 0))

    def _J(self, jacobian) -> np.ndarray:
        if jacobian is None:
            return self._jacobian
        J = np.asarray(jacobian, dtype=float)
        if J.shape != self._jacobian.shape:
            raise VgnavError(f"jacobian must have shape {self._jacobian.shape}, got {J.shape}")
        return J

    def _current_matrix(self, current: Sequence[Feature]) -> np.ndarray:
        """L(s) (k x 6) at the current features."""
        return _stack([c.aligned_to(d) for c, d in zip(current, self._desired)])[1]

    def _matrix(self, current: Sequence[Feature]) -> np.ndarray:
        """L (k x 6) for the interaction choice."""
        if self._interaction is InteractionChoice.DESIRED:
            return self._L_desired
        self._check_match(current)
        _, L_s = _stack([c.aligned_to(d) for c, d in zip(current, self._desired)])
        return L_s if self._interaction is InteractionChoice.CURRENT else 0.5 * (L_s + self._L_desired)

    def _check_match(self, current: Sequence[Feature]) -> None:
        if len(current) != len(self._desired) or any(type(c) is not type(d) for c, d in zip(current, self._desired)):
            raise VgnavError(
                f"current features ({len(current)}) do not match the task's desired features ({len(self._desired)})"
            )
