"""The robot's clearance, fix nodes and the fixes of commit 9340a38: following_distance measured from the
wall's real face and only against a near-parallel opposite wall; following_stop_before moving a wall's stop
point back until it is clear; fix nodes where a strategy ends in no place; places kept radius + safety
margin off walls (base.safety_margin_m read from the robot file); occupancy grids simplified at
GRID_SIMPLIFY_CELLS; pose goals planned from any strategy end within the odometry limit."""

import math
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import shapely
import shapely.affinity
from shapely.geometry import LineString, Point, Polygon, box

import vgnav.floorplan.loaders as loaders
from vgnav.floorplan import load_floor_plan
from vgnav.io import default_robot_config, load_robot_config
from vgnav.io.place_graph_file import load_place_graph, save_place_graph
from vgnav.places.build import build_place_model
from vgnav.places.graph import places_at
from vgnav.places.planning import plan_route
from vgnav.places.wall_setpoints import following_distance, following_stop_before

ROOT = Path(__file__).resolve().parents[1]
MAPS = ROOT / "tests" / "data" / "maps"
# of the ten HouseExpo homes the fastest to build (0.7 s) with fix nodes: 7, of door and wall strategies
HOME = MAPS / "9ce9ab501a92ac343ab5f176545881c5.json"
SANDBOX = MAPS / "tb3_sandbox.yaml"


@pytest.fixture(scope="module")
def home_model():
    return build_place_model(load_floor_plan(HOME), default_robot_config())


@pytest.fixture(scope="module")
def sandbox_model():
    return build_place_model(load_floor_plan(SANDBOX), default_robot_config())


# --- 1. following_distance ------------------------------------------------------------------------------------

@pytest.mark.parametrize("width, expected", [(1.0, 0.5), (2.4, 1.2), (3.5, 1.5), (6.0, 1.5)])
def test_a_corridor_is_followed_in_its_middle_or_at_the_desired_distance(width, expected):
    """A 10 m corridor, the wall along y = 0 (free space on its left): half the width where that is less than
    the desired 1.5 m, the desired distance where the corridor is wider than twice that."""
    free = box(0.0, 0.0, 10.0, width)
    assert following_distance(free, (0.0, 0.0), (10.0, 0.0), 1.5) == pytest.approx(expected, abs=1e-6)


@pytest.mark.parametrize("offset", [0.015, -0.015, 0.02, -0.02])
def test_a_landmark_line_a_centimetre_or_two_off_the_wall_face_still_measures_the_corridor(offset):
    """The landmark line is the simplified outline: it may lie 1-2 cm off the real wall face, into the room
    (offset > 0) or behind the face, inside the wall (offset < 0). The corridor is still about 1 m wide, so
    the distance is about half of it, not about 0 (as a ray starting inside the wall would measure)."""
    free = box(0.0, 0.0, 10.0, 1.0)
    d = following_distance(free, (0.0, offset), (10.0, offset), 1.5)
    assert d == pytest.approx(0.5, abs=0.025)


def test_a_thin_wall_behind_the_landmark_line_does_not_count_as_the_corridor():
    """Two corridors 1.0 m wide either side of a 0.1 m wall; the landmark line lies 4 cm inside the wall (an
    occupancy grid's outline simplified at 7.5 cm): the ray from behind the line must not take the free
    stretch on the wall's far side (which ends before the line) for the corridor."""
    free = box(0.0, -1.1, 10.0, -0.1).union(box(0.0, 0.0, 10.0, 1.0))
    assert following_distance(free, (0.0, -0.04), (10.0, -0.04), 1.5) == pytest.approx(0.5, abs=0.03)


def test_an_acute_corner_is_no_corridor_but_a_parallel_opposite_wall_is():
    """A triangular room (45 deg corners): the rays cast from the wall along y = 0 meet the hypotenuse 2-8 m
    off, and it is no corridor's other side: the desired distance. A trapezoid with the same acute corners
    and a parallel opposite wall 1.0 m off is a corridor: half its width."""
    wall = ((0.0, 0.0), (10.0, 0.0))
    triangle = Polygon([(0.0, 0.0), (10.0, 0.0), (0.0, 10.0)])
    assert following_distance(triangle, *wall, 1.5) == pytest.approx(1.5)
    trapezoid = Polygon([(0.0, 0.0), (10.0, 0.0), (9.0, 1.0), (1.0, 1.0)])
    assert following_distance(trapezoid, *wall, 1.5) == pytest.approx(0.5, abs=1e-6)


