"""Odometry moves: the place graph's exception (MODEL.md 6, beyond the paper).

Where a strategy leaves the robot its pose is known (a landmark fix: the
strategy ended on its landmark). From there a short straight move on
odometry reaches a point of another place, where the next landmark's
strategy starts: what the last stretch to a pose goal does, as a graph
edge. So a gap that no servoing place bridges (a part of a room no
strategy reaches, a passage wider than a door, an opening between two
cuts) still connects the graph.

A move goes from a hand-over position ``a`` to the point ``y`` of the
other place nearest ``a``, ``inset_m`` inside that place (so the robot is
well within it on arrival), when ``|a - y| <= max_m`` and the straight way
lies in free space shrunk by the robot's radius. A move the safety monitor
stops (an obstacle the map does not have) leaves a mark the planner keeps
clear of (:func:`~vgnav.places.planning.plan_route`'s ``blocked``). Its task text is
``GoTo(x, y)`` and its cost its length; the planner weighs each metre of
it ``ODOMETRY_WEIGHT`` times (:mod:`~vgnav.places.planning`), so that
strategies are preferred wherever they go.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LineString, Point

__all__ = ["ODOMETRY_WEIGHT", "odometry_text", "odometry_targets", "clear_way", "add_odometry_moves"]

ODOMETRY_WEIGHT = 2.0  # each metre of an odometry move counts this much in a plan's cost


def odometry_text(xy) -> str:
    """The task text of a move to ``xy``: ``GoTo(X, Y)``, centimetres."""
    return f"GoTo({float(xy[0]):.2f}, {float(xy[1]):.2f})"


def odometry_targets(places, position, max_m: float, clear, inset_m: float = 0.15,
                     exclude=()) -> list[tuple[str, np.ndarray, float]]:
    """The moves from ``position``: ``(place id, target, length_m)`` for each place (``(id, polygon)`` pairs,
    those in ``exclude`` and those holding ``position`` left out) whose inset point nearest ``position`` lies
    within ``max_m`` with ``clear(position, target)`` (the straight way free for the robot)."""
    p = np.asarray(position, float)
    here = Point(p)
    out = []
    for pid, polygon in places:
        if pid in exclude or polygon.distance(here) > max_m or polygon.covers(here):
            continue
        inner = polygon.buffer(-inset_m)
        if inner.is_empty:
            inner = polygon
        target = np.asarray(shapely.ops.nearest_points(inner, here)[0].coords[0], float)
        length = float(np.linalg.norm(target - p))
        if length > max_m or not polygon.covers(Point(target)):
            continue
        if length > 0 and not clear(p, target):
            continue
        out.append((pid, target, length))
    return out


def clear_way(drive_region):
    """``clear(a, b)``: the straight way from a to b lies in ``drive_region``."""
    shapely.prepare(drive_region)

    def clear(a, b) -> bool:
        return bool(drive_region.covers(LineString([a, b])))
    return clear


def add_odometry_moves(G, shrunk_free_space, max_m: float, inset_m: float = 0.15) -> int:
    """Add to the place graph ``G`` the odometry moves from every strategy edge's end pose (the module's
    text): an edge from each place holding that end to the target's place, ``strategy="odometry"``,
    ``text`` ``GoTo(X, Y)``, ``cost`` its length, ``end`` the target, ``from_position`` the end it leaves
    from and ``max_m``. Returns how many were added."""
    clear = clear_way(shrunk_free_space)
    places = [(n, d["polygon"]) for n, d in G.nodes(data=True) if d["kind"] == "place"]
    ends = {}
    for u, v, e in G.edges(data=True):
        if e.get("strategy") in ("door", "wall"):
            ends.setdefault(tuple(np.round(e["end"], 6)), set()).add(v)
    added = 0
    for end, targets in ends.items():
        holders = set()
        for v in targets:
            d = G.nodes[v]
            holders |= set(d["places"]) if d["kind"] == "gateway" else {v}
        for pid, target, length in odometry_targets(places, end, max_m, clear, inset_m, exclude=holders):
            text = odometry_text(target)
            for u in sorted(holders):
                if G.has_edge(u, pid):
                    old = G.edges[u, pid]
                    if old.get("strategy") != "odometry" or old["cost"] <= length:
                        continue  # a strategy already leads there, or a shorter move
                    added -= 1
                G.add_edge(u, pid, strategy="odometry", landmark=None, text=text, cost=length,
                           end=[float(target[0]), float(target[1])], from_position=[float(end[0]), float(end[1])],
                           max_m=max_m, corner="")
                added += 1
    return added
