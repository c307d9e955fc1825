"""Search (paper 3.1, ``InitServo := Search(s) || ServoC``): sweep the pan until the landmark is seen.

The base stands still while the pan sweeps between its limits at a set
rate; after a full sweep there and back without a sighting the search
fails (``features_lost``), so a strategy never waits forever.
"""

from __future__ import annotations

from dataclasses import dataclass

from vgnav.robot import PanConfig
from vgnav.strategies.base import Command, Proprioception, Reason, Status, StrategyStep

__all__ = ["PanSearch"]


@dataclass
class PanSearch:
    """A pan sweep; ``direction`` (+1 left, -1 right) is where it turns first."""

    pan: PanConfig
    rate_rad_s: float = 1.0
    direction: float = 1.0
    started_t_s: float | None = None

    def reset(self) -> None:
        """The landmark was seen: the next search starts afresh."""
        self.started_t_s = None

    def step(self, proprio: Proprioception, info: dict) -> StrategyStep:
        if self.started_t_s is None:
            self.started_t_s = proprio.t_s
        if proprio.pan_rad >= self.pan.max_rad - 1e-3:
            self.direction = -1.0
        elif proprio.pan_rad <= self.pan.min_rad + 1e-3:
            self.direction = 1.0
        sweep_s = 2.0 * (self.pan.max_rad - self.pan.min_rad) / self.rate_rad_s + 1.0
        info = {**info, "phase": "search"}
        if proprio.t_s - self.started_t_s > sweep_s:
            return StrategyStep(Command(), Status.FAILED, Reason.FEATURES_LOST, info)
        return StrategyStep(Command(0.0, 0.0, self.direction * self.rate_rad_s), info=info)
