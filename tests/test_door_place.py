"""Doorway places against a direct point-wise test of their definition."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, box

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.floorplan.loaders import load_floor_plan
from vgnav.floorplan.model import POST_HEIGHT_M
from vgnav.io import default_robot_config
from vgnav.places import horopter, visual_angle
from vgnav.places.build import build_place_model
from vgnav.places.door_place import (DoorPlaceParams, door_place_region, face_for_side, in_door_place,
                                     side_of_place)
from vgnav.places.horopter import min_post_distance
from vgnav.platform import world_T_camera
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.world import World


@pytest.mark.parametrize("alpha_deg", [10, 30, 60, 100])
def test_every_point_of_a_horopter_sees_the_door_under_its_angle(alpha_deg):
    """Inscribed angles: on the side of n the arc sees AB under alpha, on the other side under pi - alpha."""
    a, b, n = np.array([1.0, 2.0]), np.array([2.0, 2.5]), np.array([-0.5, 1.0]) / math.hypot(0.5, 1.0)
    alpha = math.radians(alpha_deg)
    c, r = horopter(a, b, alpha, n)
    m = 0.5 * (a + b)
    checked = 0
    for t in np.linspace(0, 2 * math.pi, 181):
        p = c + r * np.array([math.cos(t), math.sin(t)])
        if min(np.linalg.norm(p - a), np.linalg.norm(p - b)) < 1e-3:
            continue
        expected = alpha if (p - m) @ n > 0 else math.pi - alpha
        assert visual_angle(p, a, b) == pytest.approx(expected, abs=1e-9)
        checked += 1
    assert checked > 170


@pytest.fixture(scope="module")
def office():
    return load_floor_plan("default")


@pytest.mark.parametrize("name", ["D1", "D2", "D3", "D4", "D5"])
@pytest.mark.parametrize("side", [1.0, -1.0])
def test_place_agrees_with_the_pointwise_definition(office, robot, name, side):
    """2000 samples in the bounding box of the place united with the range discs clipped to free space,
    leaving out a 1 cm band around the place's boundary: disagreement at most 1 % of the place's area."""
    door = office.doorway(name)
    params = DoorPlaceParams.for_robot(robot)
    region = door_place_region(office, door, side, params)
    assert not region.is_empty
    window = region.union(Point(door.midpoint).buffer(params.range_m).intersection(office.free_space))
    x0, y0, x1, y1 = window.bounds
    rng = np.random.default_rng(hash((name, side)) % 2**32)
    n = bad = 0
    while n < 2000:
        q = rng.uniform([x0, y0], [x1, y1])
        if region.boundary.distance(Point(q)) < 0.01:
            continue
        n += 1
        bad += region.covers(Point(q)) != in_door_place(office, door, side, params, q)
    box_area = (x1 - x0) * (y1 - y0)
    assert bad / n * box_area <= 0.01 * region.area


def test_place_shrinks_with_the_robot_and_the_range(office, robot):
    door = office.doorway("D2")
    params = DoorPlaceParams.for_robot(robot)
    big = door_place_region(office, door, 1.0, dataclasses.replace(params, clearance_m=0.1))
    small = door_place_region(office, door, 1.0, dataclasses.replace(params, clearance_m=0.3))
    near = door_place_region(office, door, 1.0, dataclasses.replace(params, range_m=2.0))
    assert small.area < big.area and small.difference(big).area < 1e-9
    assert near.area < big.area


def test_each_side_uses_the_posts_of_its_own_face(office, robot):
    """On the bare outline the doorways are found with both faces of the 0.15 m wall; the room side's place
    is built on the room face's corners, the corridor side's on the corridor face's."""
    from vgnav.floorplan import FloorPlan
    from vgnav.floorplan.landmarks import extract_landmarks
    from vgnav.places.door_place import door_places, face_for_side

    bare = FloorPlan(office.free_space, ())
    found = extract_landmarks(bare).doorways
    d2 = next(d for d in found if abs(d.doorway.midpoint[0] - 10.45) < 0.1)
    ys = sorted({round(face_for_side(d2, s).post_a[1], 3) for s in (1.0, -1.0)})
    assert ys == [4.9, 5.05]
    places = {p.id: p for p in door_places(bare, DoorPlaceParams.for_robot(robot), found)}
    room_side = [p for pid, p in places.items() if pid.startswith(d2.id) and p.polygon.centroid.y < 4.9]
    corridor_side = [p for pid, p in places.items() if pid.startswith(d2.id) and p.polygon.centroid.y > 5.05]
    assert room_side and corridor_side


def test_door_place_params_come_from_the_robot(robot):
    """The visual angles are the strategy configuration's (the largest capped by what fits the image)."""
    from vgnav.places.horopter import door_visual_angles, largest_visual_angle

    p = DoorPlaceParams.for_robot(robot)
    assert p.alpha_min_rad == robot.strategies.min_visual_angle_rad
    assert p.alpha_max_rad == door_visual_angles(robot)[0] <= robot.strategies.max_visual_angle_rad
    assert (p.clearance_m, p.range_m) == (robot.base.radius_m + robot.base.safety_margin_m, robot.camera.max_range_m)
    tilted = dataclasses.replace(robot, tilt=dataclasses.replace(robot.tilt, door_servoing_rad=math.radians(30)))
    fits = largest_visual_angle(robot.camera.intrinsics.hfov_rad, math.radians(30))
    assert DoorPlaceParams.for_robot(tilted).alpha_max_rad == pytest.approx(fits) and fits < math.radians(60)


