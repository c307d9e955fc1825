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

__all__ = ["GraphParams", "build_place_graph", "places_at", "shortest_plan"]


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


