"""Recognition without ids (vgnav.perception.recognition, vgnav.vision.association): rendered images, detected
features, landmarks named by prediction and gating, and the strategies closing the loop on them."""

import json
import math

import numpy as np
import pytest
from shapely.geometry import box

from vgnav.errors import ArgumentError, ConfigError
from vgnav.floorplan import Doorway, FloorPlan
from vgnav.io import default_robot_config
from vgnav.geometry.se3 import transform_points
from vgnav.platform.frames import world_T_camera
from vgnav.robot import robot_config_from_mapping, robot_config_to_mapping
from vgnav.sim.experiments import door_servoing_run, door_world, wall_following_run
from vgnav.interfaces import Reason
from vgnav.navigation.localization import PoseUncertainty
from vgnav.perception.camera_models import NARROW_DOOR_M, floor_contact_tilt_rad, rendered_camera, robot_for_sensor
from vgnav.places.horopter import door_visual_angles, setpoint_distance
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.sensors import RecognitionProbe, rendered_recognition, true_post_height_m
from vgnav.sim.world import World
from vgnav.strategies.door_servoing import DoorServoingParams
from vgnav.vision.camera import project_points

OFF = PoseUncertainty(sigma_xy_m=0.1, sigma_theta_rad=math.radians(5.0 / 3.0), xy_per_m=0.0, theta_per_m=0.0)


@pytest.fixture(scope="module")
def robot():
    return rendered_camera(robot_for_sensor(default_robot_config(), "rendered"), 320, 240)


def two_doors_world(robot):
    near, far = box(-6.0, -4.0, 0.0, 4.0), box(0.1, -4.0, 6.1, 4.0)
    free = near.union(box(0.0, -1.2, 0.1, -0.3)).union(box(0.0, 0.3, 0.1, 1.2)).union(far)
    plan = FloorPlan(free, (Doorway("D1", (0.0, -1.2), (0.0, -0.3)), Doorway("D2", (0.0, 0.3), (0.0, 1.2))),
                     name="two doors")
    return World(plan, post_height_m=true_post_height_m(robot))


def recognise(robot, world, pose, belief, attend=None, uncertainty=None):
    tilt = robot.tilt_rad("door_servoing")
    rec = RecognitionProbe(world, robot, seed=3, uncertainty=uncertainty)
    rec.follow(world_T_camera(*belief, tilt, robot.camera.offset_m))
    return rec.measure(world_T_camera(*pose, tilt, robot.camera.offset_m), attend)


def truth(robot, world, pose, door_id):
    tilt = robot.tilt_rad("door_servoing")
    m = GeometricSensor(world, robot.camera.intrinsics, 10.0).true_measurement(
        0.0, world_T_camera(*pose, tilt, robot.camera.offset_m))
    return np.array([m.point(door_id, 0).uv, m.point(door_id, 1).uv])


def test_the_rendered_robot_looks_down_for_the_posts_feet_and_says_so_in_its_configuration():
    base = default_robot_config()
    r = robot_for_sensor(base, "rendered")
    tilt = floor_contact_tilt_rad(base)
    assert r.tilt_rad("door_servoing") == pytest.approx(tilt) and tilt > base.tilt_rad("door_servoing")
    # the tilt's promise (docs/design.md): the floor at a narrow door's setpoint, over the post guard's margin,
    # stays in the image (projected through the camera model); a degree less and it is below the bottom edge
    margin = DoorServoingParams.__dataclass_fields__["post_distance_margin"].default
    near = setpoint_distance(NARROW_DOOR_M, door_visual_angles(base)[1]) / margin
    off = np.asarray(base.camera.offset_m, float)

    def floor_seen(t):
        cTw = np.linalg.inv(world_T_camera(0.0, 0.0, 0.0, 0.0, t, off))
        floor = transform_points(cTw, [[off[0] + near, off[1], 0.0]])
        return bool(project_points(floor, base.camera.intrinsics).in_image[0])
    assert floor_seen(tilt) and not floor_seen(tilt - math.radians(1.0))
    assert r.tilt_rad("wall_following") == base.tilt_rad("wall_following")
    assert r.door_post_height_m == 0.0 and base.door_post_height_m == pytest.approx(0.75)
    assert r.perception.posts_framed and not base.perception.posts_framed
    mapping = robot_config_to_mapping(r)
    assert mapping["perception"] == {"sensor": "rendered"} and "perception" not in robot_config_to_mapping(base)
    assert robot_config_from_mapping(mapping, "x.yaml").sensor == "rendered"
    with pytest.raises(ConfigError, match="perception.sensor"):
        robot_config_from_mapping({"perception": {"sensor": "lidar"}}, "x.yaml")
    with pytest.raises(ArgumentError, match="rendered camera"):
        robot_for_sensor(r, "geometric")


