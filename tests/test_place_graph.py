"""The place graph on the default map; planning on it against brute force; the robot file's strategies
section in the graph and the planner."""

import math

import networkx as nx
import numpy as np
import pytest
from place_models import fix_nodes
from shapely.geometry import LineString, Point, box

from vgnav.errors import ArgumentError
from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.floorplan.rooms import room_of, rooms
from vgnav.io import default_robot_config
from vgnav.places.cover import find_gateways, split_place
from vgnav.places.door_place import DoorPlaceParams, door_places
from vgnav.places.graph import GraphParams, build_place_graph, places_at
from vgnav.places.wall_frame import WALL_SIDES, WallPlaceParams
from vgnav.places.wall_place import wall_band, wall_place_region

STRATEGIES = default_robot_config().strategies


def _grid_place_graph(seed):
    """Six unit-square places tiling a 3 x 2 m rectangle (convex: every straight way is clear) and random door
    strategies between them, each from a setpoint in its place to an end in another."""
    rng = np.random.default_rng(seed)
    G = nx.DiGraph()
    cells = {f"door:P{i}:front": (i % 3, i // 3) for i in range(6)}
    for n, (x, y) in cells.items():
        G.add_node(n, kind="place", place_kind="door", landmark=n.rsplit(":", 1)[0], polygon=box(x, y, x + 1, y + 1))
    inner = lambda n: np.asarray(cells[n], float) + rng.uniform(0.1, 0.9, 2)  # noqa: E731
    pairs = [(u, v) for u in cells for v in cells if u != v]
    for k, i in enumerate(rng.permutation(len(pairs))[:14]):
        u, v = pairs[i]
        G.add_edge(u, v, strategy="door", landmark=f"door:X{k}", text=f"T{k}", cost=0.0,
                   end=inner(v).tolist(), setpoint=inner(u).tolist(), corner="")
    return G


def _brute_force(G, start, done):
    """The cheapest sequence of strategies from ``start`` (each at most once) after which ``done(edge)``; each
    strategy offered from the places that hold where the last one ended, costed from there."""
    from vgnav.places.planning import strategy_cost

    edges = [(u, d) for u, _, d in G.edges(data=True)]
    best = [math.inf]

    def go(p, here, used, cost):
        for i, (u, e) in enumerate(edges):
            if i in used or u not in here or cost >= best[0]:
                continue
            c = cost + strategy_cost(e, p)
            if done(e):
                best[0] = min(best[0], c)
            else:
                go(np.asarray(e["end"]), set(places_at(G, e["end"])), used | {i}, c)
    go(np.asarray(start, float), set(places_at(G, start)), frozenset(), 0.0)
    return best[0]


@pytest.mark.parametrize("seed", range(6))
def test_planning_agrees_with_brute_force(seed):
    """networkx's Dijkstra on the hand-over graph finds the cheapest sequence of strategies."""
    from vgnav import VgnavError
    from vgnav.places.planning import plan_route

    G = _grid_place_graph(seed)
    start = (0.5, 0.5)
    for goal, done in (("door:P5:front", lambda e: e["end"][0] >= 2 and e["end"][1] >= 1),  # arrive in the far corner's place
                       ("door:X3", lambda e: e["landmark"] == "door:X3")):       # complete one strategy
        expected = _brute_force(G, start, done)
        # (no odometry moves from the start: strategies only, as the brute force)
        if math.isinf(expected):
            with pytest.raises(VgnavError, match="unreachable"):
                plan_route(G, start, goal, max_odometry_m=0.0)
            continue
        cost, steps = plan_route(G, start, goal, max_odometry_m=0.0)
        assert cost == pytest.approx(expected)
        assert sum(s.cost_m for s in steps) == pytest.approx(cost)


@pytest.fixture(scope="module")
def office_graph():
    plan = load_floor_plan("default")
    lm = extract_landmarks(plan)
    robot = default_robot_config()
    places = door_places(plan, DoorPlaceParams.for_robot(robot))
    cut = rooms(plan.free_space, lm.doorways)
    wp = WallPlaceParams.for_robot(robot)
    for w in lm.walls:
        room = room_of(cut, 0.5 * (np.asarray(w.start) + np.asarray(w.end)))
        band = wall_band(plan, w.start, w.end, wp)
        for side in WALL_SIDES:
            places += split_place(f"{w.id}:{side}", "wall", w.id,
                                  wall_place_region(plan, w.start, w.end, wp, room, side, band=band))
    gws = find_gateways(places)
    return plan, build_place_graph(places, gws, lm.doorways, lm.walls, GraphParams.for_robot(robot), lm.corners), places


def test_every_strategy_edge_ends_in_the_node_it_leads_to(office_graph):
    _, G, _ = office_graph
    from shapely.geometry import Point

    strategy_edges = [(u, v, d) for u, v, d in G.edges(data=True) if d["strategy"]]
    assert len(strategy_edges) > 50
    for u, v, d in strategy_edges:
        assert G.nodes[v]["polygon"].covers(Point(*d["end"])), (u, v)


def test_plan_from_one_room_to_another(office_graph):
    from vgnav.places.planning import plan_route

    plan, G, _ = office_graph
    start, goal = (3.5, 2.5), (15.0, 2.5)  # room R1 to room R3
    cost, steps = plan_route(G, start, f"{goal[0]:g},{goal[1]:g}")
    texts = [s.text for s in steps]
    assert any("door:D1" in t for t in texts) and any("door:D3" in t for t in texts)
    # R1 (3.5, 2.5) to R3 (15, 2.5) is 11.5 m as the crow flies; the plan goes out of R1, along the corridor, into R3
    assert 11.5 < cost < 40.0


def test_goals_of_every_kind(office_graph):
    from vgnav.places.planning import plan_route

    _, G, _ = office_graph
    for goal in ("door:D3", "door:D3:front", "15,2.5", "15,2.5,90"):
        cost, steps = plan_route(G, (3.5, 2.5), goal)
        assert steps and steps[0].source.startswith(("door:", "wall:")) and cost > 0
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
        elif d["strategy"] == "door":  # out to the setpoint on the door's axis, then through to the end
            setpoint = np.asarray(d["setpoint"])
            expected = door_path_length(pts, setpoint, end).mean()
            assert np.linalg.norm(setpoint - end) > 1.0  # the setpoint is well before the doorway ...
            assert d["cost"] > np.linalg.norm(pts - end, axis=1).mean() + 0.05  # ... so the way is longer than straight
        else:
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
            assert np.linalg.norm(np.asarray(e["end"]) - c.point) < e["stop_before_m"] + e["distance_m"] + 1e-6
        reached += bool(edges)
    assert reached >= 0.8 * len(corners)
    # a corner as a goal: the plan's last step follows one of its walls to it
    target = next(c for c in corners if goal_edges(G, c.id))
    cost, steps = plan_route(G, (3.5, 2.5), target.id)
    assert steps and steps[-1].strategy == "wall" and steps[-1].landmark in target.walls
    assert f"Stop({target.id})" in steps[-1].text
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
    assert len(steps) == 1 and steps[0].landmark == door and steps[0].strategy == "door"
    for n, d in G.nodes(data=True):
        assert set(d["visible"]) | set(d["approachable"]) == set(d["landmarks"])
        if d["kind"] == "place":
            assert d["visible"] == [d["landmark"]]


def test_corridor_walls_are_followed_down_the_middle(office_graph):
    from vgnav.places.graph import following_distance

    plan, G, _ = office_graph
    # the corridor is 1.9 m wide: half of it, not the 1.5 m a room's wall gets
    desired = STRATEGIES.wall_distance_m
    assert desired == 1.5
    assert following_distance(plan.free_space, (3.9, 5.05), (10.0, 5.05), desired) == pytest.approx(0.95, abs=0.01)
    room = following_distance(plan.free_space, (6.85, 0.15), (6.85, 4.85), desired)
    assert room == pytest.approx(desired)


def test_wall_places_offer_their_one_strategy_and_end_before_its_stop_point(office_graph):
    """A wall's place per travel direction offers following it that way, and only from where it still has
    min_run_m to go after joining its line: not from just before its stop point, nor past it."""
    from vgnav.places.planning import strategy_cost

    _, G, _ = office_graph
    walls = [(u, v, e) for u, v, e in G.edges(data=True) if e.get("strategy") == "wall"]
    assert walls and all(np.linalg.norm(e["along"]) == pytest.approx(1.0) for _, _, e in walls)
    for u, _, e in walls:
        assert e["text"].startswith(f"FollowWall({e['landmark']}, {u.split(':')[2].split('#')[0]})")
        texts = {d["text"] for _, _, d in G.out_edges(u, data=True) if d.get("strategy")}
        assert texts == {e["text"]}
        end, along = np.asarray(e["end"]), np.asarray(e["along"])
        polygon = G.nodes[u]["polygon"]
        assert not polygon.covers(Point(*(end - 0.5 * STRATEGIES.min_run_m * along)))
        assert not polygon.covers(Point(*(end + 0.5 * along)))
    u, v, e = walls[0]
    end, along = np.asarray(e["end"]), np.asarray(e["along"])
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
        e = next(d for u, _, d in G.out_edges(s.source, data=True) if d["text"] == s.text)
        assert s.cost_m == pytest.approx(strategy_cost(e, p))
        total += s.cost_m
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
    last_end = np.asarray(next(d for u, _, d in G.out_edges(steps[-1].source, data=True)
                               if d["text"] == steps[-1].text)["end"])
    d = VisibilityRoadmap(place_region(G)).lengths_to(goal, [last_end])[0]
    assert d <= 2.0 + 1e-6
    assert cost == pytest.approx(sum(s.cost_m for s in steps) + d)


def test_obstructed_first_legs_cost_more_and_wall_entry():
    from vgnav.places.planning import OBSTRUCTED_M, strategy_cost, wall_entry

    # a wall followed along +x, its stop point at (10, 1.5): from (2, 4) the robot meets the line
    # 2.5 / tan(approach) ahead of its foot (50 deg: the robot file's strategies.approach)
    approach = STRATEGIES.approach_rad
    assert approach == pytest.approx(np.radians(50.0))
    entry = wall_entry((2.0, 4.0), (10.0, 1.5), (1.0, 0.0), approach)
    assert entry == pytest.approx([2.0 + 2.5 / np.tan(approach), 1.5])
    wall = {"strategy": "wall", "end": [10.0, 1.5], "along": [1.0, 0.0], "cost": 0.0}  # (hand-made: no approach_rad)
    free = strategy_cost(wall, (2.0, 4.0), clear=lambda a, b: True, strategies=STRATEGIES)
    assert free == pytest.approx(np.hypot(*(entry - [2.0, 4.0])) + (10.0 - entry[0]))
    assert strategy_cost({**wall, "approach_rad": approach}, (2.0, 4.0), clear=lambda a, b: True) == pytest.approx(free)
    assert strategy_cost(wall, (2.0, 4.0), clear=lambda a, b: False, strategies=STRATEGIES) == pytest.approx(
        free + OBSTRUCTED_M)
    with pytest.raises(ArgumentError, match="strategies: .*carries no approach_rad"):  # the caller gives the robot's
        strategy_cost(wall, (2.0, 4.0))
    # a failed one carries its penalty
    assert strategy_cost({**wall, "penalty_m": 10.0}, (2.0, 1.5), strategies=STRATEGIES) == pytest.approx(8.0 + 10.0)
    door = {"strategy": "door", "end": [0.0, -0.5], "setpoint": [0.0, 1.0], "cost": 0.0}
    blocked = lambda a, b: not (a[0] > 1.0 and b[0] < 1.0)  # an obstacle along x = 1
    assert strategy_cost(door, (0.5, 2.0), blocked) == pytest.approx(np.hypot(0.5, 1.0) + 1.5)
    assert strategy_cost(door, (2.0, 2.0), blocked) == pytest.approx(np.hypot(2.0, 1.0) + 1.5 + OBSTRUCTED_M)


def test_the_robot_files_strategies_go_on_the_edges_the_planner_reads(office_graph, tmp_path):
    from vgnav.io import load_robot_config

    plan, G, places = office_graph
    f = tmp_path / "r.yaml"
    f.write_text("strategies:\n  min_run_m: 3.0\n  approach_deg: 30\n  pass_m: 0.8\n")
    robot = load_robot_config(f)
    lm = extract_landmarks(plan)
    H = build_place_graph(places, find_gateways(places), lm.doorways, lm.walls, GraphParams.for_robot(robot), lm.corners)
    old = {(u, d["text"]): d for u, _, d in G.edges(data=True) if d.get("strategy")}
    new = {(u, d["text"]): d for u, _, d in H.edges(data=True) if d.get("strategy")}
    walls = [k for k, d in new.items() if d["strategy"] == "wall"]
    assert walls and all(new[k]["approach_rad"] == pytest.approx(np.radians(30.0)) for k in walls)
    # door servoing passes 0.8 m, not 0.5 m, beyond the far face
    for k, d in new.items():
        if d["strategy"] == "door":
            moved = np.linalg.norm(np.subtract(d["end"], old[k]["end"]))
            assert moved == pytest.approx(0.3)
    # the wall places read the same file: taken up with 3 m to run, not 1 m (W6, the corridor's, on its line)
    wall = next(w for w in lm.walls if w.id == "wall:W6")
    e = next(d for (u, t), d in new.items() if u.startswith("wall:W6:right"))
    end, along = np.asarray(e["end"]), np.asarray(e["along"])
    default = wall_place_region(plan, wall.start, wall.end, WallPlaceParams.for_robot(default_robot_config()),
                                side="right", distance_m=e["distance_m"])
    longer = wall_place_region(plan, wall.start, wall.end, WallPlaceParams.for_robot(robot), side="right",
                               distance_m=e["distance_m"])
    assert WallPlaceParams.for_robot(robot).min_run_m == 3.0
    assert default.covers(Point(*(end - 2.0 * along))) and not longer.covers(Point(*(end - 2.0 * along)))
    assert longer.covers(Point(*(end - 3.5 * along)))


# --- fix nodes where a strategy ends in no place --------------------------------------------------------------



def test_a_strategy_that_ends_in_no_place_ends_at_a_fix_that_odometry_moves_leave_from(home_model):
    G = home_model.graph
    robot = default_robot_config()
    max_m = robot.strategies.odometry_move_m
    drive = G.graph["drive_region"]
    fixes = fix_nodes(G)
    assert fixes, "the home is expected to have a strategy that ends in no place"
    moves = 0
    for f in fixes:
        xy = np.asarray(G.nodes[f]["polygon"].coords[0], float)
        ins = list(G.in_edges(f, data=True))
        assert len(ins) == 1, f
        u, _, e = ins[0]
        assert f == f"fix:{u}"
        assert e["strategy"] in ("door", "wall")
        assert np.allclose(e["end"], xy, atol=1e-9)
        # in no place (but perhaps the one it left) and no gateway: why it is a fix
        assert not [p for p in places_at(G, xy) if p != u], f
        assert not [n for n, d in G.nodes(data=True) if d["kind"] == "gateway" and d["polygon"].covers(Point(xy))]
        for _, v, o in G.out_edges(f, data=True):
            moves += 1
            assert o["strategy"] == "odometry", (f, v)
            assert np.allclose(o["from_position"], xy, atol=1e-9)
            target = np.asarray(o["end"], float)
            assert np.linalg.norm(target - xy) <= max_m + 1e-9
            assert G.nodes[v]["kind"] == "place" and G.nodes[v]["polygon"].covers(Point(target)), (f, v)
            assert drive.covers(LineString([xy, target])), (f, v)  # the straight way is drivable
    assert moves > 0
