"""The visibility polygon of a point in a polygon with holes (MODEL.md 6).

A point q of free space F is seen from the observer p when the segment pq
stays in (closed) free space, i.e. crosses no boundary edge.

Angular sweep (exact up to floating point). Sort the boundary's vertices
by their bearing from p: between two consecutive bearings no vertex is
passed, so one edge is nearest to p throughout the sector, and the
visible boundary there is the piece of that edge between the sector's two
rays. So, with ``theta_0 < theta_1 < ... `` the vertices' bearings,

``V(p) = U_k triangle(p, e_k n ray(theta_k), e_k n ray(theta_k+1))``,
``e_k`` the first edge hit by the ray at ``(theta_k + theta_k+1) / 2``,

and its boundary is the chain of those pieces in bearing order. The
nearest edge of every sector is found by testing every edge (a compiled
loop over sectors x edges), so a query costs O(n^2) arithmetic and no
geometry library calls; sectors wider than 45 deg are split so that every ray meets
its edge's line at a bounded distance.

An observer on the boundary (within 1e-9 m) is the degenerate case (rays
leave free space at once): there the shadows are united instead,
``V(p) = F \\ U_e shadow(e)``, the shadow of edge ab the part of the wedge
from p through a and b beyond ab (an edge whose line passes through p
casts none).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from vgnav.errors import VgnavError
from vgnav.places.visibility_kernel import first_crossings

__all__ = ["visibility_polygon", "boundary_edges"]

_MAX_SECTOR_RAD = math.pi / 4


def boundary_edges(poly: Polygon) -> np.ndarray:
    """All edges (N, 2, 2) of the exterior and the holes."""
    out = []
    for ring in [poly.exterior, *poly.interiors]:
        c = np.asarray(ring.coords)[:, :2]
        out.append(np.stack([c[:-1], c[1:]], axis=1))
    return np.concatenate(out)


def _edge_distances(p: np.ndarray, a: np.ndarray, e: np.ndarray) -> np.ndarray:
    """Distance from p to each segment a + u e, u in [0, 1]."""
    ee = np.einsum("ij,ij->i", e, e)
    u = np.clip(np.einsum("ij,ij->i", p - a, e) / np.where(ee > 0, ee, 1.0), 0.0, 1.0)
    return np.hypot(*(a + u[:, None] * e - p).T)


def _sector_bearings(p: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The vertices' bearings from p, sorted, near-duplicates merged, wide sectors split; the first repeated + 2 pi."""
    d = a - p
    theta = np.unique(np.arctan2(d[:, 1], d[:, 0]))
    theta = theta[np.concatenate([[True], np.diff(theta) > 1e-12])]
    closed = np.concatenate([theta, [theta[0] + 2 * math.pi]])
    gaps = np.diff(closed)
    k = np.maximum(1, np.ceil(gaps / _MAX_SECTOR_RAD).astype(int))
    if np.any(k > 1):  # sector s split in k[s]: t0 + g i / k for i < k, every sector at once
        i = np.arange(int(k.sum())) - np.repeat(np.cumsum(k) - k, k)
        theta = np.repeat(closed[:-1], k) + np.repeat(gaps, k) * i / np.repeat(k, k)
        closed = np.concatenate([theta, [theta[0] + 2 * math.pi]])
    return closed


def _nearest_edge(p: np.ndarray, a: np.ndarray, e: np.ndarray, bearings: np.ndarray) -> np.ndarray:
    """For each ray from p at ``bearings``, the index of the first edge it crosses (-1: none)."""
    r = np.column_stack([np.cos(bearings), np.sin(bearings)])
    d = _edge_distances(p, a, e)
    order = np.argsort(d, kind="stable")
    return first_crossings(np.ascontiguousarray(r), np.ascontiguousarray(a - p), np.ascontiguousarray(e),
                            order, d[order])


def _on_edge_lines(p: np.ndarray, a: np.ndarray, e: np.ndarray, bearings: np.ndarray) -> np.ndarray:
    """Where the rays at ``bearings`` meet the lines a + u e (one line per ray): points (M, 2)."""
    r = np.column_stack([np.cos(bearings), np.sin(bearings)])
    denom = r[:, 0] * e[:, 1] - r[:, 1] * e[:, 0]
    ap = a - p
    t = (ap[:, 0] * e[:, 1] - ap[:, 1] * e[:, 0]) / denom
    return p + t[:, None] * r


def _by_shadows(free_space: Polygon, p: np.ndarray) -> Polygon:
    """``F \\ U_e shadow(e)``: the degenerate case of an observer on the boundary."""
    x0, y0, x1, y1 = free_space.bounds
    reach = 2.0 * math.hypot(x1 - x0, y1 - y0) + math.hypot(*(p - [x0, y0]))
    shadows = [s for s in (_shadow(p, a, b, reach) for a, b in boundary_edges(free_space)) if s is not None]
    return free_space.difference(shapely.union_all(shadows)) if shadows else free_space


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


def _by_sweep(edges: np.ndarray, p: np.ndarray) -> Polygon | None:
    """The angular sweep (module text); None where a sector's ray meets no edge (numerically degenerate)."""
    a, e = edges[:, 0], edges[:, 1] - edges[:, 0]
    bearings = _sector_bearings(p, a)
    mid = 0.5 * (bearings[:-1] + bearings[1:])
    k = _nearest_edge(p, a, e, mid)
    if np.any(k < 0):
        return None
    first = _on_edge_lines(p, a[k], e[k], bearings[:-1])
    last = _on_edge_lines(p, a[k], e[k], bearings[1:])
    ring = np.stack([first, last], axis=1).reshape(-1, 2)
    keep = np.concatenate([[True], np.hypot(*np.diff(ring, axis=0).T) > 1e-12])
    ring = ring[keep]
    if len(ring) < 3 or not np.all(np.isfinite(ring)):
        return None
    poly = Polygon(ring)
    return poly if poly.is_valid else None


def visibility_polygon(free_space: Polygon, observer) -> Polygon:
    """The part of ``free_space`` (a shapely Polygon with holes) seen from ``observer`` (x, y).

    The observer must lie in free space (its boundary included). Returns a
    shapely Polygon; where floating point leaves slivers, the piece that
    holds (or is nearest) the observer.
    """
    p = np.asarray(observer, dtype=float)
    if p.shape != (2,) or not np.all(np.isfinite(p)):
        raise VgnavError(f"observer must be a finite (x, y), got {observer!r}")
    edges = boundary_edges(free_space)
    edges = edges[np.hypot(*(edges[:, 1] - edges[:, 0]).T) > 0]
    a, e = edges[:, 0], edges[:, 1] - edges[:, 0]
    near_boundary = float(_edge_distances(p, a, e).min()) <= 1e-9
    if not near_boundary and not shapely.contains_xy(free_space, p[0], p[1]):
        raise VgnavError(f"observer ({p[0]:g}, {p[1]:g}) is outside free space")
    vis = None if near_boundary else _by_sweep(edges, p)
    if vis is None:
        vis = _by_shadows(free_space, p)
    if vis.geom_type == "Polygon":
        return vis
    parts = [g for g in getattr(vis, "geoms", []) if g.geom_type == "Polygon"]
    if not parts:
        return Polygon()
    here = Point(p)
    return min(parts, key=lambda g: (g.distance(here), -g.area))
