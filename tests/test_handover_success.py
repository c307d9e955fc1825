"""Hand-over success (issue 11, item 3): the planner's expected cost of an edge with a measured p_success, and
the benchmark's sampling and runs (:mod:`vgnav.navigation.handover`) on the smallest home of tests/data/maps.

The full measurement, every door and wall edge of three shared homes from 20 poses each, is
``benchmarks/handover_success.py``.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import networkx as nx
import numpy as np
import pytest

from vgnav.io import default_robot_config
import shapely
from shapely.geometry import box

from vgnav.sim.evaluation import (annotate_graph, edge_run_sets, handover_setup, measured_p_success, pose_features, run_edge, sample_poses, summarize_runs)
from vgnav.places.planning import plan_route, strategy_cost

ROOT = Path(__file__).resolve().parents[1]
SMALLEST = ROOT / "tests" / "data" / "maps" / "616b8b905c793034ca57032351589df0.json"  # 40 vertices


# --- the planner reads p_success ---------------------------------------------------------------------------

def test_an_edge_that_succeeds_with_probability_p_costs_its_length_over_p():
    door = {"strategy": "door", "end": [0.0, -0.5], "setpoint": [0.0, 1.0], "cost": 0.0}
    length = 1.0 + 1.5  # from (0, 2) to the setpoint, then through to the end
    assert strategy_cost(door, (0.0, 2.0)) == pytest.approx(length)
    assert strategy_cost({**door, "p_success": 1.0}, (0.0, 2.0)) == pytest.approx(length)
    assert strategy_cost({**door, "p_success": 0.5}, (0.0, 2.0)) == pytest.approx(2.0 * length)
    assert strategy_cost({**door, "p_success": 0.8}, (0.0, 2.0)) == pytest.approx(length / 0.8)
    # an obstructed first leg is part of what each try costs; a failure's penalty is added once
    assert strategy_cost({**door, "p_success": 0.5}, (0.0, 2.0), clear=lambda a, b: False) == pytest.approx(
        2.0 * (length + 10.0))
    assert strategy_cost({**door, "p_success": 0.5, "penalty_m": 10.0}, (0.0, 2.0)) == pytest.approx(
        2.0 * length + 10.0)
    wall = {"strategy": "wall", "end": [10.0, 1.5], "along": [1.0, 0.0], "cost": 0.0}
    strategies = default_robot_config().strategies  # (what the hand-made wall edge does not carry)
    assert strategy_cost({**wall, "p_success": 0.25}, (2.0, 1.5), strategies=strategies) == pytest.approx(4.0 * 8.0)
    # an edge that never worked is not offered
    assert strategy_cost({**door, "p_success": 0.0}, (0.0, 2.0)) is None
    assert strategy_cost({**wall, "p_success": 0.0}, (2.0, 1.5), strategies=strategies) is None


def _two_ways():
    """Places A (-2..2 x 0..2) and B (2..4 x 0..2); two door strategies from A that end in B (through two
    gateway nodes: a DiGraph keeps one edge per pair): from (-1, 1), T1 drives 3.5 m and T2 4.06 m."""
    G = nx.DiGraph()
    G.add_node("door:A:front", kind="place", place_kind="door", landmark="door:A", polygon=box(-2, 0, 2, 2))
    G.add_node("door:B:front", kind="place", place_kind="door", landmark="door:B", polygon=box(2, 0, 4, 2))
    for gw in ("gw:1", "gw:2"):
        G.add_node(gw, kind="gateway", places=["door:B:front"], polygon=box(2, 0, 4, 2))
        G.add_edge(gw, "door:B:front", strategy=None, landmark=None, text="", cost=0.0)
    G.add_edge("door:A:front", "gw:1", strategy="door", landmark="door:X1", text="T1", cost=0.0,
               setpoint=[1.5, 1.0], end=[2.5, 1.0], corner="")
    G.add_edge("door:A:front", "gw:2", strategy="door", landmark="door:X2", text="T2", cost=0.0,
               setpoint=[1.0, 1.5], end=[3.0, 1.5], corner="")
    return G


def test_plans_prefer_an_edge_that_works_to_a_shorter_one_that_does_not():
    G = _two_ways()
    start = (-1.0, 1.0)  # (3 m from B: no odometry move into it)
    t1 = 2.5 + 1.0
    t2 = float(np.hypot(2.0, 0.5) + 2.0)
    cost, steps = plan_route(G, start, "door:B:front")
    assert [s.text for s in steps] == ["T1"] and cost == pytest.approx(t1)
    G.edges["door:A:front", "gw:1"]["p_success"] = 0.5  # T1 now expects 7 m
    cost, steps = plan_route(G, start, "door:B:front")
    assert [s.text for s in steps] == ["T2"] and cost == pytest.approx(t2)
    G.edges["door:A:front", "gw:2"]["p_success"] = 0.5  # T2 now expects 8.1 m
    cost, steps = plan_route(G, start, "door:B:front")
    assert [s.text for s in steps] == ["T1"] and cost == pytest.approx(t1 / 0.5)
    assert steps[0].length_m == pytest.approx(t1)  # the path it drives, not what it is expected to cost
    G.edges["door:A:front", "gw:1"]["p_success"] = 0.0
    _, steps = plan_route(G, start, "door:B:front")
    assert [s.text for s in steps] == ["T2"]


# --- the benchmark's sampling and runs -----------------------------------------------------------------------

@pytest.fixture(scope="module")
def smallest():
    setup = handover_setup(SMALLEST)
    return setup, edge_run_sets(setup.model.graph)


def test_run_sets_are_the_door_and_wall_strategies_of_each_place(smallest):
    setup, sets = smallest
    G = setup.model.graph
    keys = {(u, d["text"]) for u, _, d in G.edges(data=True) if d.get("strategy") in ("door", "wall")}
    assert [(e.place, e.text) for e in sets] == sorted(keys)
    assert [e.index for e in sets] == list(range(len(sets)))
    assert {e.strategy for e in sets} == {"door", "wall"}
    for e in sets:
        assert e.step.source == e.place and G.nodes[e.place]["kind"] == "place"
        ends = [d["end"] for u, _, d in G.out_edges(e.place, data=True) if d.get("text") == e.text]
        assert list(e.step.end) in ends
        assert e.targets and all(t in G.nodes and G.nodes[t]["kind"] == "place" for t in e.targets)


def test_a_wall_pose_is_described_against_its_travel_direction(smallest):
    setup, sets = smallest
    e = next(e for e in sets if e.strategy == "wall")
    d = setup.model.graph.edges[e.place, e.step.to]
    along = np.asarray(d["along"], float)
    end = np.asarray(e.step.end, float)
    pose = [*(end - 2.0 * along + 0.1 * np.array([-along[1], along[0]])), math.atan2(-along[1], -along[0])]
    f = pose_features(setup, e, pose)
    assert f["ahead_m"] == pytest.approx(2.0)
    assert abs(f["along_deg"]) == pytest.approx(180.0)  # facing against the travel direction
    assert f["offset_m"] == pytest.approx(f["landmark_m"] - d["distance_m"])


def test_poses_are_uniform_in_the_place_and_seeded_by_map_and_edge(smallest):
    setup, sets = smallest
    e = max(sets, key=lambda e: setup.model.graph.nodes[e.place]["polygon"].area)
    poly = setup.model.graph.nodes[e.place]["polygon"]
    poses = sample_poses(poly, setup.name, e.index, 400)
    assert shapely.contains_xy(poly, poses[:, 0], poses[:, 1]).all()
    assert np.all((poses[:, 2] >= -math.pi) & (poses[:, 2] < math.pi))
    assert np.array_equal(sample_poses(poly, setup.name, e.index, 20), poses[:20])  # a prefix of more
    assert not np.allclose(sample_poses(poly, setup.name, e.index + 1, 20), poses[:20])
    assert not np.allclose(sample_poses(poly, "another", e.index, 20), poses[:20])
    # uniform: the share of poses in the place's left half (by area) is about its share of the area
    x0, y0, x1, y1 = poly.bounds
    left = poly.intersection(box(x0, y0, 0.5 * (x0 + x1), y1))
    share = np.mean(shapely.contains_xy(left, poses[:, 0], poses[:, 1]))
    assert share == pytest.approx(left.area / poly.area, abs=0.08)
    assert abs(np.mean(np.cos(poses[:, 2]))) < 0.12 and abs(np.mean(np.sin(poses[:, 2]))) < 0.12


def test_an_edge_run_from_hand_over_poses_is_measured(smallest):
    """Two poses (the second with 1 px noise) of one door edge: both succeed, ending at the edge's end in the
    place it hands over to; p_success goes on each of the run set's edges."""
    setup, sets = smallest
    e = next(e for e in sets if e.place == "door:D2:back")
    poses = sample_poses(setup.model.graph.nodes[e.place]["polygon"], setup.name, e.index, 2)
    records = [run_edge(setup, e, pose, k) for k, pose in enumerate(poses)]
    assert [r["noise"] for r in records] == [0.0, 1.0]
    for r, pose in zip(records, poses):
        assert r["success"] and r["status"] == "succeeded" and r["reason"] is None and r["contacts"] == 0
        assert r["pose"][:2] == pytest.approx(tuple(pose[:2]))
        assert r["end_error_m"] < 0.1 and r["in_target"]
        assert r["sim_s"] > 5.0  # it drove: a search, the approach and the pass
        mid = setup.world.landmark("door:D2").doorway.midpoint
        assert r["landmark_m"] == pytest.approx(np.linalg.norm(pose[:2] - mid))
        assert r["clearance_m"] >= 0.05
        assert 0.0 < r["post_m"] <= r["landmark_m"] + 0.5 * setup.world.landmark("door:D2").doorway.width_m + 1e-9
    assert run_edge(setup, e, poses[0], 0)["sim_s"] == records[0]["sim_s"]  # a pure function of (map, edge, pose)
    assert measured_p_success(records) == {(e.place, e.text): (1.0, 2)}
    with pytest.raises(ValueError):
        measured_p_success([records[0], {**records[1], "map": "another"}])
    G = setup.model.graph.copy()
    n = annotate_graph(G, records)
    marked = [d for u, _, d in G.edges(data=True) if "p_success" in d]
    assert n == len(marked) >= 1 and all(d["p_success"] == 1.0 and d["p_success_runs"] == 2 for d in marked)
    assert all(u == e.place and d["text"] == e.text for u, _, d in G.edges(data=True) if "p_success" in d)


