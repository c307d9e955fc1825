"""Planning on the place graph from hand-over poses (MODEL.md 6).

A strategy edge of the place graph leaves a place and ends in a known pose
(its ``end``). The robot's position during a plan is therefore always
known up to the strategies' accuracy: the start, then the end pose of the
last strategy run. Planning searches over these positions: they are the
nodes of a hand-over graph (the start, the end pose of each strategy, and
the goal), and networkx's Dijkstra runs on it with a weight function. From
a position, the strategies offered are those of every place that holds it
(the places of the gateway the last strategy ended in), each costed by its
path length *from that position*:

    door servoing:  |p - setpoint| + |end - setpoint|   (to the axis, then through)
    wall following: |p - entry| + |entry - end|          (to its line at ``approach_rad``, then along it)

where a strategy is offered from is its place's business: a wall's place
is where following it that way locks on and has room to run
(:mod:`~vgnav.places.wall_place`), a door's where servoing on it starts.
The wall edges carry ``approach_rad`` as the graph was built for the
robot (:class:`~vgnav.robot.StrategyConfig`); an edge without it (a
hand-made edge) takes the ``strategies`` given (the robot's). The edges' own ``cost`` (the mean over the place) is used only
for edges without a setpoint or travel direction. An edge that carries a
measured ``p_success`` (the fraction of its runs from sampled hand-over
poses that succeeded, :mod:`vgnav.sim.evaluation.handover`) costs its length
over ``p_success``, the expected cost of trying until it works; with
``p_success`` 0 it is not offered.

Goals:

* a landmark (``door:D1``, ``wall:W3``, ``corner:C5``) is met by completing
  one of its strategies (:func:`~vgnav.places.graph.goal_edges`);
* a place id on arriving in it (the start already in it: no steps);
* a pose ``X,Y[,THETA_DEG]`` by the last stretch from where a strategy
  leaves the robot in a place that holds the goal or within
  ``max_odometry_m`` of it (a fix, whatever place it is in): its length ``d`` is the shortest path in the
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

from dataclasses import dataclass

import networkx as nx
import numpy as np
import shapely

from vgnav.errors import ArgumentError, VgnavError
from vgnav.places.graph import Goal, goal_edges, goal_nodes, parse_goal, places_at
from vgnav.places.odometry import ODOMETRY_WEIGHT, odometry_targets, odometry_text

__all__ = ["LAST_STRETCH_WEIGHT", "UNFIXED_M", "OBSTRUCTED_M", "BLOCKED_CLEARANCE_M", "GOAL", "PlanStep", "handover_graph",
           "plan_route", "place_region", "strategy_cost", "wall_entry", "wall_value"]

LAST_STRETCH_WEIGHT = 10.0  # each metre of the last stretch beyond the odometry limit counts this much (it needs fixes)
UNFIXED_M = 100.0  # what a last stretch costs more where the map's fixes do not keep it within the odometry budget
OBSTRUCTED_M = 10.0  # what a strategy costs more when obstacles cut across its straight first leg
BLOCKED_CLEARANCE_M = 0.6  # a straight way this near a point where the robot was stopped is not clear
MARK_APPROACH_M = 0.1  # ... when it comes this much nearer the point than it starts
GOAL = "<goal>"  # the hand-over graph's goal node


def place_region(G: nx.DiGraph):
    """The union of the place graph's places: where the robot's centre may be (free space shrunk by its radius)."""
    return shapely.union_all([d["polygon"] for _, d in G.nodes(data=True) if d["kind"] == "place"])


@dataclass(frozen=True)
class PlanStep:
    """One step of a plan (:func:`plan_route`): the strategy edge of the place graph that leaves place ``source``
    for ``to``, its kind ``strategy`` (``door``, ``wall`` or ``odometry``) on ``landmark`` (None for a move on
    odometry), its task ``text``; ``cost_m`` from the position the step starts at, ``length_m`` the path it drives,
    ``end`` where it leaves the robot (m)."""

    strategy: str
    landmark: str | None
    source: str
    to: str
    text: str
    cost_m: float
    length_m: float
    end: tuple[float, float]

    @property
    def tilt_strategy(self) -> str:
        """Whose camera tilt the step runs with (:meth:`~vgnav.robot.RobotConfig.tilt_rad`): wall following's for a
        wall, door servoing's otherwise (a move on odometry looks at the landmarks that fix it as door servoing
        does)."""
        return "wall_following" if self.strategy == "wall" else "door_servoing"

    def to_dict(self) -> dict:
        """As ``vgnav plan --json`` writes it: ``{strategy, landmark, from, to, text, cost_m, length_m, end}``."""
        return {"strategy": self.strategy, "landmark": self.landmark, "from": self.source, "to": self.to,
                "text": self.text, "cost_m": self.cost_m, "length_m": self.length_m, "end": list(self.end)}


def wall_value(edge: dict, name: str, strategies=None) -> float:
    """A wall edge's ``name`` (``stop_before_m``, ``approach_rad``: the :class:`~vgnav.robot.StrategyConfig`
    field it was built with), else ``strategies``' (the robot's): an edge that lacks it with no ``strategies``
    given is an :class:`~vgnav.errors.ArgumentError` naming ``strategies``."""
    value = edge.get(name)
    if value is not None:
        return float(value)
    if strategies is None:
        raise ArgumentError(f"the wall edge {edge.get('text', '')!r} carries no {name}: give the robot's strategies",
                            "strategies")
    return float(getattr(strategies, name))


def wall_entry(p, end, along, approach_rad: float) -> np.ndarray:
    """Where wall following from ``p`` meets its desired line (through the stop point ``end``, direction
    ``along``): heading for the line at ``approach_rad``, it arrives ``offset / tan(approach_rad)`` ahead of
    the foot of ``p`` on it (past the stop point when that is nearer: the strategy then overshoots it)."""
    p, end, along = np.asarray(p, float), np.asarray(end, float), np.asarray(along, float)
    foot = end - ((end - p) @ along) * along
    return foot + float(np.linalg.norm(foot - p)) / np.tan(approach_rad) * along


def strategy_cost(edge: dict, p, clear=None, strategies=None) -> float | None:
    """Expected cost (m) of a strategy edge run from position ``p`` (one of its place's positions): its path
    length; an odometry move's ``ODOMETRY_WEIGHT`` times its length, None where it is longer than its
    ``max_m`` or not clear.

    With ``clear(a, b) -> bool`` (whether the straight way from a to b is free of obstacles for the robot),
    a strategy whose first leg (to a door's setpoint, to a wall's stop point) the map's obstacles cut
    across (for a wall: the way to its line and along it, :func:`wall_entry`) costs ``OBSTRUCTED_M``
    more: the servoing laws drive straight and do not go round things.

    An edge that carries ``p_success`` (measured: the fraction of runs from sampled hand-over poses of its
    place that succeeded, ``benchmarks/handover_success.py``) costs all of the above divided by
    ``p_success``: each try costs about the same and succeeds with probability p, so the expected number of
    tries is 1 / p; an edge with ``p_success`` 0 is not offered (None). A failed strategy's ``penalty_m``
    (set by the executor) is added to the result, once."""
    p = np.asarray(p, float)
    end = np.asarray(edge["end"], float)
    penalty = float(edge.get("penalty_m", 0.0))
    p_success = edge.get("p_success")
    if p_success is not None and not float(p_success) > 0.0:
        return None
    tries = 1.0 if p_success is None else 1.0 / min(1.0, float(p_success))
    extra = 0.0
    if edge["strategy"] == "odometry":  # a straight move on odometry, at most max_m, only where the way is clear
        length = float(np.linalg.norm(end - p))
        if length > float(edge.get("max_m", np.inf)) + 1e-9 or (clear is not None and not clear(p, end)):
            return None
        return tries * ODOMETRY_WEIGHT * length + penalty
    if edge["strategy"] == "wall":
        if edge.get("along") is None:
            return tries * float(np.linalg.norm(end - p)) + penalty
        along = np.asarray(edge["along"], float)
        entry = wall_entry(p, end, along, wall_value(edge, "approach_rad", strategies))
        rest = float((end - entry) @ along)  # along the line to the stop point (< 0: overshot)
        if clear is not None and not (clear(p, entry) and (rest <= 0 or clear(entry, end))):
            extra += OBSTRUCTED_M
        return tries * (float(np.linalg.norm(entry - p)) + abs(rest) + extra) + penalty
    if edge.get("setpoint") is not None:
        sp = np.asarray(edge["setpoint"], float)
        if clear is not None and not clear(p, sp):
            extra += OBSTRUCTED_M
        return tries * (float(np.linalg.norm(p - sp) + np.linalg.norm(end - sp)) + extra) + penalty
    return tries * float(edge["cost"]) + penalty


def _on_odometry(H: nx.DiGraph, key) -> bool:
    """Whether hand-over node ``key`` leaves the robot after a move on odometry (no landmark fix since the
    last strategy's end): then neither another move nor the last stretch may follow, so that no stretch on
    odometry alone runs longer than the limit (a strategy's end, and the start, are fixes)."""
    e = H.nodes[key].get("edge")
    return e is not None and e.get("strategy") == "odometry"


def _last_stretch_cost(d_m: float, max_odometry_m: float) -> float:
    return d_m if d_m <= max_odometry_m else max_odometry_m + LAST_STRETCH_WEIGHT * (d_m - max_odometry_m)


def plan_route(G: nx.DiGraph, start_xy, goal: str | Goal, roadmap=None, max_odometry_m: float = 2.0,
               strategies=None, blocked=(), fix_sight=None, max_along_m: float = 8.0) -> tuple[float, list[PlanStep]]:
    """From a start position to a goal (its text or its :class:`~vgnav.places.graph.Goal`): ``(cost_m, steps)``,
    each step a :class:`PlanStep`. For a pose goal the cost includes
    the last stretch's (see the module's text); ``roadmap`` (a :class:`~vgnav.geometry.roadmap.VisibilityRoadmap`
    of the region the robot may drive in) measures it and tells whether a straight way is clear, by default
    over the graph's ``drive_region`` (free space shrunk by the robot's radius, set when it was built from a
    map) or else the union of the places.
    ``strategies`` (a :class:`~vgnav.robot.StrategyConfig`) fills what a wall edge does not carry itself.
    ``blocked``: points where the safety monitor stopped the robot (an obstacle the map lacks): no way that
    passes within ``BLOCKED_CLEARANCE_M`` of them, nearer than it starts by ``MARK_APPROACH_M``, counts as
    clear (an odometry move or a last stretch there is not offered, a strategy's first leg there costs
    ``OBSTRUCTED_M`` more).
    ``fix_sight`` (a :class:`~vgnav.places.fix_sight.FixSight`): where the map offers landmark fixes. With it,
    a last stretch longer than ``max_odometry_m`` is offered where the fixes along its way keep it within the
    odometry budget (:meth:`~vgnav.places.fix_sight.FixSight.spent`, ``max_along_m`` along a line in view);
    one that runs out of fixes costs ``UNFIXED_M`` more. Besides the ends in the goal's places or within
    ``max_odometry_m`` of the goal, the last stretch may leave from any strategy's end (or the start) whose
    way to the goal is at most ``max_odometry_m + max_along_m`` long, where the fixes carry it (so a goal in
    no place and farther than the odometry limit from every place is reachable where fixes lead to it).

    The search is networkx's A* to a pose goal (the heuristic: the straight distance from a position to the goal,
    which no strategy, odometry move or last stretch undercuts) and Dijkstra to a landmark or a place, on the
    hand-over graph (:func:`handover_graph`), weighted by
    :func:`strategy_cost` from each position.

    An unreachable goal is a :class:`~vgnav.errors.VgnavError` naming what the start reaches and where the
    goal lies; a goal or start in no place an :class:`~vgnav.errors.ArgumentError` naming ``goal`` or ``start``.
    """
    start = np.asarray(start_xy, float)
    sources = set(places_at(G, start))
    goal = parse_goal(goal)
    targets, reach_m = _goal_targets(G, goal, max_odometry_m + (max_along_m if fix_sight is not None else 0.0))
    completes = set()
    if goal.kind == "node" and not (goal.node in G.nodes and G.nodes[goal.node]["kind"] == "place"):
        completes = {(u, e["text"]) for u, _, e in goal_edges(G, goal.node)}
    elif goal.kind == "node" and sources & targets:
        return 0.0, []
    if roadmap is None:
        from vgnav.geometry.roadmap import VisibilityRoadmap

        roadmap = VisibilityRoadmap(G.graph.get("drive_region") or place_region(G))
    marks = np.array([tuple(map(float, q)) for q in blocked]).reshape(-1, 2) if len(blocked) else None
    clear = _clear_way(roadmap, marks)
    moves = _start_moves(G, start, sources, max_odometry_m, clear, goal.kind == "pose" and fix_sight is not None)
    H = handover_graph(G, start, sources, moves, max_odometry_m)
    if goal.kind == "pose":
        _add_last_stretches(H, roadmap, np.asarray(goal.xy, float), targets, reach_m, max_odometry_m, marks,
                            fix_sight, max_along_m)
    else:
        _add_arrivals(H, targets, completes)
    H.add_node(GOAL)
    weight = _handover_weight(H, clear, strategies)
    cost, path = _search(G, H, goal, sources, targets, weight)
    return float(cost), _plan_steps(H, path, weight, strategies)


def _goal_targets(G: nx.DiGraph, goal: Goal, reach_m: float) -> tuple[set, float]:
    """``(targets, reach_m)``: the place graph's nodes the goal lies in (a pose goal's places, a landmark's or a
    place's goal nodes) and, for a pose goal, how far (m) from it a last stretch may leave from. A pose goal in no
    place and farther than ``reach_m`` from every place and fix is an :class:`~vgnav.errors.ArgumentError` naming
    ``goal``."""
    if goal.kind != "pose":
        return set(goal_nodes(G, goal)), reach_m
    # the plan ends with the last stretch: from where a strategy leaves the robot in the goal's places, or
    # from any such end within the odometry limit of the goal (a goal in no place has only those)
    targets = set(places_at(G, goal.xy))
    here = shapely.Point(goal.xy)
    if not targets and not any(d["kind"] in ("place", "fix") and d["polygon"].distance(here) <= reach_m
                               for _, d in G.nodes(data=True)):
        raise ArgumentError(f"no place holds the goal ({goal.xy[0]:g}, {goal.xy[1]:g}) or lies within "
                            f"{reach_m:g} m of it", "goal")
    return targets, reach_m


def _past_mark(marks: np.ndarray, way) -> bool:
    """The way (a polyline) passes a mark (``marks`` (M, 2), m) nearer than ``BLOCKED_CLEARANCE_M``, and nearer than
    its start by ``MARK_APPROACH_M`` (a way that leaves from beside a mark, after the back-off, is not held
    against it)."""
    line = shapely.LineString(way)
    near = shapely.distance(line, shapely.points(marks))
    start = np.linalg.norm(marks - np.asarray(way[0], float), axis=1)
    return bool(np.any(near < np.minimum(BLOCKED_CLEARANCE_M, start - MARK_APPROACH_M)))


def _clear_way(roadmap, marks):
    """``clear(a, b) -> bool``: whether the straight way a-b is in the drive region (``roadmap``'s) and keeps
    ``BLOCKED_CLEARANCE_M`` from every mark (``marks`` (M, 2) m, or None for none, :func:`_past_mark`)."""
    def clear(a, b) -> bool:
        """The straight way a-b is in the drive region and keeps ``BLOCKED_CLEARANCE_M`` from every mark."""
        qa, qb = roadmap.snap(a)[0], roadmap.snap(b)[0]
        if marks is not None and _past_mark(marks, [a, b]):
            return False
        return bool(roadmap.in_sight(qa, qb)[0])
    return clear


def _start_moves(G: nx.DiGraph, start, sources, max_odometry_m: float, clear, straight_to_goal: bool) -> list:
    """From the start (its pose is given: a fix), the moves on odometry into the places it is not in
    (:func:`~vgnav.places.odometry.odometry_targets`, at most ``max_odometry_m``, where ``clear``). A start in no
    place (``sources`` empty) with no such move is an :class:`~vgnav.errors.ArgumentError` naming ``start``, unless
    a last stretch may leave from it (``straight_to_goal``)."""
    places = [(n, d["polygon"]) for n, d in G.nodes(data=True) if d["kind"] == "place"]
    moves = odometry_targets(places, start, max_odometry_m, clear, exclude=sources)
    if not sources and not moves and not straight_to_goal:  # (else: straight to the goal?)
        raise ArgumentError(f"no place holds the start ({start[0]:g}, {start[1]:g}) or lies within "
                            f"{max_odometry_m:g} m of it in the clear", "start")
    return moves


def _add_last_stretches(H: nx.DiGraph, roadmap, gxy: np.ndarray, targets: set, reach_m: float, max_odometry_m: float,
                        marks, fix_sight, max_along_m: float) -> None:
    """The hand-over graph's edges to ``GOAL`` for a pose goal at ``gxy`` (m): the last stretch from each position
    that may end the plan, costed :func:`_last_stretch_cost` of its roadmap path. From where a strategy ends in
    the goal's places (``targets``) or within ``max_odometry_m`` of it; with ``fix_sight``, also from any end whose
    way to the goal is within ``reach_m``, where the map's fixes carry it there (one longer than the odometry
    limit that runs out of fixes costs ``UNFIXED_M`` more, or is not offered from such a far end). A last stretch
    leaves from a fix (a strategy's end or the start, not after a move) and not past a mark (``marks``)."""
    near = [k for k, d in H.nodes(data=True) if not _on_odometry(H, k)
            and (d["places"] & targets or np.linalg.norm(d["position"] - gxy) <= max_odometry_m)]
    far = []
    if fix_sight is not None:
        taken = set(near)
        far = [k for k, d in H.nodes(data=True) if k not in taken and not _on_odometry(H, k)
               and np.linalg.norm(d["position"] - gxy) <= reach_m]
    for group, bound in ((near, np.inf), (far, reach_m)):
        if not group:
            continue
        lengths, ways = roadmap.paths_to(gxy, np.array([H.nodes[k]["position"] for k in group]), max_m=bound)
        for k, d, way in zip(group, lengths, ways):
            if not np.isfinite(d):
                continue
            cost = _last_stretch_cost(float(d), max_odometry_m)
            way = [H.nodes[k]["position"], *way]
            if marks is not None and _past_mark(marks, way):
                continue  # past where the robot was stopped (the map lacks what is in the way)
            if fix_sight is not None and d > max_odometry_m:
                if fix_sight.spent(way, max_odometry_m, max_along_m) > 1.0:
                    if bound < np.inf:
                        continue
                    cost += UNFIXED_M
            H.add_edge(k, GOAL, cost=cost)


def _add_arrivals(H: nx.DiGraph, targets: set, completes: set) -> None:
    """The hand-over graph's edges to ``GOAL`` (cost 0) for a landmark goal, from completing one of its strategies
    (``completes``, hand-over keys), or for a place goal, from each strategy that ends in one of ``targets``."""
    ends = {k: d for k, d in H.nodes(data=True) if k != "start"}
    for k, d in ends.items():
        if (k in completes) if completes else bool(d["places"] & targets):
            H.add_edge(k, GOAL, cost=0.0)


def _handover_weight(H: nx.DiGraph, clear, strategies):
    """The hand-over graph's weight function ``weight(u, v, e)``: a strategy's cost (m) from ``u``'s position
    (:func:`strategy_cost`; None: not offered, as two moves on odometry in a row are), an edge to ``GOAL`` its
    ``cost``."""
    def weight(u, v, e):
        """The hand-over graph's weight function: a strategy's cost from ``u``'s position (None: not offered)."""
        if v == GOAL:
            return e["cost"]
        if _on_odometry(H, u) and _on_odometry(H, v):
            return None  # two moves on odometry in a row: together they may run past the limit without a fix
        return strategy_cost(H.nodes[v]["edge"], H.nodes[u]["position"], clear, strategies)
    return weight


def _search(G: nx.DiGraph, H: nx.DiGraph, goal: Goal, sources: set, targets: set, weight) -> tuple[float, list]:
    """``(cost_m, path)`` from ``"start"`` to ``GOAL`` on the hand-over graph ``H``: A* to a pose goal (the
    heuristic: the straight distance from a position to the goal, which no strategy, odometry move or last
    stretch undercuts), Dijkstra to a landmark or a place. No path is a :class:`~vgnav.errors.VgnavError`
    naming the places the start reaches and those the goal lies in (``targets``)."""
    try:
        if goal.kind == "pose":  # A*: a strategy costs at least the way it displaces the robot, the last stretch too
            gxy = np.asarray(goal.xy, float)

            def to_goal(n, _=None) -> float:
                return 0.0 if n == GOAL else float(np.hypot(*(H.nodes[n]["position"] - gxy)))
            path = nx.astar_path(H, "start", GOAL, heuristic=to_goal, weight=weight)
            cost = sum(weight(u, v, H[u][v]) for u, v in zip(path[:-1], path[1:]))
        else:
            cost, path = nx.single_source_dijkstra(H, "start", GOAL, weight=weight)
    except nx.NetworkXNoPath:
        done = nx.single_source_dijkstra_path_length(H, "start", weight=weight)
        reached = set(sources).union(*(H.nodes[k]["places"] for k in done if k != GOAL))

        def name(nodes):
            shown = sorted(n for n in nodes if G.nodes[n]["kind"] == "place")
            return ", ".join(shown[:4]) + (f" and {len(shown) - 4} more" if len(shown) > 4 else "")
        raise VgnavError(f"goal {goal.text} is unreachable: the start reaches only {name(reached)}; "
                         f"the goal lies in {name(targets) or 'no place'}") from None
    return cost, path


def _plan_steps(H: nx.DiGraph, path: list, weight, strategies) -> list[PlanStep]:
    """The plan's steps along the hand-over ``path`` (``"start"`` to ``GOAL``): each strategy's :class:`PlanStep`,
    its cost from where the step starts (``weight``) and the length it drives (m: an odometry move's straight
    way, a strategy's path without its penalty or its ``p_success``)."""
    steps = []
    for u, v in zip(path[:-2], path[1:-1]):
        d = H.nodes[v]
        e = d["edge"]
        here = H.nodes[u]["position"]
        length = (float(np.linalg.norm(np.asarray(e["end"], float) - here)) if e["strategy"] == "odometry"
                  else strategy_cost({**e, "penalty_m": 0.0, "p_success": None}, here, None, strategies))
        steps.append(PlanStep(e["strategy"], e["landmark"], d["from"], d["to"], e["text"], weight(u, v, None), length,
                              tuple(float(x) for x in e["end"])))
    return steps


def handover_graph(G: nx.DiGraph, start_xy, sources, start_moves=(), max_odometry_m: float = 2.0) -> nx.DiGraph:
    """The positions a plan on the place graph ``G`` can be at, and the strategies between them.

    Nodes: ``"start"`` (at ``start_xy``, in the places ``sources``) and each strategy once, keyed ``(place, text)``: the
    position where it leaves the robot (its ``end``). Node attributes: ``position``, ``places`` (those that
    hold it: the places of the gateways its edge leads to, or the place itself); a strategy's also
    ``edge`` (its edge data), ``from`` (its place) and ``to`` (the first node its edge leads to). An edge
    ``a -> b`` wherever strategy ``b`` leaves one of ``a``'s places; what it costs from ``a``'s position is
    the weight function's business (:func:`strategy_cost`), so that it is computed only as the search reaches it.
    ``start_moves`` (``(place, target, length_m)``, :func:`~vgnav.places.odometry.odometry_targets`): odometry
    moves from the start into places it is not in, nodes ``("<start>", text)`` reached from the start only.
    """
    H = nx.DiGraph()
    H.add_node("start", position=np.asarray(start_xy, float), places=set(sources))
    for place, target, _ in start_moves:
        text = odometry_text(target)
        edge = {"strategy": "odometry", "landmark": None, "text": text, "end": [float(target[0]), float(target[1])],
                "max_m": max_odometry_m, "cost": 0.0}
        key = ("<start>", text)
        H.add_node(key, edge=edge, position=np.asarray(target, float), places=set(places_at(G, target)) | {place},
                   **{"from": "<start>", "to": place})
        H.add_edge("start", key)
    by_place = {}
    for u, v, e in G.edges(data=True):
        if not e.get("strategy"):
            continue
        key = (u, e["text"])
        if key not in H:
            H.add_node(key, edge=e, position=np.asarray(e["end"], float), places=set(), **{"from": u, "to": v})
            by_place.setdefault(u, []).append(key)
        d = G.nodes[v]
        H.nodes[key]["places"] |= set(d["places"]) if d["kind"] == "gateway" else {v}
    for a, d in list(H.nodes(data=True)):
        for place in sorted(d["places"]):
            for b in by_place.get(place, ()):
                H.add_edge(a, b)
    return H
