"""Full evaluation grids of the two strategies (issue: strategies in closed loop).

Wall following: every start of h = -120, -110, ..., 0 deg by o = -1.0, -0.75, ..., +1.0 m,
with and without 1 px noise. Door servoing: N seeded starts drawn in the place for widths
0.7, 0.9 and 1.2 m, with and without 1 px noise. Prints pass counts and the worst figures.

With ``--sensor rendered`` the runs see rendered images (``--image-size``, default 640x480) and recognise the
landmarks themselves; ``--noises 0`` runs the noiseless half only.

Run: python benchmarks/strategies_sweep.py [--door-starts N] [--jobs J] [--sensor rendered --image-size 320x240]
"""

from __future__ import annotations

import argparse
import math
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np


ROBOT = None  # set in main: the robot with the sweep's sensor and image size (forked workers inherit it)


def _robot():
    from vgnav.io import default_robot_config

    return ROBOT or default_robot_config()


def wall_case(args):
    heading, offset, noise = args
    from vgnav.sim.experiments import wall_following_run

    seed = [int(-heading), int(round((offset + 1) * 100)), int(noise * 10)]
    r = wall_following_run(_robot(), heading, offset, noise_px=noise, seed=seed)
    ep, m = r.episode, r.metrics
    ok = (ep.status == "succeeded" and m["converged_after_m"] is not None and m["converged_after_m"] <= 6.0
          and m["max_lateral_error_after_m"] < 0.02 and m["max_heading_error_after_deg"] < 1.0
          and abs(m["stop_error_m"]) < 0.1 and ep.contacts == 0 and r.wall_end_detected)
    return {"case": (heading, offset, noise), "ok": ok, "status": ep.status, "reason": ep.reason,
            "clearance": ep.min_clearance_m, **m}


def door_case(args):
    width, noise, start, seed = args
    from vgnav.sim.experiments import door_servoing_run

    r = door_servoing_run(_robot(), start, width, noise_px=noise, seed=seed, max_time_s=120.0)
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
    ap.add_argument("--skip-door", action="store_true")
    ap.add_argument("--sensor", choices=["geometric", "rendered"], default="geometric")
    ap.add_argument("--image-size", metavar="WxH", help="the camera's image size (default 640x480)")
    ap.add_argument("--noises", type=float, nargs="+", default=[0.0, 1.0], help="pixel noises to run (default 0 1)")
    args = ap.parse_args()
    global ROBOT
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import door_world
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor
    from vgnav.sim.scenarios import sample_door_starts

    ROBOT = robot_for_sensor(default_robot_config(), args.sensor)
    if args.image_size:
        ROBOT = rendered_camera(ROBOT, *(int(v) for v in args.image_size.lower().split("x")))
    K = ROBOT.camera.intrinsics
    print(f"{args.sensor} sensor, {K.width_px}x{K.height_px}")
    t0 = time.perf_counter()
    noises = tuple(args.noises)
    with ProcessPoolExecutor(args.jobs) as pool:
        if not args.skip_wall:
            cases = [(h, o, n) for n in noises for h in range(-120, 1, 10) for o in np.arange(-1.0, 1.01, 0.25)]
            res = list(pool.map(wall_case, cases))
            for noise in noises:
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
        if args.skip_door:
            print(f"({time.perf_counter() - t0:.0f} s)")
            return
        robot = default_robot_config()  # the starts: drawn in the geometric robot's door places, as before
        cases = []
        for width in (0.7, 0.9, 1.2):
            sc = door_world(robot, width)
            for noise in noises:
                starts = sample_door_starts(sc, robot, np.random.default_rng(int(width * 100) + int(noise)), args.door_starts)
                cases += [(width, noise, s, k) for k, s in enumerate(starts)]
        res = list(pool.map(door_case, cases))
        for width in (0.7, 0.9, 1.2):
            for noise in noises:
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
