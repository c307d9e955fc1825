"""Planning on the place graph from hand-over poses (MODEL.md 6).

A strategy edge of the place graph leaves a place and ends in a known pose
(its ``end``). The robot's position during a plan is therefore always
known up to the strategies' accuracy: the start, then the end pose of the
last strategy run. Planning searches over these positions (Dijkstra):
from a position, the strategies offered are those of every place that
holds it (the places of the gateway the last strategy ended in), each
costed by its path length *from that position*:

    door servoing:  |p - setpoint| + |end - setpoint|   (to the axis, then through)
    wall following: |p - entry| + |entry - end|          (to its line at 50 deg, then along it)

and a wall-following strategy is offered only from a position at least
``MIN_RUN_M`` before its stop point along the wall (from further on it
would stop at once or have passed it) and at most ``WALL_LEAD_M`` before
the wall begins (from further back its line, seen end-on, is a sliver at
the horizon that the strategy cannot lock on to). The edges' own ``cost`` (the mean
over the place) is used only for edges without a setpoint (graphs saved
before it was kept).

Goals:

* a landmark (``door:D1``, ``wall:W3``, ``corner:C5``) is met by completing
  one of its strategies (:func:`~vgnav.places.graph.goal_edges`);
* a place id on arriving in it (the start already in it: no steps);
* a pose ``X,Y[,THETA_DEG]`` by the last stretch from a position in a place
  that holds the goal: its length ``d`` is the shortest path in the
  region the robot's centre may occupy (a :class:`VisibilityRoadmap`), and
  it costs ``d`` up to ``max_odometry_m`` and ``LAST_STRETCH_WEIGHT`` times
  each metre beyond: the last stretch runs on landmark fixes and odometry,
  not a strategy, so a plan whose strategies end near the goal is
  preferred to a long drive on fixes.

The servoing laws drive straight towards their first target and do not go
round obstacles: a strategy whose straight first leg leaves the roadmap's
region (cut by a table, a wall's corner) costs ``OBSTRUCTED_M`` more, so a
plan hands over where the way is clear when it can.
"""

from __future__ import annotations

import heapq
import itertools

import networkx as nx
import numpy as np
import shapely

from vgnav.places.graph import MIN_RUN_M, GraphParams, goal_edges, goal_nodes, parse_goal, places_at

__all__ = ["LAST_STRETCH_WEIGHT", "OBSTRUCTED_M", "plan_route", "place_region", "strategy_cost"]

LAST_STRETCH_WEIGHT = 2.0  # each metre of the last stretch beyond the odometry limit counts this much
WALL_APPROACH_RAD = np.radians(50.0)  # wall following heads for its line at most this steeply
WALL_LEAD_M = 2.0  # a wall is followed from at most this far before it begins (along the travel direction)
OBSTRUCTED_M = 10.0  # what a strategy costs more when obstacles cut across its straight first leg


def place_region(G: nx.DiGraph):
    """The union of the place graph's places: where the robot's centre may be (free space shrunk by its radius)."""
    return shapely.union_all([d["polygon"] for _, d in G.nodes(data=True) if d["kind"] == "place"])


def stop_before_m(edge: dict) -> float:
    """How far before the wall's end a wall edge stops (``GraphParams.stop_before_m`` unless the edge says)."""
    return float(edge.get("stop_before_m", GraphParams.stop_before_m))


def wall_entry(p, end, along, approach_rad: float = WALL_APPROACH_RAD) -> np.ndarray:
    """Where wall following from ``p`` meets its desired line (through the stop point ``end``, direction
    ``along``): heading for the line at ``approach_rad``, it arrives ``offset / tan(approach_rad)`` ahead of
    the foot of ``p`` on it (past the stop point when that is nearer: the strategy then overshoots it)."""
    p, end, along = np.asarray(p, float), np.asarray(end, float), np.asarray(along, float)
    foot = end - ((end - p) @ along) * along
    return foot + float(np.linalg.norm(foot - p)) / np.tan(approach_rad) * along


