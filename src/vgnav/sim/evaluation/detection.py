"""Recognition in rendered images against the geometric sensor on the same poses (issue 14).

Poses: every ``step``-th frame of the paper's Fig. 4 runs (wall following, :func:`wall_frames`) and of door
servoing from the door sweep's starts (``door_starts`` for each of the widths 0.7, 0.9, 1.2 m,
:func:`door_frames`), all run with the geometric sensor. At each pose the rendered camera's image is recognised
(:class:`vgnav.perception.recognition.Recognition`, from scratch: no tracking) from a believed pose
(:func:`believed`) that is the true pose (``exact``) or the true pose moved ``OFF_XY_M`` in a random direction
and turned ``OFF_THETA_DEG`` either way (``off``, with the pose uncertainty ``OFF`` whose 3-sigma gate covers
that), and compared with the noiseless geometric projection from the true pose. A misdetection is an error over
3 px, or nothing found while the feature is in view (120 px or more of line; both posts 10 px or more inside the
image). :func:`two_doors`: two identical doorways side by side seen together from the off belief, each counted
right, ``ambiguous``, not found or wrong. Used by ``benchmarks/detection_accuracy.py``.
"""

from __future__ import annotations

import math
import time

import numpy as np
from shapely.geometry import box

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.io import default_robot_config
from vgnav.navigation.localization import PoseUncertainty
from vgnav.platform.frames import world_T_camera
from vgnav.sim.evaluation.records import counts_text
from vgnav.sim.experiments import door_servoing_run, door_world, wall_following_run
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.scenarios import sample_door_starts
from vgnav.sim.sensors import RecognitionProbe, true_post_height_m
from vgnav.sim.world import World

__all__ = [
    "EXACT",
    "FIGURE4",
    "MODES",
    "OFF",
    "OFF_THETA_DEG",
    "OFF_XY_M",
    "TABLE_HEAD",
    "Tally",
    "believed",
    "door_frames",
    "recognise",
    "two_doors",
    "two_doors_line",
    "wall_frames",
]

FIGURE4 = ((-30.0, 1.0), (-120.0, 0.5), (0.0, -1.0), (-90.0, 1.0))
"""The Fig. 4 starts (heading deg, offset m)."""
EXACT = PoseUncertainty()
OFF = PoseUncertainty(sigma_xy_m=0.1, sigma_theta_rad=math.radians(5.0 / 3.0), xy_per_m=0.0, theta_per_m=0.0)
OFF_XY_M, OFF_THETA_DEG = 0.3, 5.0
MODES = ("exact", "off")
TABLE_HEAD = ("| features, belief | frames | median error px | p95 error px | theta p95 deg | misdetections | "
              "recognition ms/frame |\n|---|---|---|---|---|---|---|")


def believed(rng, x, y, th, mode):
    """The believed pose: the true one (``exact``) or moved ``OFF_XY_M`` and turned ``OFF_THETA_DEG`` (``off``)."""
    if mode == "exact":
        return x, y, th
    a = rng.uniform(0, 2 * math.pi)
    return (x + OFF_XY_M * math.cos(a), y + OFF_XY_M * math.sin(a),
            th + math.radians(OFF_THETA_DEG) * rng.choice([-1.0, 1.0]))


def recognise(rec, robot, pose, belief, tilt, attend):
    """``rec``'s measurement at the true ``pose`` (x, y, theta, pan) believed at ``belief``, from scratch; the
    measurement, the true camera pose and the recognition's seconds."""
    K_off = robot.camera.offset_m
    wTc = world_T_camera(*pose, tilt, K_off)
    rec.follow(world_T_camera(*belief, tilt, K_off))  # from scratch each frame: no track
    t = time.perf_counter()
    m = rec.measure(wTc, attend)
    return m, wTc, time.perf_counter() - t


def _inside(uv, K, margin):
    return margin <= uv[0] <= K.width_px - margin and margin <= uv[1] <= K.height_px - margin


class Tally:
    """Frames, misdetections, end or post errors (px), theta errors (deg) and recognition seconds of one row."""

    def __init__(self):
        self.err, self.theta, self.frames, self.mis, self.seconds = [], [], 0, 0, []

    def row(self, name):
        e = np.array(self.err) if self.err else np.array([np.nan])
        th = f"{np.percentile(self.theta, 95):.3f}" if self.theta else "-"
        return (f"| {name} | {self.frames} | {np.nanmedian(e):.3f} | {np.nanpercentile(e, 95):.3f} | {th} | "
                f"{self.mis} ({100 * self.mis / max(self.frames, 1):.2f} %) | {1000 * np.median(self.seconds):.1f} |")


def _probe(world, robot, mode):
    return (RecognitionProbe(world, robot, uncertainty=EXACT if mode == "exact" else OFF),
            GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m))


def _wall_frame(tally, found, truth):
    long_enough = np.linalg.norm(truth.ends_uv[1] - truth.ends_uv[0]) >= 120
    if found is None:
        tally.mis += bool(long_enough)
        return
    errs = [min(np.linalg.norm(e - q) for q in found.ends_uv) for e in truth.ends_uv]
    tally.err += errs
    tally.theta.append(abs(math.degrees(math.remainder(found.theta - truth.theta, math.pi))))
    tally.mis += max(errs) > 3.0


