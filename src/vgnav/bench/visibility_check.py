"""Visibility polygons timed on real homes and checked by brute force (``benchmarks/visibility_timing.py``).

:func:`time_and_check`: ``queries`` observers drawn uniform in the free space from a generator the maps share
(:func:`free_points`), each one's :func:`~vgnav.places.visibility.visibility_polygon` timed together (ms a
query), and the first observer's polygon checked against 200 more samples: a sample more than 1 mm from the
polygon's boundary is seen when the segment from the observer to it stays in free space, and the polygon must
cover it exactly then. (``vgnav bench visibility``, :mod:`vgnav.bench.visibility`, times the same function
against VisiLibity1.)
"""

from __future__ import annotations

import time

import numpy as np
from shapely.geometry import LineString, Point, Polygon

from vgnav.places.visibility import visibility_polygon

__all__ = ["CHECK_SAMPLES", "free_points", "map_line", "time_and_check"]

CHECK_SAMPLES = 200


def free_points(free: Polygon, n: int, rng) -> list[np.ndarray]:
    """``n`` points uniform in ``free`` (rejection from its bounds)."""
    x0, y0, x1, y1 = free.bounds
    pts = []
    while len(pts) < n:
        p = rng.uniform([x0, y0], [x1, y1])
        if free.contains(Point(p)):
            pts.append(p)
    return pts


def time_and_check(free: Polygon, queries: int, rng) -> tuple[float, int]:
    """Milliseconds a query over ``queries`` observers, and the first polygon's disagreements with the segment
    test on :data:`CHECK_SAMPLES` samples."""
    pts = free_points(free, queries + CHECK_SAMPLES, rng)
    t = time.perf_counter()
    polys = [visibility_polygon(free, o) for o in pts[:queries]]
    ms = 1000 * (time.perf_counter() - t) / queries
    bad = sum(free.covers(LineString([pts[0], s])) != polys[0].covers(Point(s))
              for s in pts[queries:] if polys[0].boundary.distance(Point(s)) > 1e-3)
    return ms, bad


def map_line(name: str, free: Polygon, ms: float, bad: int) -> str:
    return f"{name[:8]}  {len(free.exterior.coords):5d} vertices  {ms:7.1f} ms/query  disagreements {bad}"
