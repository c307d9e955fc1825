"""The camera velocity screw of the mobile platform (MODEL.md 4, paper 2.1 eqs. 4-5).

Base inputs: forward speed ``v`` (m/s) and turn rate ``w`` (rad/s); pan rate
``w_c`` (rad/s). The optical centre moves with ``V_M + Omega_M x P``
(only the base rate enters the cross product: the pan axis passes through
the optical centre), and the camera turns at ``w + w_c`` about the
vertical. In the camera frame, with

``a =  cos(psi) (v - dy w) + sin(psi) dx w``
``b = -sin(psi) (v - dy w) + cos(psi) dx w``

the screw is ``T = [-b, -a sin(phi), a cos(phi), 0, -(w + w_c) cos(phi), -(w + w_c) sin(phi)]``
(``dz`` drops out). It is linear in ``u = (v, w, w_c)``: ``T = J u`` with
the 6 x 3 :func:`platform_jacobian`. Only its 3-D column space is
reachable; :func:`inputs_from_screw` is the least-squares inverse onto
it. Image-space laws reach the inputs through the task function
(:class:`~vgnav.servo.ServoTask` with columns of this Jacobian).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "PLATFORM_INPUTS",
    "platform_jacobian_columns",
    "camera_screw",
    "platform_jacobian",
    "inputs_from_screw",
]

PLATFORM_INPUTS = ("v", "w", "pan_rate")


def platform_jacobian_columns(pan_rad: float, tilt_rad: float, dx_m: float, dy_m: float):
    """The columns ``(J_v, J_w, J_c)`` of the platform Jacobian (each six floats of the camera screw per unit
    input), the law every user of ``J`` calls (compiled for the kernels by :mod:`vgnav.platform.kernels`):

    ``dT/dv = [sin psi, -cos psi sin phi, cos psi cos phi, 0, 0, 0]``,
    ``dT/dw = [-b_w, -a_w sin phi, a_w cos phi, 0, -cos phi, -sin phi]`` with
    ``a_w = -cos(psi) dy + sin(psi) dx``, ``b_w = sin(psi) dy + cos(psi) dx``,
    ``dT/dw_c = [0, 0, 0, 0, -cos phi, -sin phi]``.
    """
    cp, sp = math.cos(pan_rad), math.sin(pan_rad)
    ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
    a_w = -cp * dy_m + sp * dx_m
    b_w = sp * dy_m + cp * dx_m
    return ((sp, -cp * st, cp * ct, 0.0, 0.0, 0.0),
            (-b_w, -a_w * st, a_w * ct, 0.0, -ct, -st),
            (0.0, 0.0, 0.0, 0.0, -ct, -st))


def platform_jacobian(pan_rad: float, tilt_rad: float, offset_m) -> np.ndarray:
    """``J`` (6 x 3) with ``T_cam = J [v, w, w_c]^T``: :func:`platform_jacobian_columns` as a matrix."""
    return np.array(platform_jacobian_columns(float(pan_rad), float(tilt_rad), float(offset_m[0]),
                                              float(offset_m[1]))).T.copy()


def camera_screw(v_m_s, w_rad_s, pan_rate_rad_s, pan_rad, tilt_rad, offset_m) -> np.ndarray:
    """The camera velocity screw ``T = [vx, vy, vz, wx, wy, wz]`` (camera frame) of the platform."""
    return platform_jacobian(pan_rad, tilt_rad, offset_m) @ np.array([v_m_s, w_rad_s, pan_rate_rad_s], dtype=float)


def inputs_from_screw(T_cam, jacobian, weights=None) -> np.ndarray:
    """``u = argmin |W (J u - T_cam)|``: the reachable part of a desired camera screw.

    ``weights`` (6,) scale the screw components (default all 1, so metres
    and radians count alike). Returns ``(v, w, w_c)``.
    """
    J = np.asarray(jacobian, dtype=float)
    W = np.ones(6) if weights is None else np.asarray(weights, dtype=float)
    u, *_ = np.linalg.lstsq(W[:, None] * J, W * np.asarray(T_cam, dtype=float), rcond=None)
    return u
