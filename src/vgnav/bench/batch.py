"""Benchmark 4: many wall-following episodes at once (:mod:`vgnav.sim.batch`), robot-steps per second on one core.

The Fig. 4 wall (the full-loop benchmark's scene), seeded starts over the Fig. 4 grid's range (headings -120 to
0 deg, offsets -1 to +1 m), 1 px of pixel noise, each episode to its end; and, when the HouseExpo homes are
there, home 15ded3a1's longest wall from starts beside it (60 s each at most: some fail, lose the wall or time
out), the occlusion against every edge of the plan. The starts are timed in chunks (distinct
inputs per repetition); a chunk's rate is its robot-steps (ticks that moved the robot: a sensor frame, a strategy
tick and a step each) over its wall clock, and the median and quartiles are over the chunks. The loop runs on one
core and calls no BLAS (numba kernels, one thread): the process's CPU time over the wall clock (``cpu_per_wall``)
shows it, about 1. Beside it: the single-episode path
(:func:`~vgnav.sim.experiments.wall_following_episode`, the one closed loop of every run) on the first starts, and the check
that the batch's trajectories equal those single runs to 1e-9, noise included.
"""

from __future__ import annotations

import time

import numpy as np

from vgnav.bench.timing import Timing

__all__ = ["batch_benchmark", "TARGET_STEPS_PER_S"]

TARGET_STEPS_PER_S = 1e6
NOISE_PX = 1.0
SEED = 0


def _setup():
    from vgnav.io import default_robot_config
    from vgnav.sim.scenarios import wall_scenario
    from vgnav.strategies.wall_following import WallFollowingParams

    robot = default_robot_config()
    sc = wall_scenario(distance_m=robot.strategies.wall_distance_m, post_height_m=robot.camera.height_m)
    params = WallFollowingParams.for_robot(robot, distance_m=sc.distance_m, stop_before_m=robot.strategies.stop_before_m,
                                           side=sc.side)
    return robot, sc, params


def fig4_starts(sc, n: int, seed: int = SEED) -> np.ndarray:
    """``n`` seeded starts ``(x, y, theta)`` over the Fig. 4 grid's range on the scenario's wall."""
    rng = np.random.default_rng(seed)
    return np.array([sc.start_pose(o, h) for h, o in zip(rng.uniform(-120.0, 0.0, n), rng.uniform(-1.0, 1.0, n))])


def beside_wall_starts(world, wall, robot, n: int, seed: int = SEED) -> np.ndarray:
    """``n`` seeded starts beside ``wall``: 0.3 to 2 m along it from its start, 0.4 to 1.6 m off it into the room,
    heading along it within 40 deg, the disc at least 5 cm clear of the plan."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        p = wall.start + rng.uniform(0.3, 2.0) * wall.direction + rng.uniform(0.4, 1.6) * wall.normal
        th = float(np.arctan2(wall.direction[1], wall.direction[0]) + np.radians(rng.uniform(-40.0, 40.0)))
        if world.clearance_m(float(p[0]), float(p[1]), robot.base.radius_m) > 0.05:
            out.append((float(p[0]), float(p[1]), th))
    return np.array(out)


def _scene(world, wall_id, robot, params, starts, n_chunks: int, n_checked: int, max_time_s: float) -> dict:
    """The starts timed in chunks, and the first ``n_checked`` on the single-episode path (module docstring)."""
    from vgnav.sim.batch import episode_seed, run_wall_following_batch
    from vgnav.sim.experiments import wall_following_episode
    from vgnav.sim.geometric_sensor import GeometricSensor

    def batch(chunk, record=False, first=0):
        return run_wall_following_batch(world, robot, wall_id, chunk, params, NOISE_PX, SEED, max_time_s=max_time_s,
                                        record=record, first_episode=first)

    n_episodes = len(starts)
    batch(starts[:2])  # warm-up: the kernels load (compiled on first use)
    rates, steps, succeeded, seconds, cpu = [], 0, 0, 0.0, 0.0
    for chunk in np.array_split(np.arange(n_episodes), n_chunks):
        t, c = time.perf_counter(), time.process_time()
        res = batch(starts[chunk], first=int(chunk[0]))
        dt = time.perf_counter() - t
        cpu += time.process_time() - c
        rates.append(res.robot_steps / dt)
        steps += res.robot_steps
        seconds += dt
        succeeded += int(res.succeeded.sum())
    # the single-episode path on the first starts: timed, and the batch's trajectories against it
    checked = batch(starts[:n_checked], record=True)
    worst, same, single_steps, single_s = 0.0, 0, 0, 0.0
    for i, start in enumerate(starts[:n_checked]):
        t = time.perf_counter()
        ep = wall_following_episode(world, robot, wall_id, start, params,
                                    GeometricSensor.for_robot(world, robot, NOISE_PX, episode_seed(SEED, i)), max_time_s)
        single_s += time.perf_counter() - t
        single_steps += ep.steps
        tr = checked.trajectories[i]
        if tr.shape == ep.trajectory.shape and (ep.status, ep.reason) == (checked.status[i], checked.reason[i]):
            same += 1
            worst = max(worst, float(np.abs(tr - ep.trajectory).max()))
    timing = Timing.of(1.0 / np.asarray(rates))  # seconds per robot-step, per chunk
    single_rate = single_steps / single_s
    return {"episodes": n_episodes, "chunks": n_chunks, "robot_steps": steps, "seconds": seconds,
            "steps_per_s": {"median": 1.0 / timing.median_s, "q1": 1.0 / timing.q3_s, "q3": 1.0 / timing.q1_s},
            "overall_steps_per_s": steps / seconds, "succeeded": succeeded, "noise_px": NOISE_PX,
            "cpu_per_wall": cpu / seconds,
            "single_path": {"episodes": n_checked, "steps_per_s": single_rate, "same_outcome": same,
                            "max_trajectory_difference": worst},
            "ratio_to_single_path": (steps / seconds) / single_rate,
            "target_met": bool(1.0 / timing.median_s >= TARGET_STEPS_PER_S and same == n_checked and worst <= 1e-9)}


def batch_benchmark(n_episodes: int, n_chunks: int, n_checked: int, home: str | None = None) -> dict:
    """``n_episodes`` Fig. 4 starts timed in ``n_chunks`` chunks, the first ``n_checked`` also run one by one on
    the single-episode path, timed and compared; with ``home`` (a floor plan file) a tenth as many beside its
    longest wall too, occlusion against every edge of its plan (``result["home"]``, the same figures)."""
    robot, sc, params = _setup()
    result = _scene(sc.world, sc.wall_id, robot, params, fig4_starts(sc, n_episodes), n_chunks, n_checked, 180.0)
    if home is not None:
        from pathlib import Path

        from vgnav.floorplan import load_floor_plan
        from vgnav.sim.world import World
        from vgnav.strategies.wall_following import WallFollowingParams

        world = World(load_floor_plan(home))
        wall = max(world.walls, key=lambda w: w.length_m)
        left = np.array([-wall.direction[1], wall.direction[0]])
        side = "right" if left @ wall.normal > 0 else "left"
        starts = beside_wall_starts(world, wall, robot, max(2, n_episodes // 10))
        result["home"] = {**_scene(world, wall.id, robot, WallFollowingParams.for_robot(robot, side=side), starts,
                                   n_chunks, max(1, n_checked // 5), 60.0),
                          "map": Path(home).stem[:8], "wall": wall.id, "edges": len(world.obstacle_edges)}
    return result
