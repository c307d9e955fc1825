"""Occlusion against the map's obstacle lines, compiled (numba): sight lines and sight triangles.

The obstacles are line pieces ``(x0, y0, x1, y1)`` (M, 4), the free space's boundary and any panels across
openings (:class:`~vgnav.sim.world.World`). A sight line from the eye to a target is blocked when it meets a piece
(touching counts, as for shapely's ``intersects``); a sight triangle (the eye and a stretch of wall) is clear when
no piece meets the closed triangle: none crosses its sides and none lies inside it (a pillar between the eye
and the wall). Each test first rejects the pieces whose bounding box misses the query's, so a frame's tests
cost about one comparison per piece on a large plan.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["segments_blocked", "triangle_blocked"]


@njit(cache=True)
def _orient(ax, ay, bx, by, cx, cy):
    """Twice the signed area of the triangle a, b, c (> 0: c left of a->b)."""
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True)
def _on_segment(ax, ay, bx, by, cx, cy):
    """Whether c, collinear with a-b, lies within its bounding box."""
    return min(ax, bx) <= cx <= max(ax, bx) and min(ay, by) <= cy <= max(ay, by)


@njit(cache=True)
def _meet(px, py, qx, qy, ax, ay, bx, by):
    """Whether the closed segments p-q and a-b have a point in common."""
    o1 = _orient(px, py, qx, qy, ax, ay)
    o2 = _orient(px, py, qx, qy, bx, by)
    o3 = _orient(ax, ay, bx, by, px, py)
    o4 = _orient(ax, ay, bx, by, qx, qy)
    if ((o1 > 0 and o2 < 0) or (o1 < 0 and o2 > 0)) and ((o3 > 0 and o4 < 0) or (o3 < 0 and o4 > 0)):
        return True
    if o1 == 0 and _on_segment(px, py, qx, qy, ax, ay):
        return True
    if o2 == 0 and _on_segment(px, py, qx, qy, bx, by):
        return True
    if o3 == 0 and _on_segment(ax, ay, bx, by, px, py):
        return True
    if o4 == 0 and _on_segment(ax, ay, bx, by, qx, qy):
        return True
    return False


@njit(cache=True)
def segments_blocked(ex, ey, targets, edges, nudge_m):
    """Mask (N,): whether the sight line from (ex, ey) to each target (N, 2) meets an obstacle piece, the target
    first pulled ``nudge_m`` towards the eye (at most half-way), so that touching its own wall is not occlusion."""
    n = targets.shape[0]
    out = np.zeros(n, np.bool_)
    for i in range(n):
        dx, dy = ex - targets[i, 0], ey - targets[i, 1]
        dist = np.hypot(dx, dy)
        f = min(nudge_m, 0.5 * dist) / max(dist, 1e-300)
        tx, ty = targets[i, 0] + dx * f, targets[i, 1] + dy * f
        x_lo, x_hi, y_lo, y_hi = min(ex, tx), max(ex, tx), min(ey, ty), max(ey, ty)
        for k in range(edges.shape[0]):
            ax, ay, bx, by = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
            if max(ax, bx) < x_lo or min(ax, bx) > x_hi or max(ay, by) < y_lo or min(ay, by) > y_hi:
                continue
            if _meet(ex, ey, tx, ty, ax, ay, bx, by):
                out[i] = True
                break
    return out


@njit(cache=True)
def _in_triangle(px, py, ax, ay, bx, by, cx, cy):
    """Whether p lies in the closed triangle a, b, c (either orientation)."""
    d1 = _orient(ax, ay, bx, by, px, py)
    d2 = _orient(bx, by, cx, cy, px, py)
    d3 = _orient(cx, cy, ax, ay, px, py)
    neg = d1 < 0 or d2 < 0 or d3 < 0
    pos = d1 > 0 or d2 > 0 or d3 > 0
    return not (neg and pos)


@njit(cache=True)
def triangle_blocked(ax, ay, bx, by, cx, cy, edges):
    """Whether an obstacle piece meets the closed triangle a, b, c: crosses or touches a side, or lies inside."""
    x_lo, x_hi = min(ax, bx, cx), max(ax, bx, cx)
    y_lo, y_hi = min(ay, by, cy), max(ay, by, cy)
    for k in range(edges.shape[0]):
        px, py, qx, qy = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
        if max(px, qx) < x_lo or min(px, qx) > x_hi or max(py, qy) < y_lo or min(py, qy) > y_hi:
            continue
        if _in_triangle(px, py, ax, ay, bx, by, cx, cy) or _in_triangle(qx, qy, ax, ay, bx, by, cx, cy):
            return True
        if (_meet(px, py, qx, qy, ax, ay, bx, by) or _meet(px, py, qx, qy, bx, by, cx, cy)
                or _meet(px, py, qx, qy, cx, cy, ax, ay)):
            return True
    return False


@njit(cache=True)
def distance_and_inside(x, y, edges, boundary):
    """The distance (m) from (x, y) to the nearest obstacle piece (``edges``), and whether the point lies in the
    region bounded by the pieces ``boundary`` (even-odd rule over its rings: the free space)."""
    best = np.inf
    for k in range(edges.shape[0]):
        ax, ay, bx, by = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
        dx, dy = bx - ax, by - ay
        t = ((x - ax) * dx + (y - ay) * dy) / max(dx * dx + dy * dy, 1e-300)
        t = min(max(t, 0.0), 1.0)
        ex, ey = ax + t * dx - x, ay + t * dy - y
        best = min(best, ex * ex + ey * ey)
    inside = False
    for k in range(boundary.shape[0]):
        ax, ay, bx, by = boundary[k, 0], boundary[k, 1], boundary[k, 2], boundary[k, 3]
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            inside = not inside
    return np.sqrt(best), inside
