"""vgnav: visually guided navigation of indoor mobile robots.

Closed-loop visual servoing for local moves and a place graph for global ones, after J. Kosecka,
"Visually guided navigation" (1997). The package is layered: the math (``vgnav.vision``: camera and
features; ``vgnav.servo``: the task function; ``vgnav.platform``: the mobile platform's kinematics;
``vgnav.geometry``) does no I/O and no plotting; the floor plan and its places (``vgnav.floorplan``,
``vgnav.places``: shapely and networkx), the strategies and processes, the simulator (``vgnav.sim``) and the
executor (``vgnav.navigation``) build on it; files (``vgnav.io``), plots (``vgnav.viz``, matplotlib
imported only when drawing) and the command line (``vgnav.cli``) sit on top.

What the README's examples use is here at the top level::

    import math, vgnav
    nav = vgnav.navigation_setup("default")          # the default robot, the office's place graph, world, sensor
    result = nav.navigate((3.5, 2.5, math.radians(90)), "door:D1")
"""

from vgnav.errors import (
    ArgumentError,
    ConfigError,
    MapError,
    UnderconstrainedTaskError,
    VgnavError,
)
from vgnav.floorplan import Doorway, FloorPlan, extract_landmarks, load_floor_plan
from vgnav.io import default_robot_config, load_place_graph, load_robot_config, save_place_graph
from vgnav.language import parse_expression, to_text
from vgnav.navigation import NavigationParams, NavigationResult, NavigationSetup, navigate, navigation_setup
from vgnav.places import PlaceModel, build_place_model, plan_route, visibility_polygon
from vgnav.platform import camera_screw, inputs_from_screw, platform_jacobian
from vgnav.robot import RobotConfig
from vgnav.servo import AdaptiveGain, ConstantGain, ServoTask, check_rank
from vgnav.sim import GeometricSensor, SensorNoise, World
from vgnav.strategies import DoorServoing, WallFollowing
from vgnav.vision import (
    CameraIntrinsics,
    LineFeature,
    PointFeature,
    line_interaction_matrix,
    point_interaction_matrix,
    project_points,
    project_segments,
)
from vgnav.viz import animate_navigation, plot_navigation, plot_place_graph, plot_places

__version__ = "0.1.0"

__all__ = [
    "VgnavError", "ArgumentError", "ConfigError", "MapError", "UnderconstrainedTaskError",
    "Doorway", "FloorPlan", "load_floor_plan", "extract_landmarks",
    "RobotConfig", "default_robot_config", "load_robot_config",
    "PlaceModel", "build_place_model", "plan_route", "visibility_polygon", "load_place_graph", "save_place_graph",
    "parse_expression", "to_text",
    "World", "GeometricSensor", "SensorNoise",
    "DoorServoing", "WallFollowing",
    "NavigationParams", "NavigationResult", "NavigationSetup", "navigate", "navigation_setup",
    "plot_navigation", "animate_navigation", "plot_places", "plot_place_graph",
    "CameraIntrinsics", "PointFeature", "LineFeature", "point_interaction_matrix", "line_interaction_matrix",
    "project_points", "project_segments",
    "ServoTask", "ConstantGain", "AdaptiveGain", "check_rank",
    "camera_screw", "platform_jacobian", "inputs_from_screw",
    "__version__",
]
