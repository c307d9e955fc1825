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

import math

import numpy as np
from numba import njit

from vgnav.geometry.se2 import rot2

__all__ = ["base_R_camera", "base_R_camera_rows", "camera_pose", "camera_pose_into", "world_T_base", "world_T_camera"]


@njit(cache=True)
def base_R_camera_rows(pan_rad: float, tilt_rad: float):
    """``bRc`` as nine floats, row by row (the kernels' form: no array to allocate)."""
    cp, sp = math.cos(pan_rad), math.sin(pan_rad)
    ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
    return (sp, -st * cp, ct * cp,  # columns x_c, y_c, z_c
            -cp, -st * sp, ct * sp,
            0.0, -ct, -st)


@njit(cache=True)
def base_R_camera(pan_rad: float, tilt_rad: float) -> np.ndarray:
    """``bRc``: the camera axes (columns x_c, y_c, z_c) in the base frame (compiled)."""
    R = np.empty((3, 3))
    (R[0, 0], R[0, 1], R[0, 2], R[1, 0], R[1, 1], R[1, 2], R[2, 0], R[2, 1], R[2, 2]) = \
        base_R_camera_rows(pan_rad, tilt_rad)
    return R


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


@njit(cache=True)
def camera_pose(x_m, y_m, theta_rad, pan_rad, tilt_rad, ox, oy, oz) -> np.ndarray:
    """:func:`world_T_camera` with the offset as three floats, compiled (the robot's)."""
    out = np.empty((4, 4))
    camera_pose_into(out, x_m, y_m, theta_rad, pan_rad, tilt_rad, ox, oy, oz)
    return out


@njit(cache=True)
def camera_pose_into(out, x_m, y_m, theta_rad, pan_rad, tilt_rad, ox, oy, oz):
    """:func:`camera_pose` written into ``out`` (4, 4) (the batch's: no array to allocate)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = base_R_camera_rows(pan_rad, tilt_rad)
    c, s = math.cos(theta_rad), math.sin(theta_rad)
    # Rz(theta) bRc, row by row
    out[0, 0], out[0, 1], out[0, 2] = c * r00 - s * r10, c * r01 - s * r11, c * r02 - s * r12
    out[1, 0], out[1, 1], out[1, 2] = s * r00 + c * r10, s * r01 + c * r11, s * r02 + c * r12
    out[2, 0], out[2, 1], out[2, 2] = r20, r21, r22
    out[0, 3], out[1, 3], out[2, 3] = x_m + c * ox - s * oy, y_m + s * ox + c * oy, oz
    out[3, 0], out[3, 1], out[3, 2], out[3, 3] = 0.0, 0.0, 0.0, 1.0