def test_overrides_replace_the_robots_values_for_one_command(robot):
    from vgnav.errors import ConfigError
    from vgnav.places.build import with_overrides
    from vgnav.vision.camera import CameraIntrinsics

    wide = with_overrides(robot, hfov_rad=math.radians(90.0), max_visual_angle_rad=math.radians(80.0), range_m=5.0)
    K, K0 = wide.camera.intrinsics, robot.camera.intrinsics
    assert K.hfov_rad == pytest.approx(math.radians(90.0)) and K.fx_px == pytest.approx(320.0)
    assert (K.cx_px, K.cy_px, K.fy_px / K.fx_px) == (K0.cx_px, K0.cy_px, pytest.approx(K0.fy_px / K0.fx_px))
    p = DoorPlaceParams.for_robot(wide)
    assert (p.alpha_max_rad, p.range_m) == (pytest.approx(math.radians(80.0)), 5.0)
    assert wide.strategies.stop_before_m == robot.strategies.stop_before_m and with_overrides(robot) == robot
    # an off-centre principal point keeps its place; the field of view is still the one asked for
    off = dataclasses.replace(robot, camera=dataclasses.replace(robot.camera, intrinsics=CameraIntrinsics(640, 480, 500, 510, 300, 250)))
    K = with_overrides(off, hfov_rad=math.radians(70.0)).camera.intrinsics
    assert K.hfov_rad == pytest.approx(math.radians(70.0)) and (K.cx_px, K.fy_px / K.fx_px) == (300, pytest.approx(510 / 500))
    with pytest.raises(ConfigError, match="door_setpoint_margin"):
        with_overrides(robot, min_visual_angle_rad=math.radians(55.0))


def test_a_door_place_is_where_the_way_to_its_setpoint_is_clear(robot):
    """0a1b29db's corridor doorways: the places built with door servoing's setpoint hold only poses whose
    straight way to it keeps the clearance (the point-wise definition agrees on 1500 samples, up to 1 %
    of the area), and lose what lies round a jamb."""
    from vgnav.floorplan.landmarks import ExtractionParams, extract_landmarks
    from vgnav.places.door_place import door_pass, face_for_side

    plan = load_floor_plan(Path(__file__).parent / "data" / "maps" / "0a1b29dba355df2ab02630133187bfab.json")
    params = DoorPlaceParams.for_robot(robot)
    assert params.setpoint_angle_rad is not None
    shrunk = plan.free_space.buffer(-params.clearance_m)
    lost = 0.0
    for item in extract_landmarks(plan, ExtractionParams.for_robot(robot)).doorways[:4]:
        for side in (1.0, -1.0):
            door = face_for_side(item, side)
            way = door_pass(item, side, params.setpoint_angle_rad, params.pass_m, shrunk)
            if way is None:
                continue
            free = door_place_region(plan, door, side, params, shrunk=shrunk)
            region = door_place_region(plan, door, side, params, way.setpoint, shrunk)
            assert region.difference(free).area < 1e-9
            lost += free.area - region.area
            if region.is_empty:
                continue
            x0, y0, x1, y1 = free.bounds
            rng = np.random.default_rng(7)
            n = bad = 0
            while n < 1500:
                q = rng.uniform([x0, y0], [x1, y1])
                if region.boundary.distance(Point(q)) < 0.01:
                    continue
                n += 1
                bad += region.covers(Point(q)) != in_door_place(plan, door, side, params, q, way.setpoint)
            assert bad / n * (x1 - x0) * (y1 - y0) <= 0.01 * region.area, (item.id, side)
    assert lost > 0.1  # some of these places reached round a jamb


def test_a_corridor_meeting_the_opening_square_on_offers_no_rendered_place(robot):
    """A corridor 1.2 m wide runs into a room's wall: from the room the posts are framed on the room's wall,
    from the corridor the side walls meet the opening square on and carry no frame. The rendered sensor's
    door places keep the room side only; the geometric sensor's fiducials keep both."""
    from vgnav.floorplan import Doorway, FloorPlan
    from vgnav.floorplan.door_frame import posts_framed
    from vgnav.perception.camera_models import robot_for_sensor

    door = Doorway("D", (1.8, 3.1), (3.0, 3.1))  # normal +y: the front side is the room
    plan = FloorPlan.from_rings([(0, 3.1), (1.8, 3.1), (1.8, 0), (3.0, 0), (3.0, 3.1), (5, 3.1), (5, 6), (0, 6)],
                                doorways=[door])
    assert posts_framed(plan, door, 1.0) and not posts_framed(plan, door, -1.0)
    for sensor, corridor_place in (("geometric", True), ("rendered", False)):
        params = DoorPlaceParams.for_robot(robot_for_sensor(robot, sensor))
        assert not door_place_region(plan, door, 1.0, params).is_empty
        assert door_place_region(plan, door, -1.0, params).is_empty != corridor_place
        assert in_door_place(plan, door, -1.0, params, (2.4, 1.5)) == corridor_place


# --- door places leave out the near zone round each post ------------------------------------------------------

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


# --- the sensor sees a doorway's posts from its places --------------------------------------------------------

HOME = Path(__file__).parent / "data" / "maps" / "9ce9ab501a92ac343ab5f176545881c5.json"  # three doorways (one through a thick wall), builds in < 1 s


@pytest.fixture(scope="module")
def home():
    plan = load_floor_plan(HOME)
    return build_place_model(plan, default_robot_config())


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
