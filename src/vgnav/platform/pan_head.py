"""The pan head's law: the pan driven towards a direction (MODEL.md 4), the one law every pan command goes through.

``w_c = clip(k (psi* - psi) - w, +-w_c,max)``: the set-point error times a gain ``k``, less the base's turn rate
``w`` (fed forward: the camera turns at ``w + w_c`` about the vertical, so the view's direction holds while the base
turns), clipped to the head's rate limit. The search sweeps the pan with it, wall following looks along its wall,
door servoing points the pan at its door estimate, ServoC holds the view's direction when it has nothing to centre
(``psi* = psi``). Compiled for the kernels by :mod:`vgnav.platform.kernels`.
"""

from __future__ import annotations

__all__ = ["pan_rate_towards", "clip_symmetric"]


def clip_symmetric(value: float, limit: float) -> float:
    """``value`` clipped to ``[-limit, limit]``."""
    return max(-limit, min(limit, value))


def pan_rate_towards(setpoint_rad: float, pan_rad: float, base_w_rad_s: float, gain_per_s: float,
                     max_rate_rad_s: float) -> float:
    """The pan's rate (rad/s) towards ``setpoint_rad`` (module docstring): ``gain * (setpoint - pan) - w``,
    clipped to ``+-max_rate_rad_s``."""
    return clip_symmetric(gain_per_s * (setpoint_rad - pan_rad) - base_w_rad_s, max_rate_rad_s)
