"""vgnav: visually guided navigation of indoor mobile robots.

Closed-loop visual servoing for local moves and a place graph for global
ones, after J. Kosecka, "Visually guided navigation" (1997). The pure
math (camera and features, the servo task, platform kinematics, floor
plan geometry) is importable without I/O or plotting.
"""

from vgnav.errors import (
    ArgumentError,
    ConfigError,
    MapError,
    UnderconstrainedTaskError,
    VgnavError,
)
from vgnav.floorplan import Doorway, FloorPlan, load_floor_plan
from vgnav.places import visibility_polygon
from vgnav.places.build import build_place_model
from vgnav.platform import camera_screw, inputs_from_screw, platform_jacobian
from vgnav.robot import RobotConfig
from vgnav.servo import AdaptiveGain, ConstantGain, ServoTask, check_rank
from vgnav.vision import (
    CameraIntrinsics,
    LineFeature,
    PointFeature,
    line_interaction_matrix,
    point_interaction_matrix,
    project_points,
    project_segments,
)

__version__ = "0.1.0"

__all__ = [
    "VgnavError",
    "ArgumentError",
    "ConfigError",
    "MapError",
    "UnderconstrainedTaskError",
    "Doorway",
    "FloorPlan",
    "load_floor_plan",
    "visibility_polygon",
    "build_place_model",
    "RobotConfig",
    "CameraIntrinsics",
    "PointFeature",
    "LineFeature",
    "point_interaction_matrix",
    "line_interaction_matrix",
    "project_points",
    "project_segments",
    "ServoTask",
    "ConstantGain",
    "AdaptiveGain",
    "check_rank",
    "camera_screw",
    "platform_jacobian",
    "inputs_from_screw",
    "__version__",
]
