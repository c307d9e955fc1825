"""The robot configuration: base, camera, pan head, per-strategy tilt, strategies and perception
(:mod:`~vgnav.robot.config`), and its file form (:mod:`~vgnav.robot.mapping`).

One immutable :class:`RobotConfig`, read by places, strategies and the simulator alike (nothing hard-codes a camera);
values are SI inside. Robot files are read and written by :mod:`vgnav.io.robot_file`.
"""

from vgnav.robot.config import (SENSORS, STRATEGIES, BaseConfig, CameraConfig, PanConfig, PerceptionConfig, RobotConfig,
                                StrategyConfig, TiltConfig, perception_config)
from vgnav.robot.errors import ERROR_PRESETS, NO_ERRORS, ErrorModel
from vgnav.robot.mapping import BOUNDS, place_robot_mapping, robot_config_from_mapping, robot_config_to_mapping

__all__ = ["BaseConfig", "CameraConfig", "PanConfig", "TiltConfig", "StrategyConfig", "PerceptionConfig",
           "perception_config", "RobotConfig", "SENSORS", "STRATEGIES", "BOUNDS", "robot_config_from_mapping",
           "robot_config_to_mapping", "place_robot_mapping", "ErrorModel", "ERROR_PRESETS", "NO_ERRORS"]