# --- 2. following_stop_before ---------------------------------------------------------------------------------

DIST, STOP, CLEAR, STEP = 0.3, 0.4, 0.25, 0.1
# the stop point s before the tip, DIST off the wall, lies (s - DIST) / sqrt(2) from a wall meeting it at 45 deg
S_MIN = DIST + CLEAR * math.sqrt(2.0)


def _room(length: float, height: float, acute_at: str) -> Polygon:
    """Free space on the left of the wall (0, 0)-(length, 0): a right-angled corner at one end and a 45 deg
    corner at the other (``acute_at``: ``end`` or ``start``), the room ``height`` deep."""
    room = Polygon([(0.0, 0.0), (length, 0.0), (length - height, height), (0.0, height)])
    if acute_at == "start":
        room = shapely.affinity.scale(room, xfact=-1.0, origin=(length / 2.0, 0.0))
    return room


def _stop_point(length: float, side: str, s: float) -> Point:
    return Point(length - s, DIST) if side == "right" else Point(s, DIST)


def _clear(free, q) -> bool:
    return free.covers(q) and free.boundary.distance(q) >= CLEAR - 1e-9


@pytest.mark.parametrize("side, tip", [("right", "end"), ("left", "start")])
def test_the_stop_point_moves_back_from_an_acute_corner_until_it_is_clear(side, tip):
    length = 6.0
    free = _room(length, 3.0, acute_at=tip)
    other = "left" if side == "right" else "right"
    wall = ((0.0, 0.0), (length, 0.0))
    # towards the right-angled corner the default stop point is clear: it is kept
    s = following_stop_before(free, *wall, other, DIST, STOP, CLEAR, 1.0, step_m=STEP)
    assert s == pytest.approx(STOP)
    assert _clear(free, _stop_point(length, other, s))
    # towards the acute corner the default one is in free space but too near the other wall
    q = _stop_point(length, side, STOP)
    assert free.covers(q) and free.boundary.distance(q) < CLEAR
    s = following_stop_before(free, *wall, side, DIST, STOP, CLEAR, 1.0, step_m=STEP)
    assert s is not None and s > STOP
    assert _clear(free, _stop_point(length, side, s))
    assert S_MIN - 1e-9 <= s <= S_MIN + STEP + 1e-9  # the first clear point of the steps, not farther back


@pytest.mark.parametrize("side, tip", [("right", "end"), ("left", "start")])
def test_a_wall_too_short_for_a_clear_stop_point_with_a_run_behind_it_cannot_be_followed(side, tip):
    """A 1.5 m wall into a 45 deg corner: the first clear stop point is S_MIN (0.65 m) before the corner, leaving
    0.85 m of wall behind it, less than a 1 m run; with no run asked for it is found. The other way, into the
    right-angled corner, the default stop point is clear and 1.1 m of wall lie behind it."""
    length = 1.5
    free = _room(length, 1.2, acute_at=tip)
    other = "left" if side == "right" else "right"
    wall = ((0.0, 0.0), (length, 0.0))
    assert following_stop_before(free, *wall, side, DIST, STOP, CLEAR, 1.0, step_m=STEP) is None
    s = following_stop_before(free, *wall, side, DIST, STOP, CLEAR, 0.0, step_m=STEP)
    assert s is not None and S_MIN - 1e-9 <= s <= S_MIN + STEP + 1e-9
    assert _clear(free, _stop_point(length, side, s))
    assert following_stop_before(free, *wall, other, DIST, STOP, CLEAR, 1.0, step_m=STEP) == pytest.approx(STOP)


# --- 3. fix nodes -----------------------------------------------------------------------------------------------

def _fixes(G):
    return sorted(n for n, d in G.nodes(data=True) if d["kind"] == "fix")


def test_a_strategy_that_ends_in_no_place_ends_at_a_fix_that_odometry_moves_leave_from(home_model):
    G = home_model.graph
    robot = default_robot_config()
    max_m = robot.strategies.odometry_move_m
    drive = G.graph["drive_region"]
    fixes = _fixes(G)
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


