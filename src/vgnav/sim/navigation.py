"""A navigation run in the simulator: the robot's :func:`~vgnav.navigation.navigate.navigate` on a simulated body,
judged by the truth.

:func:`navigate` puts the robot at its start pose in the world, with its camera (a
:class:`~vgnav.sim.sensors.SimulatedCamera`, or a bare camera model: its features named), and runs the robot's
navigation on the simulated body (:class:`~vgnav.sim.body.SimulatedBody`) by the robot's own map (default: the map of
the world's floor plan and landmarks, today the same). The robot reports what it believes; the run is judged by the
truth: a pose goal succeeds when the robot's true final position is within ``position_tolerance_m`` of the goal (and
its true heading within ``heading_tolerance_deg`` of a given one; else ``not_converging``), a place goal when the
robot truly is inside the place (else ``not_in_goal_place``). The :class:`NavigationResult` holds the true trajectory,
path length, contacts and final error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import networkx as nx
import numpy as np
from shapely.geometry import Point

from vgnav.interfaces import Reason, Status
from vgnav.navigation.navigate import navigate as robot_navigate
from vgnav.navigation.params import NavigationParams
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.sim.body import SimulatedBody
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.sensors import SimulatedCamera

__all__ = ["NavigationResult", "navigate", "judged"]


@dataclass
class NavigationResult:
    status: Status
    reason: str | None
    plan: list[str]
    executed: list[dict]
    replans: int
    path_length_m: float
    collisions: int
    final_position_error_m: float | None
    odometry_m: float
    time_s: float
    trajectory: np.ndarray
    approach: str | None = None  # how the last stretch to a pose goal was made: "odometry" (or None)
    plans: list[list[str]] = field(default_factory=list)  # every plan made, the first one first
    plan_starts: list[tuple[float, float]] = field(default_factory=list)  # where each plan was made from

    def to_dict(self) -> dict:
        return {
            "status": self.status, "reason": self.reason, "plan": self.plan, "executed": self.executed,
            "replans": self.replans, "path_length_m": self.path_length_m, "collisions": self.collisions,
            "final_position_error_m": self.final_position_error_m, "odometry_m": self.odometry_m,
            "time_s": self.time_s, "approach": self.approach, "plans": self.plans,
            "plan_starts": [list(p) for p in self.plan_starts],
            "trajectory": [[r[0], r[1], r[2], math.degrees(r[3]), math.degrees(r[4])] for r in self.trajectory.tolist()],
        }


def judged(outcome, G: nx.DiGraph, state, params: NavigationParams) -> tuple[Status, str | None, float | None]:
    """``(status, reason, final_position_error_m)`` of the robot's ``outcome``
    (:class:`~vgnav.navigation.navigate.NavigationOutcome`) by the robot's true final ``state`` (module docstring);
    the error is None where the goal is a landmark, or where the plan failed before its last stretch."""
    status, reason, goal = outcome.status, outcome.reason, outcome.goal
    if goal.kind == "pose" and outcome.approach is not None:  # the last stretch ran
        gx, gy = goal.xy
        error = float(np.hypot(state.x_m - gx, state.y_m - gy))
        if status == Status.SUCCEEDED and (error > params.position_tolerance_m or (
                goal.theta_rad is not None
                and abs(math.degrees(math.remainder(state.theta_rad - goal.theta_rad, math.tau)))
                > params.heading_tolerance_deg)):
            status, reason = Status.FAILED, Reason.NOT_CONVERGING
        return status, reason, error
    if status == Status.SUCCEEDED and goal.kind == "node" and goal.node in G.nodes:
        error = float(G.nodes[goal.node]["polygon"].distance(Point(state.x_m, state.y_m)))
        if error > 0:
            status, reason = Status.FAILED, Reason.NOT_IN_GOAL_PLACE
        return status, reason, error
    return status, reason, None


def navigate(G: nx.DiGraph, world, robot_cfg, start, goal_text: str, sensor, params: NavigationParams | None = None,
             progress=None, robot_map: LandmarkMap | None = None) -> NavigationResult:
    """Plan from ``start = (x, y, theta_rad)`` to ``goal_text`` on ``G`` and run it in ``world`` with ``sensor`` (a
    :class:`~vgnav.sim.sensors.SimulatedCamera`, or a camera model whose features come named: a
    :class:`~vgnav.sim.geometric_sensor.GeometricSensor`), by ``robot_map`` (default the rendered camera's
    recognition's map, else the map of the world's floor plan and landmarks). An unreachable goal at the start is a
    :class:`~vgnav.errors.VgnavError` (before anything runs). ``progress(message)`` is called as strategies start
    and end."""
    params = params or NavigationParams()
    camera = sensor if isinstance(sensor, SimulatedCamera) else SimulatedCamera(sensor)
    if robot_map is None:
        robot_map = (camera.perception.landmark_map if camera.perception is not None
                     else LandmarkMap.for_robot(world.plan, robot_cfg, world.landmarks))
    robot = SimulatedRobot(robot_cfg, RobotState(*start))
    body = SimulatedBody(world, robot, camera.model)
    out = robot_navigate(G, robot_map, robot_cfg, start, goal_text, body, camera.perception, params, progress)
    status, reason, error = judged(out, G, robot.state, params)
    traj = body.trajectory
    path = float(np.sum(np.hypot(np.diff(traj[:, 1]), np.diff(traj[:, 2])))) if len(traj) > 1 else 0.0
    return NavigationResult(status, reason, out.plan, out.executed, out.replans, path, body.contacts, error,
                            out.odometry_m, float(traj[-1, 0] - traj[0, 0]), traj, out.approach, out.plans,
                            out.plan_starts)
