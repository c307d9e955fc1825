"""End-to-end navigation: plans run by the strategies in the simulator, replanning, the safety monitor, vgnav run."""

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from vgnav.cli import main
from vgnav.floorplan import load_floor_plan
from vgnav.language.runtime import Context
from vgnav.navigation import GoTo
from vgnav.sim.navigation import navigate
from vgnav.places.build import build_place_model
from vgnav.sim.sensors import FIDUCIAL_ABOVE_CAMERA_M
from vgnav.sim.body import run_simulated
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.world import World

TWO_DOORS = Path(__file__).parent / "data" / "maps" / "two_doors.yaml"


@pytest.fixture(scope="module")
def two_doors(robot):
    plan = load_floor_plan(TWO_DOORS)
    return plan, build_place_model(plan, robot)


def world_for(robot, plan, model, blocked=()):
    world = World(plan, post_height_m=robot.camera.height_m + FIDUCIAL_ABOVE_CAMERA_M, landmarks=model.landmarks)
    for d in blocked:
        world = world.block_door(d)
    return world


def go(robot, plan, model, start, goal, blocked=()):
    world = world_for(robot, plan, model, blocked)
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    return navigate(model.graph, world, robot, start, goal, sensor)


def test_a_blocked_doorway_is_learnt_by_the_monitor_and_the_robot_goes_round(robot, two_doors):
    plan, model = two_doors
    start = (2.0, 2.0, 0.0)
    first = go(robot, plan, model, start, "8,2,0")
    door = next(e["text"] for e in first.executed if e["text"].startswith("RelPosition"))
    used = door.split("(")[1].split(",")[0]  # the doorway the plan takes first
    other = "door:D2" if used == "door:D1" else "door:D1"
    assert first.status == "succeeded" and first.replans == 0
    blocked = go(robot, plan, model, start, "8,2,0", blocked=[used])
    assert blocked.status == "succeeded", blocked.reason
    assert blocked.replans >= 1 and blocked.collisions == 0
    failed = [e for e in blocked.executed if e["status"] == "failed"]
    assert failed and failed[0]["reason"] == "too_close" and used in failed[0]["text"]
    assert any(other in e["text"] and e["status"] == "succeeded" for e in blocked.executed)
    assert blocked.final_position_error_m <= 0.10
    # the robot's disc never touched a wall or the panel
    world = world_for(robot, plan, model, [used])
    clear = [world.clearance_m(x, y, robot.base.radius_m) for _, x, y, _, _ in blocked.trajectory]
    assert min(clear) > 0


def test_no_way_left_is_a_clear_failure(robot, two_doors):
    plan, model = two_doors
    from vgnav.interfaces import Status

    r = go(robot, plan, model, (2.0, 2.0, 0.0), "8,2", blocked=["door:D1", "door:D2"])
    assert r.status == "failed" and r.reason.startswith("no_plan:") and "unreachable" in r.reason
    assert r.status is Status.FAILED and all(isinstance(e["status"], Status) for e in r.executed)  # one Status type
    assert r.collisions == 0 and r.replans >= 2


def test_goals_of_each_kind(robot, two_doors):
    plan, model = two_doors
    # a landmark: the doorway passed
    r = go(robot, plan, model, (2.0, 1.2, 0.0), "door:D1")
    assert r.status == "succeeded" and r.executed[-1]["text"].endswith("Pass(door:D1)")
    assert r.trajectory[-1, 1] > 5.15  # beyond the far face
    # a pose with a heading: within 10 cm and 5 deg
    r = go(robot, plan, model, (2.0, 1.2, 0.0), "7.5,3,-90")
    assert r.status == "succeeded", r.reason
    assert r.final_position_error_m <= 0.10
    assert abs(math.degrees(math.remainder(r.trajectory[-1, 3] + math.pi / 2, math.tau))) <= 5.0
    assert r.approach.startswith("landmarks (doorways") and r.odometry_m <= 2.0


