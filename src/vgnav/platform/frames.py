"""Frames of the mobile camera platform (MODEL.md 2 and 4).

World and base frames: x forward, y left, z up (REP 103); base pose
``(x, y, theta)`` on the floor. The camera's optical centre sits at
``offset_m = (dx, dy, dz)`` in the base frame. The pan head turns the
camera by ``pan_rad`` about the vertical through the optical centre
(positive to the left); the camera is pitched down by ``tilt_rad``.
Camera frame: z along the optical axis, x right, y down. At pan ``psi``
and tilt ``phi`` the camera axes in the base frame are

``x_c = (sin psi, -cos psi, 0)``,
``y_c = (-sin phi cos psi, -sin phi sin psi, -cos phi)``,
``z_c = (cos phi cos psi, cos phi sin psi, -sin phi)``,

the columns of ``bRc`` (at ``psi = phi = 0``: z_c forward, x_c right, y_c down).
"""

from __future__ import annotations

import numpy as np

from vgnav.geometry.se2 import rot2
from vgnav.platform.kernels import base_R_camera, base_R_camera_rows, camera_pose, camera_pose_into

__all__ = ["base_R_camera", "base_R_camera_rows", "camera_pose", "camera_pose_into", "world_T_base", "world_T_camera"]


def world_T_base(x_m: float, y_m: float, theta_rad: float) -> np.ndarray:
    """``wTb`` of a base at ``(x, y)`` with heading ``theta`` on the floor (z = 0)."""
    T = np.eye(4)
    T[:2, :2] = rot2(theta_rad)
    T[:2, 3] = [x_m, y_m]
    return T


def world_T_camera(x_m, y_m, theta_rad, pan_rad, tilt_rad, offset_m) -> np.ndarray:
    """``wTc = wTb bTc`` with ``bTc = [[bRc(pan, tilt), offset], [0, 1]]``."""
    ox, oy, oz = (float(v) for v in offset_m)
    return camera_pose(float(x_m), float(y_m), float(theta_rad), float(pan_rad), float(tilt_rad), ox, oy, oz)


