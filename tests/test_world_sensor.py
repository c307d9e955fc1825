"""The simulated world and the geometric sensor."""

import dataclasses
import math

import numpy as np
import pytest
import shapely
from free_points import MAPS, free_points
from shapely.geometry import LineString, Polygon, box

from vgnav import FloorPlan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.floorplan.loaders import load_floor_plan
from vgnav.platform import world_T_camera
from vgnav.platform.floor import image_line_of_floor_line
from vgnav.sim.geometric_sensor import GeometricSensor, SensorNoise
from vgnav.sim.scenarios import door_scenario, wall_scenario
from vgnav.sim.world import World
from vgnav.vision.camera import project_points
from vgnav.vision.lines import nearest_line_representation


def test_walls_have_free_space_on_their_left():
    sc = wall_scenario()
    for wall in sc.world.walls:
        mid = 0.5 * (wall.start + wall.end)
        assert sc.world.plan.contains(*(mid + 0.01 * wall.normal))
        assert not sc.world.plan.contains(*(mid - 0.01 * wall.normal)) or sc.world.plan.free_space.boundary.distance(
            __import__("shapely").geometry.Point(*(mid - 0.01 * wall.normal))) < 0.02
    face = sc.world.landmark(sc.wall_id)
    np.testing.assert_allclose(face.start, [0, -1.5])
    np.testing.assert_allclose(face.end, [12, -1.5])


def test_door_landmark_and_line_of_sight():
    sc = door_scenario(1.0, post_height_m=0.75)
    door = sc.world.landmark("door:D1")
    np.testing.assert_allclose(door.posts, [[0, -0.5, 0.75], [0, 0.5, 0.75]])
    np.testing.assert_allclose(door.doorway.normal, [-1, 0])  # the front is the near side
    seen = sc.world.line_of_sight((-2.0, 0.0), door.posts[:, :2])
    assert seen.all()
    # from the far room, close to the wall and off the axis, the near-face posts are hidden
    assert not sc.world.line_of_sight((0.2, 3.0), door.posts[:, :2]).any()
    # but through the opening one can be seen from farther back
    assert sc.world.line_of_sight((1.0, 3.0), door.posts[:, :2]).tolist() == [True, False]


def test_clearance():
    sc = wall_scenario()
    assert sc.world.clearance_m(5.0, 0.0, 0.2) == pytest.approx(1.3)
    assert sc.world.clearance_m(5.0, -1.4, 0.2) == pytest.approx(-0.1)


def sensor_for(world, robot, **noise):
    return GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m, SensorNoise(**noise),
                           np.random.default_rng(5))


@pytest.mark.parametrize("pose", [(2.0, 0.0, 0.0, 0.0), (3.0, 0.4, -0.3, 0.2), (6.0, -0.6, 0.2, -0.4),
                                  (4.0, 0.8, -1.2, 0.9)])
def test_measured_wall_line_matches_the_analytic_projection(robot, pose):
    """(rho, theta) of the sensor equals the projection of the wall's floor line y = -1.5 through the pinhole."""
    sc = wall_scenario()
    x, y, th, pan = pose
    tilt = robot.tilt_rad("wall_following")
    m = sensor_for(sc.world, robot).measure(0.0, world_T_camera(x, y, th, pan, tilt, robot.camera.offset_m))
    line = m.line(sc.wall_id)
    assert line is not None
    # the wall line in the base frame, then through the camera model
    c, s = math.cos(th), math.sin(th)
    to_base = lambda p: np.array([c * (p[0] - x) + s * (p[1] - y), -s * (p[0] - x) + c * (p[1] - y)])
    rho, theta = image_line_of_floor_line(to_base((0.0, -1.5)), to_base((12.0, -1.5)), pan, tilt, robot.camera.offset_m)
    got = nearest_line_representation(line.rho, line.theta, rho, theta)
    assert got == pytest.approx((rho, theta), abs=1e-9)
    # the reported end points are inside the image and on that line
    K = robot.camera.intrinsics
    assert np.all(K.in_image(line.ends_xy, margin_px=-1e-6))
    assert np.abs(line.ends_xy @ [math.cos(theta), math.sin(theta)] - rho).max() < 1e-9


