"""Reading and writing files: robot configuration, outputs written atomically."""

from vgnav.io.outputs import atomic_output
from vgnav.io.robot_file import default_robot_config, dump_robot_config, load_robot_config

__all__ = ["atomic_output", "default_robot_config", "dump_robot_config", "load_robot_config"]