def test_odometry_alone_is_limited(robot):
    """GoTo with no landmark fix: a stretch longer than max_m fails no_fix at once; a short one arrives."""
    from shapely.geometry import box

    from vgnav import FloorPlan

    world = World(FloorPlan(box(-5, -5, 5, 5)))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    for goal, ok in (((3.0, 0.0), False), ((1.5, 0.5), True)):
        sim = SimulatedRobot(robot, RobotState(0.0, 0.0, 0.0))
        run = run_simulated(world, sim, sensor, GoTo(robot, (0.0, 0.0, 0.0), goal, None, max_m=2.0), max_time_s=30.0)
        assert (run.status == "succeeded") is ok and (ok or run.reason == "no_fix")
        if ok:
            assert math.dist(run.trajectory[-1, 1:3], goal) < 0.05


def test_a_fix_far_off_the_estimate_is_an_outlier(robot):
    """GoTo blends in fixes near its estimate and leaves out one far off it (a far wall's line giving a pose metres
    away): fed the true pose plus 1 m every third frame, it arrives as if those frames had given no fix; with every
    fix 1 m off, it runs on odometry and fails no_fix once the budget is spent, rather than follow the outlier."""
    from shapely.geometry import box

    from vgnav import FloorPlan
    from vgnav.interfaces import PoseFix

    world = World(FloorPlan(box(-5, -5, 5, 5)))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    for every, goal, ok in ((3, (3.0, 0.5), True), (1, (3.0, 0.5), False)):
        sim = SimulatedRobot(robot, RobotState(0.0, 0.0, 0.0))
        frames = [0]

        def fix(ctx, estimate=None, sim=sim, every=every):
            frames[0] += 1
            s = sim.state
            off = 1.0 if frames[0] % every == 0 else 0.0
            return PoseFix(np.array([s.x_m + off, s.y_m]), s.theta_rad, 1.0)

        go = GoTo(robot, (0.0, 0.0, 0.0), goal, None, max_m=2.0, fix=fix)
        run = run_simulated(world, sim, sensor, go, max_time_s=60.0)
        assert (run.status == "succeeded") is ok and (ok or run.reason == "no_fix"), run.reason
        assert go.rejected > 0
        if ok:
            assert math.dist(run.trajectory[-1, 1:3], goal) < 0.05


def test_the_last_stretch_keeps_to_the_robots_limits(robot):
    """GoTo's pan, turn and speed commands stay within the robot configuration's limits (a slower robot
    than the default gets slower commands), and it still arrives."""
    from dataclasses import replace

    from shapely.geometry import box

    from vgnav import FloorPlan

    world = World(FloorPlan(box(-5, -5, 5, 5)))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    slow = replace(robot, pan=replace(robot.pan, max_rate_rad_s=1.0),
                   base=replace(robot.base, max_speed_m_s=0.2, max_turn_rate_rad_s=0.6))
    for cfg in (robot, slow):
        commands = []
        sim = SimulatedRobot(cfg, RobotState(0.0, 0.0, 0.0))
        go = GoTo(cfg, (0.0, 0.0, 0.0), (1.5, 0.5), math.pi, max_m=2.0, look_at=[(0.0, 3.0)])  # the pan swings left
        run = run_simulated(world, sim, sensor, go, max_time_s=60.0,
                          on_tick=lambda ctx: commands.append([*ctx.commands.get("base", (0.0, 0.0)), ctx.commands.get("pan", 0.0)]))
        assert run.status == "succeeded", run.reason
        v, w, pan = np.abs(np.array(commands)).max(axis=0)
        assert pan == pytest.approx(cfg.pan.max_rate_rad_s) and w == pytest.approx(cfg.base.max_turn_rate_rad_s)
        assert v <= min(0.3, cfg.base.max_speed_m_s) + 1e-12


