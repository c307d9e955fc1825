"""The true floor plan (sim.true_plan): walls displaced, posts offset along their walls, unmapped furniture; on
the default office and the five smallest homes."""

import math
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import LineString, MultiPoint, Point, Polygon, box

from vgnav.floorplan import Doorway, ExtractionParams, FloorPlan, extract_landmarks, load_floor_plan
from vgnav.sim.true_plan import CLIP_SIGMAS, DOOR_CLEARANCE_M, OBSTACLE_GAP_M
from vgnav.sim.true_plan import true_floor_plan, true_landmarks
from vgnav.floorplan.landmarks import Landmarks, Wall
from vgnav.sim.world import World

MAPS = Path(__file__).parent / "data" / "maps"
FIVE = ["616b8b90", "9ce9ab50", "1ee1491a", "604846b5", "51891573"]  # tests/test_real_maps.py
RADIUS_M = 0.2
REACH_M = RADIUS_M + DOOR_CLEARANCE_M


@pytest.fixture(scope="module")
def office():
    return load_floor_plan("default")


def rings(poly: Polygon) -> list[np.ndarray]:
    return [np.asarray(r.coords)[:-1] for r in [poly.exterior, *poly.interiors]]


def shifts(plan: FloorPlan, true: FloorPlan) -> np.ndarray:
    """How far each of ``plan``'s ring vertices moved (the true plan's first rings are the map's)."""
    pairs = zip(rings(plan.free_space), rings(true.free_space))
    return np.concatenate([np.linalg.norm(b - a, axis=1) for a, b in pairs])


def reachable_parts(free: Polygon) -> int:
    shrunk = free.buffer(-RADIUS_M)
    return len([g for g in getattr(shrunk, "geoms", [shrunk]) if not g.is_empty])


def test_zero_sigmas_give_the_plan_itself(office):
    true = true_floor_plan(office, 0.0, 0.0, 0.0, np.random.default_rng(1))
    assert true.plan.digest == office.digest and true.obstacles == () and true.displacement_m == 0.0


def test_no_displacement_keeps_every_coordinate_to_the_bit(office):
    true = true_floor_plan(office, 0.0, 0.0, 3.0, np.random.default_rng(2))
    assert len(true.obstacles) > 0
    for a, b in zip(rings(office.free_space), rings(true.plan.free_space)):
        assert a.tobytes() == b.tobytes()
    assert true.plan.doorways == office.doorways and true.displacement_m == 0.0


def test_walls_move_by_a_few_cm_and_posts_stay_on_the_boundary(office):
    sigma = 0.02
    moves = []
    for seed in range(5):
        true = true_floor_plan(office, sigma, 0.0, 0.0, np.random.default_rng(seed)).plan
        d = shifts(office, true)
        assert np.all(d > 0) and d.max() <= CLIP_SIGMAS * sigma + 1e-12
        moves.append(d)
        assert [e.name for e in true.doorways] == [e.name for e in office.doorways]
        for old, new in zip(office.doorways, true.doorways):
            for p in (new.post_a, new.post_b):
                assert true.free_space.boundary.distance(Point(p)) <= 1e-9
            assert abs(new.width_m - old.width_m) <= 2 * CLIP_SIGMAS * sigma
    mean = np.concatenate(moves).mean()  # a Rayleigh law's mean, slightly less for the clip at 3 sigma
    assert 0.85 * sigma * math.sqrt(math.pi / 2) < mean < 1.15 * sigma * math.sqrt(math.pi / 2)


def test_posts_slide_along_their_walls_with_their_jambs(office):
    sigma = 0.03
    true = true_floor_plan(office, 0.0, sigma, 0.0, np.random.default_rng(3)).plan
    old_v, new_v = np.vstack(rings(office.free_space)), np.vstack(rings(true.free_space))
    moved = np.flatnonzero(np.linalg.norm(new_v - old_v, axis=1) > 0)
    posts = {p for d in office.doorways for p in (d.post_a, d.post_b)}
    assert 0 < len(moved) <= 2 * len(posts)  # each post, and its jamb's other end across the 0.15 m wall
    for old, new in zip(office.doorways, true.doorways):
        for p, q in ((old.post_a, new.post_a), (old.post_b, new.post_b)):
            step = np.subtract(q, p)
            assert np.linalg.norm(step) <= CLIP_SIGMAS * sigma + 1e-12
            assert abs(float(step @ old.normal)) < 1e-12  # along the wall, not off it
            assert true.free_space.boundary.distance(Point(q)) <= 1e-9
    jambs = [i for i in moved if tuple(old_v[i]) not in posts]
    assert len(jambs) > 0
    for i in jambs:  # a jamb moves with its post: the wall stays square
        j = next(k for k in moved if tuple(old_v[k]) in posts and np.linalg.norm(old_v[k] - old_v[i]) < 0.2)
        assert np.allclose(new_v[i] - old_v[i], new_v[j] - old_v[j], atol=1e-12)


