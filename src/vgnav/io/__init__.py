"""Reading and writing files: the robot configuration, the place graph, outputs written atomically."""

from vgnav.io.outputs import atomic_output
from vgnav.io.place_graph_file import graph_floor_plan, load_place_graph, save_place_graph
from vgnav.io.robot_file import default_robot_config, dump_robot_config, load_robot_config

__all__ = ["atomic_output", "default_robot_config", "dump_robot_config", "load_robot_config", "graph_floor_plan",
           "load_place_graph", "save_place_graph"]
