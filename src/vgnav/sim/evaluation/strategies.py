"""The two strategies in closed loop over full grids of starts (the paper's set-ups, :mod:`vgnav.sim.experiments`),
each run judged by the criteria of the strategies' issue.

Wall following (:func:`wall_case`): every start of h = -120, -110, ..., 0 deg by o = -1.0, -0.75, ..., +1.0 m
(:func:`wall_cases`); a run passes when it succeeds, converges within 6 m of travel (lateral error under 2 cm,
heading error under 1 deg from then on), stops within 10 cm of its stop point, without contact and with the
wall's end detected. Door servoing (:func:`door_case`): seeded starts drawn in the door's place for widths 0.7,
0.9 and 1.2 m (:func:`door_cases`); a run passes when it succeeds within 5 cm of the setpoint, passes the door,
without contact and within the strategy's largest visual angle. :func:`wall_lines` and :func:`door_lines` write
the pass counts and the worst figures. Used by ``benchmarks/strategies_sweep.py``.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.sim.experiments import door_servoing_run, door_world, wall_following_run
from vgnav.sim.scenarios import sample_door_starts

__all__ = ["DOOR_WIDTHS_M", "wall_cases", "wall_case", "door_cases", "door_case", "wall_lines", "door_lines"]

DOOR_WIDTHS_M = (0.7, 0.9, 1.2)


def wall_cases(noises) -> list[tuple]:
    """The wall-following starts ``(heading_deg, offset_m, noise_px)``: for each noise, every heading of -120, -110,
    ..., 0 deg by every offset of -1.0, -0.75, ..., +1.0 m."""
    return [(h, o, n) for n in noises for h in range(-120, 1, 10) for o in np.arange(-1.0, 1.01, 0.25)]


def wall_case(robot, heading, offset, noise) -> dict:
    """One wall-following run (:func:`~vgnav.sim.experiments.wall_following_run`, seeded from the start) and whether
    it meets every criterion (``ok``), with its status, reason, closest approach and figures of merit."""
    seed = [int(-heading), int(round((offset + 1) * 100)), int(noise * 10)]
    r = wall_following_run(robot, heading, offset, noise_px=noise, seed=seed)
    ep, m = r.episode, r.metrics
    ok = (ep.status == "succeeded" and m["converged_after_m"] is not None and m["converged_after_m"] <= 6.0
          and m["max_lateral_error_after_m"] < 0.02 and m["max_heading_error_after_deg"] < 1.0
          and abs(m["stop_error_m"]) < 0.1 and ep.contacts == 0 and r.wall_end_detected)
    return {"case": (heading, offset, noise), "ok": ok, "status": ep.status, "reason": ep.reason,
            "clearance": ep.min_clearance_m, **m}


def door_cases(robot, noises, n_starts: int) -> list[tuple]:
    """The door-servoing runs ``(width_m, noise_px, start, seed)``: for each width and noise, ``n_starts`` starts
    drawn in ``robot``'s door place (:func:`~vgnav.sim.scenarios.sample_door_starts`, seeded from the width and
    the noise), the run seeded by the start's number."""
    cases = []
    for width in DOOR_WIDTHS_M:
        sc = door_world(robot, width)
        for noise in noises:
            starts = sample_door_starts(sc, robot, np.random.default_rng(int(width * 100) + int(noise)), n_starts)
            cases += [(width, noise, s, k) for k, s in enumerate(starts)]
    return cases


def door_case(robot, width, noise, start, seed) -> dict:
    """One door-servoing run (:func:`~vgnav.sim.experiments.door_servoing_run`, 120 s at most) and whether it meets
    every criterion (``ok``), with its status, reason, closest approach, time and figures of merit."""
    r = door_servoing_run(robot, start, width, noise_px=noise, seed=seed, max_time_s=120.0)
    ep, m = r.episode, r.metrics
    ok = (ep.status == "succeeded" and m["final_position_error_m"] is not None and m["final_position_error_m"] < 0.05
          and m["passed"] and ep.contacts == 0 and m["max_visual_angle_deg"] < math.degrees(r.strategy.alpha_max))
    return {"case": (width, noise, tuple(round(v, 3) for v in start)), "ok": ok, "status": ep.status,
            "reason": ep.reason, "clearance": ep.min_clearance_m, "time_s": ep.time_s, **m}


def _failed_lines(records: list[dict]) -> list[str]:
    return ["   FAILED " + " ".join(map(str, (x["case"], x["status"].value, x["reason"]))) for x in records
            if not x["ok"]]


def wall_lines(records: list[dict], noises) -> list[str]:
    """Per noise: the runs that meet every criterion, the worst figures, every failed run."""
    lines = []
    for noise in noises:
        r = [x for x in records if x["case"][2] == noise]
        conv = [x["converged_after_m"] for x in r if x["converged_after_m"] is not None]
        lines.append(f"wall following, noise {noise:g} px: {sum(x['ok'] for x in r)}/{len(r)} meet every criterion; "
                     f"worst: converged after {max(conv):.2f} m, lateral after 6 m "
                     f"{max(x['max_lateral_error_after_m'] for x in r) * 100:.2f} cm, heading after 6 m "
                     f"{max(x['max_heading_error_after_deg'] for x in r):.3f} deg, stop error "
                     f"{max(abs(x['stop_error_m']) for x in r) * 100:.1f} cm, closest approach "
                     f"{min(x['clearance'] for x in r):.3f} m")
        lines += _failed_lines(r)
    return lines


def door_lines(records: list[dict], noises) -> list[str]:
    """Per width and noise: the runs that pass, the worst figures, every failed run."""
    lines = []
    for width in DOOR_WIDTHS_M:
        for noise in noises:
            r = [x for x in records if x["case"][0] == width and x["case"][1] == noise]
            lines.append(f"door servoing, {width:g} m door, noise {noise:g} px: {sum(x['ok'] for x in r)}/{len(r)} ok; "
                         f"worst setpoint error {max(x['final_position_error_m'] or 9 for x in r) * 100:.1f} cm, "
                         f"largest visual angle {max(x['max_visual_angle_deg'] or 0 for x in r):.1f} deg, "
                         f"closest approach {min(x['clearance'] for x in r):.3f} m, "
                         f"median time {np.median([x['time_s'] for x in r]):.1f} s")
            lines += _failed_lines(r)
    return lines
