"""The real wheels under the robot's commands: how a differential drive's true motion departs from its encoders.

The base's controller drives each wheel so that its encoder turns as commanded: over a period ``dt`` at the
applied ``(v, w)`` the encoders count ``ds_R = (v + w h) dt`` and ``ds_L = (v - w h) dt`` (``h`` half the nominal
track width), and the robot's odometry integrates exactly that. The floor sees other travels:

- the wheels' mean radius is off by ``scale``, their ratio by ``+-delta h`` (UMBmark's E_d, as a heading drift of
  ``delta`` rad per metre driven straight): ``ds_R' = (1 + scale)(1 + delta h) ds_R``,
  ``ds_L' = (1 + scale)(1 - delta h) ds_L``; the true track is ``b / (1 + turn_scale)`` (UMBmark's E_b);
- each wheel's travel has a random error ``n`` of variance ``k |ds|`` (Chong and Kleeman), drawn per fixed
  increment of the wheel's travel (``WHEEL_NOISE_INCREMENT_M``), spread linearly over it, so that the statistics do not
  depend on the control rate;
- slip: under acceleration the travel falls short by ``slip`` times the share of full acceleration, a turn on the
  spot's rotation by ``slip`` times the share of the motion that is turning.

So the true rates (:func:`true_rates`, exact for the ideal wheels: ``(v, w)`` unchanged to the bit)::

    v' = (1 + scale)(1 - slip a)(v + delta h^2 w) + (n_R + n_L) / (2 dt)
    w' = (1 + scale)(1 - slip tau)(w + delta v)(1 + turn_scale) + (n_R - n_L)(1 + turn_scale) / (2 h dt)

with ``a = |v - v_now| / (a_max dt)`` and ``tau = |w h| / (|v| + |w h|)``. For a run of length ``D`` straight ahead
the random part alone gives the closed form (:func:`straight_covariance`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["WHEEL_NOISE_INCREMENT_M", "MOTION", "WHEEL_STATE", "ENC_X", "ENC_Y", "ENC_THETA", "FRAC_R", "FRAC_L",
           "DRAW_R", "DRAW_L", "encoders_at", "true_rates", "noise_over", "straight_covariance", "crosses"]

WHEEL_NOISE_INCREMENT_M = 0.01
"""A wheel's random travel error is drawn afresh for every centimetre it turns (its variance ``k`` times that)."""

MOTION = np.dtype([("scale", "f8"), ("drift_rad_m", "f8"), ("turn_scale", "f8"), ("k_m", "f8"), ("slip", "f8"),
                   ("sill_kick_rad", "f8"), ("half_track_m", "f8"), ("ideal", "b1")])
"""One run's wheel errors as the compiled base step takes them (drawn values, not standard deviations; the sill
kick a standard deviation, drawn at each crossing); ``ideal``: all of them zero (the true rates are the applied
ones, :func:`true_rates` exact, so the step need not compute them)."""

WHEEL_STATE = 7
"""The length of a run's wheel state: the encoders' pose, and each wheel's place in its noise increment."""
ENC_X, ENC_Y, ENC_THETA, FRAC_R, FRAC_L, DRAW_R, DRAW_L = range(WHEEL_STATE)


def encoders_at(start) -> np.ndarray:
    """A run's wheel state at ``start = (x, y, theta)``: the encoders' pose there, no noise increment drawn yet."""
    enc = np.zeros(WHEEL_STATE)
    enc[ENC_X], enc[ENC_Y], enc[ENC_THETA] = (float(v) for v in start)
    enc[DRAW_R] = enc[DRAW_L] = np.nan
    return enc


