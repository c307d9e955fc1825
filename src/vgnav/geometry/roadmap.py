"""Shortest paths inside a polygonal region: the visibility graph of its vertices (a roadmap).

The region is where the robot's centre may go (free space shrunk by the
robot's radius and a margin). The shortest path between two points of a
polygon runs straight where the segment fits, otherwise through the
polygon's vertices: Dijkstra on the graph of vertex pairs in sight of each
other (networkx) gives it. The graph is built once per region; queries
add their two ends. Points outside the region are first moved to its
nearest point (that move counts in the length).
"""

from __future__ import annotations

import networkx as nx
import numpy as np
import shapely
from shapely.geometry import Point

__all__ = ["VisibilityRoadmap"]


PAIR_ROWS = 512
"""Vertices whose pairs (with every later vertex) are tested for sight at once: the test's memory stays about
``PAIR_ROWS x n`` segments on a large region (a 64-office floor has 10 000 vertices: 50 million pairs)."""


def _pairs_from(i0: int, i1: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The pairs (i, j), ``i0 <= i < i1``, ``i < j < n``, row by row."""
    rows = np.arange(i0, i1)
    counts = n - 1 - rows  # row i pairs with i + 1 .. n - 1
    i = np.repeat(rows, counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)  # where each row's run starts
    return i, np.arange(len(i)) - first + i + 1


def _reflex_vertices(parts) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The reflex vertices of the polygons ``parts`` (interior angle above 180 deg: where the region's boundary turns
    away from it), each with the vertices before and after it on its ring: ``(vertices, before, after)``, (K, 2)
    each. A shortest path in a polygonal region bends only at these."""
    out = ([], [], [])
    for g in parts:
        g = shapely.geometry.polygon.orient(g, 1.0)  # the region on the left of every ring
        for ring in [g.exterior, *g.interiors]:
            c = np.asarray(ring.coords, float)[:-1]
            prev, nxt = np.roll(c, 1, axis=0), np.roll(c, -1, axis=0)
            turn = (c[:, 0] - prev[:, 0]) * (nxt[:, 1] - c[:, 1]) - (c[:, 1] - prev[:, 1]) * (nxt[:, 0] - c[:, 0])
            keep = turn < 0  # a right turn with the region on the left: reflex
            for lst, arr in zip(out, (c, prev, nxt)):
                lst.append(arr[keep])
    return tuple(np.vstack(lst) if lst else np.zeros((0, 2)) for lst in out)


def _tangent(v, w, before, after) -> np.ndarray:
    """Whether the line from each vertex ``v`` towards ``w`` (N, 2) touches the boundary at ``v``: the vertices
    ``before`` and ``after`` it on its ring lie on one side of the line (or on it). A shortest path through ``v``
    arrives and leaves along such lines (it wraps round the corner), so only the segments tangent at both ends
    are the roadmap's edges (the reduced visibility graph)."""
    d = w - v
    s1 = d[:, 0] * (before[:, 1] - v[:, 1]) - d[:, 1] * (before[:, 0] - v[:, 0])
    s2 = d[:, 0] * (after[:, 1] - v[:, 1]) - d[:, 1] * (after[:, 0] - v[:, 0])
    return s1 * s2 >= 0


class VisibilityRoadmap:
    """Shortest paths in ``region`` (a shapely Polygon or MultiPolygon), its outline simplified by
    ``tolerance_m`` (legs may cut that much into the region's margin)."""

    def __init__(self, region, tolerance_m: float = 0.02):
        self.region = region
        poly = region.simplify(tolerance_m) if not region.is_empty else region
        self._poly = poly
        if not poly.is_empty:
            shapely.prepare(poly)  # snap's point-in-region test, asked for every way the planner weighs
        self._inside = poly.buffer(1e-6) if not poly.is_empty else None
        if self._inside is not None:
            shapely.prepare(self._inside)
        parts = getattr(poly, "geoms", [poly]) if not poly.is_empty else []
        self.vertices, before, after = _reflex_vertices(parts)
        self.graph = nx.Graph()
        n = len(self.vertices)
        self.graph.add_nodes_from(range(n))
        for i0 in range(0, n, PAIR_ROWS):  # the vertex pairs tested a block of rows at a time (memory: n x rows)
            i, j = _pairs_from(i0, min(n, i0 + PAIR_ROWS), n)
            v, w = self.vertices[i], self.vertices[j]
            tangent = _tangent(v, w, before[i], after[i]) & _tangent(w, v, before[j], after[j])
            i, j = i[tangent], j[tangent]
            ok = self.in_sight(self.vertices[i], self.vertices[j])
            d = np.linalg.norm(self.vertices[i[ok]] - self.vertices[j[ok]], axis=1)
            self.graph.add_weighted_edges_from(zip(i[ok].tolist(), j[ok].tolist(), d.tolist()))

    def in_sight(self, a, b) -> np.ndarray:
        """Whether each segment a[k]-b[k] ((N, 2) arrays, or single points) lies in the region (vectorized)."""
        a, b = np.atleast_2d(np.asarray(a, float)), np.atleast_2d(np.asarray(b, float))
        a, b = np.broadcast_arrays(a, b)
        if self._inside is None or len(a) == 0:
            return np.zeros(len(a), bool)
        segs = shapely.linestrings(np.stack([a, b], axis=1))
        return np.asarray(shapely.covers(self._inside, segs), bool)

    def snap(self, p) -> tuple[np.ndarray, float]:
        """``p`` moved to the region's nearest point when outside it, and how far it moved (m)."""
        p = np.asarray(p, float)
        if self._inside is None or self._poly.covers(Point(*p)):
            return p, 0.0
        q = np.asarray(shapely.shortest_line(self._poly, Point(*p)).coords[0])
        return q, float(np.linalg.norm(q - p))

    def _joined(self, **ends) -> nx.Graph:
        """The roadmap with each named point (inside the region) joined to the vertices in its sight."""
        H = self.graph.copy()
        for name, q in ends.items():
            if len(self.vertices):
                for k in np.flatnonzero(self.in_sight(q, self.vertices)):
                    H.add_edge(name, int(k), weight=float(np.linalg.norm(self.vertices[k] - q)))
        return H

    def lengths_to(self, goal, points) -> np.ndarray:
        """Shortest path length (m) from each of ``points`` (N, 2) to ``goal`` in the region; inf where none."""
        return self.paths_to(goal, points, waypoints=False)[0]

    def paths_to(self, goal, points, waypoints: bool = True, max_m: float = np.inf):
        """``(lengths, paths)``: the shortest path length (m) from each of ``points`` (N, 2) to ``goal`` in the
        region (inf where none, or where longer than ``max_m``) and, with ``waypoints``, its waypoints as
        :meth:`path` gives them (``goal`` last; ``[goal]`` where none), from one Dijkstra out of the goal."""
        pts = np.atleast_2d(np.asarray(points, float))
        goal = np.asarray(goal, float)
        g, g_moved = self.snap(goal)
        out = np.full(len(pts), np.inf)
        paths = [[goal] for _ in pts] if waypoints else None
        if self._inside is None:
            return out, paths
        H = self._joined(goal=g)
        cutoff = None if not np.isfinite(max_m) else float(max_m)
        dist, route = nx.single_source_dijkstra(H, "goal", cutoff=cutoff, weight="weight") if "goal" in H else ({}, {})
        dist.pop("goal", None)
        idx = np.array(sorted(dist), int)
        via = np.array([dist[k] for k in idx])
        for m, p in enumerate(pts):
            q, moved = self.snap(p)
            if self.in_sight(q, g)[0]:
                out[m] = float(np.linalg.norm(q - g)) + moved + g_moved
                continue
            if len(idx):
                ok = np.linalg.norm(self.vertices[idx] - q, axis=1) + via <= max_m
                if ok.any():
                    ok[ok] = self.in_sight(q, self.vertices[idx[ok]])
                if ok.any():
                    total = np.linalg.norm(self.vertices[idx[ok]] - q, axis=1) + via[ok]
                    best = int(np.argmin(total))
                    out[m] = float(total[best]) + moved + g_moved
                    if waypoints:  # the goal's route to the vertex, walked back
                        paths[m] = [self.vertices[k] for k in reversed(route[int(idx[ok][best])][1:])] + [goal]
        return out, paths

    def path(self, a, b) -> list[np.ndarray]:
        """Waypoints from ``a`` to ``b`` (``b`` last): straight when the segment fits, else through the
        region's vertices. Just ``[b]`` when the region has no path between them."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        qa, _ = self.snap(a)
        qb, _ = self.snap(b)
        if self._inside is None or self.in_sight(qa, qb)[0]:
            return [b]
        H = self._joined(a=qa, b=qb)
        try:
            nodes = nx.dijkstra_path(H, "a", "b", weight="weight")
        except (nx.NetworkXNoPath, nx.NodeNotFound):
            return [b]
        return [self.vertices[k] for k in nodes[1:-1]] + [b]
