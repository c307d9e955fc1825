"""What every relative positioning strategy shares: commands, status, the update contract.

A strategy is a small state machine (like a py_trees behaviour): each
control tick :meth:`Strategy.update` takes the latest measurement (or
``None`` when the frame was dropped) and the robot's proprioception, and
returns a :class:`StrategyStep`: the command and RUNNING, SUCCEEDED or
FAILED with a reason. It never blocks and never sees the simulator's true
pose.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Protocol

from numba import njit

__all__ = ["Status", "Reason", "SearchOutcome", "Command", "Proprioception", "ProprioceptionHistory", "StrategyStep", "Strategy",
           "applied_base_rates", "limited_rates"]


class Status(StrEnum):
    """How a strategy, a process or a run stands; a ``str`` enum, so it prints and compares as its value."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


class Reason:
    """Failure reasons a caller can act on."""

    FEATURES_LOST = "features_lost"
    NOT_CONVERGING = "not_converging"
    TIMEOUT = "timeout"
    TOO_CLOSE = "too_close"
    STOP_POINT_PASSED = "stop_point_passed"  # the stop point was behind the robot when it came into view
    WRONG_SIDE = "wrong_side"  # RelPosition(door, side): the robot is on the door's other side
    SETPOINT_OUT_OF_VIEW = "setpoint_out_of_view"  # Track(s_d): a setpoint nearer the door than door servoing's min_setpoint_m
    CORNER_NOT_ON_WALL = "corner_not_on_wall"  # Stop(corner:C) after following a wall whose line does not reach C
    NOT_FOUND = "not_found"  # a camera's search: the landmark never recognised in the images
    AMBIGUOUS = "ambiguous"  # a camera's search: detections fitted the landmark's prediction more than one way


class SearchOutcome:
    """Why a search for ``landmark_id`` ended empty, from the frames it saw: ``ambiguous`` when recognition ever
    said so (two doorways alike inside the gate), ``not_found`` when the frames came from a camera (images,
    recognition by prediction), else ``features_lost`` (a labelling sensor: nothing of it was in view)."""

    def __init__(self):
        self.ambiguous = False
        self.camera = False

    def note(self, measurement, landmark_id: str | None) -> None:
        if measurement is None or landmark_id is None:
            return
        self.camera |= measurement.segments is not None
        self.ambiguous |= measurement.why_missing(landmark_id) == Reason.AMBIGUOUS

    def reason(self) -> str:
        return Reason.AMBIGUOUS if self.ambiguous else Reason.NOT_FOUND if self.camera else Reason.FEATURES_LOST

    def reset(self) -> None:
        self.ambiguous = self.camera = False


@dataclass(frozen=True)
class Command:
    """Forward speed (m/s), turn rate (rad/s) and pan rate (rad/s)."""

    v_m_s: float = 0.0
    w_rad_s: float = 0.0
    pan_rate_rad_s: float = 0.0


STOP = Command()


@dataclass(frozen=True)
class Proprioception:
    """What the robot knows of itself: odometry pose (relative to where it started), pan, applied speeds."""

    t_s: float
    odom_x_m: float
    odom_y_m: float
    odom_theta_rad: float
    pan_rad: float
    v_m_s: float
    w_rad_s: float
    travel_m: float


class ProprioceptionHistory:
    """Recent proprioception by time, so a delayed frame is read with the pan and odometry of its capture."""

    def __init__(self, horizon_s: float = 2.0):
        self.horizon_s = horizon_s
        self._items: deque[Proprioception] = deque()

    def record(self, p: Proprioception) -> None:
        self._items.append(p)
        while self._items and p.t_s - self._items[0].t_s > self.horizon_s:
            self._items.popleft()

    def at(self, t_s: float) -> Proprioception:
        """The record nearest ``t_s`` (the latest when the history is empty of older ones)."""
        return min(self._items, key=lambda q: abs(q.t_s - t_s))


@dataclass(frozen=True)
class StrategyStep:
    """One tick's command and status; ``info`` holds values for logs and plots."""

    command: Command
    status: Status = Status.RUNNING
    reason: str | None = None
    info: dict[str, Any] = field(default_factory=dict)


@njit(cache=True)
def limited_rates(v_now, w_now, v_cmd, w_cmd, max_v, max_w, max_accel, max_turn_accel, dt_s):
    """The base's limit law (compiled; the simulated robot's and every strategy's): the commands clipped to
    ``+-max_v``, ``+-max_w``, then the rates moved from the present ``v_now, w_now`` by at most the
    accelerations times ``dt_s``. Returns the ``(v, w)`` applied over the period."""
    v = min(max(v_cmd, -max_v), max_v)
    w = min(max(w_cmd, -max_w), max_w)
    step_v, step_w = max_accel * dt_s, max_turn_accel * dt_s
    return v_now + min(max(v - v_now, -step_v), step_v), w_now + min(max(w - w_now, -step_w), step_w)


def applied_base_rates(v_cmd: float, w_cmd: float, proprio: Proprioception, base, dt_s: float) -> tuple[float, float]:
    """The ``(v, w)`` the base will actually apply next period: commands clipped to the limits, rates
    moved from the present ones by at most the acceleration limits (what a pan law must feed forward;
    :func:`limited_rates`)."""
    return limited_rates(float(proprio.v_m_s), float(proprio.w_rad_s), float(v_cmd), float(w_cmd),
                         float(base.max_speed_m_s), float(base.max_turn_rate_rad_s), float(base.max_accel_m_s2),
                         float(base.max_turn_accel_rad_s2), float(dt_s))


class Strategy(Protocol):
    tilt_rad: float

    def update(self, measurement, proprio: Proprioception) -> StrategyStep: ...
