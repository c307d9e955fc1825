"""The image point's interaction rows (MODEL.md 3): the law :mod:`vgnav.vision.features` builds its matrices from
and :mod:`vgnav.vision.features_kernel` compiles as it is."""

from __future__ import annotations

__all__ = ["point_x_row", "point_y_row"]


def point_x_row(x, y, Z) -> tuple:
    """The row ``L_x = [-1/Z, 0, x/Z, x y, -(1 + x^2), y]`` of a normalized image point ``(x, y)`` at depth
    ``Z`` (m): ``dx/dt = L_x T``.

    One law for every caller: floats or arrays (elementwise) from numpy, and compiled as it is for the
    kernels (:mod:`vgnav.vision.features_kernel`, the pan's centring law).
    """
    iz = 1.0 / Z
    return (-iz, 0.0, x * iz, x * y, -(1.0 + x * x), y)


def point_y_row(x, y, Z) -> tuple:
    """The row ``L_y = [0, -1/Z, y/Z, 1 + y^2, -x y, -x]`` (as :func:`point_x_row`)."""
    iz = 1.0 / Z
    return (0.0, -iz, y * iz, 1.0 + y * y, -x * y, -x)
