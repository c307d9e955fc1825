"""Points drawn uniformly in a region of the plane, by rejection from its bounding box.

Each try draws one point ``rng.uniform([x0, y0], [x1, y1])`` in the region's bounds and keeps it when the
region contains it, so a given generator yields the same points whoever draws them (benchmarks, studies and
tests share this one rule).
"""

from __future__ import annotations

import numpy as np
import shapely

__all__ = ["uniform_point_in", "uniform_points_in"]


def uniform_point_in(region, rng) -> np.ndarray:
    """One point ``(x, y)`` uniform in ``region`` (a shapely polygon of positive area), drawn with ``rng``."""
    x0, y0, x1, y1 = region.bounds
    while True:
        p = rng.uniform([x0, y0], [x1, y1])
        if shapely.contains_xy(region, p[0], p[1]):
            return p


def uniform_points_in(region, n: int, rng) -> list[np.ndarray]:
    """``n`` points uniform in ``region``, drawn one after the other with ``rng`` (:func:`uniform_point_in`)."""
    return [uniform_point_in(region, rng) for _ in range(n)]
