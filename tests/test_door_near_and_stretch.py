"""Door places leave out the near zone round each post; the sensor sees a doorway's posts from its places;
the wall-following line keeps the clearance from obstacles along the wall; a last stretch after an
odometry move stays within the odometry limit (commits 502f860 and 292bbad)."""

import dataclasses
import math
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, box

import vgnav.places.planning as planning
from vgnav.floorplan import Doorway, FloorPlan, load_floor_plan
from vgnav.floorplan.model import POST_HEIGHT_M
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.geometry.se3 import se3_inverse, transform_points
from vgnav.places.build import build_place_model
from vgnav.places.door_place import DoorPlaceParams, door_place_region, face_for_side, in_door_place, side_of_place
from vgnav.places.horopter import min_post_distance
from vgnav.places.odometry import add_odometry_moves
from vgnav.places.planning import plan_route
from vgnav.places.wall_setpoints import following_distance
from vgnav.platform import world_T_camera
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.world import World
from vgnav.strategies.door_servoing import DoorServoing
from vgnav.vision.camera import project_points

MAPS = Path(__file__).parent / "data" / "maps"
HOME = MAPS / "9ce9ab501a92ac343ab5f176545881c5.json"  # three doorways (one through a thick wall), builds in < 1 s


@pytest.fixture(scope="module")
def home():
    plan = load_floor_plan(HOME)
    from vgnav.io import default_robot_config

    return build_place_model(plan, default_robot_config())


# --- 1. door places leave out the near zone -------------------------------------------------------------------

def _leaves_image_below(robot, post_height_m: float) -> float:
    """Independently of min_post_distance: the horizontal distance under which a post straight ahead of the
    camera (pan 0, the door-servoing tilt) is no longer in the image, found by projecting it through the
    camera model (frames + pinhole) and bisecting on ``in_image``."""
    off = np.asarray(robot.camera.offset_m, float)
    wTc = world_T_camera(0.0, 0.0, 0.0, 0.0, robot.tilt_rad("door_servoing"), off)
    cTw = se3_inverse(wTc)
    K = robot.camera.intrinsics

    def seen(d):
        P = transform_points(cTw, np.array([[off[0] + d, off[1], post_height_m]]))
        return bool(project_points(P, K).in_image[0])

    lo, hi = 1e-3, 50.0
    assert not seen(lo) and seen(hi)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if seen(mid) else (mid, hi)
    return 0.5 * (lo + hi)


def _variant(robot, tilt=None, cy=None):
    out = robot
    if tilt is not None:
        out = dataclasses.replace(out, tilt=dataclasses.replace(out.tilt, door_servoing_rad=tilt))
    if cy is not None:
        K = dataclasses.replace(out.camera.intrinsics, cy_px=cy)
        out = dataclasses.replace(out, camera=dataclasses.replace(out.camera, intrinsics=K))
    return out


@pytest.mark.parametrize("tilt, cy, height", [
    (None, None, POST_HEIGHT_M),    # the default robot and the world's posts
    (0.1, None, POST_HEIGHT_M),     # pitched down: the top edge comes lower, the post leaves it farther off
    (-0.1, None, POST_HEIGHT_M),    # pitched up
    (None, 180.0, POST_HEIGHT_M),   # principal point above the centre: less image above the axis
    (None, None, 0.3),              # a post below the camera leaves the bottom edge
    (0.1, 300.0, 0.3),
])
def test_min_post_distance_is_where_the_post_leaves_the_image(robot, tilt, cy, height):
    r = _variant(robot, tilt, cy)
    assert min_post_distance(r, height) == pytest.approx(_leaves_image_below(r, height), abs=1e-6)


def test_the_default_robots_near_distance_is_shared_by_door_servoing_and_the_door_places(robot):
    world = World(FloorPlan(box(0, 0, 4, 4)))
    h = world.post_height_m
    assert h == POST_HEIGHT_M
    # default camera: 0.5 m high, vertical half-FOV atan(240 / 554.26) = 23.4 deg, tilt 0: 0.25 / tan(23.4 deg)
    K = robot.camera.intrinsics
    by_hand = (h - robot.camera.offset_m[2]) / (K.cy_px / K.fy_px)
    assert by_hand == pytest.approx(0.5774, abs=1e-3)
    assert min_post_distance(robot, h) == pytest.approx(by_hand, rel=1e-9)
    assert min_post_distance(robot, h) == pytest.approx(_leaves_image_below(robot, h), abs=1e-6)
    servo = DoorServoing("door:D1", 0.9, h, robot)
    assert servo.min_post_distance_m == pytest.approx(min_post_distance(robot, h), rel=1e-12)
    # the door places keep farther off than where the post leaves the image
    assert DoorPlaceParams.for_robot(robot).near_m > min_post_distance(robot, h)


