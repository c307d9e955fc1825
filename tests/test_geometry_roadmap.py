"""The visibility roadmap (geometry.roadmap): the reduced visibility graph gives the full graph's shortest
paths; its vertex pairs come in blocks of rows, each pair once."""

from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import shapely

from vgnav.floorplan.loaders import load_floor_plan
from vgnav.geometry.roadmap import VisibilityRoadmap, _pairs_from

MAPS = ["default", str(Path(__file__).parent / "data" / "maps" / "0a1b29dba355df2ab02630133187bfab.json")]


@pytest.mark.parametrize("path", MAPS)
def test_the_reduced_roadmap_gives_the_shortest_paths_of_the_full_visibility_graph(path):
    """Reflex vertices and the segments tangent at both ends only (the reduced visibility graph) against every
    vertex pair in sight: the same path lengths between random points (and the same unreachable ones)."""
    region = load_floor_plan(path).free_space.buffer(-0.35)
    rm = VisibilityRoadmap(region)
    parts = getattr(rm._poly, "geoms", [rm._poly])
    verts = np.array([c for g in parts for r in [g.exterior, *g.interiors] for c in list(r.coords)[:-1]], float)
    assert len(rm.vertices) < len(verts)
    full = nx.Graph()
    i, j = np.triu_indices(len(verts), 1)
    ok = rm.in_sight(verts[i], verts[j])
    full.add_weighted_edges_from((a, b, float(np.linalg.norm(verts[a] - verts[b]))) for a, b in zip(i[ok], j[ok]))
    rng = np.random.default_rng(3)
    x0, y0, x1, y1 = region.bounds
    pts = [p for p in rng.uniform([x0, y0], [x1, y1], (400, 2)) if region.contains(shapely.Point(p))][:24]
    via_vertex = 0
    for g in pts[:4]:
        lengths = rm.lengths_to(g, np.array(pts))
        for p, got in zip(pts, lengths):
            if rm.in_sight(p, g)[0]:
                assert got == pytest.approx(np.linalg.norm(p - g), abs=1e-9)
                continue
            H = full.copy()
            for name, q in (("p", p), ("g", g)):
                H.add_weighted_edges_from((name, int(k), float(np.linalg.norm(verts[k] - q)))
                                          for k in np.flatnonzero(rm.in_sight(q, verts)))
            try:
                expected = nx.dijkstra_path_length(H, "p", "g")
            except (nx.NetworkXNoPath, nx.NodeNotFound):
                expected = np.inf
            assert got == pytest.approx(expected, abs=1e-9)
            via_vertex += np.isfinite(expected)
    assert via_vertex > 5


def test_the_roadmaps_vertex_pairs_come_in_blocks_of_rows_each_pair_once():
    for n, step in ((1, 1), (2, 1), (7, 3), (40, 512), (40, 6)):
        got = [p for i0 in range(0, n, step) for p in zip(*(a.tolist() for a in _pairs_from(i0, min(n, i0 + step), n)))]
        assert got == [(i, j) for i in range(n) for j in range(i + 1, n)]