def test_partly_occluded_wall_reports_its_visible_part(robot):
    """A pillar hides the middle of a wall: the sensor reports the longest visible part, ending at the shadow."""
    floor = box(-5, -5, 15, 5)
    pillar = box(3.45, -2.05, 3.65, -1.85)
    plan = FloorPlan(Polygon(floor.exterior.coords, [pillar.exterior.coords]))
    world = World(plan)
    # the wall y = -5 (the floor's bottom edge); camera at (2, 0) looking right-forward and down
    wall = world.wall_along((-5, -5), (15, -5))
    tilt = robot.tilt_rad("wall_following")
    wTc = world_T_camera(2.0, 0.0, math.radians(-60), 0.0, tilt, robot.camera.offset_m)
    m = sensor_for(world, robot).measure(0.0, wTc)
    line = m.line(wall.id)
    assert line is not None
    # back on the floor, the visible ends: the shadow of the pillar's corners from the eye
    from vgnav.platform.floor import floor_points_from_image

    q = floor_points_from_image(line.ends_xy, 0.0, tilt, robot.camera.offset_m)
    c, s = math.cos(math.radians(-60)), math.sin(math.radians(-60))
    ends_w = np.array([[2.0 + c * p[0] - s * p[1], s * p[0] + c * p[1]] for p in q])
    np.testing.assert_allclose(ends_w[:, 1], -5.0, atol=1e-6)
    # the pillar's shadow seen from (2, 0) spans the rays through its extreme corners, cast on the line the
    # sensor's sight lines go to (wall_inset_m off the wall, into the room)
    inset = GeometricSensor.wall_inset_m
    corners = np.asarray(pillar.exterior.coords)[:4]
    hits = 2.0 + (corners[:, 0] - 2.0) * (5.0 - inset) / (-corners[:, 1])
    shadow = [hits.min(), hits.max()]
    assert 4.0 < shadow[0] < shadow[1] < 9.0  # in view and in range
    xs = sorted(ends_w[:, 0])
    assert any(abs(x - sh) < 2e-3 for x in xs for sh in shadow)
    assert not (shadow[0] + 0.01 < xs[0] < shadow[1] - 0.01 or shadow[0] + 0.01 < xs[1] < shadow[1] - 0.01)


def test_range_limit_and_behind(robot):
    sc = wall_scenario()
    tilt = robot.tilt_rad("wall_following")
    short = dataclasses.replace(robot.camera, max_range_m=1.0)
    sensor = GeometricSensor(sc.world, robot.camera.intrinsics, short.max_range_m)
    assert sensor.measure(0.0, world_T_camera(2.0, 0.0, 0.0, 0.0, tilt, robot.camera.offset_m)).line(sc.wall_id) is None
    # facing away from the wall, the line is behind the camera
    far = sensor_for(sc.world, robot).measure(0.0, world_T_camera(2.0, 0.0, math.pi / 2, 0.0, tilt, robot.camera.offset_m))
    assert far.line(sc.wall_id) is None


def test_posts_seen_and_hidden(robot):
    sc = door_scenario(0.9, post_height_m=0.75)
    s = sensor_for(sc.world, robot)
    m = s.measure(0.0, world_T_camera(-2.0, 0.0, 0.0, 0.0, 0.0, robot.camera.offset_m))
    assert m.point("door:D1", 0) is not None and m.point("door:D1", 1) is not None
    # post A (y = -0.45) lies to the right: its image x is positive
    assert m.point("door:D1", 0).xy[0] > 0 > m.point("door:D1", 1).xy[0]
    m = s.measure(0.0, world_T_camera(-2.0, 0.0, math.pi, 0.0, 0.0, robot.camera.offset_m))
    assert m.points == ()


def test_noise_is_seeded_and_has_the_asked_spread(robot):
    sc = door_scenario(0.9, post_height_m=0.75)
    wTc = world_T_camera(-2.0, 0.1, 0.05, 0.0, 0.0, robot.camera.offset_m)
    clean = sensor_for(sc.world, robot).measure(0.0, wTc).point("door:D1", 0).uv

    def draws(seed):
        s = GeometricSensor(sc.world, robot.camera.intrinsics, 10.0, SensorNoise(pixel_sigma_px=2.0),
                            np.random.default_rng(seed))
        return np.array([s.measure(0.0, wTc).point("door:D1", 0).uv for _ in range(200)])

    a, b = draws(1), draws(1)
    np.testing.assert_array_equal(a, b)
    assert np.std(a - clean, axis=0) == pytest.approx([2.0, 2.0], rel=0.2)
    assert not np.array_equal(a, draws(2))


