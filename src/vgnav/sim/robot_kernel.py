"""The simulated robot's control period, compiled (numba): the simulated robot's and the batch's."""

from __future__ import annotations

import math

from numba import njit

from vgnav.platform.kernels import limited_rates, unicycle_step

__all__ = ["base_step", "odometry"]


@njit(cache=True)
def base_step(x, y, theta, pan, v_now, w_now, v_cmd, w_cmd, pan_rate_cmd, limits, dt_s):
    """One control period (compiled: the simulated robot's and the batch's): the command limited (speed and
    turn rate, their accelerations from the applied ``v_now, w_now``, the pan's rate and angle: the
    :data:`~vgnav.sim.robot.LIMITS` record ``limits``) and held for ``dt_s`` on the exact arc. Returns
    ``(x, y, theta, pan, pan_rate, v, w)``."""
    v, w = limited_rates(v_now, w_now, v_cmd, w_cmd, limits.max_speed_m_s, limits.max_turn_rate_rad_s,
                         limits.max_accel_m_s2, limits.max_turn_accel_rad_s2, dt_s)
    rate = min(max(pan_rate_cmd, -limits.pan_max_rate_rad_s), limits.pan_max_rate_rad_s)
    new_pan = min(max(pan + rate * dt_s, limits.pan_min_rad), limits.pan_max_rad)
    x, y, theta = unicycle_step(x, y, theta, v, w, dt_s)
    return x, y, theta, new_pan, (new_pan - pan) / dt_s, v, w


@njit(cache=True)
def odometry(x0, y0, theta0, x, y):
    """The position ``(x, y)`` in the frame of the start ``(x0, y0, theta0)``: ``R(theta0)^T (q - t)``."""
    dx, dy = x - x0, y - y0
    c, s = math.cos(theta0), math.sin(theta0)
    return c * dx + s * dy, -s * dx + c * dy
