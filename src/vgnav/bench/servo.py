"""Benchmark 2: a servo iteration, vgnav against the Machine Vision Toolbox's ``IBVS`` (issue 15).

The toolbox book's scene: its default camera (f 8 mm, 10 um pixels: 800 px, 1000 x 1000), four points
``mkgrid(2, 0.5, pose=SE3.Tz(3))``, the desired image a 400 px square round the centre, exact depths, gain
0.08, from ``Trans(1, 1, -3) Rz(0.6)`` and from seeded starts round it (x, y, z within 0.2 m, the turn within
0.2 rad), each run until the image error is under 0.5 px. An iteration is project, interaction matrices,
control law, pose update (:mod:`vgnav.servo.point_ibvs`, in numpy and compiled); its time is a run's time over
its iterations (the fastest of ``ROUNDS`` runs, the sides timed in turns), the median over the starts. The
converged poses from the book's start are compared.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from vgnav.bench.peers import PEERS, PeerError, run_worker
from vgnav.bench.timing import Timing
from vgnav.geometry.se3 import rot_z
from vgnav.servo.point_ibvs import HAVE_COMPILED, run_point_ibvs

F_PX = 800.0  # the toolbox's default camera: 8 mm over 10 um pixels
POINTS = np.array([[-0.25, -0.25, 3.0], [-0.25, 0.25, 3.0], [0.25, 0.25, 3.0], [0.25, -0.25, 3.0]])
DESIRED_PX = 200.0  # half the desired square's side (px), round the principal point
GAIN, ETERM_PX = 0.08, 0.5
BOOK_START = (1.0, 1.0, -3.0, 0.6)

__all__ = ["servo_benchmark", "starts"]


def starts(n: int, seed: int = 0) -> list[tuple[float, float, float, float]]:
    """The book's start and ``n - 1`` seeded ones round it: ``(x, y, z, rz)`` for ``Trans(x, y, z) Rz(rz)``."""
    rng = np.random.default_rng(seed)
    out = [BOOK_START]
    while len(out) < n:
        d = rng.uniform(-0.2, 0.2, 4)
        out.append(tuple(float(v) for v in np.add(BOOK_START, d)))
    return out


def _pose(start) -> np.ndarray:
    x, y, z, rz = start
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rot_z(rz), (x, y, z)
    return T


def _desired() -> np.ndarray:
    """The desired normalized image points, in the order of ``POINTS`` (the toolbox's ``p_d`` over f)."""
    return np.array([[-1, -1], [-1, 1], [1, 1], [1, -1]], float) * DESIRED_PX / F_PX


ROUNDS = 3
"""Each start's run is timed once a round on either side, the sides taking turns (vgnav numpy, vgnav compiled,
the toolbox), and its fastest over the rounds kept: a run lasts milliseconds and this shared machine's speed
drifts by half within minutes, so the sides are timed in alternation, not one after the other."""


def _vgnav_round(runs, compiled: bool):
    s_star, out = _desired(), []
    for s in runs:
        t = time.perf_counter()
        pose, steps, _ = run_point_ibvs(_pose(s), POINTS, s_star, GAIN, tol=ETERM_PX / F_PX, compiled=compiled)
        out.append((time.perf_counter() - t, steps, pose))
    return out


def servo_benchmark(n_starts: int, root: Path, seed: int = 0) -> dict:
    """The benchmark over ``n_starts`` starts with the toolbox from its environment under ``root`` when there."""
    runs = starts(n_starts, seed)
    result = {"starts": len(runs), "rounds": ROUNDS}
    kinds = [("numpy", False)] + ([("compiled", True)] if HAVE_COMPILED else [])
    peer = PEERS["mvtb"]
    python = peer.python(root)
    status = "not installed" if python is None else "ran"
    for _, compiled in kinds:  # warm-up
        run_point_ibvs(_pose(runs[0]), POINTS, _desired(), GAIN, tol=ETERM_PX / F_PX, compiled=compiled)
    mine = {name: [] for name, _ in kinds}
    theirs = []
    for _ in range(ROUNDS):
        for name, compiled in kinds:
            mine[name].append(_vgnav_round(runs, compiled))
        if python is not None and status == "ran":
            try:
                a = run_worker(python, "mvtb_ibvs_worker", {"starts": [runs[0]] + runs, "iterations": 1000,
                                                            "gain": GAIN, "warmup": 1})
                theirs.append(a["runs"])
            except PeerError as err:
                status = f"failed: {err}"
    for name, _ in kinds:
        rounds = mine[name]
        per = [min(r[k][0] for r in rounds) / max(rounds[0][k][1], 1) for k in range(len(runs))]
        result[name] = {**Timing.of(per).to_dict(), "steps_book": rounds[0][0][1],
                        "pose_book": rounds[0][0][2].tolist()}
    if theirs and status == "ran":
        timed = [r[-len(runs):] for r in theirs]  # (each worker's warm-up run, if it reports it, left out)
        per = [min(t[k]["seconds"] / max(t[k]["steps"], 1) for t in timed) for k in range(len(runs))]
        result["mvtb"] = {**Timing.of(per).to_dict(), "steps_book": timed[0][0]["steps"],
                          "pose_book": timed[0][0]["pose"]}
        book = np.array(theirs[0][0]["pose"])
        for name, _ in kinds:
            pose = np.array(result[name]["pose_book"])
            result[name]["ratio"] = result["mvtb"]["median_s"] / result[name]["median_s"]
            result[name]["pose_difference"] = {
                "translation_m": float(np.linalg.norm(pose[:3, 3] - book[:3, 3])),
                "rotation_rad": float(np.arccos(np.clip((np.trace(pose[:3, :3].T @ book[:3, :3]) - 1) / 2, -1, 1)))}
    result["peer"], result["peer_status"] = peer.title, status
    return result
