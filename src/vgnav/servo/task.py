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
import math
from dataclasses import dataclass
from enum import Enum
from typing import Sequence

import numpy as np

from vgnav.errors import UnderconstrainedTaskError, VgnavError
from vgnav.servo.gain import ConstantGain
from vgnav.servo import task_kernel
from vgnav.servo.rank import RankReport, check_rank, rank_report, require_full_rank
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
    """The positivity condition: every eigenvalue of ``C L(s) J (C L^ J)^-1`` has a positive real part
    (:func:`vgnav.servo.task_kernel.positivity`, compiled)."""
    return bool(task_kernel.positivity(np.ascontiguousarray(CLJ, dtype=float),
                                       np.ascontiguousarray(CLJ_used, dtype=float)))


def _stack(features: Sequence[Feature]) -> tuple[np.ndarray, np.ndarray]:
    s = np.concatenate([f.s for f in features])
    L = np.vstack([f.interaction_matrix() for f in features])
    return s, L


def _max_abs(values: np.ndarray) -> float:
    """``|e|_inf`` (NaN when a value is NaN, as ``numpy.max`` gives it)."""
    v = values.tolist()
    return max(map(abs, v)) if math.isfinite(sum(v)) else float(np.max(np.abs(values)))


def _readonly(a: np.ndarray) -> np.ndarray:
    """A read-only view of ``a`` (the task keeps its arrays; its readers cannot change them)."""
    view = a.view()
    view.flags.writeable = False
    return view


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


