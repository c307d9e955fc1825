"""Floors of many copies of one plan, tiled into one connected floor (for measuring how work grows with a map).

``tiled_floor(plan, n)`` lays ``n`` copies of ``plan`` on a grid of ``ceil(sqrt(n))`` columns, each copy offset
by the plan's bounding box (its outer wall's outside, ``wall_m`` beyond the free space, doubled between two
copies), and joins neighbouring copies by a doorway ``door_m`` wide through their shared wall: across each
vertical wall where both copies' free space meets it over the longest common stretch, and likewise across each
horizontal one. Every copy's own doorways keep their posts, renamed ``C<k>.<name>``; the joining ones are
``J<k>E`` (to the copy east of copy ``k``) and ``J<k>N`` (north).
"""

from __future__ import annotations

import math

import shapely
from shapely.affinity import translate
from shapely.geometry import LineString, Polygon, box

from vgnav.errors import VgnavError
from vgnav.floorplan.model import Doorway, FloorPlan

__all__ = ["tiled_floor"]


def _shared_opening(a: Polygon, b: Polygon, at: float, axis: int, door_m: float, wall_m: float):
    """Where copies ``a`` (west or south) and ``b`` face each other across the wall at ``at`` (x for ``axis`` 0,
    y for 1): the middle of the longest stretch along the wall where both have free space within ``wall_m``
    of it, as (lo, hi) of a ``door_m`` opening; None when none is ``door_m`` long."""
    grow = 1.5 * wall_m
    if axis == 0:
        band = box(at - grow, -1e9, at + grow, 1e9)
    else:
        band = box(-1e9, at - grow, 1e9, at + grow)
    near_a, near_b = a.intersection(band), b.intersection(band)

    def shadow(g):
        lo, hi = (1, 3) if axis == 0 else (0, 2)
        parts = [p for p in getattr(g, "geoms", [g]) if not p.is_empty]
        return shapely.union_all([LineString([(0, q.bounds[lo]), (0, q.bounds[hi])]) for q in parts]) if parts \
            else LineString()

    common = shadow(near_a).intersection(shadow(near_b))
    pieces = [g for g in getattr(common, "geoms", [common]) if g.geom_type == "LineString" and g.length >= door_m]
    if not pieces:
        return None
    best = max(pieces, key=lambda g: g.length)
    ys = [c[1] for c in best.coords]
    mid = 0.5 * (min(ys) + max(ys))
    return mid - door_m / 2, mid + door_m / 2


def tiled_floor(plan: FloorPlan, n: int, door_m: float = 0.9, wall_m: float | None = None) -> FloorPlan:
    """``n`` copies of ``plan`` joined into one floor (module docstring). ``wall_m``: the outer wall's thickness
    (default: the gap between the free space and the origin, as the default office has it)."""
    if n < 1:
        raise VgnavError(f"a tiled floor needs at least one copy, got {n}")
    fs = plan.free_space
    x0, y0, x1, y1 = fs.bounds
    wall = min(x0, y0) if wall_m is None else wall_m
    if not wall > 0:
        raise VgnavError("the plan's outer wall has no thickness to tile by (give wall_m)")
    width, height = (x1 - x0) + 2 * wall, (y1 - y0) + 2 * wall
    cols = math.ceil(math.sqrt(n))
    copies, doorways, cuts = [], [], []
    for k in range(n):
        i, j = k % cols, k // cols
        dx, dy = i * width, j * height
        copies.append(translate(fs, dx, dy))
        doorways += [Doorway(f"C{k}.{d.name}", (d.post_a[0] + dx, d.post_a[1] + dy),
                             (d.post_b[0] + dx, d.post_b[1] + dy)) for d in plan.doorways]
    for k in range(n):
        i, j = k % cols, k // cols
        for name, other, axis in (("E", k + 1 if i + 1 < cols else None, 0), ("N", k + cols, 1)):
            if other is None or other >= n:
                continue
            at = (i + 1) * width + x0 - wall if axis == 0 else (j + 1) * height + y0 - wall
            span = _shared_opening(copies[k], copies[other], at, axis, door_m, wall)
            if span is None:
                continue
            lo, hi = span
            if axis == 0:
                cuts.append(box(at - wall - 1e-9, lo, at + wall + 1e-9, hi))
                doorways.append(Doorway(f"J{k}{name}", (at - wall, lo), (at - wall, hi)))
            else:
                cuts.append(box(lo, at - wall - 1e-9, hi, at + wall + 1e-9))
                doorways.append(Doorway(f"J{k}{name}", (hi, at - wall), (lo, at - wall)))
    free = shapely.union_all(copies + cuts)
    if free.geom_type != "Polygon":
        raise VgnavError(f"{n} copies of {plan.name} did not join into one floor")
    free = shapely.set_precision(free, 1e-6)
    return FloorPlan(free, tuple(doorways), name=f"{plan.name} x {n}")
