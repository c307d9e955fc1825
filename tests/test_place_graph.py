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
    return plan, build_place_graph(places, gws, lm.doorways, lm.walls, corners=lm.corners), places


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
    # R1 (3.5, 2.5) to R3 (15, 2.5) is 11.5 m as the crow flies; the plan goes out of R1, along the corridor, into R3
    assert 11.5 < cost < 40.0


def test_goals_of_every_kind(office_graph):
    from vgnav.places.planning import plan_route

    _, G, _ = office_graph
    for goal in ("door:D3", "door:D3:front", "15,2.5", "15,2.5,90"):
        cost, steps = plan_route(G, (3.5, 2.5), goal)
        assert steps and steps[0]["from"].startswith(("door:", "wall:")) and cost > 0
    cost, steps = plan_route(G, (3.5, 2.5), "3.6,2.4")  # already there: only the last stretch
    assert steps == [] and cost == pytest.approx(np.hypot(0.1, 0.1))


@pytest.mark.parametrize("goal, message", [("nowhere", "expected a landmark id"), ("door:D9", "no landmark or place"),
                                           ("50,50", "no place holds the goal")])
def test_bad_goals(office_graph, goal, message):
    from vgnav import VgnavError
    from vgnav.places.planning import plan_route

    _, G, _ = office_graph
    with pytest.raises(VgnavError, match=message):
        plan_route(G, (3.5, 2.5), goal)


def test_unreachable_goal_names_the_parts(office_graph):
    from vgnav import VgnavError
    from vgnav.places.planning import plan_route

    _, G, _ = office_graph
    H = G.copy()
    H.remove_edges_from([(u, v) for u, v, d in G.edges(data=True) if d["landmark"] == "door:D3"])
    with pytest.raises(VgnavError, match="unreachable: the start reaches only .* the goal lies in"):
        plan_route(H, (3.5, 2.5), "15,2.5")


def test_edge_cost_is_the_mean_path_length_over_the_place(office_graph):
    from vgnav.places.graph import door_path_length, place_samples, wall_path_length

    _, G, places = office_graph
    for u, v, d in G.edges(data=True):
        if not d["strategy"]:
            continue
        pts = place_samples(G.nodes[u]["polygon"], 400)
        assert len(pts) > 100
        end = np.asarray(d["end"])
        if d["strategy"] == "wall":
            expected = wall_path_length(pts, end).mean()
        else:  # at least the straight distance; at most the way via the door's setpoint
            assert d["cost"] >= np.linalg.norm(pts - end, axis=1).mean() - 1e-9
            continue
        assert d["cost"] == pytest.approx(expected)
    # the path via the setpoint: out to it, then along the axis
    p, sp, e = np.array([[0.0, 3.0]]), np.array([0.0, 2.0]), np.array([0.0, -0.5])
    assert door_path_length(p, sp, e)[0] == pytest.approx(1.0 + 2.5)


def test_corners_are_approached_by_their_walls(office_graph):
    from vgnav.floorplan.landmarks import extract_landmarks
    from vgnav.places.graph import goal_edges
    from vgnav.places.planning import plan_route

    plan, G, _ = office_graph
    corners = extract_landmarks(plan).corners
    assert len(corners) > 10
    reached = 0
    for c in corners:
        edges = goal_edges(G, c.id)
        # only the two walls that meet there lead to a corner, each followed towards it
        assert {e["landmark"] for _, _, e in edges} <= set(c.walls)
        for _, _, e in edges:
            assert e["strategy"] == "wall" and f"Stop({c.id})" in e["text"]
            assert np.linalg.norm(np.asarray(e["end"]) - c.point) < 1.0 + 1.5 + 1e-6  # stop before, at the distance
        reached += bool(edges)
    assert reached >= 0.8 * len(corners)
    # a corner as a goal: the plan's last step follows one of its walls to it
    target = next(c for c in corners if goal_edges(G, c.id))
    cost, steps = plan_route(G, (3.5, 2.5), target.id)
    assert steps and steps[-1]["strategy"] == "wall" and steps[-1]["landmark"] in target.walls
    assert f"Stop({target.id})" in steps[-1]["text"]
    # and nodes list it as approachable
    assert any(target.id in d["approachable"] for _, d in G.nodes(data=True))


def test_landmark_goals_need_the_strategy_done(office_graph):
    from vgnav.places.planning import plan_route

    _, G, _ = office_graph
    start = (3.5, 2.5)
    here = [n for n in places_at(G, start) if n.startswith("door:")]
    assert here, "the start lies in a door place of R1"
    door = G.nodes[here[0]]["landmark"]
    cost, steps = plan_route(G, start, door)  # in the door's place already, yet the door must be passed
    assert len(steps) == 1 and steps[0]["landmark"] == door and steps[0]["strategy"] == "door"
    for n, d in G.nodes(data=True):
        assert set(d["visible"]) | set(d["approachable"]) == set(d["landmarks"])
        if d["kind"] == "place":
            assert d["visible"] == [d["landmark"]]


def test_corridor_walls_are_followed_down_the_middle(office_graph):
    from vgnav.places.graph import following_distance

    plan, G, _ = office_graph
    # the corridor is 1.9 m wide: half of it, not the 1.5 m a room's wall gets
    assert following_distance(plan.free_space, (3.9, 5.05), (10.0, 5.05)) == pytest.approx(0.95, abs=0.01)
    room = following_distance(plan.free_space, (6.85, 0.15), (6.85, 4.85))
    assert room == pytest.approx(1.5)


