"""The place graph on the default map, and Dijkstra against brute force."""

import itertools

import networkx as nx
import numpy as np
import pytest

from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.floorplan.rooms import room_of, rooms
from vgnav.places.cover import find_gateways, split_place
from vgnav.places.door_place import DoorPlaceParams, door_places
from vgnav.places.graph import build_place_graph, places_at, shortest_plan
from vgnav.places.wall_place import WallPlaceParams, wall_place_region


def brute_force(G, sources, targets):
    best = (float("inf"), None)
    for s, t in itertools.product(sources, targets):
        if s == t:
            best = min(best, (0.0, [s]))
            continue
        for path in nx.all_simple_paths(G, s, t):
            c = sum(G.edges[u, v]["cost"] for u, v in zip(path, path[1:]))
            best = min(best, (c, path))
    return best


@pytest.mark.parametrize("seed", range(8))
def test_dijkstra_agrees_with_brute_force(seed):
    rng = np.random.default_rng(seed)
    G = nx.gnp_random_graph(8, 0.35, seed=seed, directed=True)
    for u, v in G.edges:
        G.edges[u, v]["cost"] = float(rng.uniform(0.1, 5.0))
    sources, targets = {0, 1}, {6, 7}
    expected = brute_force(G, sources, targets)
    if expected[1] is None:
        with pytest.raises(nx.NetworkXNoPath):
            shortest_plan(G, sources, targets)
        return
    cost, path = shortest_plan(G, sources, targets)
    assert cost == pytest.approx(expected[0])
    assert sum(G.edges[u, v]["cost"] for u, v in zip(path, path[1:])) == pytest.approx(cost)


@pytest.fixture(scope="module")
def office_graph():
    plan = load_floor_plan("default")
    lm = extract_landmarks(plan)
    places = door_places(plan, DoorPlaceParams())
    cut = rooms(plan.free_space, lm.doorways)
    for w in lm.walls:
        room = room_of(cut, 0.5 * (np.asarray(w.start) + np.asarray(w.end)))
        places += split_place(w.id, "wall", w.id, wall_place_region(plan, w.start, w.end, WallPlaceParams(), room))
    gws = find_gateways(places)
    return plan, build_place_graph(places, gws, lm.doorways, lm.walls), places


def test_every_strategy_edge_ends_in_the_node_it_leads_to(office_graph):
    _, G, _ = office_graph
    from shapely.geometry import Point

    strategy_edges = [(u, v, d) for u, v, d in G.edges(data=True) if d["strategy"]]
    assert len(strategy_edges) > 50
    for u, v, d in strategy_edges:
        assert G.nodes[v]["polygon"].covers(Point(*d["end"])), (u, v)


def test_plan_from_one_room_to_another(office_graph):
    plan, G, _ = office_graph
    start, goal = (3.5, 2.5), (15.0, 2.5)  # room R1 to room R3
    cost, path = shortest_plan(G, places_at(G, start), places_at(G, goal))
    texts = [G.edges[u, v]["text"] for u, v in zip(path, path[1:]) if G.edges[u, v]["strategy"]]
    assert any("door:D1" in t for t in texts) and any("door:D3" in t for t in texts)
    assert cost > 5.0  # a rough estimate: distances from each place's representative point (to refine)


def test_goals_of_every_kind(office_graph):
    from vgnav.places.graph import plan_route

    _, G, _ = office_graph
    for goal in ("door:D3", "door:D3:front", "15,2.5", "15,2.5,90"):
        cost, steps = plan_route(G, (3.5, 2.5), goal)
        assert steps and steps[0]["from"].startswith(("door:", "wall:")) and cost > 0
    assert plan_route(G, (3.5, 2.5), "3.6,2.4") == (0.0, [])  # already there


@pytest.mark.parametrize("goal, message", [("nowhere", "expected a landmark id"), ("door:D9", "no landmark or place"),
                                           ("50,50", "no place holds the goal")])
def test_bad_goals(office_graph, goal, message):
    from vgnav import VgnavError
    from vgnav.places.graph import plan_route

    _, G, _ = office_graph
    with pytest.raises(VgnavError, match=message):
        plan_route(G, (3.5, 2.5), goal)


def test_unreachable_goal_names_the_parts(office_graph):
    from vgnav import VgnavError
    from vgnav.places.graph import plan_route

    _, G, _ = office_graph
    H = G.copy()
    H.remove_edges_from([(u, v) for u, v, d in G.edges(data=True) if d["landmark"] == "door:D3"])
    with pytest.raises(VgnavError, match="unreachable: the start reaches only .* the goal lies in"):
        plan_route(H, (3.5, 2.5), "15,2.5")
