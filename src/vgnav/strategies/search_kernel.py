"""The search's plan and the pan law, compiled (numba): :class:`~vgnav.strategies.search.SearchPlan`'s state and
steps, the strategies' and the wall-following kernel's.

A plan's state is a float64 array of ``PLAN_SIZE``: where the plan stands (``STARTED`` ... ``DIRECTION``), then its
set-points; its parameters the array of :meth:`SearchParams.as_array <vgnav.strategies.search.SearchParams.as_array>`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["pan_rate_towards", "new_plan", "plan_start", "plan_look", "MAX_SETPOINTS", "PLAN_SIZE"]


@njit(cache=True)
def pan_rate_towards(setpoint_rad: float, pan_rad: float, base_w_rad_s: float, gain_per_s: float,
                     max_rate_rad_s: float) -> float:
    """The pan's rate (rad/s) towards ``setpoint_rad``: ``gain * (setpoint - pan) - w`` (the base's turn rate
    ``w`` subtracted, so the view's direction holds while the base turns), clipped to ``+-max_rate_rad_s``."""
    rate = gain_per_s * (setpoint_rad - pan_rad) - base_w_rad_s
    return max(-max_rate_rad_s, min(max_rate_rad_s, rate))


MAX_SETPOINTS = 256
# the plan's state (float64 array of PLAN_SIZE): where the plan stands, then its set-points
STARTED, STARTED_T, LAST_T, K, TURNING, TURNED, N_SET, DIRECTION, SETPOINTS = range(9)
PLAN_SIZE = SETPOINTS + MAX_SETPOINTS
# :meth:`SearchParams.as_array`'s order
_PAN_MIN, _PAN_MAX, _HFOV, _STEP_FOV, _TIMEOUT, _TURN_RATE, _TOL, GAIN, RATE, _BASE_TURN = range(10)


def new_plan(direction: float = 1.0) -> np.ndarray:
    """A plan's state, not started, looking first towards ``direction`` (+1: ``pan_max_rad``, left; -1: right)."""
    q = np.zeros(PLAN_SIZE)
    q[DIRECTION] = direction
    return q


@njit(cache=True)
def _append_towards(q, n, a, b, params):
    """Append to the set-points (``n`` so far) those after ``a`` on the way to ``b`` (``b`` the last),
    ``step_fov * hfov`` apart; returns the new count."""
    step_fov = params[_STEP_FOV]
    if not math.isnan(step_fov) and a != b:
        step = math.copysign(step_fov * params[_HFOV], b - a)
        m = math.ceil(abs(b - a) / abs(step))  # a + i step for 0 < i < m lie strictly between a and b
        for i in range(1, m):
            if n >= MAX_SETPOINTS - 1:
                raise ValueError("a search of more than 256 set-points: step_fov is too small for the pan's range")
            q[SETPOINTS + n] = a + i * step
            n += 1
    q[SETPOINTS + n] = b
    return n + 1


@njit(cache=True)
def plan_start(q, params, t_s, pan_rad):
    """Begin at ``t_s`` (s) from ``pan_rad``: the set-points from there to the first limit, then to the other.
    Returns the first set-point."""
    q[STARTED], q[STARTED_T], q[LAST_T] = 1.0, t_s, t_s
    lo, hi = params[_PAN_MIN], params[_PAN_MAX]
    first, second = (hi, lo) if q[DIRECTION] >= 0 else (lo, hi)
    n = _append_towards(q, 0, pan_rad, first, params)
    q[N_SET] = _append_towards(q, n, first, second, params)
    q[K], q[TURNING], q[TURNED] = 0.0, 0.0, 0.0
    return q[SETPOINTS]


@njit(cache=True)
def _reverse_setpoints(q):
    n = int(q[N_SET])
    for i in range(n // 2):
        a, b = SETPOINTS + i, SETPOINTS + n - 1 - i
        q[a], q[b] = q[b], q[a]


@njit(cache=True)
def plan_look(q, params, t_s, pan_rad, w_rad_s):
    """Where to look at ``t_s`` (s), the pan at ``pan_rad`` and the base turning at ``w_rad_s`` (measured):
    ``(going_on, pan_setpoint_rad, base_w_rad_s)`` (:meth:`SearchPlan.look`); ``going_on`` False: time is up."""
    if q[STARTED] == 0.0:
        plan_start(q, params, t_s, pan_rad)
    dt = t_s - q[LAST_T]
    q[LAST_T] = t_s
    if t_s - q[STARTED_T] > params[_TIMEOUT]:
        return False, 0.0, 0.0
    w = 0.0
    turn_w = math.copysign(params[_TURN_RATE], q[DIRECTION])
    k, n = int(q[K]), int(q[N_SET])
    if q[TURNING] != 0.0:  # the base turns the rest of the way round, then the pan sweeps back
        q[TURNED] += abs(w_rad_s) * dt
        if q[TURNED] >= params[_BASE_TURN]:
            q[TURNING], q[TURNED] = 0.0, 0.0
            _reverse_setpoints(q)
            k = 0
        else:
            w = turn_w
    elif abs(pan_rad - q[SETPOINTS + k]) <= params[_TOL]:
        if k + 1 < n:
            k += 1
        elif params[_BASE_TURN] > 0:
            q[TURNING], w = 1.0, turn_w
        else:
            _reverse_setpoints(q)
            k = min(1, n - 1)
    q[K] = k
    return True, q[SETPOINTS + k], w
