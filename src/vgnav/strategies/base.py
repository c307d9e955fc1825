"""What every relative positioning strategy shares: commands, status, the update contract.

A strategy is a small state machine (like a py_trees behaviour): each
control tick :meth:`Strategy.update` takes the latest measurement (or
``None`` when the frame was dropped) and the robot's proprioception, and
returns a :class:`StrategyStep`: the command and RUNNING, SUCCEEDED or
FAILED with a reason. It never blocks and never sees the simulator's true
pose.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Protocol

__all__ = ["Status", "Reason", "Command", "Proprioception", "StrategyStep", "Strategy"]


class Status(str, Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


class Reason:
    """Failure reasons a caller can act on."""

    FEATURES_LOST = "features_lost"
    NOT_CONVERGING = "not_converging"
    TIMEOUT = "timeout"
    TOO_CLOSE = "too_close"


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


@dataclass(frozen=True)
class StrategyStep:
    """One tick's command and status; ``info`` holds values for logs and plots."""

    command: Command
    status: Status = Status.RUNNING
    reason: str | None = None
    info: dict[str, Any] = field(default_factory=dict)


class Strategy(Protocol):
    tilt_rad: float

    def update(self, measurement, proprio: Proprioception) -> StrategyStep: ...
