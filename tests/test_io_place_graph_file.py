"""The place graph file (io.place_graph_file): fix nodes survive saving and loading; mutated files load or
raise map errors, and what loads is what a planner may rely on."""

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mutations import loads_or_refuses, mutated
from place_models import fix_nodes

from vgnav.errors import MapError
from vgnav.io import load_place_graph
from vgnav.io.place_graph_file import save_place_graph
from vgnav.language import parse_expression


@pytest.mark.parametrize("suffix", [".json", ".graphml"])
def test_fix_nodes_survive_saving_and_loading(home_model, tmp_path, suffix):
    G = home_model.graph
    path = tmp_path / f"graph{suffix}"
    save_place_graph(G, path)
    H = load_place_graph(path)
    assert fix_nodes(G)
    assert fix_nodes(H) == fix_nodes(G)
    for f in fix_nodes(G):
        assert H.nodes[f]["polygon"].equals_exact(G.nodes[f]["polygon"], 1e-9)
        assert set(H.predecessors(f)) == set(G.predecessors(f))
        assert set(H.successors(f)) == set(G.successors(f))
        for _, v, o in H.out_edges(f, data=True):
            assert o["strategy"] == "odometry"
            assert np.allclose(o["from_position"], G.edges[f, v]["from_position"])
            assert np.allclose(o["end"], G.edges[f, v]["end"])


@pytest.fixture(scope="module")
def office_graph_data(tmp_path_factory):
    from vgnav.cli import main

    path = tmp_path_factory.mktemp("og") / "office.json"
    assert main(["places", "default", "-q", "--save", str(path)]) == 0
    return json.loads(path.read_text())


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                 HealthCheck.too_slow])
@given(st.data())
def test_mutated_place_graph_files_load_or_raise_map_errors(tmp_path_factory, office_graph_data, data):
    small = {**office_graph_data, "nodes": office_graph_data["nodes"][:6], "edges": office_graph_data["edges"][:12]}
    doc = mutated(small, data)
    path = tmp_path_factory.mktemp("g") / "g.json"
    path.write_text(json.dumps(doc))
    G = loads_or_refuses(load_place_graph, path, error=MapError)
    if G is not None:  # what loads is what a planner may rely on
        for _, _, d in G.edges(data=True):
            assert math.isfinite(d["cost"]) and d["cost"] >= 0
            if d.get("strategy"):
                parse_expression(d["text"])
