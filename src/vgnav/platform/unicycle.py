"""The unicycle base, integrated exactly over a control period.

With constant ``(v, w)`` for ``dt`` seconds the base moves on an arc of
radius ``v / w`` through the angle ``d = w dt``, whose chord has length
``v dt sinc(d / 2)`` (``sinc(x) = sin(x) / x``) and direction
``theta + d / 2``:

``theta' = theta + d``,
``x' = x + v dt sinc(d/2) cos(theta + d/2)``,
``y' = y + v dt sinc(d/2) sin(theta + d/2)``.

This equals ``x + v (sin(theta') - sin(theta)) / w`` etc., and stays exact
and well conditioned down to ``w = 0`` (a straight line).
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["unicycle_step"]


@njit(cache=True)
def unicycle_step(x_m: float, y_m: float, theta_rad: float, v_m_s: float, w_rad_s: float, dt_s: float):
    """The pose ``(x, y, theta)`` after ``dt_s`` at constant ``(v, w)``; theta is not wrapped (compiled: the
    simulated robot's and the batch's)."""
    d = w_rad_s * dt_s
    half = 0.5 * d
    chord = v_m_s * dt_s * (math.sin(half) / half if half != 0.0 else 1.0)  # v dt sinc(d / 2)
    mid = theta_rad + 0.5 * d
    return x_m + chord * math.cos(mid), y_m + chord * math.sin(mid), theta_rad + d
