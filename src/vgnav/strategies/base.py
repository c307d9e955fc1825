"""What the strategies share beyond the robot's interfaces: a search's outcome, and proprioception by time.

A strategy (:class:`~vgnav.interfaces.ports.Strategy`) is a small state machine (like a py_trees behaviour):
each control tick it takes the latest measurement (or ``None`` when the frame was dropped) and the robot's
proprioception, and returns a :class:`~vgnav.interfaces.ports.StrategyStep`: the command and RUNNING, SUCCEEDED
or FAILED with a reason. It never blocks and never sees the world.
"""

from __future__ import annotations

from collections import deque

from vgnav.interfaces import Proprioception, Reason

__all__ = ["SearchOutcome", "ProprioceptionHistory"]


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
