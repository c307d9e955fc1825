"""Benchmark 4: many wall-following episodes at once (:mod:`vgnav.sim.batch`), robot-steps per second on one core.

The Fig. 4 wall (the full-loop benchmark's scene), seeded starts over the Fig. 4 grid's range (headings -120 to
0 deg, offsets -1 to +1 m), 1 px of pixel noise, each episode to its end. The starts are timed in chunks (distinct
inputs per repetition); a chunk's rate is its robot-steps (ticks that moved the robot: a sensor frame, a strategy
tick and a step each) over its wall clock, and the median and quartiles are over the chunks. The loop runs on one
core and calls no BLAS (numba kernels, one thread): the process's CPU time over the wall clock (``cpu_per_wall``)
shows it, about 1. Beside it: the single-episode path
(:func:`~vgnav.sim.episode.run_episode` with the strategy and sensor objects) on the first starts, and the check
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


def batch_benchmark(n_episodes: int, n_chunks: int, n_checked: int) -> dict:
    """``n_episodes`` starts timed in ``n_chunks`` chunks; the first ``n_checked`` also run one by one on the
    single-episode path, timed and compared."""
    from vgnav.sim.batch import episode_seed, run_wall_following_batch
    from vgnav.sim.episode import run_episode
    from vgnav.sim.robot import RobotState, SimulatedRobot
    from vgnav.sim.sensor import GeometricSensor
    from vgnav.strategies.wall_following import WallFollowing

    robot, sc, params = _setup()
    starts = fig4_starts(sc, n_episodes)

    def batch(chunk, record=False, first=0):
        return run_wall_following_batch(sc.world, robot, sc.wall_id, chunk, params, NOISE_PX, SEED, record=record,
                                        first_episode=first)

    batch(starts[:2])  # warm-up: the kernels load (compiled on first use)
    rates, steps, succeeded, seconds, cpu = [], 0, 0, 0.0, 0.0
    for k, chunk in enumerate(np.array_split(np.arange(n_episodes), n_chunks)):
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
        ep = run_episode(sc.world, SimulatedRobot(robot, RobotState(*start)),
                         GeometricSensor.for_robot(sc.world, robot, NOISE_PX, episode_seed(SEED, i)),
                         WallFollowing(sc.wall_id, robot, params), max_time_s=180.0)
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
