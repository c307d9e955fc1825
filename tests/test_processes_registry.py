"""The standard registry (processes.registry): the task language means what it says. RelPosition's side,
Track's s_d, Stop(end) against Stop(corner:C) as ``standard_registry`` binds them, and ``check_task`` refusing a
corner off the wall's line before running.

Each test changes one argument of a task and sees the outcome change with it, on the default office in the
simulator (MODEL.md 7; paper 3.1).
"""

import math

import numpy as np
import pytest

from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.language import PAPER_DEFINITIONS, parse_definitions, parse_expression
from vgnav.language.runtime import TaskError, instantiate
from vgnav.processes.registry import check_task, standard_registry
from vgnav.sim.body import run_simulated
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.world import World


@pytest.fixture(scope="module")
def office(robot):
    plan = load_floor_plan("default")
    return World.for_robot(plan, robot, extract_landmarks(plan))


def run_text(world, robot, text, start, strategy="door_servoing", max_time_s=120.0):
    expr = parse_expression(text)
    check_task(expr, world.landmarks)
    root = instantiate(expr, standard_registry(robot, world), parse_definitions(PAPER_DEFINITIONS))
    sim = SimulatedRobot(robot, RobotState(*start), tilt_rad=robot.tilt_rad(strategy))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    return run_simulated(world, sim, sensor, root, max_time_s=max_time_s)


# D1 joins R1 (below, y < 4.9: the doorway's back, its normal points up into the corridor) and the corridor
R1_BELOW_D1 = (3.45, 2.0, math.radians(80.0))
D1_BACK_FACE_Y = 4.9


def test_rel_position_servoes_on_the_side_it_names(office, robot):
    back = run_text(office, robot, "RelPosition(door:D1, back)", R1_BELOW_D1)
    assert back.status == "succeeded", back.reason
    x, y = back.trajectory[-1, 1:3]
    assert abs(x - 3.45) < 0.05 and 0.5 < D1_BACK_FACE_Y - y < 1.5  # on the axis, in front of the back face
    front = run_text(office, robot, "RelPosition(door:D1, front)", R1_BELOW_D1)
    assert front.status == "failed" and front.reason == "wrong_side"


@pytest.mark.parametrize("distance_m", [1.4, 2.2])
def test_track_tracks_the_setpoint_it_is_given(office, robot, distance_m):
    """Two setpoints, two distances from the doorway, each within 5 cm of its own."""
    run = run_text(office, robot, f"RelPosition(door:D1, {distance_m})", (3.2, 1.3, math.radians(70.0)))
    assert run.status == "succeeded", run.reason
    x, y = run.trajectory[-1, 1:3]
    assert math.hypot(x - 3.45, (D1_BACK_FACE_Y - y) - distance_m) < 0.05


def test_a_near_setpoint_is_reached_on_the_door_estimate_a_nearer_one_fails(office, robot):
    """0.3 m before D1 the posts no longer fit the image (a doorway off a narrow corridor): the approach ends
    there on the door estimate once they leave the view, within 5 cm; under 0.1 m it is refused."""
    near = run_text(office, robot, "RelPosition(door:D1, 0.3)", R1_BELOW_D1)
    assert near.status == "succeeded", near.reason
    x, y = near.trajectory[-1, 1:3]
    assert math.hypot(x - 3.45, (D1_BACK_FACE_Y - y) - 0.3) < 0.05 and near.contacts == 0
    run = run_text(office, robot, "RelPosition(door:D1, 0.05)", R1_BELOW_D1)
    assert run.status == "failed" and run.reason == "setpoint_out_of_view"


def test_track_refuses_a_setpoint_it_cannot_mean(office, robot):
    with pytest.raises(TaskError, match="s_d must be front, back or a distance"):
        run_text(office, robot, "RelPosition(door:D1, sideways)", R1_BELOW_D1)


CORRIDOR_START = (4.6, 6.0, 0.0)  # in the corridor, W6 (y = 5.05, x 3.9 to 10) on the right


def test_stop_end_stops_at_the_gap_stop_corner_follows_on_to_the_corner(office, robot):
    """W6, D2's gap, W12, D3's gap, W18 run in line to corner C13 at x = 19.9: Stop(end) stops 1 m before W6's
    end (x = 10), Stop(corner:C13) 1 m before the corner."""
    stop_before = robot.strategies.stop_before_m
    end = run_text(office, robot, "FollowWall(wall:W6, right) : Stop(end)", CORRIDOR_START, "wall_following")
    assert end.status == "succeeded", end.reason
    assert end.trajectory[-1, 1] == pytest.approx(10.0 - stop_before, abs=0.1)
    corner = run_text(office, robot, "FollowWall(wall:W6, right) : Stop(corner:C13)", CORRIDOR_START,
                      "wall_following", max_time_s=150.0)
    assert corner.status == "succeeded", corner.reason
    assert corner.trajectory[-1, 1] == pytest.approx(19.9 - stop_before, abs=0.1)
    assert corner.contacts == 0 and np.all(np.abs(corner.trajectory[len(corner.trajectory) // 3:, 2] - 6.0) < 0.15)


def test_a_corner_not_on_the_wall_is_refused_before_running(office):
    with pytest.raises(TaskError, match="corner:C5 is not on wall:W6"):
        check_task(parse_expression("FollowWall(wall:W6, right) : Stop(corner:C5)"), office.landmarks)
    with pytest.raises(TaskError, match="corner:C13 is not on wall:W6"):  # the line runs the other way on the left
        check_task(parse_expression("FollowWall(wall:W6, left) : Stop(corner:C13)"), office.landmarks)
    check_task(parse_expression("FollowWall(wall:W6, right) : Stop(corner:C13)"), office.landmarks)
