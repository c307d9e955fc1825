"""ServoC's law in numbers, compiled (numba): :mod:`vgnav.strategies.centring`'s (paper 2.3, eq. 7)."""

from __future__ import annotations

import numpy as np
from numba import njit

from vgnav.platform.kernels import platform_jacobian_columns
from vgnav.vision.features_kernel import point_x_row

__all__ = ["centring_law"]


@njit(cache=True)
def centring_law(xy, depths_m, pan_rad, tilt_rad, dx, dy, v_m_s, w_rad_s, gain_per_s):
    """The law's numbers (compiled): ``(w_c, e, L_m J_c, L_m* J_c)`` for the points ``xy`` (N, 2) at depths
    ``depths_m`` (N,), ``e = x_m - x_m*`` against the same points shifted to a zero mean, ``L_m`` the mean of
    the points' ``L_x`` rows (:func:`~vgnav.vision.point_laws.point_x_row`, compiled) and ``J`` the platform Jacobian
    (its columns :func:`~vgnav.platform.kinematics.platform_jacobian_columns`, compiled, camera offset
    ``(dx, dy)``)."""
    n = xy.shape[0]
    sx = 0.0
    for i in range(n):
        sx += xy[i, 0]
    x_m = sx / n
    sd = 0.0
    for i in range(n):
        sd += xy[i, 0] - x_m
    e = x_m - sd / n
    cur = np.zeros(6)
    des = np.zeros(6)
    for i in range(n):
        x, y = xy[i, 0], xy[i, 1]
        now, wanted = point_x_row(x, y, depths_m[i]), point_x_row(x - x_m, y, depths_m[i])
        for j in range(6):
            cur[j] += now[j]
            des[j] += wanted[j]
    for j in range(6):
        cur[j] /= n
        des[j] /= n
    J_v, J_w, J_c = platform_jacobian_columns(pan_rad, tilt_rad, dx, dy)
    # the camera screw of the base's (v, w), J_v v + J_w w, and L_m J_c, over the entries J can make non-zero
    # (J_v[3:] = J_w[3] = 0, J_c = (0, 0, 0, 0, -cos phi, -sin phi))
    T0, T1, T2 = J_v[0] * v_m_s + J_w[0] * w_rad_s, J_v[1] * v_m_s + J_w[1] * w_rad_s, J_v[2] * v_m_s + J_w[2] * w_rad_s
    T4, T5 = J_w[4] * w_rad_s, J_w[5] * w_rad_s
    ff = cur[0] * T0 + cur[1] * T1 + cur[2] * T2 + cur[4] * T4 + cur[5] * T5
    lj = cur[4] * J_c[4] + cur[5] * J_c[5]
    lj_desired = des[4] * J_c[4] + des[5] * J_c[5]
    return (-gain_per_s * e - ff) / lj, e, lj, lj_desired