def test_wall_edges_are_not_offered_from_past_their_stop_point(office_graph):
    from vgnav.places.graph import MIN_RUN_M
    from vgnav.places.planning import strategy_cost

    _, G, _ = office_graph
    walls = [(u, v, e) for u, v, e in G.edges(data=True) if e.get("strategy") == "wall"]
    assert walls and all(np.linalg.norm(e["along"]) == pytest.approx(1.0) for _, _, e in walls)
    u, v, e = walls[0]
    end, along = np.asarray(e["end"]), np.asarray(e["along"])
    assert strategy_cost(e, end - 0.5 * MIN_RUN_M * along) is None  # too close before the stop point
    assert strategy_cost(e, end + 0.5 * along) is None  # past it
    assert strategy_cost(e, end - 3.0 * along) == pytest.approx(3.0)


def test_costs_run_from_the_hand_over_pose(office_graph):
    """A plan's step costs its path from where the step before it ended, and they add up to the plan's cost."""
    from vgnav.places.planning import plan_route, strategy_cost

    _, G, _ = office_graph
    cost, steps = plan_route(G, (3.5, 2.5), "door:D3")
    assert len(steps) >= 2
    p = np.array([3.5, 2.5])
    total = 0.0
    for s in steps:
        e = next(d for u, _, d in G.out_edges(s["from"], data=True) if d["text"] == s["text"])
        assert s["cost_m"] == pytest.approx(strategy_cost(e, p))
        total += s["cost_m"]
        p = np.asarray(e["end"])
    assert cost == pytest.approx(total)
    door = next(d for _, _, d in G.edges(data=True) if d.get("strategy") == "door")
    sp, end = np.asarray(door["setpoint"]), np.asarray(door["end"])
    assert strategy_cost(door, sp + [0.0, 1.0]) == pytest.approx(1.0 + np.linalg.norm(end - sp))


def test_pose_goals_prefer_strategies_that_end_near_the_goal(office_graph):
    """Ten metres down the corridor: rather than one long last stretch the plan follows walls towards the goal
    so that the last stretch is short (each metre past the odometry limit weighs LAST_STRETCH_WEIGHT)."""
    from vgnav.geometry.roadmap import VisibilityRoadmap
    from vgnav.places.planning import place_region, plan_route

    _, G, _ = office_graph
    start, goal = (16.9, 5.6), (6.4, 5.6)
    cost, steps = plan_route(G, start, f"{goal[0]},{goal[1]}")
    assert steps, "the goal is in a place the start is in, yet the plan does not drive 10 m on fixes"
    last_end = np.asarray(next(d for u, _, d in G.out_edges(steps[-1]["from"], data=True)
                               if d["text"] == steps[-1]["text"])["end"])
    d = VisibilityRoadmap(place_region(G)).lengths_to(goal, [last_end])[0]
    assert d <= 2.0 + 1e-6
    assert cost == pytest.approx(sum(s["cost_m"] for s in steps) + d)


def test_obstructed_first_legs_cost_more_and_wall_entry():
    from vgnav.places.planning import OBSTRUCTED_M, strategy_cost, wall_entry

    # a wall followed along +x, its stop point at (10, 1.5): from (2, 4) the robot meets the line
    # 2.5 / tan(50 deg) ahead of its foot
    entry = wall_entry((2.0, 4.0), (10.0, 1.5), (1.0, 0.0))
    assert entry == pytest.approx([2.0 + 2.5 / np.tan(np.radians(50.0)), 1.5])
    wall = {"strategy": "wall", "end": [10.0, 1.5], "along": [1.0, 0.0], "cost": 0.0}
    free = strategy_cost(wall, (2.0, 4.0), clear=lambda a, b: True)
    assert free == pytest.approx(np.hypot(*(entry - [2.0, 4.0])) + (10.0 - entry[0]))
    assert strategy_cost(wall, (2.0, 4.0), clear=lambda a, b: False) == pytest.approx(free + OBSTRUCTED_M)
    # too near the stop point already the strategy is not offered at all; a failed one carries its penalty
    assert strategy_cost(wall, (9.5, 1.5)) is None
    assert strategy_cost({**wall, "penalty_m": 10.0}, (2.0, 1.5)) == pytest.approx(8.0 + 10.0)
    door = {"strategy": "door", "end": [0.0, -0.5], "setpoint": [0.0, 1.0], "cost": 0.0}
    blocked = lambda a, b: not (a[0] > 1.0 and b[0] < 1.0)  # an obstacle along x = 1
    assert strategy_cost(door, (0.5, 2.0), blocked) == pytest.approx(np.hypot(0.5, 1.0) + 1.5)
    assert strategy_cost(door, (2.0, 2.0), blocked) == pytest.approx(np.hypot(2.0, 1.0) + 1.5 + OBSTRUCTED_M)


def test_a_wall_is_not_followed_from_far_before_it_begins():
    """Seen end-on from far back, a wall's line is a sliver at the horizon: not offered from there."""
    from vgnav.places.planning import WALL_LEAD_M, strategy_cost

    # a 6 m wall from x = 4 to x = 10 followed along +x, stopping 1 m before its end: (9, 1.5)
    wall = {"strategy": "wall", "end": [9.0, 1.5], "along": [1.0, 0.0], "cost": 0.0, "length_m": 6.0,
            "stop_before_m": 1.0}
    assert strategy_cost(wall, (4.0 - WALL_LEAD_M + 0.1, 1.5)) is not None
    assert strategy_cost(wall, (4.0 - WALL_LEAD_M - 0.1, 1.5)) is None
    assert strategy_cost({k: v for k, v in wall.items() if k != "length_m"}, (-5.0, 1.5)) is not None
