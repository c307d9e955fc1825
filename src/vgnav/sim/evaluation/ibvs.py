"""4-point IBVS of a free-flying camera swept over seeded starts, per interaction-matrix choice, and the
interaction matrices and the platform screw checked against finite differences.

:func:`choice_sweep`: every start (:func:`~vgnav.sim.free_camera.sample_start_offsets`) servoed with one choice of
``L`` (``desired``, ``current``, ``mean``; :class:`~vgnav.servo.task.ServoTask`, constant gain ``lambda``): the
successes' steps, the failures with their reasons and the rotation about the optical axis they started with, and
the worst deviation of the near-goal per-step error ratio from ``1 - lambda dt`` (the exponential decay
``e_{k+1} = (1 - lambda dt) e_k`` of a step). :func:`fd_errors`: the worst relative error of the point (eq. of
:func:`~vgnav.vision.features.point_interaction_matrix`) and line interaction matrices and of the platform
screw (:func:`~vgnav.platform.kinematics.camera_screw`) against central differences. Used by
``benchmarks/ibvs_sweep.py``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from vgnav.geometry.se3 import se3_exp, se3_inverse, transform_points
from vgnav.platform import camera_screw, unicycle_step, world_T_camera
from vgnav.servo import ConstantGain, ServoTask
from vgnav.sim.free_camera import (
    desired_pose_facing,
    perturbed_pose,
    point_features,
    run_free_camera_ibvs,
    sample_start_offsets,
    square_target,
)
from vgnav.vision import line_interaction_matrix, point_interaction_matrix
from vgnav.vision.lines import (
    nearest_line_representation,
    plane_through_line,
    project_line,
)

__all__ = ["CHOICES", "IbvsSetup", "choice_line", "choice_sweep", "fd_errors", "fd_line"]

CHOICES = ("desired", "current", "mean")


class IbvsSetup:
    """The sweep's set-up: the 0.3 m square target seen from 1 m, its desired features, the seeded starts, the
    camera ``K``, the frame period ``dt`` (s) and the gain ``lam`` (1/s)."""

    def __init__(self, robot, n: int, seed: int, lam: float = 1.0):
        self.K, self.dt, self.lam = robot.camera.intrinsics, robot.camera.frame_period_s, lam
        self.points, self.wTc_d = square_target(0.3), desired_pose_facing(1.0)
        _, self.desired = point_features(self.wTc_d, self.points, self.K)
        self.seed = seed
        self.starts = sample_start_offsets(np.random.default_rng(seed), n, self.K, self.points, self.wTc_d)

    def head(self) -> str:
        return (f"{len(self.starts)} seeded starts (seed {self.seed}), lambda {self.lam}/s, dt {self.dt:.4f} s, "
                f"expected ratio {1 - self.lam * self.dt:.6f}")


def choice_sweep(s: IbvsSetup, choice: str) -> dict:
    """Every start servoed with ``choice``: ``steps`` of the successes, ``fails`` ((|rz| deg, reason)), the worst
    near-goal ratio deviation ``dev`` and the sweep's ``wall_s``."""
    t0 = time.perf_counter()
    steps, fails, dev = [], [], 0.0
    for off in s.starts:
        r = run_free_camera_ibvs(ServoTask(s.desired, ConstantGain(s.lam), choice), s.points,
                                 perturbed_pose(s.wTc_d, off), s.K, s.dt)
        if r.succeeded:
            steps.append(r.steps)
            near = r.error_norms[1:] < 1e-3 * r.error_norms[0]
            dev = max(dev, float(np.max(np.abs(r.error_ratios()[near] - (1 - s.lam * s.dt)))))
        else:
            fails.append((abs(math.degrees(off.rz_rad)), r.reason))
    return {"choice": choice, "starts": len(s.starts), "steps": steps, "fails": fails, "dev": dev,
            "wall_s": time.perf_counter() - t0}