def wall_frames(robot, step: int, mode: str, rng) -> Tally:
    """The wall line's ends and theta over every ``step``-th frame of the Fig. 4 runs."""
    tally = Tally()
    tilt = robot.tilt_rad("wall_following")
    for h, o in FIGURE4:
        run = wall_following_run(default_robot_config(), h, o)  # the poses: a geometric run
        sc = run.scenario
        rec, truth_sensor = _probe(sc.world, robot, mode)
        for _, x, y, th, pan in run.episode.trajectory[::step]:  # seen at the rendered robot's tilt
            truth = truth_sensor.true_measurement(0.0, world_T_camera(x, y, th, pan, tilt, robot.camera.offset_m),
                                                  {sc.wall_id}).line(sc.wall_id)
            if truth is None:
                continue
            bx, by, bth = believed(rng, x, y, th, mode)
            m, _, dt = recognise(rec, robot, (x, y, th, pan), (bx, by, bth, pan), tilt, {sc.wall_id})
            tally.frames += 1
            tally.seconds.append(dt)
            _wall_frame(tally, m.line(sc.wall_id), truth)
    return tally


def _door_frame(tally, m, door_id, a, b, in_view):
    fa, fb = m.point(door_id, 0), m.point(door_id, 1)
    if fa is None or fb is None:
        tally.mis += bool(in_view)
        return
    errs = [float(np.linalg.norm(fa.uv - a.uv)), float(np.linalg.norm(fb.uv - b.uv))]
    tally.err += errs
    tally.mis += max(errs) > 3.0


def door_frames(robot, step: int, door_starts: int, mode: str, rng) -> Tally:
    """The door posts' floor contacts over every ``step``-th frame of door servoing from ``door_starts`` seeded
    starts per width, where both posts are seen from the front."""
    tally = Tally()
    tilt = robot.tilt_rad("door_servoing")
    K = robot.camera.intrinsics
    for width in (0.7, 0.9, 1.2):
        sc = door_world(robot, width)
        starts = sample_door_starts(sc, robot, np.random.default_rng(int(width * 100)), door_starts)
        rec, truth_sensor = _probe(sc.world, robot, mode)
        for start in starts:
            run = door_servoing_run(default_robot_config(), start, width, max_time_s=60.0)  # a geometric run
            for _, x, y, th, pan in run.episode.trajectory[::step]:
                wTc = world_T_camera(x, y, th, pan, tilt, robot.camera.offset_m)
                truth = truth_sensor.true_measurement(0.0, wTc, {sc.door_id})
                a, b = truth.point(sc.door_id, 0), truth.point(sc.door_id, 1)
                if a is None or b is None or x > -0.05:  # both posts, from the front
                    continue
                bx, by, bth = believed(rng, x, y, th, mode)
                m, _, dt = recognise(rec, robot, (x, y, th, pan), (bx, by, bth, pan), tilt, {sc.door_id})
                tally.frames += 1
                tally.seconds.append(dt)
                _door_frame(tally, m, sc.door_id, a, b, _inside(a.uv, K, 10) and _inside(b.uv, K, 10))
    return tally


def _two_doors_world(robot) -> World:
    """Two identical doorways (0.9 m) 1.5 m apart in one wall between two rooms."""
    near = box(-6.0, -4.0, 0.0, 4.0)
    far = box(0.1, -4.0, 6.1, 4.0)
    free = near.union(box(0.0, -1.2, 0.1, -0.3)).union(box(0.0, 0.3, 0.1, 1.2)).union(far)
    plan = FloorPlan(free, (Doorway("D1", (0.0, -1.2), (0.0, -0.3)), Doorway("D2", (0.0, 0.3), (0.0, 1.2))),
                     name="two doors")
    return World(plan, post_height_m=true_post_height_m(robot))


def _count_doors(counts, m, posts):
    for d, (a, b) in posts.items():
        fa, fb = m.point(d, 0), m.point(d, 1)
        if fa is None:
            counts[m.why_missing(d) or "not_found"] += 1
        elif max(np.linalg.norm(fa.uv - a.uv), np.linalg.norm(fb.uv - b.uv)) <= 3.0:
            counts["right"] += 1
        else:
            counts["wrong"] += 1


def two_doors(robot, n: int, rng) -> dict:
    """Two identical doorways 1.5 m apart in one wall; ``n`` poses in front seeing both; each recognised from the
    off belief: counts of right / ambiguous / not found / wrong."""
    world = _two_doors_world(robot)
    rec = RecognitionProbe(world, robot, uncertainty=OFF)
    K, tilt = robot.camera.intrinsics, robot.tilt_rad("door_servoing")
    truth_sensor = GeometricSensor(world, K, robot.camera.max_range_m)
    counts = {"right": 0, "ambiguous": 0, "not_found": 0, "wrong": 0}
    done = 0
    while done < n:
        x, y = rng.uniform(-4.5, -1.8), rng.uniform(-1.5, 1.5)
        th = math.atan2(-y, -x) + rng.uniform(-0.15, 0.15)
        wTc = world_T_camera(x, y, th, 0.0, tilt, robot.camera.offset_m)
        truth = truth_sensor.true_measurement(0.0, wTc)
        posts = {d: (truth.point(d, 0), truth.point(d, 1)) for d in ("door:D1", "door:D2")}
        if any(p is None or not _inside(p.uv, K, 10) for pair in posts.values() for p in pair):
            continue
        done += 1
        bx, by, bth = believed(rng, x, y, th, "off")
        m, _, _ = recognise(rec, robot, (x, y, th, 0.0), (bx, by, bth, 0.0), tilt, None)
        _count_doors(counts, m, posts)
    return counts


def two_doors_line(n: int, counts: dict) -> str:
    return (f"two identical doors in view ({n} poses, belief off by {OFF_XY_M:g} m / {OFF_THETA_DEG:g} deg), "
            "per door: " + counts_text(counts.items()))