def test_two_identical_doors_are_each_named_right_from_the_true_pose(robot):
    world = two_doors_world(robot)
    pose = (-3.0, 0.2, math.radians(-4.0), 0.0)
    m = recognise(robot, world, pose, pose)
    for door in ("door:D1", "door:D2"):
        found = np.array([m.point(door, 0).uv, m.point(door, 1).uv])
        assert np.max(np.linalg.norm(found - truth(robot, world, pose, door), axis=1)) < 1.5


@pytest.mark.parametrize("shift_y", [0.3, -0.3])
def test_a_door_predicted_onto_its_twin_is_never_named_as_the_twin(robot, shift_y):
    """The belief 0.3 m sideways and 5 deg turned: a door's gate reaches its twin's posts; it comes out right or
    ambiguous, never with the other door's posts."""
    world = two_doors_world(robot)
    pose = (-3.6, 0.1, math.radians(2.0), 0.0)
    belief = (pose[0], pose[1] + shift_y, pose[2] + math.copysign(math.radians(5.0), shift_y), 0.0)
    m = recognise(robot, world, pose, belief, uncertainty=OFF)
    named = 0
    for door in ("door:D1", "door:D2"):
        p = m.point(door, 0)
        if p is None:
            assert m.why_missing(door) in ("ambiguous", "not_found")
            continue
        found = np.array([p.uv, m.point(door, 1).uv])
        assert np.max(np.linalg.norm(found - truth(robot, world, pose, door), axis=1)) < 3.0
        named += 1
    assert named + sum(m.why_missing(d) == "ambiguous" for d in ("door:D1", "door:D2")) >= 1


def test_doors_whose_gates_each_hold_both_doorways_are_ambiguous_not_guessed(robot):
    """A pose uncertainty of 0.5 m (a 1.5 m gate, the doors' spacing): either door's gate holds both doorways'
    posts, so neither can be told apart from the other by prediction: both ambiguous."""
    world = two_doors_world(robot)
    pose = (-3.6, 0.1, math.radians(2.0), 0.0)
    wide = PoseUncertainty(sigma_xy_m=0.5, sigma_theta_rad=math.radians(1.0), xy_per_m=0.0, theta_per_m=0.0)
    m = recognise(robot, world, pose, (pose[0], pose[1] + 0.3, pose[2] + math.radians(5.0), 0.0), uncertainty=wide)
    assert m.points == ()
    assert m.why_missing("door:D1") == "ambiguous" and m.why_missing("door:D2") == "ambiguous"


def test_a_panel_across_a_doorway_is_not_taken_for_its_opening(robot):
    world = two_doors_world(robot).block_door("door:D1")
    pose = (-3.0, -0.6, 0.0, 0.0)
    m = recognise(robot, world, pose, pose, attend={"door:D1"})
    assert m.point("door:D1", 0) is None and m.why_missing("door:D1") == "not_found"


def test_the_wall_line_is_recognised_within_a_pixel_even_from_a_belief_off_by_a_third_of_a_metre(robot):
    from vgnav.sim.scenarios import wall_scenario

    sc = wall_scenario(distance_m=1.5, post_height_m=0.5)
    tilt = robot.tilt_rad("wall_following")
    pose = (3.0, -0.4, math.radians(-20.0), 0.0)
    wTc = world_T_camera(*pose, tilt, robot.camera.offset_m)
    want = GeometricSensor(sc.world, robot.camera.intrinsics, 10.0).true_measurement(0.0, wTc).line(sc.wall_id)
    for belief, unc in ((pose, None), ((3.2, -0.2, math.radians(-15.0), 0.0), OFF)):
        rec = RecognitionProbe(sc.world, robot, seed=1, uncertainty=unc)
        rec.follow(world_T_camera(*belief, tilt, robot.camera.offset_m))
        got = rec.measure(wTc, {sc.wall_id}).line(sc.wall_id)
        assert got is not None
        assert max(min(np.linalg.norm(e - q) for q in got.ends_uv) for e in want.ends_uv) < 1.5
        assert abs(math.degrees(math.remainder(got.theta - want.theta, math.pi))) < 0.3


