"""Room-to-room navigation on the default office (issue 5's sweep).

For every ordered pair of rooms (free space cut at every doorway), RUNS seeded runs from a random start in
the first room to a random goal pose in the second, both at least 0.5 m from obstacles; odd-numbered runs
have 1 px of pixel noise. Prints per pair the successes, and overall: success rate, contacts, replans,
final position errors, path lengths, simulated and wall-clock time, and every failure with its reason.

Run: python benchmarks/navigation_sweep.py [RUNS_PER_PAIR] [WORKERS]
"""

from __future__ import annotations

import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from shapely.geometry import Point

_MODEL = None


def _setup():
    global _MODEL
    from vgnav.floorplan import load_floor_plan
    from vgnav.floorplan.rooms import rooms
    from vgnav.io import default_robot_config
    from vgnav.places.build import build_place_model

    robot = default_robot_config()
    plan = load_floor_plan("default")
    model = build_place_model(plan, robot)
    cut = sorted(rooms(plan.free_space, model.landmarks.doorways), key=lambda r: (r.centroid.y, r.centroid.x))
    _MODEL = (robot, plan, model, cut)


def draw_pose(rng, room, plan, clearance_m=0.5):
    """A pose in ``room`` at least ``clearance_m`` from every obstacle, heading uniform."""
    x0, y0, x1, y1 = room.bounds
    while True:
        p = rng.uniform([x0, y0], [x1, y1])
        if room.covers(Point(p)) and plan.free_space.boundary.distance(Point(p)) >= clearance_m:
            return float(p[0]), float(p[1]), float(rng.uniform(-180, 180))


def one_run(job):
    i, j, k = job
    if _MODEL is None:
        _setup()
    robot, plan, model, cut = _MODEL
    from vgnav.navigation import navigate
    from vgnav.sim.experiments import DOOR_POST_ABOVE_CAMERA_M
    from vgnav.sim.sensor import GeometricSensor, SensorNoise
    from vgnav.sim.world import World

    rng = np.random.default_rng([i, j, k])
    start = draw_pose(rng, cut[i], plan)
    goal = draw_pose(rng, cut[j], plan)
    world = World(plan, post_height_m=robot.camera.height_m + DOOR_POST_ABOVE_CAMERA_M, landmarks=model.landmarks)
    noise = 1.0 if k % 2 else 0.0
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m,
                             SensorNoise(pixel_sigma_px=noise), np.random.default_rng([i, j, k, 1]))
    t = time.perf_counter()
    try:
        r = navigate(model.graph, world, robot, (start[0], start[1], math.radians(start[2])),
                     f"{goal[0]:.3f},{goal[1]:.3f},{goal[2]:.1f}", sensor)
        status, reason = r.status, r.reason
        out = dict(contacts=r.collisions, replans=r.replans, error=r.final_position_error_m, path=r.path_length_m,
                   sim=r.time_s, steps=len(r.executed))
    except Exception as err:  # a planning error is a failure of the sweep too
        status, reason, out = "error", f"{type(err).__name__}: {err}", {}
    return dict(pair=(i, j), run=k, noise=noise, start=start, goal=goal, status=status, reason=reason,
                wall=time.perf_counter() - t, **out)


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    workers = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    _setup()
    n = len(_MODEL[3])
    jobs = [(i, j, k) for i in range(n) for j in range(n) if i != j for k in range(runs)]
    t = time.perf_counter()
    with ProcessPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(one_run, jobs))
    ok = [r for r in results if r["status"] == "succeeded"]
    print(f"{len(ok)}/{len(results)} runs succeeded ({n} rooms, {n * (n - 1)} ordered pairs, {runs} runs each; "
          f"odd runs with 1 px noise); {time.perf_counter() - t:.0f} s wall clock")
    for (i, j) in sorted({r["pair"] for r in results}):
        rs = [r for r in results if r["pair"] == (i, j)]
        print(f"  room {i} -> room {j}: {sum(r['status'] == 'succeeded' for r in rs)}/{len(rs)}")
    done = [r for r in results if "contacts" in r]
    if done:
        err = [r["error"] for r in ok if r.get("error") is not None]
        print(f"contacts: {sum(r['contacts'] for r in done)}; replans: {sum(r['replans'] for r in done)}")
        if err:
            print(f"final position error (succeeded): median {np.median(err):.3f} m, max {max(err):.3f} m")
        print(f"path length median {np.median([r['path'] for r in done]):.1f} m; simulated time median "
              f"{np.median([r['sim'] for r in done]):.0f} s; wall clock per run median "
              f"{np.median([r['wall'] for r in results]):.1f} s")
    for r in results:
        if r["status"] != "succeeded":
            print(f"  FAILED room {r['pair'][0]} -> {r['pair'][1]} run {r['run']} (noise {r['noise']:g} px): "
                  f"start {r['start']}, goal {r['goal']}: {r['reason']}")


if __name__ == "__main__":
    main()
