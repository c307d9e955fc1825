"""The servo task: task-function control ``T = -lambda pinv(L) (s - s_d)`` (MODEL.md 3).

A :class:`ServoTask` holds the desired features ``s_d``, a gain and the
choice of interaction matrix (as ViSP's ``vpServo``): at the desired value
``L(s_d)`` (``"desired"``), at the current value ``L(s)`` (``"current"``),
or their mean ``(L(s) + L(s_d)) / 2`` (``"mean"``). Given the current
features it returns the command; the task itself never changes.

The controlled inputs ``u`` reach the camera screw through a Jacobian
``T = J u`` (6 x m): by default a column selection of the six screw
components (a free-flying camera), or the mobile platform's Jacobian so
that the law gives ``(v, w, pan rate)`` directly:
``u = -lambda pinv(L J) e``.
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
    (angles wrapped); ``L``: the matrix inverted (``L J``); ``gain``: the
    lambda used; ``rank``: its rank report.
    """

    u: np.ndarray
    error: np.ndarray
    L: np.ndarray
    gain: float
    rank: RankReport

    @property
    def error_norm(self) -> float:
        return float(np.linalg.norm(self.error))


def _stack(features: Sequence[Feature]) -> tuple[np.ndarray, np.ndarray]:
    s = np.concatenate([f.s for f in features])
    L = np.vstack([f.interaction_matrix() for f in features])
    return s, L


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
        all six); ignored when ``jacobian`` is given.
    jacobian:
        A 6 x m matrix mapping the controlled inputs to the camera screw
        (e.g. :func:`vgnav.platform.platform_jacobian`).
    input_names:
        Names of the m inputs for messages (with ``jacobian``).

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
        condition_limit: float = 1e6,
    ):
        self.desired = tuple(desired)
        if not self.desired:
            raise VgnavError("a servo task needs at least one desired feature")
        self.gain = ConstantGain() if gain is None else gain
        try:
            self.interaction = InteractionChoice(interaction)
        except ValueError:
            raise VgnavError(f"interaction must be desired, current or mean, got {interaction!r}") from None
        self.condition_limit = condition_limit
        if jacobian is not None:
            self.jacobian = np.asarray(jacobian, dtype=float)
            if self.jacobian.ndim != 2 or self.jacobian.shape[0] != 6:
                raise VgnavError(f"jacobian must be 6 x m, got shape {self.jacobian.shape}")
            m = self.jacobian.shape[1]
            self.input_names = tuple(input_names) if input_names is not None else tuple(f"u{i}" for i in range(m))
        else:
            idx = [DOF_NAMES.index(d) if isinstance(d, str) else int(d) for d in (dof or range(6))]
            self.jacobian = np.eye(6)[:, idx]
            self.input_names = tuple(DOF_NAMES[i] for i in idx)
        self.s_d, self.L_desired = _stack(self.desired)
        self.desired_rank = require_full_rank(
            self.L_desired @ self.jacobian, self.input_names, condition_limit=condition_limit
        )
        if not self.desired_rank.ok:
            log.warning("servo task: %s", self.desired_rank.describe(self.input_names))

    def error(self, current: Sequence[Feature]) -> np.ndarray:
        """``e = s - s_d``, feature by feature (line angles wrapped, representation matched)."""
        self._check_match(current)
        return np.concatenate([c.error(d) for c, d in zip(current, self.desired)])

    def interaction_matrix(self, current: Sequence[Feature], jacobian=None) -> np.ndarray:
        """The matrix the law inverts, ``L J``, for the task's interaction choice."""
        J = self.jacobian if jacobian is None else np.asarray(jacobian, dtype=float)
        if self.interaction is InteractionChoice.DESIRED:
            L = self.L_desired
        else:
            _, L_s = _stack([c.aligned_to(d) for c, d in zip(current, self.desired)])
            L = L_s if self.interaction is InteractionChoice.CURRENT else 0.5 * (L_s + self.L_desired)
        return L @ J

    def command(self, current: Sequence[Feature], jacobian=None) -> ServoCommand:
        """``u = -lambda(|e|_inf) pinv(L J) e``.

        Raises :class:`~vgnav.errors.UnderconstrainedTaskError` when the
        matrix in use has lost rank (a singular configuration).
        """
        e = self.error(current)
        L = self.interaction_matrix(current, jacobian)
        report = check_rank(L, condition_limit=self.condition_limit)
        if not report.full_rank:
            raise UnderconstrainedTaskError(report.describe(self.input_names))
        lam = float(self.gain(float(np.max(np.abs(e)))))
        u = -lam * (np.linalg.pinv(L) @ e)
        return ServoCommand(u=u, error=e, L=L, gain=lam, rank=report)

    def is_locally_stable(self, current: Sequence[Feature], jacobian=None) -> bool:
        """The convergence condition ``C L > 0``: every eigenvalue of ``pinv(L_used) L(s) J`` has a positive real part."""
        J = self.jacobian if jacobian is None else np.asarray(jacobian, dtype=float)
        _, L_s = _stack([c.aligned_to(d) for c, d in zip(current, self.desired)])
        M = np.linalg.pinv(self.interaction_matrix(current, J)) @ (L_s @ J)
        return bool(np.all(np.linalg.eigvals(M).real > 0))

    def _check_match(self, current: Sequence[Feature]) -> None:
        if len(current) != len(self.desired) or any(type(c) is not type(d) for c, d in zip(current, self.desired)):
            raise VgnavError(
                f"current features ({len(current)}) do not match the task's desired features ({len(self.desired)})"
            )
