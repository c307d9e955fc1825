"""The simulated robot's control period, compiled (numba): the simulated robot's and the batch's."""

from __future__ import annotations

import math

from numba import njit

from vgnav.geometry.kernels import compiled
from vgnav.platform.kernels import limited_rates, unicycle_step
from vgnav.sim import wheels
from vgnav.sim.wheels import DRAW_L, DRAW_R, ENC_THETA, ENC_X, ENC_Y, FRAC_L, FRAC_R, WHEEL_NOISE_INCREMENT_M

__all__ = ["base_step", "odometry", "drive"]

true_rates = compiled(wheels.true_rates)
noise_over = compiled(wheels.noise_over)
crosses = compiled(wheels.crosses)


@njit(cache=True)
def _sill_kick(x0, y0, x1, y1, sills, sd_rad, rng):
    """The heading kick (rad) of the step from ``(x0, y0)`` to ``(x1, y1)``: one normal draw (``sd_rad``) for each
    sill (rows ``(ax, ay, bx, by)``) it crosses."""
    kick = 0.0
    if sd_rad > 0.0:
        for i in range(sills.shape[0]):
            if crosses(x0, y0, x1, y1, sills[i, 0], sills[i, 1], sills[i, 2], sills[i, 3]):
                kick += rng.normal(0.0, sd_rad)
    return kick


@njit(cache=True)
def base_step(x, y, theta, pan, v_now, w_now, v_cmd, w_cmd, pan_rate_cmd, limits, dt_s, motion, enc, sills,
              rng_r, rng_l, rng_sill):
    """One control period (compiled: the simulated robot's and the batch's): the command limited (speed and
    turn rate, their accelerations from the applied ``v_now, w_now``, the pan's rate and angle: the
    :data:`~vgnav.sim.robot.LIMITS` record ``limits``) and held for ``dt_s``. The encoders' pose (``enc``, a
    :data:`~vgnav.sim.wheels.WHEEL_STATE` array, updated in place) moves on the exact arc of the applied rates; the
    true pose on the arc of the wheels' true rates (:mod:`vgnav.sim.wheels`: the :data:`~vgnav.sim.wheels.MOTION`
    record ``motion``, each wheel's travel noise from ``rng_r``, ``rng_l``) and a heading kick (from ``rng_sill``)
    at each of the ``sills`` (rows ``(ax, ay, bx, by)``) it crosses. With ideal wheels the true pose is the
    encoders' to the bit. Returns the true ``(x, y, theta)``, the pan, its rate and the applied ``(v, w)``."""
    v, w = limited_rates(v_now, w_now, v_cmd, w_cmd, limits.max_speed_m_s, limits.max_turn_rate_rad_s,
                         limits.max_accel_m_s2, limits.max_turn_accel_rad_s2, dt_s)
    rate = min(max(pan_rate_cmd, -limits.pan_max_rate_rad_s), limits.pan_max_rate_rad_s)
    new_pan = min(max(pan + rate * dt_s, limits.pan_min_rad), limits.pan_max_rad)
    if motion.ideal:  # the ideal wheels: the true arc is the encoders' (they start at the true pose and stay on it)
        x1, y1, theta1 = unicycle_step(x, y, theta, v, w, dt_s)
        enc[ENC_X], enc[ENC_Y], enc[ENC_THETA] = x1, y1, theta1
        return x1, y1, theta1, new_pan, (new_pan - pan) / dt_s, v, w
    enc[ENC_X], enc[ENC_Y], enc[ENC_THETA] = unicycle_step(enc[ENC_X], enc[ENC_Y], enc[ENC_THETA], v, w, dt_s)
    n_r = n_l = 0.0
    h = motion.half_track_m
    if motion.k_m > 0.0:
        sd = math.sqrt(motion.k_m * WHEEL_NOISE_INCREMENT_M)
        n_r, enc[FRAC_R], enc[DRAW_R] = noise_over((v + w * h) * dt_s, enc[FRAC_R], enc[DRAW_R], sd, rng_r)
        n_l, enc[FRAC_L], enc[DRAW_L] = noise_over((v - w * h) * dt_s, enc[FRAC_L], enc[DRAW_L], sd, rng_l)
    v_true, w_true = true_rates(v, w, v_now, limits.max_accel_m_s2, dt_s, motion.scale, motion.drift_rad_m,
                                motion.turn_scale, motion.slip, h, n_r, n_l)
    x1, y1, theta1 = unicycle_step(x, y, theta, v_true, w_true, dt_s)
    theta1 += _sill_kick(x, y, x1, y1, sills, motion.sill_kick_rad, rng_sill)
    return x1, y1, theta1, new_pan, (new_pan - pan) / dt_s, v, w


@njit(cache=True)
def odometry(x0, y0, theta0, x, y):
    """The position ``(x, y)`` in the frame of the start ``(x0, y0, theta0)``: ``R(theta0)^T (q - t)``."""
    dx, dy = x - x0, y - y0
    c, s = math.cos(theta0), math.sin(theta0)
    return c * dx + s * dy, -s * dx + c * dy


@njit(cache=True)
def drive(x, y, theta, v_now, w_now, v_cmd, w_cmd, n_ticks, limits, dt_s, motion, enc, sills, rng_r, rng_l,
          rng_sill):
    """``n_ticks`` control periods of :func:`base_step` under the constant command ``(v_cmd, w_cmd)`` from the applied
    ``(v_now, w_now)`` (the pan still): the true ``(x, y, theta)`` and applied ``(v, w)`` after them, the encoders'
    pose in ``enc``. What a study of the motion model drives (its covariance, its systematic errors)."""
    pan = 0.0
    for _ in range(n_ticks):
        x, y, theta, pan, _, v_now, w_now = base_step(x, y, theta, pan, v_now, w_now, v_cmd, w_cmd, 0.0, limits, dt_s,
                                                      motion, enc, sills, rng_r, rng_l, rng_sill)
    return x, y, theta, v_now, w_now
