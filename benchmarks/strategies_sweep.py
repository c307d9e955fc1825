"""Full evaluation grids of the two strategies (issue: strategies in closed loop).

Wall following: every start of h = -120, -110, ..., 0 deg by o = -1.0, -0.75, ..., +1.0 m,
with and without 1 px noise. Door servoing: N seeded starts drawn in the place for widths
0.7, 0.9 and 1.2 m, with and without 1 px noise. Prints pass counts and the worst figures (the runs and their
criteria: :mod:`vgnav.sim.evaluation.strategies`).

With ``--sensor rendered`` the runs see rendered images (``--image-size``, default 640x480) and recognise the
landmarks themselves; ``--noises 0`` runs the noiseless half only.

Run: python benchmarks/strategies_sweep.py [--door-starts N] [--jobs J] [--sensor rendered --image-size 320x240]
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

ROBOT = None  # set in main: the robot with the sweep's sensor and image size (forked workers inherit it)


def _robot():
    from vgnav.io import default_robot_config

    return ROBOT or default_robot_config()


def wall_case(args):
    """One wall-following start in a worker (:func:`vgnav.sim.evaluation.strategies.wall_case`)."""
    from vgnav.sim.evaluation.strategies import wall_case as run

    return run(_robot(), *args)


def door_case(args):
    """One door-servoing start in a worker (:func:`vgnav.sim.evaluation.strategies.door_case`)."""
    from vgnav.sim.evaluation.strategies import door_case as run

    return run(_robot(), *args)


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
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor
    from vgnav.sim.evaluation.strategies import door_cases, door_lines, wall_cases, wall_lines

    ROBOT = robot_for_sensor(default_robot_config(), args.sensor)
    if args.image_size:
        ROBOT = rendered_camera(ROBOT, *(int(v) for v in args.image_size.lower().split("x")))
    K = ROBOT.camera.intrinsics
    print(f"{args.sensor} sensor, {K.width_px}x{K.height_px}")
    t0 = time.perf_counter()
    noises = tuple(args.noises)
    with ProcessPoolExecutor(args.jobs) as pool:
        if not args.skip_wall:
            for line in wall_lines(list(pool.map(wall_case, wall_cases(noises))), noises):
                print(line)
        if args.skip_door:
            print(f"({time.perf_counter() - t0:.0f} s)")
            return
        # the starts: drawn in the geometric robot's door places, as before
        for line in door_lines(list(pool.map(door_case, door_cases(default_robot_config(), noises, args.door_starts))),
                               noises):
            print(line)
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
