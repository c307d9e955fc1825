"""Full evaluation grids of the two strategies (issue: strategies in closed loop).

Wall following: every start of h = -120, -110, ..., 0 deg by o = -1.0, -0.75, ..., +1.0 m,
with and without 1 px noise. Door servoing: N seeded starts drawn in the place for widths
0.7, 0.9 and 1.2 m, with and without 1 px noise. Prints pass counts and the worst figures.

Run: python benchmarks/strategies_sweep.py [--door-starts N] [--jobs J]
"""

from __future__ import annotations

import argparse
import math
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def wall_case(args):
    heading, offset, noise = args
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import wall_following_run

    seed = [int(-heading), int(round((offset + 1) * 100)), int(noise * 10)]
    r = wall_following_run(default_robot_config(), heading, offset, noise_px=noise, seed=seed)
    ep, m = r.episode, r.metrics
    ok = (ep.status == "succeeded" and m["converged_after_m"] is not None and m["converged_after_m"] <= 6.0
          and m["max_lateral_error_after_m"] < 0.02 and m["max_heading_error_after_deg"] < 1.0
          and abs(m["stop_error_m"]) < 0.1 and ep.contacts == 0 and r.wall_end_detected)
    return {"case": (heading, offset, noise), "ok": ok, "status": ep.status, "reason": ep.reason,
            "clearance": ep.min_clearance_m, **m}


def door_case(args):
    width, noise, start, seed = args
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import door_servoing_run

    r = door_servoing_run(default_robot_config(), start, width, noise_px=noise, seed=seed, max_time_s=120.0)
    ep, m = r.episode, r.metrics
    ok = (ep.status == "succeeded" and m["final_position_error_m"] is not None and m["final_position_error_m"] < 0.05
          and m["passed"] and ep.contacts == 0 and m["max_visual_angle_deg"] < math.degrees(r.strategy.alpha_max))
    return {"case": (width, noise, tuple(round(v, 3) for v in start)), "ok": ok, "status": ep.status,
            "reason": ep.reason, "clearance": ep.min_clearance_m, "time_s": ep.time_s, **m}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--door-starts", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--skip-wall", action="store_true")
    args = ap.parse_args()
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import door_world
    from vgnav.sim.scenarios import sample_door_starts

    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        if not args.skip_wall:
            cases = [(h, o, n) for n in (0.0, 1.0) for h in range(-120, 1, 10) for o in np.arange(-1.0, 1.01, 0.25)]
            res = list(pool.map(wall_case, cases))
            for noise in (0.0, 1.0):
                r = [x for x in res if x["case"][2] == noise]
                conv = [x["converged_after_m"] for x in r if x["converged_after_m"] is not None]
                print(f"wall following, noise {noise:g} px: {sum(x['ok'] for x in r)}/{len(r)} meet every criterion; "
                      f"worst: converged after {max(conv):.2f} m, lateral after 6 m "
                      f"{max(x['max_lateral_error_after_m'] for x in r) * 100:.2f} cm, heading after 6 m "
                      f"{max(x['max_heading_error_after_deg'] for x in r):.3f} deg, stop error "
                      f"{max(abs(x['stop_error_m']) for x in r) * 100:.1f} cm, closest approach "
                      f"{min(x['clearance'] for x in r):.3f} m")
                for x in r:
                    if not x["ok"]:
                        print("   FAILED", x["case"], x["status"].value, x["reason"])
        robot = default_robot_config()
        cases = []
        for width in (0.7, 0.9, 1.2):
            sc = door_world(robot, width)
            for noise in (0.0, 1.0):
                starts = sample_door_starts(sc, robot, np.random.default_rng(int(width * 100) + int(noise)), args.door_starts)
                cases += [(width, noise, s, k) for k, s in enumerate(starts)]
        res = list(pool.map(door_case, cases))
        for width in (0.7, 0.9, 1.2):
            for noise in (0.0, 1.0):
                r = [x for x in res if x["case"][0] == width and x["case"][1] == noise]
                print(f"door servoing, {width:g} m door, noise {noise:g} px: {sum(x['ok'] for x in r)}/{len(r)} ok; "
                      f"worst setpoint error {max(x['final_position_error_m'] or 9 for x in r) * 100:.1f} cm, "
                      f"largest visual angle {max(x['max_visual_angle_deg'] or 0 for x in r):.1f} deg, "
                      f"closest approach {min(x['clearance'] for x in r):.3f} m, "
                      f"median time {np.median([x['time_s'] for x in r]):.1f} s")
                for x in r:
                    if not x["ok"]:
                        print("   FAILED", x["case"], x["status"].value, x["reason"])
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
