"""The search's plan as laws on records: where to look next until the landmark is seen (paper 3.1).

:class:`~vgnav.strategies.search.SearchPlan` (the readable interface, its docstring the plan's rules) keeps its
state in a :data:`PLAN` record and its parameters in a :data:`SEARCH` record, and steps them with :func:`plan_look`;
the wall-following tick steps the same records with the same function, compiled
(:mod:`vgnav.strategies.search_kernel`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["SEARCH", "PLAN", "MAX_SETPOINTS", "new_plan", "plan_start", "plan_look"]

MAX_SETPOINTS = 256

SEARCH = np.dtype([
    ("pan_min_rad", "f8"), ("pan_max_rad", "f8"), ("hfov_rad", "f8"),
    ("step_fov", "f8"),                  # set-points this share of hfov apart; NaN: the limits only (a sweep)
    ("timeout_s", "f8"), ("base_turn_rate_rad_s", "f8"), ("setpoint_tolerance_rad", "f8"),
    ("pan_gain_per_s", "f8"), ("pan_rate_rad_s", "f8"),  # the pan law's gain and clip, for the plan's user
    ("base_turn_rad", "f8"),             # what the pan cannot see: the base turns this far after a sweep
])
"""A search's parameters (:class:`~vgnav.strategies.search.SearchParams` as a record)."""

PLAN = np.dtype([
    ("started", "?"), ("started_t_s", "f8"), ("last_t_s", "f8"),
    ("k", "i8"),                         # the set-point looked at now
    ("turning", "?"), ("turned_rad", "f8"),  # the base's turn after a sweep, and how far it has turned
    ("n_setpoints", "i8"), ("direction", "f8"),  # +1: towards pan_max_rad first (left), -1: right
    ("setpoints", "f8", (MAX_SETPOINTS,)),
])
"""Where a search's plan stands, and its set-points."""


def new_plan(direction: float = 1.0):
    """A plan's state, not started, looking first towards ``direction`` (+1: ``pan_max_rad``, left; -1: right)."""
    q = np.zeros(1, PLAN).view(np.recarray)[0]
    q.direction = direction
    return q


def _append_towards(q, n, a, b, params):
    """Append to the set-points (``n`` so far) those after ``a`` on the way to ``b`` (``b`` the last),
    ``step_fov * hfov`` apart; returns the new count."""
    step_fov = params.step_fov
    if not math.isnan(step_fov) and a != b:
        step = math.copysign(step_fov * params.hfov_rad, b - a)
        m = math.ceil(abs(b - a) / abs(step))  # a + i step for 0 < i < m lie strictly between a and b
        for i in range(1, m):
            if n >= MAX_SETPOINTS - 1:
                raise ValueError("a search of more than 256 set-points: step_fov is too small for the pan's range")
            q.setpoints[n] = a + i * step
            n += 1
    q.setpoints[n] = b
    return n + 1


def plan_start(q, params, t_s, pan_rad):
    """Begin at ``t_s`` (s) from ``pan_rad``: the set-points from there to the first limit, then to the other.
    Returns the first set-point."""
    q.started, q.started_t_s, q.last_t_s = True, t_s, t_s
    lo, hi = params.pan_min_rad, params.pan_max_rad
    first, second = (hi, lo) if q.direction >= 0 else (lo, hi)
    n = _append_towards(q, 0, pan_rad, first, params)
    q.n_setpoints = _append_towards(q, n, first, second, params)
    q.k, q.turning, q.turned_rad = 0, False, 0.0
    return q.setpoints[0]


def _reverse_setpoints(q):
    n = q.n_setpoints
    for i in range(n // 2):
        a, b = i, n - 1 - i
        q.setpoints[a], q.setpoints[b] = q.setpoints[b], q.setpoints[a]


def plan_look(q, params, t_s, pan_rad, w_rad_s):
    """Where to look at ``t_s`` (s), the pan at ``pan_rad`` and the base turning at ``w_rad_s`` (measured):
    ``(going_on, pan_setpoint_rad, base_w_rad_s)`` (:meth:`SearchPlan.look
    <vgnav.strategies.search.SearchPlan.look>`); ``going_on`` False: time is up."""
    if not q.started:
        plan_start(q, params, t_s, pan_rad)
    dt = t_s - q.last_t_s
    q.last_t_s = t_s
    if t_s - q.started_t_s > params.timeout_s:
        return False, 0.0, 0.0
    w = 0.0
    turn_w = math.copysign(params.base_turn_rate_rad_s, q.direction)
    k, n = q.k, q.n_setpoints
    if q.turning:  # the base turns the rest of the way round, then the pan sweeps back
        q.turned_rad += abs(w_rad_s) * dt
        if q.turned_rad >= params.base_turn_rad:
            q.turning, q.turned_rad = False, 0.0
            _reverse_setpoints(q)
            k = 0
        else:
            w = turn_w
    elif abs(pan_rad - q.setpoints[k]) <= params.setpoint_tolerance_rad:
        if k + 1 < n:
            k += 1
        elif params.base_turn_rad > 0:
            q.turning, w = True, turn_w
        else:
            _reverse_setpoints(q)
            k = min(1, n - 1)
    q.k = k
    return True, q.setpoints[k], w
