"""A navigation run in the simulator: the robot's :func:`~vgnav.navigation.navigate.navigate` on a simulated body,
its verdict beside the truth.

:func:`navigate` puts the robot at its start pose in the world (telling it the start with the run's start error), with
its camera (a :class:`~vgnav.sim.sensors.SimulatedCamera`, or a bare camera model: its features named), and runs the
robot's navigation on the simulated body (:class:`~vgnav.sim.body.SimulatedBody`, with the run's errors) by the robot's
own map (default: the map of the world's floor plan and landmarks). The robot reports ``status`` and ``reason`` as it
believes them; the truth judges the run (:mod:`vgnav.sim.verdict`): ``outcome`` (success, failure, silent_failure,
false_failure) and ``truth`` (the true final pose and error). ``judged_status`` and ``judged_reason`` are the run's
status by the truth: the robot's, but a success the truth denies for a pose or place goal is ``not_converging`` or
``not_in_goal_place``. The :class:`NavigationResult` holds the true trajectory, path length, contacts and final error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from vgnav.interfaces import Status
from vgnav.navigation.navigate import navigate as robot_navigate
from vgnav.navigation.params import NavigationParams
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.sim.body import SimulatedBody
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.run_errors import NO_RUN_ERRORS, RunErrors
from vgnav.sim.sensors import SimulatedCamera
from vgnav.sim.verdict import outcome_of, truth_of
from vgnav.sim.world import sills_of

__all__ = ["NavigationResult", "navigate"]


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
    outcome: str = "success"  # the truth's judgement of the robot's verdict (vgnav.sim.verdict.OUTCOMES)
    truth: dict = field(default_factory=dict)  # the true final pose, its error, whether the goal was truly reached
    errors: dict | None = None  # the run's drawn errors (None: the ideal robot)

    @property
    def succeeded(self) -> bool:
        """Whether the goal was reached, as the robot says and the truth confirms."""
        return self.outcome == "success"

    @property
    def judged_status(self) -> Status:
        """The status by the truth (module docstring)."""
        return Status.SUCCEEDED if self.succeeded else Status.FAILED

    @property
    def judged_reason(self) -> str | None:
        if self.outcome == "silent_failure":
            return self.truth.get("reason")
        return self.reason

    def to_dict(self) -> dict:
        return {
            "status": self.status, "reason": self.reason, "outcome": self.outcome, "truth": self.truth,
            **({} if self.errors is None else {"errors": self.errors}), "plan": self.plan, "executed": self.executed,
            "replans": self.replans, "path_length_m": self.path_length_m, "collisions": self.collisions,
            "final_position_error_m": self.final_position_error_m, "odometry_m": self.odometry_m,
            "time_s": self.time_s, "approach": self.approach, "plans": self.plans,
            "plan_starts": [list(p) for p in self.plan_starts],
            "trajectory": [[r[0], r[1], r[2], math.degrees(r[3]), math.degrees(r[4])] for r in self.trajectory.tolist()],
        }


def navigate(G: nx.DiGraph, world, robot_cfg, start, goal_text: str, sensor, params: NavigationParams | None = None,
             progress=None, robot_map: LandmarkMap | None = None, errors: RunErrors = NO_RUN_ERRORS) -> NavigationResult:
    """Plan from ``start = (x, y, theta_rad)`` to ``goal_text`` on ``G`` and run it in ``world`` with ``sensor`` (a
    :class:`~vgnav.sim.sensors.SimulatedCamera`, or a camera model whose features come named: a
    :class:`~vgnav.sim.geometric_sensor.GeometricSensor`), by ``robot_map`` (default the rendered camera's
    recognition's map, else the map of the world's floor plan and landmarks). An unreachable goal at the start is a
    :class:`~vgnav.errors.VgnavError` (before anything runs). ``progress(message)`` is called as strategies start
    and end. ``errors``: the run's (:class:`~vgnav.sim.run_errors.RunErrors`; default none: the ideal robot, in
    a ``world`` of its own map)."""
    params = params or NavigationParams()
    camera = sensor if isinstance(sensor, SimulatedCamera) else SimulatedCamera(sensor)
    if robot_map is None:
        robot_map = (camera.perception.landmark_map if camera.perception is not None
                     else LandmarkMap.for_robot(world.plan, robot_cfg, world.landmarks))
    robot = SimulatedRobot(robot_cfg, RobotState(*start), errors=errors, sills=sills_of(world))
    body = SimulatedBody(world, robot, camera.model)
    out = robot_navigate(G, robot_map, robot_cfg, robot.told_start_pose, goal_text, body, camera.perception, params,
                         progress)
    traj = body.trajectory
    last_s = out.executed[-1]["duration_s"] if out.executed else 0.0
    truth = truth_of(out.goal, traj, world, G, params, robot_cfg.strategies, last_s)
    error = truth["error_m"] if (out.goal.kind == "node" and out.status == Status.SUCCEEDED and out.goal.node in G.nodes
                                 or out.goal.kind == "pose" and out.approach is not None) else None
    path = float(np.sum(np.hypot(np.diff(traj[:, 1]), np.diff(traj[:, 2])))) if len(traj) > 1 else 0.0
    return NavigationResult(out.status, out.reason, out.plan, out.executed, out.replans, path, body.contacts, error,
                            out.odometry_m, float(traj[-1, 0] - traj[0, 0]), traj, out.approach, out.plans,
                            out.plan_starts, outcome_of(out.status, truth), truth,
                            None if errors.is_none else errors.to_dict())