def test_posts_inside_an_edge_slide_along_it():
    plan = FloorPlan.from_rings([(0, 0), (6, 0), (6, 4), (0, 4)], [[(2, 2), (3, 2), (3, 3), (2, 3)]],
                                [Doorway("D1", (6.0, 1.0), (6.0, 2.0))])
    for seed in range(5):
        true = true_floor_plan(plan, 0.02, 0.02, 0.0, np.random.default_rng(seed)).plan
        ring = np.asarray(true.free_space.exterior.coords)
        edge = LineString(ring[1:3])  # the wall from (6, 0) to (6, 4), displaced
        d = true.doorway("D1")
        assert all(edge.distance(Point(p)) <= 1e-12 for p in (d.post_a, d.post_b))
        assert abs(d.width_m - 1.0) <= 4 * CLIP_SIGMAS * 0.02
        lm = true_landmarks(plan, true, extract_landmarks(plan))
        assert lm.doorways[0].doorway == d and lm.doorways[0].faces[0] == (d.post_a, d.post_b)
        inside = true_landmarks(plan, true, Landmarks(walls=[Wall("wall:X", (6.0, 0.5), (6.0, 3.5))])).walls[0]
        assert inside.start != (6.0, 0.5) and inside.end != (6.0, 3.5)
        carried = true_landmarks(plan, true, Landmarks(walls=[Wall("wall:D", (6.0, 1.0), (6.0, 2.0))])).walls[0]
        offsets = [math.dist(carried.start, d.post_a), math.dist(carried.end, d.post_b)]
        assert 0 < min(offsets) and max(offsets) <= CLIP_SIGMAS * 0.02 + 1e-12  # the posts' own offsets
        on_edges = [q for w in [*lm.walls, inside] for q in (w.start, w.end)]
        assert max(edge.distance(Point(q)) for q in (inside.start, inside.end)) <= 1e-12
        assert max(true.free_space.boundary.distance(Point(q)) for q in on_edges) <= 1e-9


def test_same_seed_same_plan_other_seed_another(office):
    def draw(seed):
        return true_floor_plan(office, 0.02, 0.02, 3.0, np.random.default_rng(seed))

    a, b, c = draw(7), draw(7), draw(8)
    assert a.plan.digest == b.plan.digest and a == b
    assert a.plan.digest != c.plan.digest


def test_obstacle_count_follows_the_rate(office):
    rate, area = 3.0, office.free_space.area
    drawn = [true_floor_plan(office, 0.02, 0.02, rate, np.random.default_rng(s)) for s in range(30)]
    assert abs(np.mean([t.drawn for t in drawn]) - rate * area / 100) < 1.6  # Poisson(6.7): sd of the mean 0.47
    placed = [t.boxes + t.tables for t in drawn]
    assert all(t.boxes + t.tables + t.skipped == t.drawn for t in drawn) and np.mean(placed) > 5.0
    assert sum(t.boxes for t in drawn) > 0 and sum(t.tables for t in drawn) > 0
    assert all(len(t.obstacles) == t.boxes + 4 * t.tables for t in drawn)


def openings(plan: FloorPlan) -> list:
    lm = extract_landmarks(plan, ExtractionParams(min_door_m=2 * RADIUS_M + 0.2))
    return [MultiPoint([p for f in d.faces for p in f]).convex_hull for d in lm.doorways]


def assert_placed_well(plan: FloorPlan, true, keep_free=()):
    """Every obstacle in free space clear of the walls, off every opening and ``keep_free`` point, and the
    robot's reachable free space in as many parts as the map's."""
    walls = Polygon(true.plan.free_space.exterior, true.plan.free_space.interiors[:len(plan.free_space.interiors)])
    door_lines = [LineString([d.post_a, d.post_b]) for p in (plan, true.plan) for d in p.doorways]
    for o in true.obstacles:
        assert walls.contains(o) and o.distance(walls.boundary) >= OBSTACLE_GAP_M - 1e-9
        assert all(o.distance(g) >= REACH_M - 1e-9 for g in [*openings(plan), *door_lines])
        assert all(o.distance(Point(p[:2])) >= REACH_M - 1e-9 for p in keep_free)
    assert reachable_parts(true.plan.free_space) == reachable_parts(plan.free_space)


def test_obstacles_keep_clear_of_walls_doors_and_the_run(office):
    keep = [(2.0, 6.0, 0.0), (18.0, 9.0)]
    for seed in range(6):
        true = true_floor_plan(office, 0.02, 0.02, 6.0, np.random.default_rng(seed), RADIUS_M, keep)
        assert len(true.obstacles) > 0
        assert_placed_well(office, true, keep)
        assert {d.name for d in true.plan.doorways} == {d.name for d in office.doorways}


