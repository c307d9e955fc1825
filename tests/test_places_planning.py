"""Route planning (places.planning): no plan ends with an odometry move and a stretch beyond the odometry limit,
the last stretch leaves from a fix; a pose goal in no place is planned from a strategy's end within the limit;
A* to a pose goal plans what Dijkstra plans."""

from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import shapely
from shapely.geometry import box

import vgnav.places.planning as planning
from vgnav.floorplan import load_floor_plan
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model
from vgnav.places.graph import places_at
from vgnav.places.odometry import add_odometry_moves
from vgnav.places.planning import plan_route

MAPS = Path(__file__).parent / "data" / "maps"
HOME = MAPS / "9ce9ab501a92ac343ab5f176545881c5.json"  # three doorways (one through a thick wall), with fix nodes


@pytest.fixture(scope="module")
def home():
    plan = load_floor_plan(HOME)
    return build_place_model(plan, default_robot_config())


# --- a last stretch after an odometry move stays within the odometry limit ------------------------------------

MAX_ODO = 2.0


HALL = box(0, 0, 10, 2)


def _hall_graph():
    """Four door places along a 10 m x 2 m hall: A (x 0-2), B (2.5-4.5), C (5.5-6.5), D (8.5-10).
    T_A (in A) ends at (4.3, 1) in B: a fix 1.2 m short of C; from there add_odometry_moves adds the move into
    C, GoTo(5.65, 1.00), 1.35 m. T_Z (in B) ends at (8.6, 1) in D but succeeds one time in ten (costly)."""
    G = nx.DiGraph()
    for n, poly in (("door:A:front", box(0, 0, 2, 2)), ("door:B:front", box(2.5, 0, 4.5, 2)),
                    ("door:C:front", box(5.5, 0, 6.5, 2)), ("door:D:front", box(8.5, 0, 10, 2))):
        G.add_node(n, kind="place", place_kind="door", landmark=n.rsplit(":", 1)[0], polygon=poly)
    G.add_edge("door:A:front", "door:B:front", strategy="door", landmark="door:A", text="T_A", cost=0.0,
               end=[4.3, 1.0], setpoint=[1.0, 1.0], corner="")
    G.add_edge("door:B:front", "door:D:front", strategy="door", landmark="door:Z", text="T_Z", cost=0.0,
               end=[8.6, 1.0], setpoint=[3.5, 1.0], corner="", p_success=0.1)
    add_odometry_moves(G, HALL, MAX_ODO)
    e = G.edges["door:B:front", "door:C:front"]
    assert e["strategy"] == "odometry" and e["end"] == pytest.approx([5.65, 1.0])
    return G


def _unfixed_tail(start, goal, steps):
    """(length of the last step if it is an odometry move, its straight stretch to the goal, the whole
    distance driven on odometry since the last strategy's end (or the start): trailing moves + stretch),
    each measured from where the plan really is (the start or the previous step's end)."""
    ends = [np.asarray(start, float)] + [np.asarray(s.end, float) for s in steps]
    stretch = float(np.linalg.norm(ends[-1] - np.asarray(goal, float)))
    last = float(np.linalg.norm(ends[-1] - ends[-2])) if steps and steps[-1].strategy == "odometry" else 0.0
    run = stretch
    for k in range(len(steps) - 1, -1, -1):
        if steps[k].strategy != "odometry":
            break
        run += float(np.linalg.norm(ends[k + 1] - ends[k]))
    return last, stretch, run


def _plan(G, start, goal, roadmap):
    return plan_route(G, start, f"{goal[0]},{goal[1]}", roadmap, max_odometry_m=MAX_ODO)


@pytest.mark.parametrize("goal", [(7.5, 1.0), (7.2, 0.5), (7.3, 1.6)])
def test_no_plan_ends_with_an_odometry_move_and_a_stretch_beyond_the_limit(goal, monkeypatch):
    G, rm = _hall_graph(), VisibilityRoadmap(HALL)
    start = (1.0, 1.0)
    _, steps = _plan(G, start, goal, rm)
    _, _, run = _unfixed_tail(start, goal, steps)
    assert steps[-1].strategy != "odometry" and run <= MAX_ODO, steps
    # the case matters: were moves not marked as such, the cheapest plan is T_A, the move into C and a
    # stretch from there, beyond the limit
    monkeypatch.setattr(planning, "_on_odometry", lambda H, key: False)
    _, unchecked = _plan(G, start, goal, rm)
    last, stretch, _ = _unfixed_tail(start, goal, unchecked)
    assert unchecked[-1].strategy == "odometry" and last + stretch > MAX_ODO


def test_the_last_stretch_leaves_from_a_fix_even_where_odometry_is_cheap(monkeypatch):
    """From a fix a direct stretch is never longer than a move plus a stretch: the last stretch leaves from
    a strategy's end or the start, never after a move, even with odometry made cheap (0.5 per metre)."""
    monkeypatch.setattr(planning, "ODOMETRY_WEIGHT", 0.5)
    G, rm = _hall_graph(), VisibilityRoadmap(HALL)
    start = (1.0, 1.0)
    for goal in ((6.1, 1.0), (7.5, 1.0)):
        _, steps = _plan(G, start, goal, rm)
        _, _, run = _unfixed_tail(start, goal, steps)
        assert steps[-1].strategy != "odometry" and run <= MAX_ODO, steps