def _one_door_plan():
    """Two 4 x 4 m rooms either side of a 0.1 m wall (x 4-4.1), a 1 m opening at y 1.5-2.5; the doorway's
    posts on the left room's face (its normal (-1, 0): the front is the left room)."""
    free = box(0, 0, 4, 4).union(box(4.1, 0, 8.1, 4)).union(box(4.0, 1.5, 4.1, 2.5))
    return FloorPlan(free, (Doorway("D1", (4.0, 1.5), (4.0, 2.5)),))


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_door_place_holds_no_point_within_near_m_of_a_post(robot, side):
    plan = _one_door_plan()
    door = plan.doorways[0]
    params = DoorPlaceParams.for_robot(robot)
    assert params.near_m == pytest.approx(min_post_distance(robot, POST_HEIGHT_M) + 0.1)
    region = door_place_region(plan, door, side, params)
    free_of_near = door_place_region(plan, door, side, dataclasses.replace(params, near_m=0.0))
    assert not region.is_empty
    for post in (door.post_a, door.post_b):
        # the disc is a 128-gon inscribed in the circle: its edges lie at most r (1 - cos(pi / 128)) inside
        assert region.distance(Point(post)) >= params.near_m - 1e-3
        assert free_of_near.distance(Point(post)) < params.near_m - 0.05  # there is something to leave out
    assert free_of_near.area > region.area + 0.005


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_in_door_place_agrees_with_the_region_near_the_posts(robot, side):
    plan = _one_door_plan()
    door = plan.doorways[0]
    params = DoorPlaceParams.for_robot(robot)
    region = door_place_region(plan, door, side, params)
    edge = region.boundary
    checked = inside = 0
    for post in (np.array(door.post_a), np.array(door.post_b)):
        g = np.arange(-1.0, 1.0001, 0.03)
        pts = (post + np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2))
        pts = pts[np.linalg.norm(pts - post, axis=1) <= 1.0]
        for p in pts:
            if edge.distance(Point(p)) < 0.01:
                continue
            want = region.covers(Point(p))
            got = in_door_place(plan, door, side, params, p)
            assert got == want, (p.tolist(), got, want, float(np.linalg.norm(p - post)))
            checked += 1
            inside += want
            if want:
                assert np.linalg.norm(p - door.post_a) >= params.near_m
                assert np.linalg.norm(p - door.post_b) >= params.near_m
    assert checked > 1000 and inside > 50  # both answers were exercised


# --- 2. the simulated sensor sees a doorway's posts from its places ---------------------------------------------

def _uniform(polygon, n, rng):
    x0, y0, x1, y1 = polygon.bounds
    out = np.empty((0, 2))
    while len(out) < n:
        q = rng.uniform([x0, y0], [x1, y1], size=(4 * n, 2))
        out = np.vstack([out, q[shapely.contains_xy(polygon, q[:, 0], q[:, 1])]])
    return out[:n]


def _rim(polygon, n, inset_m=0.01):
    """Points ``inset_m`` inside the place's outline (its visibility edges are where sight is marginal)."""
    ring = polygon.buffer(-inset_m).boundary
    return np.array([ring.interpolate(t, normalized=True).coords[0] for t in np.linspace(0, 1, n, endpoint=False)])


def _door_places(model):
    return [p for p in model.places if p.kind == "door"]


def test_the_posts_are_in_line_of_sight_from_every_door_place(home):
    rng = np.random.default_rng(502)
    world = World(home.plan, landmarks=home.landmarks)
    places = _door_places(home)
    assert {side_of_place(p.id) for p in places} == {1.0, -1.0}
    for p in places:
        door = world.landmark(p.landmark)
        pts = np.vstack([_uniform(p.polygon, 150, rng), _rim(p.polygon, 150)])
        seen = np.array([bool(world.line_of_sight(q, door.sight_points(q)).all()) for q in pts])
        assert seen.mean() >= 0.99, (p.id, float(seen.mean()))