def true_rates(v, w, v_now, max_accel, dt_s, scale, drift_rad_m, turn_scale, slip, half_track_m, n_r, n_l):
    """``(v', w')``: the base's true rates over the period (module docstring) when the encoders measure the applied
    ``(v, w)`` (m/s, rad/s), the wheels' random travel errors over it being ``n_r, n_l`` (m)."""
    h = half_track_m
    accel = min(abs(v - v_now) / (max_accel * dt_s), 1.0)
    turning = abs(w * h) / (abs(v) + abs(w * h)) if w != 0.0 else 0.0
    v_true = (1.0 + scale) * (1.0 - slip * accel) * (v + drift_rad_m * h * h * w) + (n_r + n_l) / (2.0 * dt_s)
    w_true = ((1.0 + scale) * (1.0 - slip * turning) * (w + drift_rad_m * v) * (1.0 + turn_scale)
              + (n_r - n_l) * (1.0 + turn_scale) / (2.0 * h * dt_s))
    return v_true, w_true


def noise_over(travel_m, frac, draw, sd_increment_m, rng):
    """``(noise, frac, draw)``: a wheel's random error (m) over ``travel_m`` more of its travel, from where it is in
    its increment (``frac`` of it done, its error ``draw`` over the whole increment); a new increment's error is
    drawn from ``rng`` (normal, ``sd_increment_m``) as it begins (a NaN ``draw``: none yet)."""
    if draw != draw:
        draw = rng.normal(0.0, sd_increment_m)
    noise, left = 0.0, abs(travel_m) / WHEEL_NOISE_INCREMENT_M
    while left > 0.0:
        take = min(left, 1.0 - frac)
        noise += draw * take
        frac += take
        left -= take
        if frac >= 1.0:
            frac, draw = 0.0, rng.normal(0.0, sd_increment_m)
    return noise, frac, draw


def crosses(x0, y0, x1, y1, ax, ay, bx, by) -> bool:
    """Whether the step from ``(x0, y0)`` to ``(x1, y1)`` crosses the segment ``a b`` (a sill), ends excluded."""
    d1 = (bx - ax) * (y0 - ay) - (by - ay) * (x0 - ax)
    d2 = (bx - ax) * (y1 - ay) - (by - ay) * (x1 - ax)
    if d1 * d2 >= 0.0:
        return False
    e1 = (x1 - x0) * (ay - y0) - (y1 - y0) * (ax - x0)
    e2 = (x1 - x0) * (by - y0) - (y1 - y0) * (bx - x0)
    return e1 * e2 < 0.0


def straight_covariance(k_m: float, track_width_m: float, distance_m: float) -> np.ndarray:
    """The closed form of the pose covariance (x along the run, y across it, theta) after ``distance_m`` straight
    ahead with each wheel's travel error of variance ``k |ds|``: the wheels' errors ``N_R, N_L`` are independent
    random walks of variance ``k s``, so the heading ``theta(s) = (N_R(s) - N_L(s)) / b`` is one of variance
    ``q s`` (``q = 2 k / b^2``), independent of the mean travel error ``(N_R + N_L) / 2``; ``y = integral of theta
    ds`` and ``x = D + (N_R + N_L) / 2 - integral of theta^2 / 2 ds`` (the cosine's second order, which over metres
    matters as much as the travel error: ``Var(integral_0^D W^2) = q^2 D^4 / 3`` for a random walk ``W``)::

        var x = k D / 2 + q^2 D^4 / 12,  var theta = q D,  var y = q D^3 / 3,  cov(y, theta) = q D^2 / 2
    """
    k, b, d = float(k_m), float(track_width_m), float(distance_m)
    q = 2.0 * k / b ** 2
    var_th = q * d
    return np.array([[k * d / 2.0 + q * q * d ** 4 / 12.0, 0.0, 0.0],
                     [0.0, q * d ** 3 / 3.0, q * d ** 2 / 2.0],
                     [0.0, q * d ** 2 / 2.0, var_th]])


def sd_increment(k_m: float) -> float:
    """The standard deviation (m) of a wheel's travel error over one increment: ``sqrt(k * increment)``."""
    return math.sqrt(k_m * WHEEL_NOISE_INCREMENT_M)
