"""A navigation's budgets and tolerances (:class:`NavigationParams`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from vgnav.errors import ArgumentError

__all__ = ["NavigationParams"]


@dataclass(frozen=True)
class NavigationParams:
    """The executor's budgets: the last stretch's odometry (``max_odometry_m`` with no fix; ``max_odometry_along_m``
    while a wall line in view holds the heading and the position across it: the drift along it is then the wheels'
    scale error alone, 5 cm over 8 m at 0.6 %; runs of both kinds share one budget), the goal's tolerances, one
    strategy's time (simulated s), the replans, and what a failed strategy costs (dearer by ``failed_penalty_m``
    after each failure, out of the graph after ``tries_per_edge``)."""

    max_odometry_m: float = 2.0
    max_odometry_along_m: float = 8.0
    position_tolerance_m: float = 0.10
    heading_tolerance_deg: float = 5.0
    edge_time_s: float = 240.0       # one strategy's time budget (simulated)
    max_replans: int = 10
    tries_per_edge: int = 2          # a strategy that failed this often is taken out of the graph
    failed_penalty_m: float = 10.0   # before that, each failure makes it dearer by this much

    def __post_init__(self):
        """Every value a finite number, positive (the odometry budgets may be 0: no odometry), the counts
        whole numbers of at least 1: an :class:`~vgnav.errors.ArgumentError` names the one that is not."""
        for name in ("max_odometry_m", "max_odometry_along_m", "position_tolerance_m", "heading_tolerance_deg",
                     "edge_time_s", "failed_penalty_m"):
            value, zero_ok = getattr(self, name), name.startswith("max_odometry")
            if (isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)
                    or not (value >= 0 if zero_ok else value > 0)):
                raise ArgumentError(f"must be a {'non-negative' if zero_ok else 'positive'} number, got {value!r}",
                                    name)
        for name in ("max_replans", "tries_per_edge"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ArgumentError(f"must be a whole number of at least 1, got {value!r}", name)