def strategy_cost(edge: dict, p, clear=None) -> float | None:
    """Path length (m) of a strategy edge run from position ``p``; None where it is not offered from there
    (a wall followed from less than ``MIN_RUN_M`` before its stop point).

    With ``clear(a, b) -> bool`` (whether the straight way from a to b is free of obstacles for the robot),
    a strategy whose first leg (to a door's setpoint, to a wall's stop point) the map's obstacles cut
    across (for a wall: the way to its line and along it, :func:`wall_entry`) costs ``OBSTRUCTED_M``
    more: the servoing laws drive straight and do not go round things.
    A failed strategy's ``penalty_m`` (set by the executor) is added too."""
    p = np.asarray(p, float)
    end = np.asarray(edge["end"], float)
    extra = float(edge.get("penalty_m", 0.0))
    if edge["strategy"] == "wall":
        if edge.get("along") is None:
            return float(np.linalg.norm(end - p)) + extra
        along = np.asarray(edge["along"], float)
        ahead = (end - p) @ along  # the stop point, this far ahead along the wall
        if ahead < MIN_RUN_M:
            return None
        if edge.get("length_m") is not None and ahead - (float(edge["length_m"]) - stop_before_m(edge)) > WALL_LEAD_M:
            return None  # the wall begins too far ahead: its line is a sliver on the horizon from here
        entry = wall_entry(p, end, along)
        rest = float((end - entry) @ along)  # along the line to the stop point (< 0: overshot)
        if clear is not None and not (clear(p, entry) and (rest <= 0 or clear(entry, end))):
            extra += OBSTRUCTED_M
        return float(np.linalg.norm(entry - p)) + abs(rest) + extra
    if edge.get("setpoint") is not None:
        sp = np.asarray(edge["setpoint"], float)
        if clear is not None and not clear(p, sp):
            extra += OBSTRUCTED_M
        return float(np.linalg.norm(p - sp) + np.linalg.norm(end - sp)) + extra
    return float(edge["cost"]) + extra


def _strategies(G: nx.DiGraph):
    """Each strategy once, keyed ``(place, text)``: its edge data, the first node it leads to, and the places
    its end pose lies in (the places of the gateways it leads to, or the place itself)."""
    out, by_place = {}, {}
    for u, v, e in G.edges(data=True):
        if not e.get("strategy"):
            continue
        key = (u, e["text"])
        if key not in out:
            out[key] = {"edge": e, "from": u, "to": v, "places": set()}
            by_place.setdefault(u, []).append(key)
        d = G.nodes[v]
        out[key]["places"] |= set(d["places"]) if d["kind"] == "gateway" else {v}
    return out, by_place


def _last_stretch_cost(d_m: float, max_odometry_m: float) -> float:
    return d_m if d_m <= max_odometry_m else max_odometry_m + LAST_STRETCH_WEIGHT * (d_m - max_odometry_m)


