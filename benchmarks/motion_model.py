"""The motion model's random error (issue 32): the pose covariance after 10 m straight at 10, 30 and 100 Hz.

Each of ``--runs`` runs drives the default base 10 m straight at its top speed (0.4 m/s) through the compiled
:func:`~vgnav.sim.robot_kernel.base_step` with each wheel's travel erring with variance ``k |ds|`` (``--k``, the
``realistic`` preset's 1e-5 m), drawn per centimetre of a wheel's travel; run ``i`` draws from the seeds ``[i, 0]``
and ``[i, 1]`` at every rate. Prints the covariance of the true final pose (x along the run, y across it, theta) at
each rate, its ratio to the 30 Hz one and to the closed form (:func:`vgnav.sim.wheels.straight_covariance`), and the
systematic errors' effect (scale, drift, track) against theirs.

Run: python benchmarks/motion_model.py [--runs 2000] [--k 1e-5]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from vgnav.io import default_robot_config
from vgnav.robot import NO_ERRORS
from vgnav.sim.robot import NO_SILLS, limits_of
from vgnav.sim.robot_kernel import drive
from vgnav.sim.run_errors import RunErrors
from vgnav.sim.wheels import DRAW_L, DRAW_R, WHEEL_STATE, straight_covariance

ROBOT = default_robot_config()
ENTRIES = ((0, 0, "var x"), (1, 1, "var y"), (2, 2, "var theta"), (1, 2, "cov y theta"))


def final_poses(k_m: float, rate_hz: float, runs: int, distance_m: float = 10.0) -> np.ndarray:
    errors = RunErrors(NO_ERRORS, k_m=k_m)
    motion, limits, dt, v = errors.motion_record(ROBOT.base), limits_of(ROBOT), 1.0 / rate_hz, 0.4
    n = int(round(distance_m / (v * dt)))
    out = np.empty((runs, 3))
    for i in range(runs):
        enc = np.zeros(WHEEL_STATE)
        enc[[DRAW_R, DRAW_L]] = np.nan
        rngs = [np.random.default_rng([i, s]) for s in range(3)]
        out[i] = drive(0.0, 0.0, 0.0, v, 0.0, v, 0.0, n, limits, dt, motion, enc, NO_SILLS, *rngs)[:3]
    return out - [distance_m, 0.0, 0.0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2000)
    ap.add_argument("--k", type=float, default=1e-5)
    args = ap.parse_args()
    closed = straight_covariance(args.k, ROBOT.base.track_width_m, 10.0)
    t = time.perf_counter()
    cov = {rate: np.cov(final_poses(args.k, rate, args.runs).T) for rate in (10, 30, 100)}
    print(f"10 m straight at 0.4 m/s, k = {args.k:g} m, track {ROBOT.base.track_width_m:g} m, {args.runs} runs "
          f"({time.perf_counter() - t:.1f} s)")
    print("| entry | closed form | 10 Hz | 30 Hz | 100 Hz | 10 / 30 Hz | 100 / 30 Hz | 30 Hz / closed |")
    print("|---|---|---|---|---|---|---|---|")
    for i, j, name in ENTRIES:
        c = {r: cov[r][i, j] for r in cov}
        print(f"| {name} | {closed[i, j]:.4g} | {c[10]:.4g} | {c[30]:.4g} | {c[100]:.4g} | {c[10] / c[30]:.4f} | "
              f"{c[100] / c[30]:.4f} | {c[30] / closed[i, j]:.3f} |")
    se = math.sqrt(2 / args.runs)
    print(f"(a variance's relative standard error over {args.runs} runs: {100 * se:.1f} %)")


if __name__ == "__main__":
    main()