def test_the_safety_monitor_stops_before_contact(robot):
    from shapely.geometry import box

    from vgnav import FloorPlan
    from vgnav.language.runtime import Process
    from vgnav.interfaces import Status

    class Ram(Process):
        actuators = frozenset({"base"})

        def tick(self, ctx):
            ctx.command("base", (0.4, 0.0))
            return Status.RUNNING
    world = World(FloorPlan(box(0, 0, 4, 4)))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    sim = SimulatedRobot(robot, RobotState(1.0, 2.0, 0.0))
    run = run_simulated(world, sim, sensor, Ram(), safety_margin_m=0.05)
    assert run.status == "failed" and run.reason == "too_close" and run.contacts == 0
    assert 0.0 < world.clearance_m(sim.state.x_m, sim.state.y_m, robot.base.radius_m) < 0.05 + 0.4 / 30 + 1e-9


@pytest.mark.parametrize("width, enough", [(0.7, False), (2.0, True)])
def test_backoff_gets_clear_in_a_corridor_narrower_than_its_clearance(robot, width, enough):
    """After a too_close stop, BackOff moves away from the wall: where the clearance it asks for (0.3 m) is
    to be had it gets it; in a 0.7 m corridor (0.15 m each side of the robot at best) it stops, no longer
    stuck, once the clearance is twice the safety margin and stops growing."""
    from shapely.geometry import box

    from vgnav import FloorPlan
    from vgnav.navigation.backoff import BackOff

    world = World(FloorPlan(box(0, 0, 6, width)))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    # 3 cm from the lower wall, heading 40 deg into it
    sim = SimulatedRobot(robot, RobotState(3.0, robot.base.radius_m + 0.03, math.radians(-40.0)))
    margin = robot.base.safety_margin_m
    run = run_simulated(world, sim, sensor, BackOff(clear_m=margin + 0.25, max_m=1.0, min_clear_m=2 * margin),
                      safety_margin_m=-1.0)
    clear = world.clearance_m(sim.state.x_m, sim.state.y_m, robot.base.radius_m)
    assert run.status == "succeeded", run.reason
    assert run.contacts == 0 and clear >= 2 * margin
    assert (clear >= margin + 0.25) == enough


def test_backoff_turns_away_from_a_wall_it_was_stopped_alongside(robot):
    """Stopped 3 cm from a wall and parallel to it, neither forwards nor backwards opens the clearance:
    BackOff turns in place until the probe ahead says it faces away, then goes forward and gets clear."""
    from shapely.geometry import box

    from vgnav import FloorPlan
    from vgnav.navigation.backoff import BackOff

    world = World(FloorPlan(box(0, 0, 6, 3)))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    sim = SimulatedRobot(robot, RobotState(3.0, robot.base.radius_m + 0.03, 0.0))
    margin = robot.base.safety_margin_m
    run = run_simulated(world, sim, sensor, BackOff(clear_m=margin + 0.25, max_m=1.0, min_clear_m=2 * margin),
                      safety_margin_m=-1.0)
    assert run.status == "succeeded", run.reason
    assert world.clearance_m(sim.state.x_m, sim.state.y_m, robot.base.radius_m) >= margin + 0.25
    assert run.contacts == 0 and math.sin(sim.state.theta_rad) > 0.5  # it faces away from the wall (y = 0)