def plan_route(G: nx.DiGraph, start_xy, goal_text: str, roadmap=None, max_odometry_m: float = 2.0):
    """From a start position to a goal: ``(cost_m, steps)``, each step ``{strategy, landmark, from, to,
    text, cost_m}`` (``cost_m`` from the position the step starts at). For a pose goal the cost includes
    the last stretch's (see the module's text); ``roadmap`` (a :class:`~vgnav.geometry.roadmap.VisibilityRoadmap`
    of the region the robot may drive in) measures it, by default over the union of the places.

    An unreachable goal is a :class:`~vgnav.errors.VgnavError` naming what the start reaches and where the
    goal lies; a goal or start in no place an :class:`~vgnav.errors.ArgumentError`.
    """
    from vgnav.errors import ArgumentError, VgnavError

    start = np.asarray(start_xy, float)
    sources = set(places_at(G, start))
    if not sources:
        raise ArgumentError(f"no place holds the start ({start[0]:g}, {start[1]:g})", "--start")
    goal = parse_goal(goal_text)
    targets = set(goal_nodes(G, goal))
    strategies, by_place = _strategies(G)
    completes = set()
    if goal[0] == "node" and not (goal[1] in G.nodes and G.nodes[goal[1]]["kind"] == "place"):
        completes = {(u, e["text"]) for u, _, e in goal_edges(G, goal[1])}

    if roadmap is None:
        from vgnav.geometry.roadmap import VisibilityRoadmap

        roadmap = VisibilityRoadmap(place_region(G))

    def clear(a, b) -> bool:
        qa, qb = roadmap.snap(a)[0], roadmap.snap(b)[0]
        return bool(roadmap.in_sight(qa, qb)[0])

    last = {}  # pose goal: the last stretch's cost from each position that may end the plan
    if goal[0] == "pose":
        gxy = np.asarray(goal[1], float)
        ends = {"start": start} if sources & targets else {}
        ends.update({k: np.asarray(s["edge"]["end"], float) for k, s in strategies.items() if s["places"] & targets})
        if ends:
            keys = list(ends)
            lengths = roadmap.lengths_to(gxy, np.array([ends[k] for k in keys]))
            last = {k: _last_stretch_cost(float(d), max_odometry_m) for k, d in zip(keys, lengths) if np.isfinite(d)}
    elif not completes and sources & targets:
        return 0.0, []

    def position(key):
        return start if key == "start" else np.asarray(strategies[key]["edge"]["end"], float)

    def places_of(key):
        return sources if key == "start" else strategies[key]["places"]

    def is_goal(key):
        if key == "start":
            return False
        return key in completes if completes else bool(strategies[key]["places"] & targets)

    SINK = "<goal>"
    dist, came = {"start": 0.0}, {}
    tie = itertools.count()
    heap = [(0.0, next(tie), "start")]
    done, reached = set(), set(sources)
    while heap:
        d, _, key = heapq.heappop(heap)
        if key in done:
            continue
        done.add(key)
        if key == SINK:
            break
        if goal[0] == "node" and is_goal(key):  # a landmark or place goal: reached on completing this step
            came[SINK] = key
            dist[SINK] = d
            break
        if key in last:  # a pose goal: the last stretch from here
            c = d + last[key]
            if c < dist.get(SINK, np.inf):
                dist[SINK], came[SINK] = c, key
                heapq.heappush(heap, (c, next(tie), SINK))
        p = position(key)
        for place in places_of(key):
            reached.add(place)
            for nxt in by_place.get(place, ()):
                step = strategy_cost(strategies[nxt]["edge"], p, clear)
                if step is None or nxt in done:
                    continue
                c = d + step
                if c < dist.get(nxt, np.inf):
                    dist[nxt], came[nxt] = c, key
                    heapq.heappush(heap, (c, next(tie), nxt))
    if SINK not in came:
        reached |= set().union(*(strategies[k]["places"] for k in done if k in strategies))

        def name(nodes):
            shown = sorted(n for n in nodes if G.nodes[n]["kind"] == "place")
            return ", ".join(shown[:4]) + (f" and {len(shown) - 4} more" if len(shown) > 4 else "")
        raise VgnavError(f"goal {goal_text} is unreachable: the start reaches only {name(reached)}; "
                         f"the goal lies in {name(targets)}")
    chain, key = [], came[SINK]
    while key != "start":
        chain.append(key)
        key = came[key]
    chain.reverse()
    steps, p = [], start
    for key in chain:
        s = strategies[key]
        e = s["edge"]
        steps.append({"strategy": e["strategy"], "landmark": e["landmark"], "from": s["from"], "to": s["to"],
                      "text": e["text"], "cost_m": strategy_cost(e, p, clear)})
        p = position(key)
    return float(dist[SINK]), steps
