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
reachable; :func:`inputs_from_screw` and :func:`inputs_from_image_law`
are the least-squares inverses onto it.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from vgnav.errors import VgnavError

__all__ = [
    "PLATFORM_INPUTS",
    "camera_screw",
    "platform_jacobian",
    "inputs_from_screw",
    "inputs_from_image_law",
]

PLATFORM_INPUTS = ("v", "w", "pan_rate")


def platform_jacobian(pan_rad: float, tilt_rad: float, offset_m) -> np.ndarray:
    """``J`` (6 x 3) with ``T_cam = J [v, w, w_c]^T``.

    Columns: ``dT/dv = [sin psi, -cos psi sin phi, cos psi cos phi, 0, 0, 0]``,
    ``dT/dw = [-b_w, -a_w sin phi, a_w cos phi, 0, -cos phi, -sin phi]`` with
    ``a_w = -cos(psi) dy + sin(psi) dx``, ``b_w = sin(psi) dy + cos(psi) dx``,
    ``dT/dw_c = [0, 0, 0, 0, -cos phi, -sin phi]``.
    """
    dx, dy = float(offset_m[0]), float(offset_m[1])
    cp, sp = np.cos(pan_rad), np.sin(pan_rad)
    ct, st = np.cos(tilt_rad), np.sin(tilt_rad)
    a_w = -cp * dy + sp * dx
    b_w = sp * dy + cp * dx
    return np.array(
        [
            [sp, -b_w, 0.0],
            [-cp * st, -a_w * st, 0.0],
            [cp * ct, a_w * ct, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, -ct, -ct],
            [0.0, -st, -st],
        ]
    )


def camera_screw(v_m_s, w_rad_s, pan_rate_rad_s, pan_rad, tilt_rad, offset_m) -> np.ndarray:
    """The camera velocity screw ``T = [vx, vy, vz, wx, wy, wz]`` (camera frame) of the platform."""
    return platform_jacobian(pan_rad, tilt_rad, offset_m) @ np.array([v_m_s, w_rad_s, pan_rate_rad_s], dtype=float)


def _input_mask(free) -> np.ndarray:
    names = PLATFORM_INPUTS if free is None else tuple(free)
    unknown = [n for n in names if n not in PLATFORM_INPUTS]
    if unknown:
        raise VgnavError(f"unknown platform inputs {unknown}; choose from {PLATFORM_INPUTS}")
    return np.array([n in names for n in PLATFORM_INPUTS])


def inputs_from_screw(T_cam, jacobian, weights=None) -> np.ndarray:
    """``u = argmin |W (J u - T_cam)|``: the reachable part of a desired camera screw.

    ``weights`` (6,) scale the screw components (default all 1, so metres
    and radians count alike). Returns ``(v, w, w_c)``.
    """
    J = np.asarray(jacobian, dtype=float)
    W = np.ones(6) if weights is None else np.asarray(weights, dtype=float)
    u, *_ = np.linalg.lstsq(W[:, None] * J, W * np.asarray(T_cam, dtype=float), rcond=None)
    return u


def inputs_from_image_law(L, s_dot_desired, jacobian, free=None, fixed: Mapping[str, float] | None = None) -> np.ndarray:
    """The platform inputs that best realise a desired feature velocity.

    Solves ``L J u = s_dot_desired`` in least squares for the ``free``
    inputs (default all of ``v, w, pan_rate``), the others held at their
    ``fixed`` values (default 0): with an image-space law
    ``s_dot_desired = -lambda (s - s_d)`` this is the servo law on the
    reachable directions. Returns the full ``(v, w, w_c)``.

    When the optical centre is on the base's axis (``dx = dy = 0``) the
    columns of ``w`` and ``w_c`` coincide: only ``w + w_c`` is constrained
    and the least-norm solution splits it equally. Fix one of them (as
    door servoing fixes ``w`` from the heading law) to get the other.
    """
    mask = _input_mask(free)
    u = np.zeros(3)
    for name, value in (fixed or {}).items():
        if name not in PLATFORM_INPUTS:
            raise VgnavError(f"unknown platform input {name!r}; choose from {', '.join(PLATFORM_INPUTS)}")
        i = PLATFORM_INPUTS.index(name)
        if mask[i]:
            raise VgnavError(f"input {name!r} is both free and fixed")
        u[i] = value
    LJ = np.asarray(L, dtype=float) @ np.asarray(jacobian, dtype=float)
    rhs = np.asarray(s_dot_desired, dtype=float) - LJ[:, ~mask] @ u[~mask]
    sol, *_ = np.linalg.lstsq(LJ[:, mask], rhs, rcond=None)
    u[mask] = sol
    return u
