"""The camera's axes on the base at pan ``psi`` and tilt ``phi`` (MODEL.md 2), as one law on floats.

``x_c = (sin psi, -cos psi, 0)``, ``y_c = (-sin phi cos psi, -sin phi sin psi, -cos phi)``,
``z_c = (cos phi cos psi, cos phi sin psi, -sin phi)``: the columns of ``bRc``
(:mod:`vgnav.platform.frames`). Compiled for the kernels by :mod:`vgnav.platform.kernels`.
"""

from __future__ import annotations

import math

__all__ = ["base_R_camera_rows"]


def base_R_camera_rows(pan_rad: float, tilt_rad: float):
    """``bRc`` as nine floats, row by row (the kernels' form: no array to allocate)."""
    cp, sp = math.cos(pan_rad), math.sin(pan_rad)
    ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
    return (sp, -st * cp, ct * cp,  # columns x_c, y_c, z_c
            -cp, -st * sp, ct * sp,
            0.0, -ct, -st)
