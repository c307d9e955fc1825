"""The pinhole camera's projection, the laws every projecting function calls (MODEL.md 2).

A camera-frame point ``(X, Y, Z)`` (m) in front of the camera has the normalized image coordinates
``x = X / Z, y = Y / Z`` (unit focal length, :func:`pinhole`) and the pixels ``u = fx x + cx, v = fy y + cy``
(:func:`to_pixels`). Written for floats or numpy arrays alike (elementwise), and compiled as they are for the
kernels (:mod:`vgnav.vision.kernels`).
"""

from __future__ import annotations

__all__ = ["pinhole", "to_pixels"]


def pinhole(X, Y, Z) -> tuple:
    """``(x, y) = (X / Z, Y / Z)``: the normalized image of the camera-frame point ``(X, Y, Z)``, ``Z > 0``."""
    return X / Z, Y / Z


def to_pixels(x, y, fx_px, fy_px, cx_px, cy_px) -> tuple:
    """``(u, v) = (fx x + cx, fy y + cy)``: normalized image coordinates to pixels."""
    return fx_px * x + cx_px, fy_px * y + cy_px