@pytest.mark.parametrize("suffix", [".json", ".graphml"])
def test_fix_nodes_survive_saving_and_loading(home_model, tmp_path, suffix):
    G = home_model.graph
    path = tmp_path / f"graph{suffix}"
    save_place_graph(G, path)
    H = load_place_graph(path)
    assert _fixes(G)
    assert _fixes(H) == _fixes(G)
    for f in _fixes(G):
        assert H.nodes[f]["polygon"].equals_exact(G.nodes[f]["polygon"], 1e-9)
        assert set(H.predecessors(f)) == set(G.predecessors(f))
        assert set(H.successors(f)) == set(G.successors(f))
        for _, v, o in H.out_edges(f, data=True):
            assert o["strategy"] == "odometry"
            assert np.allclose(o["from_position"], G.edges[f, v]["from_position"])
            assert np.allclose(o["end"], G.edges[f, v]["end"])


# --- 4. places keep the clearance -------------------------------------------------------------------------------

def _place_area(model) -> float:
    return sum(p.polygon.area for p in model.places)


def test_places_keep_radius_plus_safety_margin_off_walls(home_model):
    robot = default_robot_config()
    assert robot.base.safety_margin_m > 0  # else clearance and radius are the same and this shows nothing
    clearance = robot.base.clearance_m
    assert clearance == pytest.approx(robot.base.radius_m + robot.base.safety_margin_m)
    shrunk = home_model.plan.free_space.buffer(-clearance)
    tolerant = shrunk.buffer(1e-6)
    for p in home_model.places:
        assert tolerant.covers(p.polygon), (p.id, p.polygon.difference(shrunk).area)
    for g in home_model.gateways:
        assert tolerant.covers(g.polygon), g.id
    assert home_model.graph.graph["drive_region"].symmetric_difference(shrunk).area < 1e-6


def test_the_robot_files_safety_margin_is_read_and_shrinks_the_places(home_model, tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("base:\n  safety_margin_m: 0.15\n", encoding="utf-8")
    robot = load_robot_config(path)
    default = default_robot_config()
    assert robot.base.safety_margin_m == pytest.approx(0.15)
    assert robot.base.radius_m == default.base.radius_m  # the other keys keep their defaults
    model = build_place_model(load_floor_plan(HOME), robot)
    assert model.clearance_m == pytest.approx(default.base.radius_m + 0.15)
    tolerant = model.plan.free_space.buffer(-(default.base.radius_m + 0.15)).buffer(1e-6)
    assert all(tolerant.covers(p.polygon) for p in model.places)
    assert _place_area(model) < _place_area(home_model)


# --- 5. occupancy grids simplified at 1.5 cells -----------------------------------------------------------------

def test_the_sandbox_grid_gives_the_arena_walls(sandbox_model):
    assert len(sandbox_model.landmarks.walls) >= 6  # the hexagon's sides at least
    assert sum(d["kind"] == "place" for _, d in sandbox_model.graph.nodes(data=True)) >= 6


def test_the_sandbox_place_graph_is_connected(sandbox_model):
    """The hexagon's sides are short (about 2.2 m) and pillars stand 1.4 m off the bottom wall: its line is
    followed nearer (the line followed keeps the clearance from them), so it has places, and the graph is
    one part."""
    G = sandbox_model.graph
    place_nodes = {n for n, d in G.nodes(data=True) if d["kind"] == "place"}
    assert any(place_nodes <= c for c in nx.weakly_connected_components(G))


def test_at_half_a_cell_the_sandbox_grid_staircases_break_up_the_walls(sandbox_model, monkeypatch):
    monkeypatch.setattr(loaders, "GRID_SIMPLIFY_CELLS", 0.5)
    fine = build_place_model(load_floor_plan(SANDBOX), default_robot_config())
    assert len(fine.landmarks.walls) < len(sandbox_model.landmarks.walls)


def test_the_simplified_grid_outline_stays_within_its_tolerance_of_the_cells(sandbox_model, monkeypatch):
    """GRID_SIMPLIFY_CELLS' docstring: the outline stays within 1.5 cells (7.5 cm at 0.05 m) of the cells'
    boundary (Douglas-Peucker's bound)."""
    monkeypatch.setattr(loaders, "GRID_SIMPLIFY_CELLS", 0.0)
    cells = load_floor_plan(SANDBOX).free_space
    outline = sandbox_model.plan.free_space
    assert outline.boundary.hausdorff_distance(cells.boundary) <= 1.5 * 0.05 + 1e-9


# --- 6. pose goals from a strategy end within the odometry limit -------------------------------------------------

def test_a_pose_goal_in_no_place_is_planned_from_a_strategy_end_within_the_odometry_limit(home_model):
    G = home_model.graph
    free = home_model.plan.free_space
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