def test_latency_and_dropped_frames(robot):
    sc = door_scenario(0.9, post_height_m=0.75)
    poses = [world_T_camera(-2.0, 0.0, 0.0, 0.0, 0.0, robot.camera.offset_m),
             world_T_camera(-1.9, 0.0, 0.0, 0.0, 0.0, robot.camera.offset_m),
             world_T_camera(-1.8, 0.0, 0.0, 0.0, 0.0, robot.camera.offset_m)]
    late = GeometricSensor(sc.world, robot.camera.intrinsics, 10.0, SensorNoise(latency_frames=2))
    out = [late.measure(float(t), p) for t, p in enumerate(poses)]
    assert out[0] is None and out[1] is None and out[2].t_s == 0.0  # the frame captured two periods ago
    lossy = GeometricSensor(sc.world, robot.camera.intrinsics, 10.0, SensorNoise(drop_probability=0.5),
                            np.random.default_rng(0))
    got = [lossy.measure(0.0, poses[0]) for _ in range(200)]
    assert 0.38 < sum(m is None for m in got) / 200 < 0.62


@pytest.mark.parametrize("d", [1.0, 1.5, 2.5])
def test_measured_wall_line_matches_the_closed_form(robot, d):
    """Aligned at distance d from a wall on the right, camera at height h pitched down by phi, pan 0:
    the interpretation plane's normal is (h, -d cos phi, -d sin phi), so
    rho = d sin(phi) / sqrt(h^2 + d^2 cos^2 phi) and theta = atan2(-d cos(phi), h)."""
    sc = wall_scenario(distance_m=d)
    tilt, h = robot.tilt_rad("wall_following"), robot.camera.offset_m[2]
    m = sensor_for(sc.world, robot).measure(0.0, world_T_camera(4.0, 0.0, 0.0, 0.0, tilt, robot.camera.offset_m))
    line = m.line(sc.wall_id)
    k = math.sqrt(h * h + d * d * math.cos(tilt) ** 2)
    assert (line.rho, line.theta) == pytest.approx((d * math.sin(tilt) / k, math.atan2(-d * math.cos(tilt), h)), abs=1e-9)


def test_world_from_landmarks_reports_the_place_graphs_ids_and_blocks_a_door():
    from vgnav.floorplan import load_floor_plan
    from vgnav.floorplan.landmarks import extract_landmarks

    plan = load_floor_plan("default")
    lm = extract_landmarks(plan)
    world = World(plan, landmarks=lm)
    assert [w.id for w in world.walls] == [w.id for w in lm.walls]
    assert [d.id for d in world.doors] == [d.id for d in lm.doorways]
    w12 = world.landmark("wall:W12")
    assert np.allclose(w12.start, lm.walls[11].start) and np.allclose(w12.end, lm.walls[11].end)
    # free space lies left of every wall, as the sensor expects
    for w in world.walls:
        mid = 0.5 * (w.start + w.end) + 0.05 * w.normal
        assert plan.free_space.covers(shapely.geometry.Point(mid)), w.id
    # a blocked door: the panel stops sight through the opening and a robot in it touches the panel
    d1 = world.landmark("door:D1").doorway
    n = d1.normal
    a, b = d1.midpoint + 1.0 * n, d1.midpoint - 1.0 * n
    assert world.line_of_sight(a, [b])[0]
    blocked = world.block_door("door:D1")
    assert not blocked.line_of_sight(a, [b])[0]
    assert blocked.clearance_m(*d1.midpoint, 0.2) < 0 < world.clearance_m(*d1.midpoint, 0.2)


def test_the_camera_sees_the_face_of_a_thick_wall_on_its_side():
    from vgnav.floorplan import load_floor_plan
    from vgnav.floorplan.landmarks import extract_landmarks

    plan = load_floor_plan("default")
    world = World(plan, landmarks=extract_landmarks(plan))
    d1 = world.landmark("door:D1")
    assert d1.faces is not None and d1.thickness_m == pytest.approx(0.15, abs=0.02)
    n, m = d1.doorway.normal, d1.doorway.midpoint
    for side in (1.0, -1.0):
        posts = d1.posts_facing(m + 2.0 * side * n)
        face_mid = posts[:, :2].mean(axis=0)
        assert (face_mid - m) @ (side * n) >= -1e-9  # the face on the viewer's side
        assert (posts[1, :2] - posts[0, :2]) @ d1.doorway.direction > 0  # oriented like the doorway


# --- sight, clearance and door posts against shapely and each door alone --------------------------------------