def test_vgnav_run_json_plot_and_trajectory(tmp_path, capsys):
    out = tmp_path / "t.csv"
    code = main(["run", str(TWO_DOORS), "--start", "2,1.2,0", "--goal", "door:D1", "--json", "-q",
                 "--trajectory", str(out), "--plot", str(tmp_path / "run.png"), "--noise-px", "1", "--seed", "3"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["status"] == "succeeded"
    for key in ("status", "reason", "plan", "executed", "replans", "path_length_m", "collisions",
                "final_position_error_m", "odometry_m", "time_s", "trajectory"):
        assert key in data
    assert all(set(e) >= {"text", "status", "duration_s"} for e in data["executed"])
    assert data["plan"] and all(len(row) == 5 for row in data["trajectory"])
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["t_s", "x_m", "y_m", "theta_deg", "pan_deg"] and len(rows) == len(data["trajectory"]) + 1
    assert (tmp_path / "run.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv, message", [
    (["--block", "door:D9"], "--block: no doorway 'door:D9'"),
    (["--gif", "x.png"], "--gif: picture must end in .gif"),
    (["--trajectory", "x.txt"], "--trajectory: file must end in .csv"),
    (["--noise-px", "-1"], "--noise-px: must be a non-negative number of pixels"),
    (["--noise-px", "nan"], "--noise-px: must be a non-negative number of pixels up to 20, got nan"),
    (["--max-odometry-m", "nan"], "--max-odometry-m: must be a non-negative number, got nan"),
    (["--seed", "-1"], "--seed: must be a non-negative integer"),
])
def test_run_errors(capsys, argv, message):
    assert main(["run", str(TWO_DOORS), "--start", "2,2,0", "--goal", "8,2", "-q", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err


def test_two_wall_lines_fix_the_pose(robot):
    """A corner's two wall lines in view give the robot's pose exactly (noiseless, a full fix); one line fixes
    the heading and the position across it exactly and leaves the position along it as the estimate had it."""
    from vgnav.floorplan.landmarks import extract_landmarks
    from vgnav.navigation.goto import fixing_walls, map_sight
    from vgnav.perception.fixes import walls_fix
    from vgnav.perception.landmark_map import LandmarkMap

    plan = load_floor_plan("default")
    world = World(plan, post_height_m=0.75, landmarks=extract_landmarks(plan))
    robot_map = LandmarkMap.for_robot(plan, robot, world.landmarks)
    walls = fixing_walls(robot_map, [np.array([2.0, 1.5])], 10.0, map_sight(plan.free_space))
    fix = walls_fix(robot, robot_map, walls)
    for pose, full in (((3.0, 2.0, math.radians(-135)), True), ((4.0, 3.0, math.radians(-100)), False)):
        sim = SimulatedRobot(robot, RobotState(*pose), tilt_rad=robot.tilt_rad("door_servoing"))
        sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
        ctx = Context()
        ctx.proprio = sim.proprioception()
        ctx.measurement = sensor.measure(0.0, sim.camera_pose(), frozenset(walls))
        estimate = np.array(pose[:2]) + (0.1, -0.2)
        got = fix(ctx, (estimate, pose[2] + 0.05))  # a rough estimate resolves the half turn
        assert got is not None and (got.normal is None) is full
        assert math.remainder(got.theta_rad - pose[2], math.tau) == pytest.approx(0, abs=1e-6)
        assert 0 < got.weight <= 1
        if full:
            assert np.allclose(got.xy, pose[:2], atol=1e-6)
        else:  # the wall below the robot (y = 0 in the office): y fixed, x the estimate's
            n = got.normal
            assert abs(n[1]) == pytest.approx(1.0)
            assert n @ got.xy == pytest.approx(n @ np.array(pose[:2]), abs=1e-6)
            assert np.allclose(got.xy - n * (n @ got.xy), estimate - n * (n @ estimate), atol=1e-9)


def test_the_last_stretch_goes_round_an_obstacle():
    from shapely.geometry import LineString, box

    from vgnav.geometry.roadmap import VisibilityRoadmap

    room = box(0, 0, 6, 4).difference(box(2.5, 1, 3.5, 3)).buffer(-0.35)
    roadmap = VisibilityRoadmap(room)
    assert len(roadmap.path((1, 2), (1, 3.2))) == 1  # in plain sight: straight
    path = roadmap.path((1, 2), (5, 2))
    pts = [np.array([1.0, 2.0]), *path]
    assert np.allclose(path[-1], (5, 2)) and len(path) >= 3
    # within the room up to the 2 cm the polygon is simplified by (the margin in the room absorbs it)
    assert all(room.buffer(0.021).covers(LineString([p, q])) for p, q in zip(pts, pts[1:]))
    length = sum(np.linalg.norm(q - p) for p, q in zip(pts, pts[1:]))
    assert 4.0 < length < 4.0 + 2 * 1.4  # round the 2 m tall block, not the room's far corners
    assert roadmap.lengths_to((5, 2), [(1, 2)])[0] == pytest.approx(length, abs=1e-6)
    # paths_to: the same lengths and ways from one Dijkstra out of the goal
    lengths, ways = roadmap.paths_to((5, 2), [(1, 2), (1, 3.2), (4.5, 2.0)])
    for (x, y), d, way in zip([(1, 2), (1, 3.2), (4.5, 2.0)], lengths, ways):
        pts = [np.array([x, y], float), *way]
        assert np.allclose(way[-1], (5, 2)) and all(roadmap.in_sight(p, q)[0] for p, q in zip(pts, pts[1:]))
        assert sum(np.linalg.norm(q - p) for p, q in zip(pts, pts[1:])) == pytest.approx(d, abs=1e-6)
    assert len(ways[2]) == 1 and lengths[0] == pytest.approx(length, abs=1e-6)
    assert roadmap.lengths_to((5, 2), [(1, 3.2)])[0] < length + 1.2
    walled = VisibilityRoadmap(box(0, 0, 2, 2).union(box(3, 0, 5, 2)))  # two rooms, no way between
    assert np.isinf(walled.lengths_to((4, 1), [(1, 1)])[0]) and np.isfinite(walled.lengths_to((4, 1), [(4.5, 1)])[0])


def test_a_doorways_posts_fix_the_pose_exactly(robot, two_doors):
    """Noiseless, door_fix gives the true pose from either side of a thick wall's doorway (the face in view);
    with the posts out of the image, none."""
    from vgnav.perception.fixes import door_fix

    plan, model = two_doors
    world = world_for(robot, plan, model)
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    fix = door_fix(robot, world, "door:D1")
    cases = (((3.0, 1.0, math.radians(10)), 0.0, True), ((7.5, 1.5, math.radians(170)), 0.3, True),
             ((3.5, 1.25, math.radians(90)), -1.5, True),  # the pan turned towards it
             ((3.5, 1.25, math.radians(90)), 0.0, False))  # 90 deg off the optical axis: out of the image
    for pose, pan, fixed in cases:
        sim = SimulatedRobot(robot, RobotState(*pose, pan_rad=pan), tilt_rad=robot.tilt_rad("door_servoing"))
        ctx = Context()
        ctx.proprio = sim.proprioception()
        ctx.measurement = sensor.measure(0.0, sim.camera_pose(), frozenset({"door:D1"}))
        got = fix(ctx)
        assert (got is not None) is fixed, pose
        if fixed:
            assert np.allclose(got[0], pose[:2], atol=1e-9)
            assert math.remainder(got[1] - pose[2], math.tau) == pytest.approx(0, abs=1e-9)
            assert 0 < got[2] <= 1


def test_the_planner_learns_from_failed_edges(robot, two_doors):
    """A failed edge is dearer (the next plan takes the other doorway), gone after its second failure; with
    both doorways gone no plan is left; past max_replans replanning ends; the caller's graph is untouched."""
    from vgnav.geometry.roadmap import VisibilityRoadmap
    from vgnav.navigation.params import NavigationParams
    from vgnav.navigation.planner import Planner

    plan, model = two_doors
    roadmap = VisibilityRoadmap(plan.free_space.buffer(-0.35))
    # strategies only (no odometry moves, which would go round through the doorways on odometry)
    G = model.graph.copy()
    G.remove_edges_from([(u, v) for u, v, d in G.edges(data=True) if d.get("strategy") == "odometry"])
    no_moves = NavigationParams(max_odometry_m=0.0)
    planner = Planner(G, roadmap, "8,2", no_moves)
    first = planner.plan((2.0, 2.0))[0]
    used = first.landmark
    planner.mark_failed(first)
    marked = [d for u, v, d in planner.graph.edges(data=True) if u == first.source and d.get("text") == first.text]
    assert marked and all(d["penalty_m"] == 10.0 for d in marked)
    assert all("penalty_m" not in d for _, _, d in G.edges(data=True))
    steps, why = planner.replan((2.0, 2.0), "x failed")
    assert why is None and steps[0].landmark != used  # round by the other doorway
    other = steps[0]
    planner.mark_failed(other)
    planner.mark_failed(other)  # its second failure: gone
    assert not any(u == other.source and d.get("text") == other.text for u, _, d in planner.graph.edges(data=True))
    steps, why = planner.replan((2.0, 2.0), "x failed")
    assert why is None and steps[0].text == first.text  # the dearer way is all that is left
    planner.mark_failed(steps[0])
    steps, why = planner.replan((2.0, 2.0), "y failed")
    assert steps == [] and why.startswith("no_plan: y failed; ")
    assert planner.replans == 4 and len(planner.plans) == len(planner.plan_starts) == 3
    strict = Planner(G, roadmap, "8,2", NavigationParams(max_replans=1, max_odometry_m=0.0))
    step = strict.plan((2.0, 2.0))[0]
    strict.mark_failed(step)
    assert strict.replan((2.0, 2.0), "a failed")[1] is None
    strict.mark_failed(step)
    assert strict.replan((2.0, 2.0), "b failed") == ([], "too many replans; last: b failed")


@pytest.mark.parametrize("goal_y, along_m, ok", [(16.0, None, True), (16.0, 2.0, False), (24.0, None, False)])
def test_a_wall_line_in_view_stretches_the_odometry_budget_along_it(robot, goal_y, along_m, ok):
    """Down a 3 m x 40 m corridor the corner behind fixes the pose for about 10 m (the camera's range); beyond,
    the side walls' lines (parallel: no full fix) hold the heading and the position across, and odometry
    along them runs on ``max_odometry_along_m`` (8 m by default): 6 m of it arrives, 14 m does not, nor
    6 m when that budget is the plain odometry limit."""
    import dataclasses

    from shapely.geometry import box

    from vgnav import FloorPlan
    from vgnav.floorplan.landmarks import extract_landmarks
    from vgnav.geometry.roadmap import VisibilityRoadmap
    from vgnav.navigation.goto import go_to
    from vgnav.navigation.params import NavigationParams
    from vgnav.navigation.runs import Runs
    from vgnav.perception.landmark_map import LandmarkMap
    from vgnav.sim.body import SimulatedBody

    plan = FloorPlan(box(0, 0, 3, 40))
    world = World(plan, landmarks=extract_landmarks(plan))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    params = NavigationParams() if along_m is None else dataclasses.replace(NavigationParams(), max_odometry_along_m=along_m)
    start = (1.5, 1.0, math.pi / 2)
    sim = SimulatedRobot(robot, RobotState(*start))
    runs = Runs(SimulatedBody(world, sim, sensor), robot, start, None, params, lambda message: None)
    roadmap = VisibilityRoadmap(plan.free_space.buffer(-(robot.base.clearance_m + 0.1)))
    r, go, fixed_on = go_to(runs, LandmarkMap.for_robot(plan, robot, world.landmarks), robot, roadmap, (1.5, goal_y),
                            None, params)
    assert fixed_on == ["walls"]
    assert (r.status == "succeeded") is ok, r.reason
    s = sim.state
    if ok:
        assert math.dist((s.x_m, s.y_m), (1.5, goal_y)) < 0.10
        assert go.odometry_m > 2.0  # beyond the plain limit since the last full fix
    else:
        assert r.reason == "no_fix" and 10.0 < s.y_m < goal_y - 0.5


def test_vgnav_run_writes_the_gif_it_is_asked_for(tmp_path, capsys):
    """`vgnav run ... --gif run.gif` writes an animation: PIL opens it as a GIF of many frames."""
    from PIL import Image

    out = tmp_path / "run.gif"
    code = main(["run", "default", "--start", "3.5,2.5,0", "--goal", "door:D1", "--gif", str(out), "-q"])
    capsys.readouterr()
    assert code == 0 and out.is_file()
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames > 10
