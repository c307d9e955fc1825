"""Figures of merit of closed-loop runs, from the simulator's true trajectory."""

from __future__ import annotations

import math

import numpy as np

from vgnav.geometry.angles import wrap_angle
from vgnav.geometry.paths import travel_along
from vgnav.sim.episode import Episode

__all__ = ["travel_along", "mode_distance", "wall_following_metrics", "door_servoing_metrics"]


def mode_distance(ep: Episode) -> dict[str, float]:
    """Metres driven in each of the strategy's modes (the ``mode`` of each tick's info; the motion from a
    tick to the next counts for that tick's mode)."""
    steps = np.hypot(np.diff(ep.trajectory[:, 1]), np.diff(ep.trajectory[:, 2]))
    out: dict[str, float] = {}
    for info, d in zip(ep.infos, steps):
        mode = info.get("mode", "other")
        out[mode] = out.get(mode, 0.0) + float(d)
    return out


def wall_following_metrics(ep: Episode, scenario, stop_before_m: float, settle_m: float = 6.0,
                           lateral_tol_m: float = 0.02, heading_tol_deg: float = 1.0) -> dict:
    """Lateral and heading errors against the desired line, before and after ``settle_m`` of travel.

    ``converged_after_m``: the travel after which both errors stay within
    tolerance until the end (``None`` if they never do);
    ``max_*_after_m``: the largest errors from ``settle_m`` of travel on.
    """
    tr = ep.trajectory
    s = travel_along(tr)
    lat = np.abs([scenario.lateral_error_m(y) for y in tr[:, 2]])
    head = np.degrees(np.abs(wrap_angle(tr[:, 3])))
    ok = (lat < lateral_tol_m) & (head < heading_tol_deg)
    bad = np.flatnonzero(~ok)
    if not ok[-1]:
        converged = None
    else:
        converged = float(s[bad[-1] + 1]) if bad.size else 0.0
    after = s >= settle_m
    return {
        "converged_after_m": converged,
        "settle_m": settle_m,
        "max_lateral_error_after_m": float(lat[after].max()) if after.any() else None,
        "max_heading_error_after_deg": float(head[after].max()) if after.any() else None,
        "final_lateral_error_m": float(scenario.lateral_error_m(tr[-1, 2])),
        "final_heading_error_deg": float(math.degrees(wrap_angle(tr[-1, 3]))),
        "stop_x_m": float(tr[-1, 1]),
        "stop_error_m": float(tr[-1, 1] - (scenario.wall_end_x_m() - stop_before_m)),
        "travel_m": float(s[-1]),
        "mode_distance_m": mode_distance(ep),
    }


def door_servoing_metrics(ep: Episode, scenario, setpoint_xy, pass_x_m: float = 0.5) -> dict:
    """Error at the setpoint (true position when the strategy declared it reached), whether the centre got
    ``pass_x_m`` past the near face, the largest visual angle on the way there."""
    from vgnav.places.horopter import visual_angle

    tr = ep.trajectory
    reached = [i for i, info in enumerate(ep.infos) if info.get("setpoint_reached")]
    k = reached[0] if reached else None
    err = float(np.hypot(*(tr[k, 1:3] - np.asarray(setpoint_xy)))) if k is not None else None
    a, b = scenario.posts_xy
    upto = k if k is not None else len(tr) - 1
    angles = [visual_angle(tr[i, 1:3], a, b) for i in range(upto + 1) if tr[i, 1] < 0]
    return {
        "final_position_error_m": err,
        "setpoint_reached_t_s": float(tr[k, 0]) if k is not None else None,
        "passed": bool(tr[:, 1].max() >= pass_x_m),
        "max_visual_angle_deg": float(np.degrees(max(angles))) if angles else None,
        "final_x_m": float(tr[-1, 1]),
        "final_y_m": float(tr[-1, 2]),
        "mode_distance_m": mode_distance(ep),
    }