def test_a_rendered_door_servoing_run_reaches_its_setpoint_and_passes(robot):
    run = door_servoing_run(robot, (-2.6, 0.6, math.radians(-15.0)), 0.9)
    assert run.episode.status == "succeeded", run.episode.reason
    assert run.metrics["final_position_error_m"] < 0.05 and run.metrics["passed"]
    assert run.episode.contacts == 0
    assert run.episode.measurements[5].segments is not None  # the frames were images, not labelled features


def test_a_rendered_wall_following_run_meets_the_fig4_tolerances(robot):
    run = wall_following_run(robot, -60.0, 0.5)
    m = run.metrics
    assert run.episode.status == "succeeded", run.episode.reason
    assert m["converged_after_m"] is not None and m["converged_after_m"] <= 6.0
    assert m["max_lateral_error_after_m"] < 0.02 and m["max_heading_error_after_deg"] < 1.0
    assert abs(m["stop_error_m"]) < 0.1 and run.wall_end_detected


def test_a_search_for_a_door_the_camera_cannot_find_fails_not_found(robot):
    """The map's doorway is panelled over: the images never show it; the search ends not_found (the labelling
    sensor would say features_lost)."""
    from vgnav.perception.landmark_map import LandmarkMap
    from vgnav.processes.registry import standard_registry
    from vgnav.sim.episode import run_task
    from vgnav.sim.robot import RobotState, SimulatedRobot

    sc = door_world(robot, 0.9)
    world = sc.world.block_door(sc.door_id)
    robot_map = LandmarkMap.for_robot(sc.world.plan, robot, sc.world.landmarks)  # the robot's map knows no panel
    rec = rendered_recognition(world, robot, robot_map=robot_map)
    ep = run_task(world, SimulatedRobot(robot, RobotState(-2.5, 0.3, 0.0)), rec,
                  f"RelPosition({sc.door_id}, 1.0) : Pass({sc.door_id})", standard_registry(robot, robot_map),
                  robot.tilt_rad("door_servoing"), {sc.door_id}, max_time_s=60.0)
    assert ep.status == "failed" and ep.reason == Reason.NOT_FOUND
    assert {i.get("mode") for i in ep.infos} == {"search"}  # it never saw the doorway


