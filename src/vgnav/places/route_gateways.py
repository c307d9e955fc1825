"""Where a route hands over from one strategy to the next: its gateways (paper Figs. 8, 9 and 10).

A plan (:func:`~vgnav.places.planning.plan_route`) is a sequence of
strategies, each leaving a place and ending in a pose; the next one starts
from a place that holds that pose. The pose lies in every gateway of the
places that hold it; the *hand-over gateway* is one of those that contains
the next strategy's place: the one whose other place is a doorway's (the
paper's example, door to wall), else the largest. :func:`route_graph` joins
a few routes' places and hand-over gateways into the graph the paper's
Fig. 10 draws: nodes named by their places, edges labelled with the
strategy that takes the robot from one to the next.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx
import numpy as np
from shapely.geometry import Point

__all__ = ["Handover", "handover_gateway", "route_handovers", "route_graph", "strategy_ends"]


@dataclass(frozen=True)
class Handover:
    """After the strategy ``text`` (run from place ``place``) the robot is at ``pose`` (x, y in metres); the next
    strategy leaves ``next_place`` (None after the last) and ``gateway`` is the hand-over gateway (None when
    no gateway holds the pose with that place: the strategy ends in a single place, or in none)."""

    text: str
    place: str
    pose: tuple[float, float]
    next_place: str | None
    gateway: str | None


def handover_gateway(G: nx.DiGraph, xy, next_place: str | None = None) -> str | None:
    """The gateway of the place graph ``G`` that holds ``xy`` and has ``next_place`` among its places (any when
    None): one whose other place is a doorway's first, then the largest; None when there is none."""
    p = Point(float(xy[0]), float(xy[1]))
    found = []
    for n, d in G.nodes(data=True):
        if d["kind"] != "gateway" or (next_place is not None and next_place not in d["places"]):
            continue
        if d["polygon"].covers(p):
            others = [q for q in d["places"] if q != next_place]
            door = any(G.nodes[q].get("place_kind") == "door" for q in others if q in G.nodes)
            found.append((door, d["polygon"].area, n))
    return max(found)[2] if found else None


def route_handovers(G: nx.DiGraph, steps, poses=None) -> list[Handover]:
    """The :class:`Handover` after each of ``steps`` (:class:`~vgnav.places.planning.PlanStep`, as
    :func:`~vgnav.places.planning.plan_route` gives them); ``poses``, when given, are where each step really
    ended (an executed run's), used in place of the planned ``end`` (which serves where no gateway holds the
    real one)."""
    out = []
    for k, step in enumerate(steps):
        nxt = steps[k + 1].source if k + 1 < len(steps) else None
        planned = tuple(float(v) for v in step.end)
        pose = planned if poses is None or poses[k] is None else (float(poses[k][0]), float(poses[k][1]))
        gw = handover_gateway(G, pose, nxt)
        if gw is None and pose != planned:
            gw = handover_gateway(G, planned, nxt)
        out.append(Handover(step.text, step.source, pose, nxt, gw))
    return out


def strategy_ends(G: nx.DiGraph, place: str, text: str) -> list[str]:
    """The nodes the strategy edge ``text`` out of ``place`` leads to (the gateways, or the place, holding its end)."""
    return [v for _, v, d in G.out_edges(place, data=True) if d.get("text") == text]


def route_graph(G: nx.DiGraph, routes) -> nx.DiGraph:
    """The place graph of ``routes`` (each a list of :class:`Handover`), as the paper's Fig. 10 draws it: a node
    per start place and per hand-over gateway (after the last strategy: its gateway, else the node its edge
    leads to), an edge from each node to the next labelled with the strategy run between them (``text``,
    ``strategy``, ``place``: the place it runs from). Node attributes: ``kind`` (``place`` or ``gateway``),
    ``places`` (the place graph's places it stands for) and ``at``, the ``(route, step)`` index pairs where the
    routes pass it (for drawing)."""
    R = nx.DiGraph()

    def add(node, r, k):
        d = G.nodes[node]
        places = list(d["places"]) if d["kind"] == "gateway" else [node]
        if node not in R:
            R.add_node(node, kind=d["kind"], places=places, at=[])
        R.nodes[node]["at"].append((r, k))

    for r, route in enumerate(routes):
        if not route:
            continue
        here = route[0].place
        add(here, r, 0)
        for k, h in enumerate(route):
            there = h.gateway
            if there is None:
                ends = strategy_ends(G, h.place, h.text)
                there = ends[0] if ends else None
            if there is None or there not in G:
                break
            add(there, r, k + 1)
            edge = next((d for _, v, d in G.out_edges(h.place, data=True) if d.get("text") == h.text), {})
            R.add_edge(here, there, text=h.text, strategy=edge.get("strategy"), place=h.place,
                       end=list(np.asarray(h.pose, float)))
            here = there
    return R
