"""Simulation: the camera in the loop.

The world (a floor plan extruded, its landmarks with ids), the geometric sensor and its noise, the robot
under its limits, the episode loop, the paper's set-ups (the Fig. 4 wall, the door) and their runs, a
free-flying camera for IBVS. The rendered camera and its recognition are :mod:`vgnav.sim.rendered_sensor`
(with :mod:`vgnav.sim.render` and its compiled loops, :mod:`vgnav.sim.raycast`), imported on their own so
that ``import vgnav`` does not load OpenCV (numba it does: the visibility kernel, the geometric sensor's wall
view and its occlusion tests are compiled, :mod:`vgnav.sim.wall_view`, :mod:`vgnav.sim.occlusion`).
"""

from vgnav.sim.episode import Episode, run_episode
from vgnav.sim.experiments import (
    DoorRun,
    WallRun,
    check_door_setup,
    check_noise,
    check_wall_setup,
    door_servoing_run,
    door_world,
    wall_following_run,
)
from vgnav.sim.free_camera import (
    FreeCameraRun,
    StartOffset,
    desired_pose_facing,
    perturbed_pose,
    point_features,
    run_free_camera_ibvs,
    sample_start_offsets,
    square_target,
)
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.scenarios import DoorScenario, WallScenario, door_scenario, wall_scenario
from vgnav.sim.sensor import GeometricSensor, Measurement, Sensor, SensorNoise
from vgnav.sim.world import DOOR_POST_ABOVE_CAMERA_M, World

__all__ = [
    "Episode", "run_episode",
    "DoorRun", "WallRun", "check_door_setup", "check_noise", "check_wall_setup", "door_servoing_run", "door_world",
    "wall_following_run",
    "FreeCameraRun", "StartOffset", "desired_pose_facing", "perturbed_pose", "point_features", "run_free_camera_ibvs",
    "sample_start_offsets", "square_target",
    "RobotState", "SimulatedRobot",
    "DoorScenario", "WallScenario", "door_scenario", "wall_scenario",
    "GeometricSensor", "Measurement", "Sensor", "SensorNoise",
    "DOOR_POST_ABOVE_CAMERA_M", "World",
]