def test_an_odometry_edge_taken_from_elsewhere_in_its_place_keeps_the_limit():
    G, rm = _hall_graph(), VisibilityRoadmap(HALL)
    start, goal = (3.7, 1.0), (6.1, 1.0)
    _, steps = _plan(G, start, goal, rm)
    last, stretch, _ = _unfixed_tail(start, goal, steps)
    assert not (steps[-1].strategy == "odometry" and last + stretch > MAX_ODO), (steps, last, stretch)


@pytest.mark.parametrize("start", [(2.74, 4.50), (4.57, 4.42)])
def test_a_real_homes_plans_keep_the_last_stretch_after_a_move_within_the_limit(home, start):
    goal = (2.28, 2.14)
    _, steps = plan_route(home.graph, start, f"{goal[0]},{goal[1]}", max_odometry_m=MAX_ODO)
    last, stretch, _ = _unfixed_tail(start, goal, steps)
    assert not (steps[-1].strategy == "odometry" and last + stretch > MAX_ODO), (
        [s.text for s in steps], last, stretch)


def test_a_real_homes_plans_drive_no_more_than_the_limit_on_odometry_since_a_fix(home):
    start, goal = (3.19, 4.83), (1.67, 2.76)
    _, steps = plan_route(home.graph, start, f"{goal[0]},{goal[1]}", max_odometry_m=MAX_ODO)
    last, stretch, run = _unfixed_tail(start, goal, steps)
    assert last + stretch <= MAX_ODO
    assert run <= MAX_ODO, ([s.text for s in steps], run)
    assert not any(a.strategy == b.strategy == "odometry" for a, b in zip(steps, steps[1:])), steps


# --- pose goals from a strategy end within the odometry limit -------------------------------------------------

def test_a_pose_goal_in_no_place_is_planned_from_a_strategy_end_within_the_odometry_limit(home):
    G = home.graph
    free = home.plan.free_space
    drive = G.graph["drive_region"]
    covered = shapely.union_all([d["polygon"] for _, d in G.nodes(data=True) if d["kind"] == "place"])
    ends = np.array(sorted({tuple(e["end"]) for _, _, e in G.edges(data=True) if e.get("strategy") in ("door", "wall")}))
    x0, y0, x1, y1 = drive.bounds
    xs, ys = np.meshgrid(np.arange(x0, x1, 0.1), np.arange(y0, y1, 0.1))
    grid = np.column_stack([xs.ravel(), ys.ravel()])
    pts = shapely.points(grid)
    keep = shapely.contains(drive, pts) & ~shapely.covers(covered, pts) & (shapely.distance(free.boundary, pts) >= 0.5)
    candidates = [g for g in grid[keep] if np.min(np.linalg.norm(ends - g, axis=1)) <= 2.0]
    assert candidates, "the home is expected to have drivable points in no place near a strategy's end"
    places = [n for n, d in G.nodes(data=True) if d["kind"] == "place"]
    for goal in [candidates[k] for k in np.unique(np.linspace(0, len(candidates) - 1, 6).astype(int))]:
        assert not places_at(G, goal)
        # start from the place whose representative point lies farthest from the goal
        start = max((np.asarray(G.nodes[n]["polygon"].representative_point().coords[0]) for n in places),
                    key=lambda p: np.linalg.norm(p - goal))
        assert np.linalg.norm(start - goal) > 2.0
        cost, steps = plan_route(G, start, f"{goal[0]},{goal[1]}")
        assert steps and np.isfinite(cost)
        assert np.linalg.norm(np.asarray(steps[-1].end) - goal) <= 2.0 + 1e-9, (goal, steps[-1])


# --- A* against Dijkstra --------------------------------------------------------------------------------------

def test_a_star_to_a_pose_goal_plans_what_dijkstra_plans(robot, monkeypatch):
    """Plans to pose goals by A* (the straight-distance heuristic) against Dijkstra on the same hand-over graph:
    the same cost and the same steps, on seeded queries across the office."""
    from vgnav.bench.builds import planning_queries
    from vgnav.sim.setup import navigation_setup

    nav = navigation_setup("default", robot)
    queries = planning_queries(nav.graph, 12, seed=1)

    def plans():
        out = []
        for s, g in queries:
            cost, steps = nav.plan_route(s, f"{g[0]:.3f},{g[1]:.3f}")
            out.append((cost, [x.text for x in steps]))
        return out
    with_a_star = plans()

    def dijkstra(H, source, target, heuristic=None, weight=None):
        return nx.single_source_dijkstra(H, source, target, weight=weight)[1]
    monkeypatch.setattr(planning.nx, "astar_path", dijkstra)
    assert plans() == with_a_star
    assert sum(len(steps) >= 2 for _, steps in with_a_star) >= 4  # plans through several strategies