def test_places_keep_the_safety_margin_and_a_pose_inside_it_is_a_measured_failure(smallest):
    """Places reach only to the free space shrunk by the robot's clearance (radius + the safety monitor's
    margin): no sampled hand-over pose lies inside the margin. A pose moved into it fails at once,
    too_close."""
    from shapely.geometry import Point
    from shapely.ops import nearest_points

    setup, sets = smallest
    radius, margin = setup.robot.base.radius_m, setup.robot.base.safety_margin_m
    for e in sets:
        poses = sample_poses(setup.model.graph.nodes[e.place]["polygon"], setup.name, e.index, 60)
        assert min(setup.world.clearance_m(p[0], p[1], radius) for p in poses) >= margin - 1e-6, e.place
    p = poses[0]
    wall = np.asarray(nearest_points(setup.model.plan.free_space.exterior, Point(p[:2]))[0].coords[0])
    away = (p[:2] - wall) / np.linalg.norm(p[:2] - wall)
    tight = np.array([*(wall + (radius + 0.02) * away), p[2]])
    assert 0.0 < setup.world.clearance_m(tight[0], tight[1], radius) < margin
    r = run_edge(setup, e, tight, 0)
    assert not r["success"] and r["reason"] == "too_close" and r["sim_s"] == 0.0 and r["clearance_m"] < 0.05
    s = summarize_runs([r])
    assert s["success_rate"] == 0.0 and s["failures"] == [((e.strategy, "too_close"), 1)]


def test_the_benchmark_runs_from_a_checkout_and_saves_p_success(tmp_path):
    """benchmarks/handover_success.py on one edge of the smallest home, two poses: its summary and the saved graph."""
    from vgnav.io.place_graph_file import load_place_graph

    out = tmp_path / "g.json"
    got = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "handover_success.py"), "--maps", str(SMALLEST),
                          "--max-edges", "1", "--poses", "2", "--workers", "1", "--save", str(out),
                          "--json", str(tmp_path / "r.json")], capture_output=True, text=True, timeout=300)
    assert got.returncode == 0, got.stderr
    assert "1 edges, 2 runs:" in got.stdout and "success by kind of hand-over pose" in got.stdout
    records = json.loads((tmp_path / "r.json").read_text())["records"]
    assert len(records) == 2 and len({(r["place"], r["text"]) for r in records}) == 1
    G = load_place_graph(out)
    marked = [(u, d) for u, _, d in G.edges(data=True) if "p_success" in d]
    p = sum(r["success"] for r in records) / 2
    assert marked and all((u, d["text"]) == (records[0]["place"], records[0]["text"]) for u, d in marked)
    assert all(d["p_success"] == pytest.approx(p) and d["p_success_runs"] == 2 for _, d in marked)
