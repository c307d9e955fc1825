"""The visibility polygon of a point in a polygon with holes (MODEL.md 6).

A point q of free space is seen from the observer p when the segment pq
stays in (closed) free space, i.e. crosses no boundary edge. The points
hidden behind one edge ab form its *shadow*: the part of the wedge from p
through a and b that lies beyond ab. So

``V(p) = F \\ U_e shadow(e)``

exactly (up to floating point), with the shadows built as polygons and
united by GEOS (cascaded union). Edges whose line passes through p cast
no shadow (zero area), which makes an observer on the boundary or at a
vertex, and collinear vertices, harmless. Each shadow is closed far
beyond the floor's bounding box by a fan of far points (every sub-angle
under 60 deg), so even an edge that subtends almost 180 deg (an observer
next to a wall) hides the whole half-plane behind it.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from vgnav.errors import VgnavError

__all__ = ["visibility_polygon", "boundary_edges"]


def boundary_edges(poly: Polygon) -> np.ndarray:
    """All edges (N, 2, 2) of the exterior and the holes."""
    out = []
    for ring in [poly.exterior, *poly.interiors]:
        c = np.asarray(ring.coords)[:, :2]
        out.append(np.stack([c[:-1], c[1:]], axis=1))
    return np.concatenate(out)


def _shadow(p: np.ndarray, a: np.ndarray, b: np.ndarray, reach: float):
    """The region behind edge ab seen from p, closed ``reach`` beyond the floor; None when ab points at p."""
    da, db = a - p, b - p
    cross = da[0] * db[1] - da[1] * db[0]
    la, lb = math.hypot(*da), math.hypot(*db)
    if la < 1e-12 or lb < 1e-12 or abs(cross) <= 1e-12 * la * lb:
        return None  # p on the edge's line (or at an end): the shadow has no area
    ta, tb = math.atan2(da[1], da[0]), math.atan2(db[1], db[0])
    sweep = math.remainder(tb - ta, 2 * math.pi)  # signed, |sweep| < pi
    k = max(1, math.ceil(abs(sweep) / math.radians(60)))
    r = reach / math.cos(abs(sweep) / (2 * k))
    fan = [p + r * np.array([math.cos(ta + sweep * i / k), math.sin(ta + sweep * i / k)]) for i in range(k + 1)]
    return Polygon([a, b, *fan[::-1]])


def visibility_polygon(free_space: Polygon, observer) -> Polygon:
    """The part of ``free_space`` (a shapely Polygon with holes) seen from ``observer`` (x, y).

    The observer must lie in free space (its boundary included). Returns a
    shapely Polygon; where floating point leaves slivers, the piece that
    holds (or is nearest) the observer.
    """
    p = np.asarray(observer, dtype=float)
    if p.shape != (2,) or not np.all(np.isfinite(p)):
        raise VgnavError(f"observer must be a finite (x, y), got {observer!r}")
    if free_space.distance(Point(p)) > 1e-9:
        raise VgnavError(f"observer ({p[0]:g}, {p[1]:g}) is outside free space")
    x0, y0, x1, y1 = free_space.bounds
    reach = 2.0 * math.hypot(x1 - x0, y1 - y0) + math.hypot(*(p - [x0, y0]))
    shadows = [s for s in (_shadow(p, a, b, reach) for a, b in boundary_edges(free_space)) if s is not None]
    vis = free_space.difference(shapely.union_all(shadows)) if shadows else free_space
    if vis.geom_type == "Polygon":
        return vis
    parts = [g for g in getattr(vis, "geoms", []) if g.geom_type == "Polygon"]
    if not parts:
        return Polygon()
    here = Point(p)
    return min(parts, key=lambda g: (g.distance(here), -g.area))
