"""Room-to-room navigation on the default office (issue 5's sweep).

For every ordered pair of rooms (free space cut at every doorway), the trials of
:mod:`vgnav.sim.evaluation`: with ``--grid N`` every start ``s`` and goal ``g`` of an N x N grid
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

import numpy as np

_SETUP = None


def _trial(job):
    global _SETUP
    from vgnav.sim.evaluation import run_trial, trial_setup

    if _SETUP is None:
        _SETUP = trial_setup()
    i, j, s, g, noise = job
    try:
        return run_trial(_SETUP, i, j, s, g, noise)
    except Exception as err:  # a planning error is a failure of the sweep too
        return dict(pair=(i, j), start_index=s, goal_index=g, noise=noise, status="error",
                    reason=f"{type(err).__name__}: {err}")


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
    from vgnav.sim.evaluation import trial_setup
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor

    t0 = time.perf_counter()
    robot = robot_for_sensor(default_robot_config(), args.sensor)
    if args.image_size:
        robot = rendered_camera(robot, *(int(v) for v in args.image_size.lower().split("x")))
    _SETUP = trial_setup(robot=robot)  # built once; forked workers inherit it
    n = len(_SETUP.rooms)
    if args.grid:
        cells = [(s, g, 1.0 if (s + g) % 2 else 0.0) for s in range(args.grid) for g in range(args.grid)]
        form = f"{args.grid} x {args.grid} starts and goals per pair, 1 px noise where s + g is odd"
    else:
        cells = [(k, k, 1.0 if k % 2 else 0.0) for k in range(args.diagonal)]
        form = f"{args.diagonal} trials per pair, odd ones with 1 px noise"
    if args.noise_px is not None:
        cells = [(s, g, args.noise_px) for s, g, _ in cells]
        form += f" (here all with {args.noise_px:g} px)"
    form += f"; {args.sensor} sensor, {robot.camera.intrinsics.width_px}x{robot.camera.intrinsics.height_px}"
    jobs = [(i, j, s, g, noise) for i in range(n) for j in range(n) if i != j for s, g, noise in cells]
    ctx = multiprocessing.get_context("fork")
    t = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers, mp_context=ctx) as pool:
        results = list(pool.map(_trial, jobs))
    wall = time.perf_counter() - t
    ok = [r for r in results if r["status"] == "succeeded"]
    print(f"{len(ok)}/{len(results)} runs succeeded ({n} rooms, {n * (n - 1)} ordered pairs; {form}); "
          f"{wall:.0f} s wall clock for the runs with {args.workers} workers ({time.perf_counter() - t0:.0f} s in all)")
    for noise in sorted({r["noise"] for r in results}):
        rs = [r for r in results if r["noise"] == noise]
        print(f"  {noise:g} px noise: {sum(r['status'] == 'succeeded' for r in rs)}/{len(rs)}")
    for (i, j) in sorted({r["pair"] for r in results}):
        rs = [r for r in results if r["pair"] == (i, j)]
        print(f"  room {i} -> room {j}: {sum(r['status'] == 'succeeded' for r in rs)}/{len(rs)}")
    done = [r for r in results if "contacts" in r]
    if done:
        err = np.array([r["error"] for r in ok if r.get("error") is not None])
        print(f"contacts: {sum(r['contacts'] for r in done)} in {len(done)} runs; replans: {sum(r['replans'] for r in done)} "
              f"(runs with any: {sum(r['replans'] > 0 for r in done)})")
        if len(err):
            print(f"final position error (succeeded): median {np.median(err):.3f} m, 95th percentile "
                  f"{np.percentile(err, 95):.3f} m, max {err.max():.3f} m")
        print(f"path length median {np.median([r['path'] for r in done]):.1f} m (max {max(r['path'] for r in done):.1f}); "
              f"simulated time median {np.median([r['sim'] for r in done]):.0f} s; wall clock per run median "
              f"{np.median([r['wall'] for r in done]):.1f} s")
        causes = {}
        for r in done:
            for text, reason in r["failed_steps"]:
                if text == "BackOff":
                    continue
                kind = "door servoing" if text.startswith("RelPosition") else "wall following" if text.startswith(
                    "FollowWall") else text.split("(")[0]
                causes[(kind, reason)] = causes.get((kind, reason), 0) + 1
        if causes:
            print("failed strategies (then replanned): " + ", ".join(
                f"{kind} {reason} {n}" for (kind, reason), n in sorted(causes.items(), key=lambda kv: -kv[1])))
    for r in results:
        if r["status"] != "succeeded":
            print(f"  FAILED room {r['pair'][0]} -> {r['pair'][1]} trial ({r['start_index']}, {r['goal_index']}) "
                  f"(noise {r['noise']:g} px): start {r.get('start')}, goal {r.get('goal')}: {r['reason']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1, default=list)


if __name__ == "__main__":
    main()
