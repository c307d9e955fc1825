"""The mobile camera platform: unicycle base, pan/tilt head, their kinematics."""

from vgnav.platform.frames import base_R_camera, world_T_base, world_T_camera
from vgnav.platform.kinematics import (
    PLATFORM_INPUTS,
    camera_screw,
    inputs_from_image_law,
    inputs_from_screw,
    platform_jacobian,
)
from vgnav.platform.unicycle import unicycle_step

__all__ = [
    "base_R_camera",
    "world_T_base",
    "world_T_camera",
    "PLATFORM_INPUTS",
    "camera_screw",
    "inputs_from_image_law",
    "inputs_from_screw",
    "platform_jacobian",
    "unicycle_step",
]
