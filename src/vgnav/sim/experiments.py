"""One closed-loop run of a strategy on the paper's set-ups: world, robot, sensor, the strategy's task, figures.

The command line, the tests and the evaluation scripts all build their runs here, so a run means the same
everywhere: the strategy's task as the task language writes it (``FollowWall(wall, side) : Stop(end)``,
``RelPosition(door, s_d) : Pass(door)``), its processes those ``vgnav run`` runs (given this set-up's strategy
parameters), in the one closed loop with the safety monitor (:func:`~vgnav.sim.episode.run_task`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from vgnav.errors import ArgumentError
from vgnav.perception.camera_models import robot_for_sensor
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.places.graph import Goal
from vgnav.robot import RobotConfig
from vgnav.processes.registry import standard_registry
from vgnav.sim.episode import Episode, run_task
from vgnav.sim.evaluate import door_servoing_metrics, wall_following_metrics
from vgnav.sim.geometric_sensor import check_noise
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.scenarios import DoorScenario, WallScenario, door_scenario, wall_scenario
from vgnav.sim.run_errors import NO_RUN_ERRORS, RunErrors, run_errors_for
from vgnav.sim.sensors import make_sensor, true_post_height_m
from vgnav.sim.verdict import outcome_of, truth_of
from vgnav.sim.world import sills_of
from vgnav.strategies.door_servoing import DoorServoing
from vgnav.strategies.wall_following import WallFollowing, WallFollowingParams

__all__ = ["WallRun", "DoorRun", "wall_following_run", "wall_following_episode", "door_servoing_run", "door_world",
           "check_wall_setup",
           "check_door_setup"]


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


def check_wall_setup(robot: RobotConfig, distance_m: float, stop_before_m: float, heading_deg: float | None = None,
                     offset_m: float | None = None) -> None:
    """The Fig. 4 set-up's values for ``robot``: the desired distance 0.3 to 4 m and beyond the robot's
    radius + 5 cm, the stop 0 to 8 m before the wall's end, the start heading within +-180 deg and its
    offset keeping the disc on the floor and off the wall (when given). An
    :class:`~vgnav.errors.ArgumentError` names the value at fault."""
    if not 0.3 <= distance_m <= 4.0:
        raise ArgumentError(f"must be between 0.3 and 4 m, got {distance_m:g}", "distance_m")
    if distance_m <= robot.base.radius_m + 0.05:
        raise ArgumentError(f"must exceed the robot radius ({robot.base.radius_m:g} m) with a margin", "distance_m")
    if not 0.0 <= stop_before_m <= 8.0:
        raise ArgumentError(f"must be between 0 and 8 m, got {stop_before_m:g}", "stop_before_m")
    if heading_deg is not None and not -180.0 <= heading_deg <= 180.0:
        raise ArgumentError(f"must be between -180 and 180 deg, got {heading_deg:g}", "heading_deg")
    if offset_m is not None and not -distance_m + robot.base.radius_m < offset_m <= 3.0:
        raise ArgumentError(f"puts the robot's disc into the wall or off the floor: {offset_m:g} m", "offset_m")


def check_door_setup(robot: RobotConfig, width_m: float, start=None) -> None:
    """The door set-up's values for ``robot``: a door 0.5 to 2 m wide with 5 cm to spare each side of the
    disc, a start ``(x, y, theta_rad)`` (when given) in front of it (x < 0) with the disc on the floor."""
    if not 0.5 <= width_m <= 2.0:
        raise ArgumentError(f"must be between 0.5 and 2 m, got {width_m:g}", "width_m")
    if width_m <= 2 * robot.base.radius_m + 0.1:
        raise ArgumentError(f"{width_m:g} m is too narrow for the robot's {2 * robot.base.radius_m:g} m disc", "width_m")
    if start is not None:
        x, y = float(start[0]), float(start[1])
        if x >= 0:
            raise ArgumentError(f"the robot must start in front of the door (x < 0), got x = {x:g}", "start")
        if door_world(robot, width_m).world.clearance_m(x, y, robot.base.radius_m) < 0:
            raise ArgumentError(f"the robot's disc at ({x:g}, {y:g}) overlaps a wall or leaves the floor", "start")


def wall_following_run(robot: RobotConfig, heading_deg: float, offset_m: float, distance_m: float | None = None,
                       stop_before_m: float | None = None, noise_px: float = 0.0, seed=0, fault=None,
                       max_time_s: float = 180.0, scenario: WallScenario | None = None,
                       sensor: str | None = None, observer=None, law: str = "designed",
                       paper_gain_per_s: float | None = None) -> WallRun:
    """Wall following from ``(offset, heading)`` on the Fig. 4 wall; ``fault`` wraps the sensor (e.g. a blackout);
    ``sensor``: ``geometric`` or ``rendered`` (default: the robot's own, :func:`~vgnav.sim.sensors.make_sensor`);
    ``observer`` sees
    each rendered frame; ``law``: the image law, ``designed`` or ``paper`` (eq. 6, its ``k_p`` ``paper_gain_per_s``;
    :class:`~vgnav.strategies.wall_following.WallFollowingParams`).
    The distance and stop-before default to the robot's strategy configuration."""
    distance_m = robot.strategies.wall_distance_m if distance_m is None else distance_m
    stop_before_m = robot.strategies.stop_before_m if stop_before_m is None else stop_before_m
    if scenario is None:
        check_wall_setup(robot, distance_m, stop_before_m, heading_deg, offset_m)
    check_noise(noise_px, seed)
    robot = _robot_for(robot, sensor)
    sc = scenario or wall_scenario(distance_m=distance_m, post_height_m=robot.camera.height_m)
    x, y, th = sc.start_pose(offset_m, heading_deg)
    params = WallFollowingParams.for_robot(robot, distance_m=sc.distance_m, stop_before_m=stop_before_m, side=sc.side,
                                           law=law, paper_gain_per_s=paper_gain_per_s)
    robot_map = _map_of(sc, robot)
    errors = run_errors_for(robot, seed)
    ep = wall_following_episode(sc.world, robot, sc.wall_id, (x, y, th), params,
                                _sensor(sc.world, robot, noise_px, seed, fault, observer, robot_map, errors),
                                max_time_s, robot_map, errors)
    strategy = ep.sessions[("wall", sc.wall_id)]
    stop = replace(robot.strategies, wall_distance_m=sc.distance_m, stop_before_m=stop_before_m)
    _judge(ep, sc.world, sc.wall_id, stop)
    return WallRun(ep, sc, strategy, wall_following_metrics(ep, sc, stop_before_m=stop_before_m))


def _sensor(world, robot, noise_px, seed, fault, observer, robot_map, errors):
    """The camera of a run whose calibration errs by ``errors``: imaging through the true camera."""
    return make_sensor(world, robot, noise_px, seed, fault, observer, robot_map=robot_map,
                       true_intrinsics=errors.true_intrinsics(robot.camera.intrinsics))


def _judge(ep: Episode, world, landmark_id: str, strategies) -> None:
    """The episode's truth and outcome (:mod:`vgnav.sim.verdict`): a wall's stop point reached, a doorway passed."""
    truth = truth_of(Goal(landmark_id, node=landmark_id), ep.trajectory, world, None, None, strategies, ep.time_s)
    ep.truth, ep.outcome = truth, outcome_of(ep.status, truth)


def wall_following_episode(world, robot: RobotConfig, wall_id: str, start, params: WallFollowingParams, sensor,
                           max_time_s: float = 180.0, robot_map: LandmarkMap | None = None,
                           errors: RunErrors = NO_RUN_ERRORS) -> Episode:
    """``FollowWall(wall_id, side) : Stop(end)`` from ``start = (x, y, theta_rad)`` in ``world`` with ``sensor``, the
    strategy's ``params`` given (its side the task's), on the robot's map ``robot_map`` (default: the world's plan
    and landmarks, :func:`_map_of`), the robot's wheels and camera erring by ``errors``: the run every
    wall-following experiment makes (the batch equals it)."""
    robot_map = robot_map or LandmarkMap.for_robot(world.plan, robot, world.landmarks)
    registry = standard_registry(robot, robot_map, make_wall=lambda wall, side: WallFollowing(wall, robot, params))
    return run_task(world, SimulatedRobot(robot, RobotState(*start), errors=errors, sills=sills_of(world)), sensor,
                    f"FollowWall({wall_id}, {params.side}) : Stop(end)", registry, robot.tilt_rad("wall_following"),
                    {wall_id}, max_time_s)


def _robot_for(robot: RobotConfig, sensor: str | None) -> RobotConfig:
    """``robot`` with the camera ``sensor`` (None: its own; :func:`~vgnav.perception.camera_models.robot_for_sensor`)."""
    return robot if sensor is None else robot_for_sensor(robot, sensor)


def _map_of(scenario, robot: RobotConfig) -> LandmarkMap:
    """The robot's map of a set-up: its floor plan, the doorways' posts where the robot's perception sees them."""
    return LandmarkMap.for_robot(scenario.world.plan, robot, scenario.world.landmarks)


def door_world(robot: RobotConfig, width_m: float) -> DoorScenario:
    """The door set-up for this robot: its posts where its camera shows them
    (:func:`~vgnav.sim.sensors.true_post_height_m`: the geometric camera's fiducials above its optical centre, or
    the rendered door frames' floor contacts)."""
    return door_scenario(width_m, post_height_m=true_post_height_m(robot))


def door_servoing_run(robot: RobotConfig, start, width_m: float = 0.9, noise_px: float = 0.0, seed=0, fault=None,
                      max_time_s: float = 180.0, sensor: str | None = None, observer=None) -> DoorRun:
    """Door servoing from ``start = (x, y, theta_rad)`` in the door's frame, through the doorway
    (the values checked by :func:`check_door_setup` and :func:`~vgnav.sim.geometric_sensor.check_noise`). With
    ``sensor="rendered"`` the robot is :func:`~vgnav.perception.camera_models.robot_for_sensor`'s (door servoing tilted to see the posts' feet;
    default: the robot's own sensor)."""
    check_door_setup(robot, width_m, start)
    check_noise(noise_px, seed)
    robot = _robot_for(robot, sensor)
    sc = door_world(robot, width_m)
    robot_map = _map_of(sc, robot)
    setpoint_m = DoorServoing.on_robot(sc.door_id, width_m, robot).setpoint_distance_m
    registry = standard_registry(robot, robot_map,
                                 make_door=lambda door_id: DoorServoing.on_robot(door_id, width_m, robot))
    errors = run_errors_for(robot, seed)
    ep = run_task(sc.world, SimulatedRobot(robot, RobotState(*start), errors=errors, sills=sills_of(sc.world)),
                  _sensor(sc.world, robot, noise_px, seed, fault, observer, robot_map, errors),
                  f"RelPosition({sc.door_id}, {setpoint_m!r}) : Pass({sc.door_id})", registry,
                  robot.tilt_rad("door_servoing"), {sc.door_id}, max_time_s)
    strategy = ep.sessions.get(("door", sc.door_id)) or DoorServoing.on_robot(sc.door_id, width_m, robot)
    setpoint = (-strategy.setpoint_distance_m, 0.0)
    _judge(ep, sc.world, sc.door_id, robot.strategies)
    return DoorRun(ep, sc, strategy, door_servoing_metrics(ep, sc, setpoint), setpoint)