@pytest.mark.parametrize("path", MAPS)
def test_sight_lines_and_triangles_agree_with_shapely(path):
    world = World(load_floor_plan(path))
    fs, rng = world.plan.free_space, np.random.default_rng(7)
    x0, y0, x1, y1 = fs.bounds
    blocked_lines = blocked_triangles = 0
    for eye in free_points(world.plan, rng, 25):
        targets = rng.uniform([x0, y0], [x1, y1], (40, 2))
        d = eye - targets
        dist = np.linalg.norm(d, axis=1)
        pulled = targets + d * (np.minimum(1e-3, 0.5 * dist) / dist)[:, None]
        lines = shapely.linestrings(np.stack([np.broadcast_to(eye, targets.shape), pulled], axis=1))
        expected = ~shapely.intersects(lines, _obstacles(world))
        np.testing.assert_array_equal(world.line_of_sight(eye, targets), expected)
        blocked_lines += int((~expected).sum())
        for a, b in zip(targets[::2], targets[1::2]):
            tri = shapely.polygons([eye, a, b, eye])
            expected_clear = not shapely.intersects(tri, _obstacles(world))
            assert world.sees_whole_segment(eye, a, b) == expected_clear
            blocked_triangles += not expected_clear
    assert 0 < blocked_lines < 25 * 40 and 0 < blocked_triangles < 25 * 20  # both answers occur


def _obstacles(world):
    """The world's obstacles as one shapely geometry: the free space's boundary and the panels."""
    return shapely.union_all([world.plan.free_space.boundary, *world.blocks])


def test_a_pillar_inside_the_sight_triangle_blocks_it():
    room = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)], [[(4, 4.5), (4, 5.5), (5, 5.5), (5, 4.5)]])
    world = World(FloorPlan(room, ()))
    assert not world.sees_whole_segment((1.0, 5.0), (9.0, 2.0), (9.0, 8.0))  # the pillar lies inside: no side crossed
    assert world.sees_whole_segment((1.0, 5.0), (9.0, 8.0), (9.0, 9.0))


@pytest.mark.parametrize("path", MAPS)
def test_clearance_agrees_with_shapely_inside_and_out_and_with_a_panel(path):
    world = World(load_floor_plan(path))
    x0, y0, x1, y1 = world.plan.free_space.bounds
    c = world.plan.free_space.representative_point()
    blocked = world.block_door(world.doors[0].id) if world.doors else world.with_blocks(
        [LineString([(c.x - 0.5, c.y), (c.x + 0.5, c.y)])])
    x0, y0, x1, y1 = world.plan.free_space.bounds
    rng = np.random.default_rng(5)
    outside = 0
    for w in (world, blocked):
        for p in rng.uniform([x0 - 1, y0 - 1], [x1 + 1, y1 + 1], (300, 2)):
            q = shapely.Point(p)
            d = _obstacles(w).distance(q)
            expected = (d if w.plan.free_space.covers(q) else -d) - 0.2
            assert w.clearance_m(p[0], p[1], 0.2) == pytest.approx(expected, abs=1e-12)
            outside += expected < -0.2
    assert 0 < outside < 600
    if world.doors:
        door = world.doors[0].doorway
        mid = 0.5 * (np.asarray(door.post_a) + np.asarray(door.post_b))
    else:
        mid = np.array([c.x + 0.2, c.y])
    assert blocked.clearance_m(*mid) == pytest.approx(0.0, abs=1e-9)  # on the panel
    assert world.clearance_m(*mid) > 0.3


@pytest.mark.parametrize("path", MAPS)
def test_the_doors_posts_projected_together_are_each_doors_own(path, robot):
    """The sensor's door posts (all doors at once, :meth:`World.door_sides`) against each door projected alone
    from its face on the eye's side, seen within range and in sight (thick walls' faces included)."""
    plan = load_floor_plan(path)
    world = World.for_robot(plan, robot, extract_landmarks(plan))
    sensor = GeometricSensor.for_robot(world, robot)
    rng, compared = np.random.default_rng(2), 0
    for eye in free_points(plan, rng, 150):
        wTc = world_T_camera(eye[0], eye[1], rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1), rng.uniform(0, 0.3),
                             robot.camera.offset_m)
        cTw, e = np.linalg.inv(wTc), wTc[:3, 3]
        expected = []
        for door in world.doors:
            posts = door.posts_facing(e[:2])
            proj = project_points(posts @ cTw[:3, :3].T + cTw[:3, 3], sensor.intrinsics)
            ok = proj.in_image & (np.linalg.norm(posts - e, axis=1) <= sensor.max_range_m)
            ok &= world.line_of_sight(e[:2], door.sight_points(e[:2]))
            expected += [(door.id, int(i), proj.uv[i]) for i in np.flatnonzero(ok)]
        got = sensor.true_measurement(0.0, wTc).points
        assert [(p.landmark_id, p.index) for p in got] == [x[:2] for x in expected]
        for p, x in zip(got, expected):
            np.testing.assert_allclose(p.uv, x[2], atol=1e-9)
        compared += len(got)
    assert compared > 20
