"""Room-to-room navigation on the default office (issue 5's sweep).

For every ordered pair of rooms (free space cut at every doorway), the trials of
:mod:`vgnav.sim.evaluation.rooms`: with ``--grid N`` every start ``s`` and goal ``g`` of an N x N grid
(N starts in the first room, N goal poses in the second, at least 0.5 m from obstacles), 1 px of pixel
noise where ``s + g`` is odd; with ``--diagonal N`` (the suite's form) the N trials ``(k, k)``, 1 px of
noise where ``k`` is odd. Prints per pair the successes, and overall: success rate (noiseless and noisy),
contacts, replans, final position errors, path lengths, simulated and wall-clock time, and every failure
with its reason. ``--json FILE`` keeps every trial's record.

Run: python benchmarks/navigation_sweep.py [--grid 5 | --diagonal 2] [--workers 2] [--json FILE]
     [--sensor rendered --image-size 320x240 --noise-px 1]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor

_SETUP = None


def _trial(job):
    """One trial in a worker (the set-up inherited by fork, else built once here)."""
    global _SETUP
    from vgnav.sim.evaluation.rooms import trial_or_error, trial_setup

    if _SETUP is None:
        _SETUP = trial_setup()
    return trial_or_error(_SETUP, job)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    form = ap.add_mutually_exclusive_group()
    form.add_argument("--grid", type=int, help="N x N starts and goals per pair")
    form.add_argument("--diagonal", type=int, default=2, help="N trials (k, k) per pair (default 2)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", help="write every trial's record here")
    ap.add_argument("--sensor", choices=["geometric", "rendered"], default="geometric")
    ap.add_argument("--image-size", default=None, metavar="WxH", help="the camera's image size (default 640x480)")
    ap.add_argument("--noise-px", type=float, default=None,
                    help="this pixel noise on every trial (default: 1 px on the odd ones, none on the even)")
    args = ap.parse_args()
    global _SETUP
    from vgnav.io import default_robot_config
    from vgnav.sim.evaluation.rooms import sweep_cells, sweep_head, sweep_jobs, sweep_lines, trial_setup
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor

    t0 = time.perf_counter()
    robot = robot_for_sensor(default_robot_config(), args.sensor)
    if args.image_size:
        robot = rendered_camera(robot, *(int(v) for v in args.image_size.lower().split("x")))
    _SETUP = trial_setup(robot=robot)  # built once; forked workers inherit it
    n = len(_SETUP.rooms)
    cells, form = sweep_cells(args.grid, args.diagonal, args.noise_px)
    form += f"; {args.sensor} sensor, {robot.camera.intrinsics.width_px}x{robot.camera.intrinsics.height_px}"
    ctx = multiprocessing.get_context("fork")
    t = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers, mp_context=ctx) as pool:
        results = list(pool.map(_trial, sweep_jobs(n, cells)))
    wall = time.perf_counter() - t
    print(f"{sweep_head(results, n, form)}; {wall:.0f} s wall clock for the runs with {args.workers} workers "
          f"({time.perf_counter() - t0:.0f} s in all)")
    for line in sweep_lines(results):
        print(line)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1, default=list)


if __name__ == "__main__":
    main()
