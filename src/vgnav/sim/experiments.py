"""One closed-loop run of a strategy on the paper's set-ups: world, robot, sensor, strategy, figures.

The command line, the tests and the evaluation scripts all build their
runs here, so a run means the same everywhere.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.robot import RobotConfig
from vgnav.sim.episode import Episode, run_episode
from vgnav.sim.evaluate import door_servoing_metrics, wall_following_metrics
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.scenarios import DoorScenario, WallScenario, door_scenario, wall_scenario
from vgnav.sim.sensor import GeometricSensor, SensorNoise
from vgnav.strategies.door_servoing import DoorServoing
from vgnav.strategies.wall_following import WallFollowing, WallFollowingParams

__all__ = ["DOOR_POST_ABOVE_CAMERA_M", "WallRun", "DoorRun", "wall_following_run", "door_servoing_run",
           "door_world"]

DOOR_POST_ABOVE_CAMERA_M = 0.25  # door fiducials this far above the optical centre: depth from their elevation


@dataclass
class WallRun:
    episode: Episode
    scenario: WallScenario
    strategy: WallFollowing
    metrics: dict

    @property
    def wall_end_detected(self) -> bool:
        return any(i.get("wall_end_detected") for i in self.episode.infos)


@dataclass
class DoorRun:
    episode: Episode
    scenario: DoorScenario
    strategy: DoorServoing
    metrics: dict
    setpoint: tuple[float, float]


def _sensor(world, robot: RobotConfig, noise_px: float, seed, fault=None):
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m,
                             SensorNoise(pixel_sigma_px=noise_px), np.random.default_rng(seed))
    return fault(sensor) if fault is not None else sensor


def wall_following_run(robot: RobotConfig, heading_deg: float, offset_m: float, distance_m: float | None = None,
                       stop_before_m: float | None = None, noise_px: float = 0.0, seed=0, fault=None,
                       max_time_s: float = 180.0, scenario: WallScenario | None = None) -> WallRun:
    """Wall following from ``(offset, heading)`` on the Fig. 4 wall; ``fault`` wraps the sensor (e.g. a blackout).
    The distance and stop-before default to the robot's strategy configuration."""
    distance_m = robot.strategies.wall_distance_m if distance_m is None else distance_m
    stop_before_m = robot.strategies.stop_before_m if stop_before_m is None else stop_before_m
    sc = scenario or wall_scenario(distance_m=distance_m, post_height_m=robot.camera.height_m)
    x, y, th = sc.start_pose(offset_m, heading_deg)
    params = WallFollowingParams.for_robot(robot, distance_m=sc.distance_m, stop_before_m=stop_before_m, side=sc.side)
    strategy = WallFollowing(sc.wall_id, robot, params)
    ep = run_episode(sc.world, SimulatedRobot(robot, RobotState(x, y, th)), _sensor(sc.world, robot, noise_px, seed, fault),
                     strategy, max_time_s=max_time_s)
    return WallRun(ep, sc, strategy, wall_following_metrics(ep, sc, stop_before_m=stop_before_m))


def door_world(robot: RobotConfig, width_m: float) -> DoorScenario:
    """The door set-up for this robot: fiducials ``DOOR_POST_ABOVE_CAMERA_M`` above its camera."""
    return door_scenario(width_m, post_height_m=robot.camera.height_m + DOOR_POST_ABOVE_CAMERA_M)


def door_servoing_run(robot: RobotConfig, start, width_m: float = 0.9, noise_px: float = 0.0, seed=0, fault=None,
                      max_time_s: float = 180.0) -> DoorRun:
    """Door servoing from ``start = (x, y, theta_rad)`` in the door's frame, through the doorway."""
    sc = door_world(robot, width_m)
    post_h = robot.camera.height_m + DOOR_POST_ABOVE_CAMERA_M
    strategy = DoorServoing(sc.door_id, width_m, post_h, robot)
    ep = run_episode(sc.world, SimulatedRobot(robot, RobotState(*start)), _sensor(sc.world, robot, noise_px, seed, fault),
                     strategy, max_time_s=max_time_s)
    setpoint = (-strategy.setpoint_distance_m, 0.0)
    return DoorRun(ep, sc, strategy, door_servoing_metrics(ep, sc, setpoint), setpoint)
