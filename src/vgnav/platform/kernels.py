"""The platform's laws compiled (numba), for the simulated robot, the batch and the strategies' kernels.

- The camera's pose on the base (MODEL.md 2, :mod:`vgnav.platform.frames`): ``bRc`` at pan ``psi`` and tilt
  ``phi``, and ``wTc = wTb bTc``.
- The unicycle base integrated exactly over a control period: with constant ``(v, w)`` for ``dt`` seconds the
  base moves on an arc of radius ``v / w`` through the angle ``d = w dt``, whose chord has length
  ``v dt sinc(d / 2)`` (``sinc(x) = sin(x) / x``) and direction ``theta + d / 2``: ``theta' = theta + d``,
  ``x' = x + v dt sinc(d/2) cos(theta + d/2)``, ``y' = y + v dt sinc(d/2) sin(theta + d/2)``. This equals
  ``x + v (sin(theta') - sin(theta)) / w`` etc., and stays exact and well conditioned down to ``w = 0``.
- The base's limit law, :func:`vgnav.interfaces.motion.limited_rates`, and the pan head's,
  :func:`vgnav.platform.pan_head.pan_rate_towards`, compiled.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.geometry.kernels import compiled
from vgnav.interfaces import motion
from vgnav.platform import camera_axes, kinematics, pan_head

__all__ = ["base_R_camera_rows", "base_R_camera", "camera_pose", "camera_pose_into", "unicycle_step", "limited_rates",
           "pan_rate_towards", "platform_jacobian_columns"]

limited_rates = compiled(motion.limited_rates)
""":func:`vgnav.interfaces.motion.limited_rates`, compiled (the simulated robot's and the kernels')."""


base_R_camera_rows = compiled(camera_axes.base_R_camera_rows)
""":func:`vgnav.platform.camera_axes.base_R_camera_rows`, compiled."""


@njit(cache=True)
def base_R_camera(pan_rad: float, tilt_rad: float) -> np.ndarray:
    """``bRc``: the camera axes (columns x_c, y_c, z_c) in the base frame (compiled)."""
    R = np.empty((3, 3))
    (R[0, 0], R[0, 1], R[0, 2], R[1, 0], R[1, 1], R[1, 2], R[2, 0], R[2, 1], R[2, 2]) = \
        base_R_camera_rows(pan_rad, tilt_rad)
    return R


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


@njit(cache=True)
def unicycle_step(x_m: float, y_m: float, theta_rad: float, v_m_s: float, w_rad_s: float, dt_s: float):
    """The pose ``(x, y, theta)`` after ``dt_s`` at constant ``(v, w)``; theta is not wrapped (compiled: the
    simulated robot's and the batch's)."""
    d = w_rad_s * dt_s
    half = 0.5 * d
    chord = v_m_s * dt_s * (math.sin(half) / half if half != 0.0 else 1.0)  # v dt sinc(d / 2)
    mid = theta_rad + 0.5 * d
    return x_m + chord * math.cos(mid), y_m + chord * math.sin(mid), theta_rad + d


pan_rate_towards = compiled(pan_head.pan_rate_towards)
""":func:`vgnav.platform.pan_head.pan_rate_towards`, compiled."""


platform_jacobian_columns = compiled(kinematics.platform_jacobian_columns)
""":func:`vgnav.platform.kinematics.platform_jacobian_columns`, compiled."""
