"""The interaction matrix of an image line, as one law on floats (MODEL.md 3; Espiau, Chaumette and Rives 1992).

The image line ``x cos(theta) + y sin(theta) = rho`` of a 3-D line on the plane ``A X + B Y + C Z + D = 0``
(camera frame, ``D != 0``) moves as ``d(rho, theta)/dt = L T`` with the camera screw ``T``:

``lambda_rho   = (A rho cos(theta) + B rho sin(theta) + C) / D``
``lambda_theta = (A sin(theta) - B cos(theta)) / D``
``L_rho   = [lambda_rho cos, lambda_rho sin, -lambda_rho rho, (1 + rho^2) sin, -(1 + rho^2) cos, 0]``
``L_theta = [lambda_theta cos, lambda_theta sin, -lambda_theta rho, -rho cos, -rho sin, -1]``

:func:`~vgnav.vision.features.line_interaction_matrix` builds its matrices from this law (one line or N as
arrays), and wall following's compiled tick calls it compiled (:mod:`vgnav.geometry.kernels`).
"""

from __future__ import annotations

import math

__all__ = ["line_interaction_rows", "line_rows_cos_sin", "row_dot"]


def line_rows_cos_sin(rho, c, s, A, B, C, D):
    """``(L_rho, L_theta)`` (module docstring) from ``c = cos(theta)``, ``s = sin(theta)``: floats, or arrays
    (elementwise, numpy) for the matrices of N lines."""
    lr, lt, q = (A * rho * c + B * rho * s + C) / D, (A * s - B * c) / D, 1.0 + rho * rho
    return ((lr * c, lr * s, -lr * rho, q * s, -q * c, 0.0),
            (lt * c, lt * s, -lt * rho, -rho * c, -rho * s, -1.0))


def line_interaction_rows(rho: float, theta_rad: float, A: float, B: float, C: float, D: float):
    """``(L_rho, L_theta)``, each six floats (module docstring): :func:`line_rows_cos_sin` at ``theta_rad``."""
    return line_rows_cos_sin(rho, math.cos(theta_rad), math.sin(theta_rad), A, B, C, D)


def row_dot(row, column) -> float:
    """``row . column`` of two six-vectors (a row of ``L`` and a column of the platform Jacobian), summed in order."""
    return (row[0] * column[0] + row[1] * column[1] + row[2] * column[2] + row[3] * column[3]
            + row[4] * column[4] + row[5] * column[5])
