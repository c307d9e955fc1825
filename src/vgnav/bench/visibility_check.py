"""Visibility polygons timed on real homes and checked by brute force (``benchmarks/visibility_timing.py``).

:func:`time_and_check`: ``queries`` observers drawn uniform in the free space from a generator the maps share
(:func:`~vgnav.geometry.sampling.uniform_points_in`), each one's :func:`~vgnav.places.visibility.visibility_polygon` timed together (ms a
query), and the first observer's polygon checked against 200 more samples: a sample more than 1 mm from the
polygon's boundary is seen when the segment from the observer to it stays in free space, and the polygon must
cover it exactly then. (``vgnav bench visibility``, :mod:`vgnav.bench.visibility`, times the same function
against VisiLibity1.)
"""

from __future__ import annotations

import time

from shapely.geometry import LineString, Point, Polygon

from vgnav.geometry.sampling import uniform_points_in
from vgnav.places.visibility import visibility_polygon

__all__ = ["CHECK_SAMPLES", "map_line", "time_and_check"]

CHECK_SAMPLES = 200


def time_and_check(free: Polygon, queries: int, rng) -> tuple[float, int]:
    """Milliseconds a query over ``queries`` observers, and the first polygon's disagreements with the segment
    test on :data:`CHECK_SAMPLES` samples."""
    pts = uniform_points_in(free, queries + CHECK_SAMPLES, rng)
    t = time.perf_counter()
    polys = [visibility_polygon(free, o) for o in pts[:queries]]
    ms = 1000 * (time.perf_counter() - t) / queries
    bad = sum(free.covers(LineString([pts[0], s])) != polys[0].covers(Point(s))
              for s in pts[queries:] if polys[0].boundary.distance(Point(s)) > 1e-3)
    return ms, bad


def map_line(name: str, free: Polygon, ms: float, bad: int) -> str:
    return f"{name[:8]}  {len(free.exterior.coords):5d} vertices  {ms:7.1f} ms/query  disagreements {bad}"
