"""The image lines' laws in floats: one line's canonical form, its line from homogeneous coordinates, its
representation nearest a reference (MODEL.md 3). Compiled for the kernels and the scalar paths of
:mod:`vgnav.vision.lines` by :mod:`vgnav.vision.lines_kernel`.
"""

from __future__ import annotations

import math

from vgnav.geometry.angles import wrap_scalar

__all__ = ["normalize_scalar", "line_scalar", "nearest_line_scalar"]


def normalize_scalar(rho: float, theta: float) -> tuple[float, float]:
    """:func:`normalize_line` of one line, in floats (the same values as the array path)."""
    if rho < 0:
        rho, theta = -rho, theta + math.pi
    rho = rho + 0.0
    theta = wrap_scalar(theta)
    if rho == 0:
        theta = wrap_scalar(2.0 * theta) / 2.0
    return rho, theta


def line_scalar(nx: float, ny: float, nz: float) -> tuple[float, float]:
    """:func:`_line_from_homogeneous` of one row, in floats: canonical ``(rho, theta)``, NaN when degenerate."""
    k = math.hypot(nx, ny)
    if not k > 1e-12 * max(math.sqrt(nx * nx + ny * ny + nz * nz), 1e-300):
        return math.nan, math.nan
    return normalize_scalar(-nz / k, math.atan2(ny, nx))


def nearest_line_scalar(rho: float, theta: float, rho_ref: float, theta_ref: float) -> tuple[float, float]:
    """:func:`nearest_line_representation` of one line, in floats (the kernels' and the scalar path's)."""
    same, flip = wrap_scalar(theta - theta_ref), wrap_scalar(theta + math.pi - theta_ref)
    if (-rho - rho_ref) ** 2 + flip**2 < (rho - rho_ref) ** 2 + same**2:
        return -rho, theta_ref + flip
    return rho, theta_ref + same
