"""vgnav: visually guided navigation of indoor mobile robots.

Closed-loop visual servoing for local moves and a place graph for global ones, after J. Kosecka, "Visually guided
navigation" (1997). The package is a house of layers: the robot's interfaces at the bottom (``vgnav.interfaces``:
status, commands, measurements, the body and localization ports), the math (``vgnav.geometry``, ``vgnav.vision``,
``vgnav.servo``, ``vgnav.platform``) with no I/O and no plotting, the floor plan and its places (``vgnav.floorplan``,
``vgnav.places``), the robot (``vgnav.strategies``, ``vgnav.perception``, ``vgnav.language``, ``vgnav.processes``,
``vgnav.navigation``), which talks to the world only through its ports; files (``vgnav.io``), plots (``vgnav.viz``),
the simulator (``vgnav.sim``: one adapter of the ports, and what composes a simulated run), the benchmarks
(``vgnav.bench``) and the command line (``vgnav.cli``) on top.

What the README's examples use is here at the top level, each name loaded on first use (PEP 562: ``import vgnav``
or ``import vgnav.vision`` loads neither the simulator, nor navigation, nor matplotlib, nor numba)::

    import math, vgnav
    nav = vgnav.navigation_setup("default")          # the default robot, the office's place graph, world, camera
    result = nav.navigate((3.5, 2.5, math.radians(90)), "door:D1")
"""

from vgnav._lazy import lazy_names
from vgnav._version import __version__

_NAMES = {
    "VgnavError": "errors", "ArgumentError": "errors", "ConfigError": "errors", "MapError": "errors",
    "UnderconstrainedTaskError": "errors",
    "Doorway": "floorplan", "FloorPlan": "floorplan", "load_floor_plan": "floorplan", "extract_landmarks": "floorplan",
    "RobotConfig": "robot", "ErrorModel": "robot", "ERROR_PRESETS": "robot",
    "default_robot_config": "io", "load_robot_config": "io", "load_place_graph": "io", "save_place_graph": "io",
    "PlaceModel": "places", "build_place_model": "places", "plan_route": "places", "visibility_polygon": "places",
    "parse_expression": "language", "to_text": "language",
    "World": "sim", "GeometricSensor": "sim", "SensorNoise": "sim", "NavigationResult": "sim", "NavigationSetup": "sim",
    "navigate": "sim", "navigation_setup": "sim",
    "NavigationParams": "navigation",
    "DoorServoing": "strategies", "WallFollowing": "strategies",
    "plot_navigation": "viz", "animate_navigation": "viz", "plot_places": "viz", "plot_place_graph": "viz",
    "CameraIntrinsics": "vision", "PointFeature": "vision", "LineFeature": "vision",
    "point_interaction_matrix": "vision", "line_interaction_matrix": "vision", "project_points": "vision",
    "project_segments": "vision",
    "ServoTask": "servo", "ConstantGain": "servo", "AdaptiveGain": "servo", "check_rank": "servo",
    "camera_screw": "platform", "platform_jacobian": "platform", "inputs_from_screw": "platform",
}

__all__ = [*_NAMES, "__version__"]


__getattr__, __dir__ = lazy_names("vgnav", _NAMES, globals())
