"""Odometry moves: short straight moves between landmark fixes where no strategy bridges a gap."""

import networkx as nx
import numpy as np
import pytest
from shapely.geometry import LineString, box

from vgnav import VgnavError
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.places.odometry import ODOMETRY_WEIGHT, add_odometry_moves, odometry_targets
from vgnav.places.planning import plan_route

A, B, C = box(0, 0, 2, 2), box(3, 0, 5, 2), box(5.5, 0, 7, 2)


def _clear_in(region):
    return lambda a, b: region.covers(LineString([a, b]))


def test_targets_are_the_nearest_inset_points_within_reach_and_in_the_clear():
    places = [("A", A), ("B", B)]
    hall = box(0, 0, 7, 2)
    (pid, target, length), = odometry_targets(places, (1.9, 1.0), 2.0, _clear_in(hall))
    assert pid == "B" and target == pytest.approx([3.15, 1.0]) and length == pytest.approx(1.25)
    assert odometry_targets(places, (1.9, 1.0), 1.2, _clear_in(hall)) == []  # beyond reach
    walled = hall.difference(box(2.4, 0, 2.5, 2))  # a wall across the gap
    assert odometry_targets(places, (1.9, 1.0), 2.0, _clear_in(walled)) == []


def _graph():
    G = nx.DiGraph()
    for n, poly in (("door:A:front", A), ("door:B:front", B), ("door:C:front", C)):
        G.add_node(n, kind="place", place_kind="door", landmark=n.rsplit(":", 1)[0], polygon=poly)
    # a strategy in A that ends near A's right edge, one in B that ends in C
    G.add_edge("door:A:front", "door:A:front", strategy="door", landmark="door:A", text="T_A", cost=0.0,
               end=[1.9, 1.0], setpoint=[1.0, 1.0], corner="")
    G.add_edge("door:B:front", "door:C:front", strategy="door", landmark="door:Z", text="T_Z", cost=0.0,
               end=[6.0, 1.0], setpoint=[4.0, 1.0], corner="")
    return G


def test_moves_join_what_no_strategy_does():
    G = _graph()
    assert add_odometry_moves(G, box(0, 0, 7, 2), 2.0) >= 1
    e = G.edges["door:A:front", "door:B:front"]
    assert e["strategy"] == "odometry" and e["text"] == "GoTo(3.15, 1.00)"
    assert e["end"] == pytest.approx([3.15, 1.0]) and e["cost"] == pytest.approx(1.25)
    assert e["from_position"] == pytest.approx([1.9, 1.0])
    # the wall's strategy end (1.9, 1) is 1.25 m from B; the planner weighs the move's metres
    hall = VisibilityRoadmap(box(0, 0, 7, 2))
    cost, steps = plan_route(G, (1.0, 1.0), "door:Z", hall, max_odometry_m=2.0)
    assert [s.text for s in steps] == ["T_A", "GoTo(3.15, 1.00)", "T_Z"]
    assert steps[1].strategy == "odometry" and steps[1].cost_m == pytest.approx(ODOMETRY_WEIGHT * 1.25)
    assert steps[1].length_m == pytest.approx(1.25)  # what it drives (the plan's odometry share counts it)
    walled = box(0, 0, 7, 2).difference(box(2.4, 0, 2.5, 2))
    H = _graph()
    add_odometry_moves(H, walled, 2.0)
    assert not H.has_edge("door:A:front", "door:B:front")


def test_a_start_in_no_place_moves_into_one_and_the_limit_holds():
    G = _graph()
    start = (2.5, 1.0)  # between A and B, in neither
    hall = VisibilityRoadmap(box(0, 0, 7, 2))
    cost, steps = plan_route(G, start, "door:Z", hall, max_odometry_m=2.0)
    assert steps[0].strategy == "odometry" and steps[0].source == "<start>"
    assert np.linalg.norm(np.subtract(steps[0].end, start)) <= 2.0
    assert steps[-1].text == "T_Z"
    with pytest.raises(VgnavError, match="no place holds the start"):
        plan_route(G, (2.5, 1.0), "door:Z", hall, max_odometry_m=0.3)
