"""Paths on the floor: the length driven along a trajectory."""

from __future__ import annotations

import numpy as np

__all__ = ["travel_along"]


def travel_along(trajectory: np.ndarray) -> np.ndarray:
    """Cumulative path length (m) at each row of a ``[t, x, y, theta, pan]`` trajectory."""
    steps = np.hypot(np.diff(trajectory[:, 1]), np.diff(trajectory[:, 2]))
    return np.concatenate([[0.0], np.cumsum(steps)])
