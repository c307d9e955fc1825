"""Sweep of 4-point IBVS of a free-flying camera: success and convergence per interaction-matrix choice.

Run: python benchmarks/ibvs_sweep.py [N_STARTS] [SEED]
Prints, per choice, the successes, the failures with their reasons and the
smallest |rotation about the optical axis| that failed, the median number
of steps, and the worst deviation of the near-goal per-step error ratio
from 1 - lambda dt. Also the worst finite-difference relative errors of
the interaction matrices and the platform screw.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from vgnav import ConstantGain, ServoTask, camera_screw, line_interaction_matrix, point_interaction_matrix
from vgnav.geometry.se3 import se3_exp, se3_inverse, transform_points
from vgnav.io import default_robot_config
from vgnav.platform import unicycle_step, world_T_camera
from vgnav.sim import desired_pose_facing, perturbed_pose, point_features, run_free_camera_ibvs, sample_start_offsets, square_target
from vgnav.vision.lines import nearest_line_representation, plane_through_line, project_line


def fd_errors(rng, n=2000, h=1e-5):
    moved = lambda P, T, s: transform_points(se3_inverse(se3_exp(T * s)), P)
    worst_p = worst_l = worst_s = 0.0
    for _ in range(n):
        P = rng.uniform([-2, -2, 0.5], [2, 2, 6])
        T = rng.uniform(-1, 1, 6)
        fd = (moved(P, T, h)[:2] / moved(P, T, h)[2] - moved(P, T, -h)[:2] / moved(P, T, -h)[2]) / (2 * h)
        pred = point_interaction_matrix(P[0] / P[2], P[1] / P[2], P[2]) @ T
        worst_p = max(worst_p, np.linalg.norm(fd - pred) / np.linalg.norm(pred))
        P1, P2 = rng.uniform([-2, -2, 1], [2, 2, 6]), rng.uniform([-2, -2, 1], [2, 2, 6])
        r0, t0, _ = project_line(P1, P2)
        a = moved(np.array([P1, P2]), T, h)
        b = moved(np.array([P1, P2]), T, -h)
        sa = np.array(nearest_line_representation(*project_line(a[0], a[1])[:2], r0, t0))
        sb = np.array(nearest_line_representation(*project_line(b[0], b[1])[:2], r0, t0))
        pred = line_interaction_matrix(r0, t0, plane_through_line(P1, P2)) @ T
        if np.linalg.norm(pred) > 1e-2:
            worst_l = max(worst_l, np.linalg.norm((sa - sb) / (2 * h) - pred) / np.linalg.norm(pred))
        pose = (*rng.uniform(-5, 5, 2), rng.uniform(-np.pi, np.pi))
        u = rng.uniform([-0.5, -1.5, -2], [0.5, 1.5, 2])
        pan, tilt, off = rng.uniform(-3, 3), rng.uniform(-0.6, 0.6), rng.uniform([-0.3, -0.3, 0.2], [0.3, 0.3, 1])
        at = lambda t: world_T_camera(*unicycle_step(*pose, u[0], u[1], t), pan + u[2] * t, tilt, off)
        c0 = se3_inverse(at(0.0))
        Tp, Tm = c0 @ at(h), c0 @ at(-h)
        dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h)
        fd = np.concatenate([(Tp[:3, 3] - Tm[:3, 3]) / (2 * h), [dR[2, 1], dR[0, 2], dR[1, 0]]])
        T_pl = camera_screw(*u, pan, tilt, off)
        worst_s = max(worst_s, np.linalg.norm(fd - T_pl) / np.linalg.norm(T_pl))
    return worst_p, worst_l, worst_s


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    robot = default_robot_config()
    K, dt, lam = robot.camera.intrinsics, robot.camera.frame_period_s, 1.0
    points, wTc_d = square_target(0.3), desired_pose_facing(1.0)
    _, desired = point_features(wTc_d, points, K)
    starts = sample_start_offsets(np.random.default_rng(seed), n, K, points, wTc_d)
    print(f"{len(starts)} seeded starts (seed {seed}), lambda {lam}/s, dt {dt:.4f} s, expected ratio {1 - lam * dt:.6f}")
    for choice in ("desired", "current", "mean"):
        t0 = time.perf_counter()
        steps, fails, dev = [], [], 0.0
        for off in starts:
            r = run_free_camera_ibvs(ServoTask(desired, ConstantGain(lam), choice), points, perturbed_pose(wTc_d, off), K, dt)
            if r.succeeded:
                steps.append(r.steps)
                near = r.error_norms[1:] < 1e-3 * r.error_norms[0]
                dev = max(dev, float(np.max(np.abs(r.error_ratios()[near] - (1 - lam * dt)))))
            else:
                fails.append((abs(math.degrees(off.rz_rad)), r.reason))
        wall = time.perf_counter() - t0
        min_fail = f", smallest failing |rz| {min(f[0] for f in fails):.1f} deg" if fails else ""
        reasons = sorted({f[1] for f in fails})
        print(f"{choice:8s}: {len(steps)}/{len(starts)} converged, median {np.median(steps):.0f} steps, "
              f"ratio deviation <= {dev:.2e}; failures {len(fails)} {reasons}{min_fail}  ({wall:.1f} s)")
    wp, wl, ws = fd_errors(np.random.default_rng(seed))
    print(f"finite differences, worst relative error: point L {wp:.2e}, line L {wl:.2e}, platform screw {ws:.2e}")


if __name__ == "__main__":
    main()