def test_the_world_sees_and_hits_the_obstacles(office):
    true = true_floor_plan(office, 0.0, 0.0, 3.0, np.random.default_rng(4))
    world, mapped = World(true.plan), World(office)
    o = max(true.obstacles, key=lambda g: g.area)
    c = np.array(o.centroid.coords[0])
    assert world.clearance_m(*c) < 0 and mapped.clearance_m(*c) > 0
    assert len(world.obstacle_edges) >= len(mapped.obstacle_edges) + len(true.obstacles)
    hidden = 0
    for a in np.linspace(0, np.pi, 12, endpoint=False):  # sight lines across the obstacle
        u = np.array([np.cos(a), np.sin(a)])
        eye, target = c + 0.6 * u, c - 0.6 * u
        if mapped.line_of_sight(eye, [target])[0] and office.contains(*eye) and office.contains(*target):
            assert not world.line_of_sight(eye, [target])[0]
            hidden += 1
    assert hidden > 0


@pytest.mark.parametrize("prefix", FIVE)
def test_the_five_homes_stay_valid(prefix):
    plan = load_floor_plan(next(MAPS.glob(f"{prefix}*.json")))
    for seed in range(4):
        true = true_floor_plan(plan, 0.02, 0.02, 5.0, np.random.default_rng(seed), RADIUS_M)
        assert isinstance(true.plan, FloorPlan) and true.tries <= 3
        d = shifts(plan, true.plan)
        assert np.all(d > 0) and d.max() <= CLIP_SIGMAS * 0.02 + 1e-12
        assert_placed_well(plan, true)


def landmark_points(lm) -> np.ndarray:
    return np.array([q for w in lm.walls for q in (w.start, w.end)] + [c.point for c in lm.corners]
                    + [q for d in lm.doorways for f in d.faces for q in f], float)


@pytest.mark.parametrize("source", ["default", *FIVE])
def test_the_maps_landmarks_move_onto_the_true_plan(source):
    plan = load_floor_plan(source if source == "default" else next(MAPS.glob(f"{source}*.json")))
    lm = extract_landmarks(plan, ExtractionParams(min_door_m=2 * RADIUS_M + 0.2))
    true = true_floor_plan(plan, 0.02, 0.02, 3.0, np.random.default_rng(5), RADIUS_M, landmarks=lm).plan
    moved = true_landmarks(plan, true, lm)
    assert [w.id for w in moved.walls] == [w.id for w in lm.walls]
    assert [d.id for d in moved.doorways] == [d.id for d in lm.doorways]
    old, new = landmark_points(lm), landmark_points(moved)
    assert np.all(np.linalg.norm(new - old, axis=1) > 0)
    assert max(true.free_space.boundary.distance(Point(q)) for q in new) <= 1e-9
    for d in moved.doorways:  # a doorway given with the map is the true plan's, its posts offset
        if d.given:
            assert d.doorway == true.doorway(d.doorway.name) and (d.doorway.post_a, d.doorway.post_b) in d.faces
    world = World(true, landmarks=moved)
    assert [tuple(x.posts[0, :2]) for x in world.doors] == [d.doorway.post_a for d in moved.doorways]


def test_landmarks_stay_put_without_displacement(office):
    lm = extract_landmarks(office, ExtractionParams(min_door_m=2 * RADIUS_M + 0.2))
    true = true_floor_plan(office, 0.0, 0.0, 3.0, np.random.default_rng(6), RADIUS_M, landmarks=lm).plan
    moved = true_landmarks(office, true, lm)
    assert landmark_points(moved).tobytes() == landmark_points(lm).tobytes()
    assert moved.walls == lm.walls and moved.doorways == lm.doorways


def test_an_undisplaceable_plan_is_refused():
    # four slots 1 mm off the outer walls: a few cm of displacement nearly always crosses one of them
    slots = [box(1, 0.001, 9, 0.5), box(1, 9.5, 9, 9.999), box(0.001, 1, 0.5, 9), box(9.5, 1, 9.999, 9)]
    plan = FloorPlan(Polygon(box(0, 0, 10, 10).exterior, [s.exterior for s in slots]))
    with pytest.raises(ValueError, match="no valid displacement"):
        true_floor_plan(plan, 0.05, 0.0, 0.0, np.random.default_rng(0))


@pytest.mark.parametrize("bad", [-0.01, math.nan, math.inf])
def test_sigmas_must_be_finite_and_non_negative(office, bad):
    with pytest.raises(ValueError, match="walls_m"):
        true_floor_plan(office, bad, 0.0, 0.0, np.random.default_rng(0))