def test_the_sensor_reports_both_posts_from_the_door_places(home, robot):
    """End to end: the robot in a door place, turned so that the bisector of the posts' directions is ahead,
    at the door-servoing tilt: the geometric sensor reports both posts (in the image, in range, not occluded)."""
    rng = np.random.default_rng(292)
    world = World(home.plan, landmarks=home.landmarks)
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    tilt = robot.tilt_rad("door_servoing")
    for p in _door_places(home):
        door = world.landmark(p.landmark)
        pts = _uniform(p.polygon, 60, rng)
        both = []
        for q in pts:
            posts = door.posts_facing(q)[:, :2]
            u = (posts - q) / np.linalg.norm(posts - q, axis=1)[:, None]
            ahead = u[0] + u[1]
            wTc = world_T_camera(q[0], q[1], math.atan2(ahead[1], ahead[0]), 0.0, tilt, robot.camera.offset_m)
            m = sensor.true_measurement(0.0, wTc, attend={door.id})
            both.append(m.point(door.id, 0) is not None and m.point(door.id, 1) is not None)
        assert np.mean(both) >= 0.99, (p.id, float(np.mean(both)))


def test_sight_points_lie_on_the_eyes_side_within_a_centimetre_of_its_face_posts(home):
    world = World(home.plan, landmarks=home.landmarks)
    items = {x.id: x for x in home.landmarks.doorways}
    rng = np.random.default_rng(7)
    for p in _door_places(home):
        side = side_of_place(p.id)
        door = world.landmark(p.landmark)
        face = face_for_side(items[p.landmark], side)
        posts = np.array([face.post_a, face.post_b])
        n = side * door.doorway.normal
        for eye in _uniform(p.polygon, 20, rng):
            sight = door.sight_points(eye)
            assert np.linalg.norm(sight - posts, axis=1).max() <= 0.0101, (p.id, sight.tolist(), posts.tolist())
            if side > 0:  # the front: moved into free space on the front, off the doorway's line
                assert ((sight - posts) @ n).min() > 0.005, (p.id, sight.tolist(), posts.tolist())
                assert ((sight - door.doorway.midpoint) @ n).min() > 0.005
            else:  # never past the back face towards the front
                assert ((sight - posts) @ n).min() >= -1e-9, (p.id, sight.tolist(), posts.tolist())


# --- 3. wall following's line keeps the clearance from obstacles along the wall --------------------------------

ROOM = box(0, 0, 8, 3)
# the ray samples of following_distance lie at 20, 35, 50, 65, 80 % of the wall (x = 1.6, 2.8, 4.0, 5.2, 6.4):
# the pillar stands between two of them, so it is no corridor's opposite wall and only the clearance sees it
PILLAR_BOTTOM = box(3.25, 1.4, 3.55, 1.7)  # near face 1.4 m off the bottom wall y = 0
PILLAR_TOP = box(4.45, 1.3, 4.75, 1.6)     # near face 1.4 m off the top wall y = 3


@pytest.mark.parametrize("start, end, pillar", [((0.0, 0.0), (8.0, 0.0), PILLAR_BOTTOM),
                                                ((8.0, 3.0), (0.0, 3.0), PILLAR_TOP)])
def test_the_followed_line_keeps_the_clearance_from_a_pillar(start, end, pillar):
    free = ROOM.difference(pillar)
    clearance, slack = 0.25, 0.05
    d = following_distance(free, start, end, 1.5, clearance_m=clearance)
    a, b = np.array(start), np.array(end)
    t = (b - a) / np.linalg.norm(b - a)
    n = np.array([-t[1], t[0]])
    s0 = clearance + slack
    line = LineString([a + s0 * t + d * n, b - s0 * t + d * n])
    assert line.distance(pillar) >= clearance - 1e-9
    assert free.covers(line) and free.boundary.distance(line) >= clearance - 1e-9
    assert d < 1.5
    # not shrunk further than the pillar needs (its near face 1.4 m off: 1.15 m keeps 0.25 m; steps of 5 cm)
    assert d >= 1.1 - 1e-9
    # the desired line itself would pass 0.1 m from the pillar
    assert LineString([a + s0 * t + 1.5 * n, b - s0 * t + 1.5 * n]).distance(pillar) < clearance
    assert following_distance(free, start, end, 1.5) == pytest.approx(1.5)


@pytest.mark.parametrize("start, end", [((0.0, 0.0), (8.0, 0.0)), ((8.0, 3.0), (0.0, 3.0))])
def test_without_a_pillar_the_desired_distance_stays(start, end):
    assert following_distance(ROOM, start, end, 1.5, clearance_m=0.25) == pytest.approx(1.5)
    assert following_distance(ROOM, start, end, 1.5) == pytest.approx(1.5)


# --- 4. a last stretch after an odometry move stays within the odometry limit -----------------------------------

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
