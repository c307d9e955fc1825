"""The mobile camera platform: unicycle base, pan/tilt head, their kinematics, and what its camera sees of the floor and the landmarks."""

from vgnav.platform.frames import base_R_camera, world_T_base, world_T_camera
from vgnav.platform.kinematics import (
    PLATFORM_INPUTS,
    camera_screw,
    inputs_from_screw,
    platform_jacobian,
)
from vgnav.platform.floor import (
    floor_line_from_image_line,
    floor_points_from_image,
    image_line_of_floor_line,
    image_of_floor_points,
    virtual_pan_rotation,
)
from vgnav.platform.landmark_geometry import (
    doorway_frame,
    elevated_point_depths,
    elevated_points_in_base,
    pose_from_point_pair,
)
from vgnav.platform.kernels import unicycle_step

__all__ = [
    "base_R_camera",
    "world_T_base",
    "world_T_camera",
    "PLATFORM_INPUTS",
    "camera_screw",
    "inputs_from_screw",
    "platform_jacobian",
    "unicycle_step",
    "floor_line_from_image_line",
    "floor_points_from_image",
    "image_line_of_floor_line",
    "image_of_floor_points",
    "virtual_pan_rotation",
    "doorway_frame",
    "elevated_point_depths",
    "elevated_points_in_base",
    "pose_from_point_pair",
]