def test_servo_door_with_the_rendered_camera_writes_every_frame_it_saw(tmp_path, capsys):
    from vgnav.cli import main

    out = tmp_path / "frames"
    code = main(["servo", "door", "--start", "-2.5,0.5,-10", "--sensor", "rendered", "--image-size", "320x240",
                 "--frames", str(out), "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 0 and summary["status"] == "succeeded"
    frames = sorted(out.glob("frame_*.png"))
    assert len(frames) == summary["steps"] + 1  # one image per tick, the last one included
    import cv2

    assert cv2.imread(str(frames[0])).shape == (240, 320, 3)
    assert not list(tmp_path.glob(".frames.*"))  # the folder it was written in first is gone


@pytest.mark.parametrize("argv, flag", [
    (["servo", "door", "--start", "-2.5,0.5,-10", "--frames", "F"], "--frames"),
    (["servo", "wall", "--heading", "-30", "--offset", "0.5", "--sensor", "rendered", "--image-size", "big"],
     "--image-size"),
])
def test_camera_flags_that_cannot_work_are_refused(tmp_path, capsys, argv, flag, monkeypatch):
    from vgnav.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert flag in err and "Traceback" not in err
    assert not (tmp_path / "F").exists()


def test_the_gate_grows_with_the_pose_uncertainty_and_sums_the_axes(robot):
    from vgnav.vision.association import MIN_GATE, gate_from_uncertainty, image_of

    K = robot.camera.intrinsics
    wTc = world_T_camera(0.0, 0.0, 0.0, 0.0, 0.0, robot.camera.offset_m)
    P = np.array([[3.0, -0.5, 0.0], [3.0, 0.5, 0.0]])
    assert gate_from_uncertainty(P, wTc, K, 0.0, 0.0).px == pytest.approx(MIN_GATE.px)
    turn = gate_from_uncertainty(P, wTc, K, 0.0, math.radians(1.0))
    move = gate_from_uncertainty(P, wTc, K, 0.1, 0.0)
    both = gate_from_uncertainty(P, wTc, K, 0.1, math.radians(1.0))
    assert both.px - MIN_GATE.px == pytest.approx((turn.px - MIN_GATE.px) + (move.px - MIN_GATE.px))
    # a 3 deg turn moves a point 3 m ahead by about fx tan(3 deg) pixels
    assert turn.px - MIN_GATE.px == pytest.approx(K.fx_px * math.tan(math.radians(3.0)), rel=0.1)
    # and the gate holds the image of the points seen from the pose moved by 3 sigma on every axis at once
    moved = world_T_camera(0.3, 0.3, math.radians(3.0), 0.0, 0.0, robot.camera.offset_m)
    assert np.max(np.linalg.norm(image_of(P, moved, K) - image_of(P, wTc, K), axis=1)) <= both.px


def test_a_pair_two_doors_could_be_is_given_to_neither():
    from vgnav.vision.association import Gate, resolve_doors

    p = np.array([[100.0, 50.0], [60.0, 52.0]])
    q = np.array([[220.0, 50.0], [180.0, 52.0]])
    assert resolve_doors({"A": [p], "B": [q]})["A"][1] is None
    assert resolve_doors({"A": [p], "B": [p + 1.0]}) == {"A": (None, "ambiguous"), "B": (None, "ambiguous")}
    assert resolve_doors({"A": [p, q]})["A"] == (None, "ambiguous")
    assert resolve_doors({"A": []})["A"] == (None, "not_found")
    # B saw nothing, but its prediction's gate holds A's pair: A is not named
    gates = {"A": (p, Gate(10.0, 2.0)), "B": (p + 20.0, Gate(40.0, 2.0))}  # 28 px off, inside B's 40 px gate
    assert resolve_doors({"A": [p], "B": []}, gates)["A"][1] == "ambiguous"
    gates["B"] = (p + 20.0, Gate(20.0, 2.0))  # outside B's 20 px gate
    assert resolve_doors({"A": [p], "B": []}, gates)["A"][1] is None


def test_landmarks_seen_where_predicted_keep_the_pose_uncertainty_from_growing_with_odometry(robot):
    """Forty metres of odometry with no landmark would leave gates a metre and more wide, and two identical doors
    1.5 m apart ambiguous; seen where predicted each frame, they confirm the pose and stay named."""
    world = two_doors_world(robot)
    tilt = robot.tilt_rad("door_servoing")
    wTc = world_T_camera(-3.6, 0.1, math.radians(2.0), 0.0, tilt, robot.camera.offset_m)
    stale = RecognitionProbe(world, robot, seed=3)
    stale.follow(wTc, 40.0)
    m = stale.measure(wTc)
    assert m.why_missing("door:D1") == "ambiguous" and m.why_missing("door:D2") == "ambiguous"
    rec = RecognitionProbe(world, robot, seed=3)
    rec.follow(wTc)
    for k in range(41):
        rec.travel_m = float(k)
        m = rec.measure(wTc)
    assert m.point("door:D1", 0) is not None and m.point("door:D2", 0) is not None


def test_the_verticals_vanishing_point_depends_on_the_tilt_alone(robot):
    """Every vertical world line's image runs through ``vertical_vanishing_point``, from any heading and
    position at one tilt."""
    from vgnav.vision.association import image_of, vertical_vanishing_point

    K = robot.camera.intrinsics
    tilt = robot.tilt_rad("door_servoing")
    vps = []
    for x, y, th in ((0.0, 0.0, 0.0), (1.5, -2.0, 2.0), (-3.0, 1.0, -1.0)):
        wTc = world_T_camera(x, y, th, 0.2, tilt, robot.camera.offset_m)
        vp = vertical_vanishing_point(wTc, K)
        vps.append(vp[:2] / vp[2])
        ahead = wTc[:3, 3] + 2.5 * wTc[:3, 2] + 0.4 * wTc[:3, 0]
        uv = image_of(np.array([[ahead[0], ahead[1], 0.0], [ahead[0], ahead[1], 0.4]]), wTc, K)
        d = uv[1] - uv[0]
        n = np.array([-d[1], d[0]]) / np.linalg.norm(d)
        assert abs((vps[-1] - uv[0]) @ n) < 1e-6 * np.linalg.norm(vps[-1] - uv[0])
    assert np.allclose(vps, vps[0])


@pytest.mark.parametrize("width_m, pose", [(0.7, (-0.98, -0.32, 0.3)), (0.7, (-1.08, 0.32, -0.3)),
                                           (1.2, (-1.38, 0.06, 0.0))])
def test_a_doorway_close_up_is_named_right_from_a_belief_off_by_a_third_of_a_metre(robot, width_m, pose):
    """Near a doorway, from a belief 0.3 m and 5 deg off, the gate covers the whole image: the far frame's outer
    edges (the right polarity, on the wrong side) do not make a second pair, and a post predicted outside the
    image is still found where it is (its edge runs to the verticals' vanishing point)."""
    sc = door_world(robot, width_m)
    x, y, th = pose
    belief = (x + 0.3 * math.cos(1.0), y + 0.3 * math.sin(1.0), th + math.radians(5.0))
    want = truth(robot, sc.world, (x, y, th, 0.0), sc.door_id)
    m = recognise(robot, sc.world, (x, y, th, 0.0), (*belief, 0.0), {sc.door_id}, OFF)
    assert m.why_missing(sc.door_id) is None
    got = np.array([m.point(sc.door_id, 0).uv, m.point(sc.door_id, 1).uv])
    assert np.max(np.linalg.norm(got - want, axis=1)) < 2.0


def test_a_doorway_seen_through_a_nearer_ones_opening_does_not_make_the_nearer_one_ambiguous(robot):
    """Two doorways in line, the far one 2.5 m behind the near one and seen through its opening: their images
    are a few pixels apart, but the near pair's feet lie at the near doorway's depth, metres from the far
    one's, so the near doorway is named (was ``ambiguous``: the far one's image gate held the near posts)."""
    from vgnav.vision.association import DepthGate, resolve_doors

    near_room, far_room = box(-6.0, -4.0, 0.0, 4.0), box(0.1, -4.0, 2.6, 4.0)
    free = (near_room.union(box(0.0, -0.45, 0.1, 0.45)).union(far_room).union(box(2.6, -0.45, 2.7, 0.45))
            .union(box(2.7, -4.0, 6.0, 4.0)))
    plan = FloorPlan(free, (Doorway("D1", (0.0, -0.45), (0.0, 0.45)), Doorway("D2", (2.6, -0.45), (2.6, 0.45))),
                     name="doors in line")
    world = World(plan, post_height_m=true_post_height_m(robot))
    pose = (-2.2, 0.05, 0.0, 0.0)
    m = recognise(robot, world, pose, pose, {"door:D1"})
    assert m.why_missing("door:D1") is None
    got = np.array([m.point("door:D1", 0).uv, m.point("door:D1", 1).uv])
    assert np.max(np.linalg.norm(got - truth(robot, world, pose, "door:D1"), axis=1)) < 2.0
    # the depth gate is what tells them apart: without it the same pair is the far door's too
    pair, K = got, robot.camera.intrinsics
    wTc = world_T_camera(*pose, robot.tilt_rad("door_servoing"), robot.camera.offset_m)
    from vgnav.vision.association import Gate
    wide = Gate(60.0, 10.0)
    assert resolve_doors({"a": [pair]}, {"b": (pair + 5.0, wide)})["a"][1] is not None
    assert resolve_doors({"a": [pair]}, {"b": (pair + 5.0, wide, DepthGate(4.7, 0.5))}, wTc, K)["a"][1] is None


def test_doorways_are_looked_for_only_while_one_is_attended(robot):
    """Following a wall (attending it alone) the robot does not look for the doorways ahead: none is tracked and
    fewer pixels are rendered; attending a doorway, both doorways in view compete and the attended one is named
    and tracked."""
    world = two_doors_world(robot)
    tilt = robot.tilt_rad("door_servoing")
    pose = (-3.0, 0.0, 0.0, 0.0)
    wall = next(w.id for w in world.walls if abs(w.start[0]) < 1e-6 or abs(w.end[0]) < 1e-6)
    shaded = {}
    for attend in ({wall}, {wall, "door:D1"}):
        rec = RecognitionProbe(world, robot, seed=3)
        frames = []
        capture = rec.camera.capture
        rec.camera.capture = lambda wTc: frames.append(capture(wTc)) or frames[-1]
        bTc = world_T_camera(*pose, tilt, robot.camera.offset_m)
        rec.follow(bTc)
        m = rec.measure(bTc, frozenset(attend))
        shaded[len(attend)] = frames[0].pixels_shaded
        if "door:D1" in attend:
            assert m.why_missing("door:D1") is None and "door:D1" in rec.recognition._tracks
        else:
            assert not m.points and not any(k.startswith("door:") for k in rec.recognition._tracks)
    assert shaded[1] < shaded[2]


def test_a_tracked_doorway_is_found_again_by_moving_edges_on_its_posts(robot):
    """Door posts predicted 2-3 px off (a tracked doorway): the moving-edge tracker finds both floor contacts within
    a pixel of their projection from the true pose, reading a small part of the frame."""
    from vgnav.perception.recognition import _door_prediction
    from vgnav.vision.association import Gate, depth_gate, tracked_pair

    world = two_doors_world(robot)
    camera = RecognitionProbe(world, robot, seed=1).camera
    K, tilt = robot.camera.intrinsics, robot.tilt_rad("door_servoing")
    found = 0
    for k, pose in enumerate([(-2.5, -0.75, 0.0, 0.0), (-2.0, -0.9, 0.1, 0.0), (-3.0, -1.2, -0.15, 0.1),
                              (-1.5, 0.75, 0.0, 0.0)]):
        door_id = "door:D1" if pose[1] < 0 else "door:D2"
        door = world.landmark(door_id)
        wTc = world_T_camera(*pose, tilt, robot.camera.offset_m)
        frame = camera._renderer.frame(wTc, np.random.default_rng(k))
        posts = door.posts_facing(wTc[:3, 3][:2])
        pred = _door_prediction(posts, wTc, K)
        true = truth(robot, world, pose, door_id)
        pred["contacts"] = pred["contacts"] + np.array([[2.0, -1.5], [-2.5, 1.0]])
        pair = tracked_pair(frame.profiles, pred, wTc, K, door.doorway.width_m, Gate(8.0, 3.0),
                            depth=depth_gate(posts, wTc, K, 0.05))
        assert pair is not None, pose
        assert np.max(np.linalg.norm(pair - true, axis=1)) <= 1.0
        assert frame.pixels_shaded < 0.1 * K.width_px * K.height_px
        found += 1
    assert found == 4


def test_a_doorway_missed_in_the_whole_frame_is_searched_for_again_a_few_frames_later(robot):
    """The belief has the doorway in view close up, its gate covering the image, but the camera looks away from it:
    the whole frame is searched in vain (``not_found``), then for ``FULL_SEARCH_EVERY - 1`` frames it is not
    searched again (still ``not_found``, nothing detected), then it is; the camera turned to it, the next search
    finds it."""
    from vgnav.perception.recognition import FULL_SEARCH_EVERY

    sc = door_world(robot, 0.9)
    tilt = robot.tilt_rad("door_servoing")
    rec = RecognitionProbe(sc.world, robot, seed=3, uncertainty=OFF)
    belief = world_T_camera(-1.2, 0.0, 0.0, 0.0, tilt, robot.camera.offset_m)
    rec.follow(belief)
    away = world_T_camera(-1.2, 0.0, math.radians(70.0), 0.0, tilt, robot.camera.offset_m)
    searched = []
    for _ in range(2 * FULL_SEARCH_EVERY):
        m = rec.measure(away, {sc.door_id})
        assert m.why_missing(sc.door_id) == "not_found"
        searched.append(len(m.segments) > 0)
    assert searched == [k % FULL_SEARCH_EVERY == 0 for k in range(2 * FULL_SEARCH_EVERY)]
    m = rec.measure(belief, {sc.door_id})  # looking at it, in a frame the search is due: found
    assert m.why_missing(sc.door_id) is None
    assert np.max(np.linalg.norm(np.array([m.point(sc.door_id, i).uv for i in range(2)])
                                 - truth(robot, sc.world, (-1.2, 0.0, 0.0, 0.0), sc.door_id), axis=1)) < 2.0