def choice_line(r: dict) -> str:
    fails = r["fails"]
    min_fail = f", smallest failing |rz| {min(f[0] for f in fails):.1f} deg" if fails else ""
    reasons = sorted({f[1] for f in fails})
    return (f"{r['choice']:8s}: {len(r['steps'])}/{r['starts']} converged, median {np.median(r['steps']):.0f} steps, "
            f"ratio deviation <= {r['dev']:.2e}; failures {len(fails)} {reasons}{min_fail}  ({r['wall_s']:.1f} s)")


def _moved(P, T, s):
    return transform_points(se3_inverse(se3_exp(T * s)), P)


def _point_error(rng, h) -> tuple:
    """A point's relative error and the screw ``T`` it moved by (the line is moved by the same)."""
    P = rng.uniform([-2, -2, 0.5], [2, 2, 6])
    T = rng.uniform(-1, 1, 6)
    fd = (_moved(P, T, h)[:2] / _moved(P, T, h)[2] - _moved(P, T, -h)[:2] / _moved(P, T, -h)[2]) / (2 * h)
    pred = point_interaction_matrix(P[0] / P[2], P[1] / P[2], P[2]) @ T
    return np.linalg.norm(fd - pred) / np.linalg.norm(pred), T


def _line_error(rng, T, h):
    P1, P2 = rng.uniform([-2, -2, 1], [2, 2, 6]), rng.uniform([-2, -2, 1], [2, 2, 6])
    r0, t0, _ = project_line(P1, P2)
    a = _moved(np.array([P1, P2]), T, h)
    b = _moved(np.array([P1, P2]), T, -h)
    sa = np.array(nearest_line_representation(*project_line(a[0], a[1])[:2], r0, t0))
    sb = np.array(nearest_line_representation(*project_line(b[0], b[1])[:2], r0, t0))
    pred = line_interaction_matrix(r0, t0, plane_through_line(P1, P2)) @ T
    if np.linalg.norm(pred) > 1e-2:
        return np.linalg.norm((sa - sb) / (2 * h) - pred) / np.linalg.norm(pred)
    return None


def _screw_error(rng, h):
    pose = (*rng.uniform(-5, 5, 2), rng.uniform(-np.pi, np.pi))
    u = rng.uniform([-0.5, -1.5, -2], [0.5, 1.5, 2])
    pan, tilt, off = rng.uniform(-3, 3), rng.uniform(-0.6, 0.6), rng.uniform([-0.3, -0.3, 0.2], [0.3, 0.3, 1])
    at = lambda t: world_T_camera(*unicycle_step(*pose, u[0], u[1], t), pan + u[2] * t, tilt, off)
    c0 = se3_inverse(at(0.0))
    Tp, Tm = c0 @ at(h), c0 @ at(-h)
    dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h)
    fd = np.concatenate([(Tp[:3, 3] - Tm[:3, 3]) / (2 * h), [dR[2, 1], dR[0, 2], dR[1, 0]]])
    T_pl = camera_screw(*u, pan, tilt, off)
    return np.linalg.norm(fd - T_pl) / np.linalg.norm(T_pl)


def fd_errors(rng, n=2000, h=1e-5) -> tuple[float, float, float]:
    """The worst relative errors over ``n`` random cases (the draws from ``rng`` in the same order each case: a
    point and a screw, a line, a platform pose and its inputs) of the point and line interaction matrices and of
    the platform screw against central differences of step ``h``."""
    worst_p = worst_l = worst_s = 0.0
    for _ in range(n):
        e_p, T = _point_error(rng, h)
        worst_p = max(worst_p, e_p)
        e_l = _line_error(rng, T, h)
        if e_l is not None:
            worst_l = max(worst_l, e_l)
        worst_s = max(worst_s, _screw_error(rng, h))
    return worst_p, worst_l, worst_s


def fd_line(errors) -> str:
    wp, wl, ws = errors
    return f"finite differences, worst relative error: point L {wp:.2e}, line L {wl:.2e}, platform screw {ws:.2e}"
