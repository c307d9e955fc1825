"""Benchmark 2: a servo iteration, vgnav's ``ServoTask`` against the Machine Vision Toolbox's ``IBVS`` (issue 31).

The toolbox book's scene: its default camera (f 8 mm, 10 um pixels: 800 px, 1000 x 1000), four points
``mkgrid(2, 0.5, pose=SE3.Tz(3))``, the desired image a 400 px square round the centre (the camera at
``Trans(0, 0, 2)``), exact depths, ``lambda dt`` 0.08, from ``Trans(1, 1, -3) Rz(0.6)`` and from seeded starts
round it (x, y, z within 0.2 m, the turn within 0.2 rad), each run until the image error is under 0.5 px.

vgnav's side is what ``vgnav servo ibvs`` runs, through the same public functions: a
:class:`~vgnav.servo.ServoTask` on the desired points' :class:`~vgnav.vision.features.PointFeatures` with the
command's defaults (``L`` at the mean of the current and desired features, the constant gain 1/s), servoed by
:func:`~vgnav.sim.free_camera.run_free_camera_ibvs` with a control period of 0.08 s. An iteration on either side
is: project the points, their interaction matrices, the control law, the pose update (vgnav's also checks the
rank and the positivity condition, the toolbox's computes the condition number and keeps a history). Its time is
a run's time over its iterations (the fastest of ``ROUNDS`` runs, the sides timed in turns), the median over the
starts. The converged poses from the book's start are compared.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from vgnav.bench.peers import PEERS, PeerError, run_worker
from vgnav.bench.timing import Timing
from vgnav.geometry.se3 import rot_z
from vgnav.servo import ConstantGain, ServoTask
from vgnav.sim.free_camera import point_features, run_free_camera_ibvs
from vgnav.vision.camera import CameraIntrinsics

F_PX = 800.0  # the toolbox's default camera: 8 mm over 10 um pixels
CAMERA = CameraIntrinsics(1000, 1000, F_PX, F_PX, 500.0, 500.0)
POINTS = np.array([[-0.25, -0.25, 3.0], [-0.25, 0.25, 3.0], [0.25, 0.25, 3.0], [0.25, -0.25, 3.0]])
DESIRED = (0.0, 0.0, 2.0, 0.0)  # the pose that sees the 400 px square (``x, y, z, rz``)
GAIN, ETERM_PX = 0.08, 0.5  # the toolbox's lambda (per iteration) and its termination (px)
LAMBDA_PER_S = 1.0  # vgnav servo ibvs's default gain; with DT_S its lambda dt is the toolbox's
DT_S = GAIN / LAMBDA_PER_S
MAX_STEPS = 3000  # vgnav servo ibvs's default step budget
BOOK_START = (1.0, 1.0, -3.0, 0.6)

__all__ = ["servo_benchmark", "starts", "servo_run"]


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


def _task() -> ServoTask:
    """The task ``vgnav servo ibvs`` builds, on the book's desired image (``s_d`` projected from ``DESIRED``)."""
    _, desired = point_features(_pose(DESIRED), POINTS, CAMERA)
    return ServoTask(desired, gain=ConstantGain(LAMBDA_PER_S), interaction="mean")


def servo_run(task: ServoTask, start):
    """One run from ``start`` until the image error is under ``ETERM_PX`` (the toolbox's termination): the
    :class:`~vgnav.sim.free_camera.FreeCameraRun` and its wall-clock seconds."""
    wTc = _pose(start)
    _, current = point_features(wTc, POINTS, CAMERA)
    e = task.error(current)
    e0 = math.sqrt(float(e @ e))
    t = time.perf_counter()
    run = run_free_camera_ibvs(task, POINTS, wTc, CAMERA, DT_S, max_steps=MAX_STEPS, tol_ratio=ETERM_PX / F_PX / e0)
    return run, time.perf_counter() - t


ROUNDS = 3
"""Each start's run is timed once a round on either side, the sides taking turns, and its fastest over the
rounds kept: a run lasts milliseconds and this shared machine's speed drifts by half within minutes, so the sides
are timed in alternation, not one after the other."""


def _pose_difference(pose: np.ndarray, book: np.ndarray) -> dict:
    return {"translation_m": float(np.linalg.norm(pose[:3, 3] - book[:3, 3])),
            "rotation_rad": float(np.arccos(np.clip((np.trace(pose[:3, :3].T @ book[:3, :3]) - 1) / 2, -1, 1)))}


def servo_benchmark(n_starts: int, root: Path, seed: int = 0) -> dict:
    """The benchmark over ``n_starts`` starts with the toolbox from its environment under ``root`` when there."""
    runs = starts(n_starts, seed)
    result = {"starts": len(runs), "rounds": ROUNDS, "dt_s": DT_S, "interaction": "mean", "lambda_per_s": LAMBDA_PER_S}
    peer = PEERS["mvtb"]
    python = peer.python(root)
    status = "not installed" if python is None else "ran"
    task = _task()
    servo_run(task, runs[0])  # warm-up
    mine, theirs = [], []
    for _ in range(ROUNDS):
        mine.append([servo_run(task, s) for s in runs])
        if python is not None and status == "ran":
            try:
                a = run_worker(python, "mvtb_ibvs_worker", {"starts": [runs[0]] + runs, "iterations": 1000,
                                                            "gain": GAIN, "warmup": 1})
                theirs.append(a["runs"])
            except PeerError as err:
                status = f"failed: {err}"
    per = [min(r[k][1] for r in mine) / max(mine[0][k][0].steps, 1) for k in range(len(runs))]
    book_run = mine[0][0][0]
    result["vgnav"] = {**Timing.of(per).to_dict(), "steps_book": book_run.steps, "status_book": book_run.status.value,
                       "pose_book": book_run.poses[-1].tolist()}
    if theirs and status == "ran":
        timed = [r[-len(runs):] for r in theirs]  # (each worker's warm-up run, if it reports it, left out)
        per = [min(t[k]["seconds"] / max(t[k]["steps"], 1) for t in timed) for k in range(len(runs))]
        result["mvtb"] = {**Timing.of(per).to_dict(), "steps_book": timed[0][0]["steps"],
                          "pose_book": timed[0][0]["pose"]}
        result["vgnav"]["ratio"] = result["mvtb"]["median_s"] / result["vgnav"]["median_s"]
        result["vgnav"]["pose_difference"] = _pose_difference(book_run.poses[-1], np.array(theirs[0][0]["pose"]))
    result["peer"], result["peer_status"] = peer.title, status
    return result
