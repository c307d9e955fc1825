"""Angle helpers (radians)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["wrap_angle", "wrap_scalar"]


def wrap_scalar(angle_rad: float) -> float:
    """:func:`wrap_angle` of one float: the formula the array path and the kernels share (compiled for them by
    :mod:`vgnav.geometry.kernels`)."""
    return angle_rad - 2.0 * math.pi * math.ceil((angle_rad - math.pi) / (2.0 * math.pi))


def wrap_angle(angle_rad):
    """Wrap angles to (-pi, pi].

    ``wrap(a) = a - 2 pi * ceil((a - pi) / (2 pi))``; works element-wise on
    arrays and returns a float for a scalar.
    """
    if isinstance(angle_rad, float):  # a python or numpy float: the same formula in floats
        return float(wrap_scalar(angle_rad))
    a = np.asarray(angle_rad, dtype=float)
    wrapped = a - 2.0 * np.pi * np.ceil((a - np.pi) / (2.0 * np.pi))
    return float(wrapped) if wrapped.ndim == 0 else wrapped