def _input_jacobian(jacobian, input_names, dof) -> tuple[np.ndarray, tuple[str, ...]]:
    """The input Jacobian ``J`` (6 x m, C order) and the inputs' names: the given one, or the columns of the
    identity that select ``dof``."""
    if jacobian is None:
        idx, names = _dof_columns(dof)
        return np.ascontiguousarray(np.eye(6)[:, idx]), names
    J = np.array(jacobian, dtype=float, order="C")
    if J.ndim != 2 or J.shape[0] != 6 or J.shape[1] < 1:
        raise VgnavError(f"jacobian must be 6 x m, got shape {J.shape}")
    names = tuple(input_names) if input_names is not None else tuple(f"u{i}" for i in range(J.shape[1]))
    if len(names) != J.shape[1]:
        raise VgnavError(f"{len(names)} input names for a jacobian of {J.shape[1]} columns")
    return J, names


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
        self._types = tuple(map(type, self._desired))
        self._gain = ConstantGain() if gain is None else gain
        try:
            self._interaction = InteractionChoice(interaction)
        except ValueError:
            raise VgnavError(f"interaction must be desired, current or mean, got {interaction!r}") from None
        self._choice = tuple(InteractionChoice).index(self._interaction)  # (the kernel's code: 0, 1, 2)
        self._condition_limit = float(condition_limit)
        self._jacobian, self._input_names = _input_jacobian(jacobian, input_names, dof)
        self._s_d, self._L_desired = _stack(self._desired)
        k = len(self._s_d)
        W = np.ones(k) if weights is None else np.array(weights, dtype=float)
        if W.shape != (k,) or not np.all(np.isfinite(W) & (W > 0)):
            raise VgnavError(f"weights must be {k} positive numbers, got {weights!r}")
        self._weights = W
        self._C = None
        if combination is not None:
            C = np.array(combination, dtype=float)
            if C.shape != (self._jacobian.shape[1], k):
                raise VgnavError(f"combination must be {self._jacobian.shape[1]} x {k} (inputs x feature values), "
                                 f"got {C.shape}")
            if weights is not None:
                raise VgnavError("weights shape ViSP's default combination; with a given combination matrix choose C instead")
            self._C = C
        self._LJ_desired = self._L_desired @ self._jacobian
        self._desired_rank = require_full_rank(self._LJ_desired, self._input_names, condition_limit=self._condition_limit)
        if self._C is not None:  # the law's matrix at the desired features (the "desired" choice inverts it each time)
            self._CLJ_desired = self._C @ self._LJ_desired
            self._CLJ_desired_rank = check_rank(self._CLJ_desired, condition_limit=self._condition_limit)
        if not self._desired_rank.ok:
            log.warning("servo task: %s", self._desired_rank.describe(self._input_names))

    # read-only views of the task (it keeps its own arrays: the compiled law takes them as they are)
    desired = property(lambda self: self._desired, doc="The desired features.")
    gain = property(lambda self: self._gain, doc="The gain lambda(|e|_inf).")
    interaction = property(lambda self: self._interaction, doc="Where L is evaluated.")
    jacobian = property(lambda self: _readonly(self._jacobian), doc="Default input Jacobian J (6 x m), read-only.")
    input_names = property(lambda self: self._input_names, doc="Names of the controlled inputs.")
    weights = property(lambda self: _readonly(self._weights), doc="Per-value gains W, read-only.")
    s_d = property(lambda self: _readonly(self._s_d), doc="Stacked desired values, read-only.")
    L_desired = property(lambda self: _readonly(self._L_desired), doc="L(s_d) (k x 6), read-only.")
    desired_rank = property(lambda self: self._desired_rank, doc="Rank report of L(s_d) J.")
    combination = property(lambda self: None if self._C is None else _readonly(self._C),
                           doc="The given combination matrix C (m x k), or None for (L J)^+.")

    def error(self, current: Sequence[Feature]) -> np.ndarray:
        """``e = s - s_d``, feature by feature (line angles wrapped, representation matched)."""
        self._check_match(current)
        return self._error(current)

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
        self._check_match(current)
        err = self._error(current)
        L_now = self._current_matrix(current)
        J = self._J(jacobian)
        T_ff = None if feedforward_screw is None else np.array(feedforward_screw, dtype=float).reshape(6)
        if self._C is None:
            return self._pinv_command(err, L_now, J, np.zeros(6) if T_ff is None else T_ff)
        L = self._used_matrix(L_now)
        ff = np.zeros(len(err)) if T_ff is None else L @ T_ff
        return self._combination_command(err, L, L_now, J, ff, jacobian is None)

    def _pinv_command(self, err, L_now, J, T_ff) -> ServoCommand:
        """ViSP's law, ``C = (L J)^+``, the interaction matrix chosen in the kernel
        (:func:`~vgnav.servo.task_kernel.pinv_law`, compiled)."""
        lam = float(self._gain(_max_abs(err)))
        out, positive = task_kernel.pinv_law(L_now, self._L_desired, self._choice, J, err, self._weights, lam, T_ff)
        k, m = len(err), J.shape[1]  # the rows of out: u, e, sigma, L J (k), V (m), C L(s) J (m), C L J (m)
        report = rank_report(out[2, :min(k, m)], out[3 + k:3 + k + m], k, condition_limit=self._condition_limit)
        if not report.full_rank:
            raise UnderconstrainedTaskError(report.describe(self._input_names))
        return ServoCommand(u=out[0], error=err, L=out[3:3 + k], gain=lam, rank=report, task_error=out[1],
                            CLJ=out[3 + k + m:3 + k + 2 * m], CLJ_used=out[3 + k + 2 * m:], positive=positive)

    def _combination_command(self, err, L, L_now, J, ff, own_jacobian: bool) -> ServoCommand:
        """The law with the given ``C``: ``u = -(C L J)^-1 (lambda e + C L T_ff)``."""
        C = self._C
        e = C @ err
        if self._interaction is InteractionChoice.DESIRED and own_jacobian:  # C L J and its rank, as at the start
            CLJ_used, report = self._CLJ_desired, self._CLJ_desired_rank
        else:
            CLJ_used = C @ (L @ J)
            report = check_rank(CLJ_used, condition_limit=self._condition_limit)
        if not report.full_rank:
            raise UnderconstrainedTaskError(report.describe(self._input_names))
        lam = float(self._gain(_max_abs(e)))
        rhs = -lam * e - C @ ff
        # (one input: LAPACK's LU of a 1 x 1 matrix is this division)
        u = rhs / CLJ_used[0, 0] if CLJ_used.shape == (1, 1) else np.linalg.solve(CLJ_used, rhs)
        CLJ = C @ L_now @ J
        return ServoCommand(u=u, error=err, L=CLJ_used, gain=lam, rank=report, task_error=e, CLJ=CLJ,
                            CLJ_used=CLJ_used, positive=positivity(CLJ, CLJ_used))

    def is_locally_stable(self, current: Sequence[Feature], jacobian=None) -> bool:
        """The convergence condition ``C L > 0``: every eigenvalue of ``pinv(L_used J) L(s) J W`` has a positive real part."""
        J = self._J(jacobian)
        self._check_match(current)
        M = np.linalg.pinv(self._matrix(current) @ J) @ (self._weights[:, None] * (self._current_matrix(current) @ J))
        return bool(np.all(np.linalg.eigvals(M).real > 0))

    def _J(self, jacobian) -> np.ndarray:
        if jacobian is None:
            return self._jacobian
        J = np.array(jacobian, dtype=float, order="C")
        if J.shape != self._jacobian.shape:
            raise VgnavError(f"jacobian must have shape {self._jacobian.shape}, got {J.shape}")
        return J

    def _error(self, current: Sequence[Feature]) -> np.ndarray:
        """``s - s_d`` of features that match the desired ones."""
        if len(current) == 1:
            return current[0].error(self._desired[0])
        return np.concatenate([c.error(d) for c, d in zip(current, self._desired)])

    def _current_matrix(self, current: Sequence[Feature]) -> np.ndarray:
        """L(s) (k x 6) at features that match the desired ones (each in the representation nearest its own)."""
        if len(current) == 1:
            return current[0].aligned_to(self._desired[0]).interaction_matrix()
        return np.vstack([c.aligned_to(d).interaction_matrix() for c, d in zip(current, self._desired)])

    def _used_matrix(self, L_now: np.ndarray) -> np.ndarray:
        """L (k x 6) for the interaction choice, given ``L_now`` = L(s)."""
        if self._interaction is InteractionChoice.DESIRED:
            return self._L_desired
        return L_now if self._interaction is InteractionChoice.CURRENT else 0.5 * (L_now + self._L_desired)

    def _matrix(self, current: Sequence[Feature]) -> np.ndarray:
        """L (k x 6) for the interaction choice."""
        if self._interaction is InteractionChoice.DESIRED:
            return self._L_desired
        self._check_match(current)
        return self._used_matrix(self._current_matrix(current))

    def _check_match(self, current: Sequence[Feature]) -> None:
        if tuple(map(type, current)) != self._types:
            raise VgnavError(
                f"current features ({len(current)}) do not match the task's desired features ({len(self._desired)})"
            )
