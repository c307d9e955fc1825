"""Runs and EdgeRunner (navigation.runs): processes run one after another on the simulated body and recorded; a plan
step run as its edge's task, a failure marked in the planner, and after the safety monitor's stop a position
blocked and a back-off run."""

import math

import networkx as nx
import pytest
from shapely.geometry import LineString, box

from vgnav.errors import VgnavError
from vgnav.floorplan import FloorPlan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.interfaces import Reason, Status
from vgnav.navigation.goto import GoTo
from vgnav.navigation.params import NavigationParams
from vgnav.navigation.planner import Planner
from vgnav.navigation.runs import EdgeOutcome, EdgeRunner, Runs
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.places.planning import PlanStep
from vgnav.sim.body import SimulatedBody
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.world import World

PLAN = FloorPlan(box(0, 0, 6, 3))
START = (1.0, 1.5, 0.0)
PANEL = LineString([(2.3, 0.5), (2.3, 2.5)])  # across the way, and not in the robot's map


def setup(robot, blocks=()):
    world = World(PLAN, landmarks=extract_landmarks(PLAN)).with_blocks(blocks)
    sim = SimulatedRobot(robot, RobotState(*START))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    told = []
    runs = Runs(SimulatedBody(world, sim, sensor), robot, START, None, NavigationParams(), told.append)
    return runs, sim, told


def runner(robot, runs):
    params = NavigationParams()
    roadmap = VisibilityRoadmap(PLAN.free_space.buffer(-(robot.base.clearance_m + 0.1)))
    G = nx.DiGraph()
    G.add_node("p", kind="place")
    G.add_edge("p", "p", text="GoTo(2.80, 1.50)", strategy="odometry", cost=1.0)
    planner = Planner(G, roadmap, "2.8,1.5", params)
    lmap = LandmarkMap.for_robot(PLAN, robot, extract_landmarks(PLAN))
    return EdgeRunner(runs, planner, robot, lmap, params, roadmap), planner


def move(text="GoTo(2.80, 1.50)", end=(2.8, 1.5)):
    return PlanStep("odometry", None, "p", "p", text, 1.8, 1.8, end)


def test_runs_are_recorded_in_order_and_told(robot):
    runs, sim, told = setup(robot)
    assert runs.here() == pytest.approx(START[:2])
    first = runs.run(GoTo(robot, runs.localization, (2.0, 1.5), max_m=2.0), "first", 0.0)
    second = runs.run(GoTo(robot, runs.localization, (2.0, 2.5), max_m=2.0), "second", 0.1)
    assert first.status == second.status == Status.SUCCEEDED
    assert [e["text"] for e in runs.executed] == ["first", "second"]
    assert all(e["duration_s"] > 0 and e["reason"] is None for e in runs.executed)
    assert runs.tilt_rad == 0.1 and sim.tilt_rad == 0.1  # the camera pointed at the run's tilt
    assert len(told) == 4 and "first" in told[0] and "succeeded" in told[1]
    # the robot's localization followed the odometry: where it believes it is, is where it is (no slip here)
    assert runs.here() == pytest.approx((sim.state.x_m, sim.state.y_m), abs=1e-9)
    assert math.dist(runs.here(), (2.0, 2.5)) < 0.1


def test_an_odometry_step_runs_goto_to_its_end_and_succeeds_unmarked(robot):
    runs, sim, _ = setup(robot)
    run_edge, planner = runner(robot, runs)
    assert run_edge(move()) == EdgeOutcome()
    assert math.dist((sim.state.x_m, sim.state.y_m), (2.8, 1.5)) < 0.1
    assert planner.failures == {} and planner.blocked == [] and planner.replans == 0
    assert [e["text"] for e in runs.executed][0].startswith("GoTo(2.80, 1.50)")


def test_after_the_safety_monitors_stop_the_place_is_blocked_and_the_robot_backs_off(robot):
    """A panel the map lacks across the way: the move fails ``too_close``; the edge is marked, where the robot
    stopped is blocked for the plans from then on, and a BackOff (the monitor watching for contact only) gets the
    robot clear of the panel."""
    runs, sim, _ = setup(robot, [PANEL])
    run_edge, planner = runner(robot, runs)
    out = run_edge(move())
    assert out.failure == "GoTo(2.80, 1.50) failed (too_close)" and out.stop is None
    assert planner.failures == {("p", "GoTo(2.80, 1.50)"): 1} and planner.replans == 1
    assert planner.graph.edges["p", "p"]["penalty_m"] == NavigationParams().failed_penalty_m
    (bx, by), = planner.blocked
    assert 2.3 - robot.base.clearance_m - 0.1 < bx < 2.3 - robot.base.radius_m and by == pytest.approx(1.5, abs=0.05)
    assert [e["text"] for e in runs.executed][1:] == ["BackOff"] and runs.executed[1]["status"] == Status.SUCCEEDED
    assert runs.executed[0]["reason"] == Reason.TOO_CLOSE
    gap = 2.3 - sim.state.x_m - robot.base.radius_m
    # backwards, its heading kept, to the back-off's clearance (the margin and 0.25 m) and little beyond
    assert robot.base.safety_margin_m + 0.25 - 1e-3 <= gap <= robot.base.safety_margin_m + 0.25 + 0.02
    assert sim.state.theta_rad == pytest.approx(0.0, abs=1e-6)


def test_a_step_whose_task_cannot_be_made_names_its_edge(robot):
    runs, _, _ = setup(robot)
    run_edge, _ = runner(robot, runs)
    step = PlanStep("door", "door:D9", "p", "q", "RelPosition(door:D9, back) : Nowhere()", 1.0, 1.0, (1.0, 1.0))
    with pytest.raises(VgnavError, match="edge p -> q: "):
        run_edge(step)
    assert runs.executed == []
