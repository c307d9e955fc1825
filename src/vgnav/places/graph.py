"""The place graph (MODEL.md 6) and planning on it by Dijkstra.

Nodes are places (``kind="place"``) and gateways (``kind="gateway"``,
the overlaps of places). A strategy edge leaves a place and ends where the
strategy leaves the robot: door servoing through a door from one side
ends 0.5 m past the far face on the door's axis; wall following ends at
the stop point at the desired distance, ``stop_before_m`` short of the
wall's end it runs to. The edge goes to every gateway that holds that end
pose, or, outside gateways, to the place that does; a gateway hands over
to each of its places at no cost. Edge attributes: ``strategy``
(``door`` / ``wall``), ``landmark``, ``text`` (the task language,
MODEL.md 7), ``cost`` (expected path length, m) and ``end`` (the end pose).
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx
import numpy as np
from shapely.geometry import Point

__all__ = ["GraphParams", "build_place_graph", "places_at", "shortest_plan", "parse_goal", "goal_nodes", "plan_route"]


@dataclass(frozen=True)
class GraphParams:
    pass_m: float = 0.5          # door servoing ends this far past the far face
    wall_distance_m: float = 1.5  # wall following's desired distance
    stop_before_m: float = 1.0


def places_at(G: nx.DiGraph, xy) -> list[str]:
    """The place nodes whose region holds the point ``xy``."""
    p = Point(*xy)
    return [n for n, d in G.nodes(data=True) if d["kind"] == "place" and d["polygon"].covers(p)]


def _targets(G: nx.DiGraph, xy, source: str) -> list[str]:
    p = Point(*xy)
    gws = [n for n, d in G.nodes(data=True) if d["kind"] == "gateway" and d["polygon"].covers(p)]
    if gws:
        return gws
    return [n for n in places_at(G, xy) if n != source]


def build_place_graph(places, gateways, doorways, walls, params: GraphParams | None = None) -> nx.DiGraph:
    """``places``/``gateways`` from :mod:`vgnav.places.cover`; ``doorways`` ExtractedDoorway items (or
    Doorways); ``walls`` :class:`~vgnav.floorplan.landmarks.Wall` items (free space on their left)."""
    params = params or GraphParams()
    G = nx.DiGraph()
    for p in places:
        G.add_node(p.id, kind="place", place_kind=p.kind, landmark=p.landmark, polygon=p.polygon)
    for g in gateways:
        G.add_node(g.id, kind="gateway", places=list(g.places), polygon=g.polygon)
        for pid in g.places:
            G.add_edge(g.id, pid, strategy=None, landmark=None, text="", cost=0.0)
    doors = {f"door:{getattr(d, 'doorway', d).name}": d for d in doorways}
    wall_by_id = {w.id: w for w in walls}
    for p in places:
        centre = np.asarray(p.polygon.representative_point().coords[0])
        if p.kind == "door":
            item = doors[p.landmark]
            door = getattr(item, "doorway", item)
            side = 1.0 if p.id.split(":")[2].startswith("front") else -1.0
            faces = getattr(item, "faces", ()) or ((door.post_a, door.post_b),)
            # the far face is the one farthest along the way through (-side * normal)
            through = -side * door.normal
            far = max(faces, key=lambda f: (0.5 * (np.asarray(f[0]) + np.asarray(f[1])) - door.midpoint) @ through)
            far_mid = 0.5 * (np.asarray(far[0]) + np.asarray(far[1]))
            end = far_mid + params.pass_m * through
            cost = float(np.linalg.norm(end - centre))
            text = f"RelPosition({p.landmark}, {p.id.split(':')[2]}) : Pass({p.landmark})"
            ends = [(end, text, cost, "door")]
        elif p.kind == "wall":
            w = wall_by_id[p.landmark]
            a, b = np.asarray(w.start, float), np.asarray(w.end, float)
            d = (b - a) / np.linalg.norm(b - a)
            n = np.array([-d[1], d[0]])  # into free space
            ends = []
            for tip, direction, side in ((b, d, "right"), (a, -d, "left")):
                end = tip - params.stop_before_m * direction + params.wall_distance_m * n
                text = f"FollowWall({p.landmark}, {side}) : Stop({'end' if side == 'right' else 'start'})"
                ends.append((end, text, float(np.linalg.norm(end - centre)), "wall"))
        else:
            continue
        for end, text, cost, strategy in ends:
            for target in _targets(G, end, p.id):
                G.add_edge(p.id, target, strategy=strategy, landmark=p.landmark, text=text, cost=cost,
                           end=[float(end[0]), float(end[1])])
    return G


def shortest_plan(G: nx.DiGraph, sources, targets) -> tuple[float, list[str]]:
    """Dijkstra from any of ``sources`` to any of ``targets`` on ``cost``: ``(cost, node path)``.

    Raises ``networkx.NetworkXNoPath`` when no target is reachable.
    """
    targets = set(targets)
    if not targets:
        raise nx.NetworkXNoPath("no goal node")
    dist, paths = nx.multi_source_dijkstra(G, set(sources), weight="cost")
    reached = [t for t in targets if t in dist]
    if not reached:
        raise nx.NetworkXNoPath("goal not reachable")
    best = min(reached, key=lambda t: (dist[t], t))
    return float(dist[best]), paths[best]




def parse_goal(text: str):
    """A goal as written on the command line: a landmark id (``door:D1``, ``wall:W3``), a place id
    (``door:D1:front``), or a pose ``X,Y`` / ``X,Y,THETA_DEG``. Returns ``("node", id)`` or ``("pose", (x, y))``."""
    from vgnav.errors import ArgumentError

    parts = text.split(",")
    if len(parts) in (2, 3):
        try:
            values = [float(v) for v in parts]
        except ValueError:
            values = None
        if values is not None:
            if not all(np.isfinite(values)):
                raise ArgumentError(f"goal pose must be finite, got {text!r}", "--goal")
            return "pose", (values[0], values[1])
    if ":" in text and not any(c.isspace() for c in text):
        return "node", text
    raise ArgumentError(f"expected a landmark id (door:D1), a place id (door:D1:front) or X,Y[,THETA_DEG], got {text!r}",
                        "--goal")


def goal_nodes(G: nx.DiGraph, goal) -> list[str]:
    """The place nodes that satisfy a parsed goal (a landmark's places, the place itself, or the places at a pose)."""
    from vgnav.errors import ArgumentError

    kind, value = goal
    if kind == "pose":
        nodes = places_at(G, value)
        if not nodes:
            raise ArgumentError(f"no place holds the goal ({value[0]:g}, {value[1]:g})", "--goal")
        return nodes
    if value in G.nodes and G.nodes[value]["kind"] == "place":
        return [value]
    nodes = [n for n, d in G.nodes(data=True) if d["kind"] == "place" and d["landmark"] == value]
    if not nodes:
        raise ArgumentError(f"no landmark or place {value!r} in the place graph", "--goal")
    return nodes


def plan_route(G: nx.DiGraph, start_xy, goal_text: str):
    """From a start position to a goal: ``(cost_m, steps)``, each step the strategy edge's data with
    ``from``/``to``. An unreachable goal is a :class:`~vgnav.errors.VgnavError` naming the disconnected parts."""
    from vgnav.errors import ArgumentError, VgnavError

    sources = places_at(G, start_xy)
    if not sources:
        raise ArgumentError(f"no place holds the start ({start_xy[0]:g}, {start_xy[1]:g})", "--start")
    targets = goal_nodes(G, parse_goal(goal_text))
    if set(sources) & set(targets):
        return 0.0, []
    try:
        cost, path = shortest_plan(G, sources, targets)
    except nx.NetworkXNoPath:
        reach = set().union(*(nx.descendants(G, s) | {s} for s in sources))
        def name(nodes):
            shown = sorted(n for n in nodes if G.nodes[n]["kind"] == "place")
            return ", ".join(shown[:4]) + (f" and {len(shown) - 4} more" if len(shown) > 4 else "")
        raise VgnavError(f"goal {goal_text} is unreachable: the start reaches only {name(reach)}; "
                         f"the goal lies in {name(targets)}") from None
    steps = []
    for u, v in zip(path, path[1:]):
        d = G.edges[u, v]
        if d["strategy"]:
            steps.append({"strategy": d["strategy"], "landmark": d["landmark"], "from": u, "to": v,
                          "text": d["text"], "cost_m": d["cost"]})
    return cost, steps
