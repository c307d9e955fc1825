"""The unicycle base, integrated exactly over a control period.

With constant ``(v, w)`` for ``dt`` seconds the base moves on an arc:
``theta' = theta + w dt``,
``x' = x + v (sin(theta') - sin(theta)) / w``,
``y' = y - v (cos(theta') - cos(theta)) / w``,
and on a straight line when ``w = 0`` (the limit, used below
``|w dt| < 1e-9`` with its series).
"""

from __future__ import annotations

import math

__all__ = ["unicycle_step"]


def unicycle_step(x_m: float, y_m: float, theta_rad: float, v_m_s: float, w_rad_s: float, dt_s: float):
    """The pose ``(x, y, theta)`` after ``dt_s`` at constant ``(v, w)``; theta is not wrapped."""
    dth = w_rad_s * dt_s
    if abs(dth) < 1e-9:
        # chord of an almost straight arc: heading at mid-step, length v dt
        mid = theta_rad + 0.5 * dth
        return x_m + v_m_s * dt_s * math.cos(mid), y_m + v_m_s * dt_s * math.sin(mid), theta_rad + dth
    th1 = theta_rad + dth
    r = v_m_s / w_rad_s
    return x_m + r * (math.sin(th1) - math.sin(theta_rad)), y_m - r * (math.cos(th1) - math.cos(theta_rad)), th1
