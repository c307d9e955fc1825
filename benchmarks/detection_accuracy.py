"""Recognition in rendered images against the geometric sensor on the same poses (issue 14).

Poses: every STEP-th frame of the paper's Fig. 4 runs (wall following) and of door servoing from the door
sweep's starts (N starts for each of the widths 0.7, 0.9, 1.2 m), all run with the geometric sensor. At each
pose the rendered camera's image is recognised (:class:`vgnav.perception.recognition.Recognition`, from scratch:
no tracking) from a believed pose that is

- ``exact``: the true pose (the gate of the default pose uncertainty), or
- ``off``: the true pose moved 0.3 m in a random direction and turned 5 deg either way, with a pose
  uncertainty whose 3-sigma gate covers that (0.1 m, 1.67 deg);

and compared with the noiseless geometric projection from the true pose: the wall line's end points and
theta, the posts' floor contacts. A misdetection is an error over 3 px, or nothing found while the feature
is in view (120 px or more of line; both posts 10 px or more inside the image). Then two identical doorways
side by side, seen together from the off belief: each must come out right or ``ambiguous``, never as the
other. Prints one table (``--markdown`` for the issue's note).

    python benchmarks/detection_accuracy.py [--step 15] [--door-starts 20] [--width 640 --height 480]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from shapely.geometry import box

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.io import default_robot_config
from vgnav.platform.frames import world_T_camera
from vgnav.sim.experiments import door_servoing_run, door_world, wall_following_run
from vgnav.sim.sensors import RecognitionProbe, true_post_height_m
from vgnav.perception.camera_models import rendered_camera, robot_for_sensor
from vgnav.sim.scenarios import sample_door_starts
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.world import World
from vgnav.navigation.localization import PoseUncertainty

FIGURE4 = ((-30.0, 1.0), (-120.0, 0.5), (0.0, -1.0), (-90.0, 1.0))
GEOMETRIC = default_robot_config()
EXACT = PoseUncertainty()
OFF = PoseUncertainty(sigma_xy_m=0.1, sigma_theta_rad=math.radians(5.0 / 3.0), xy_per_m=0.0, theta_per_m=0.0)
OFF_XY_M, OFF_THETA_DEG = 0.3, 5.0


def believed(rng, x, y, th, mode):
    if mode == "exact":
        return x, y, th
    a = rng.uniform(0, 2 * math.pi)
    return (x + OFF_XY_M * math.cos(a), y + OFF_XY_M * math.sin(a),
            th + math.radians(OFF_THETA_DEG) * rng.choice([-1.0, 1.0]))


def recognise(rec, robot, pose, belief, tilt, attend):
    K_off = robot.camera.offset_m
    wTc = world_T_camera(*pose, tilt, K_off)
    rec.follow(world_T_camera(*belief, tilt, K_off))  # from scratch each frame: no track
    t = time.perf_counter()
    m = rec.measure(wTc, attend)
    return m, wTc, time.perf_counter() - t


def inside(uv, K, margin):
    return margin <= uv[0] <= K.width_px - margin and margin <= uv[1] <= K.height_px - margin


class Tally:
    def __init__(self):
        self.err, self.theta, self.frames, self.mis, self.seconds = [], [], 0, 0, []

    def row(self, name):
        e = np.array(self.err) if self.err else np.array([np.nan])
        th = f"{np.percentile(self.theta, 95):.3f}" if self.theta else "-"
        return (f"| {name} | {self.frames} | {np.nanmedian(e):.3f} | {np.nanpercentile(e, 95):.3f} | {th} | "
                f"{self.mis} ({100 * self.mis / max(self.frames, 1):.2f} %) | {1000 * np.median(self.seconds):.1f} |")


def wall_frames(robot, args, mode, rng):
    tally = Tally()
    tilt = robot.tilt_rad("wall_following")
    for h, o in FIGURE4:
        run = wall_following_run(default_robot_config(), h, o)  # the poses: a geometric run
        sc = run.scenario
        world = sc.world
        rec = RecognitionProbe(world, robot, uncertainty=EXACT if mode == "exact" else OFF)
        truth_sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
        for _, x, y, th, pan in run.episode.trajectory[::args.step]:  # seen at the rendered robot's tilt
            truth = truth_sensor.true_measurement(0.0, world_T_camera(x, y, th, pan, tilt, robot.camera.offset_m),
                                                  {sc.wall_id}).line(sc.wall_id)
            if truth is None:
                continue
            bx, by, bth = believed(rng, x, y, th, mode)
            m, _, dt = recognise(rec, robot, (x, y, th, pan), (bx, by, bth, pan), tilt, {sc.wall_id})
            tally.frames += 1
            tally.seconds.append(dt)
            found = m.line(sc.wall_id)
            long_enough = np.linalg.norm(truth.ends_uv[1] - truth.ends_uv[0]) >= 120
            if found is None:
                tally.mis += bool(long_enough)
                continue
            errs = [min(np.linalg.norm(e - q) for q in found.ends_uv) for e in truth.ends_uv]
            tally.err += errs
            tally.theta.append(abs(math.degrees(math.remainder(found.theta - truth.theta, math.pi))))
            tally.mis += max(errs) > 3.0
    return tally


def door_frames(robot, args, mode, rng):
    tally = Tally()
    tilt = robot.tilt_rad("door_servoing")
    K = robot.camera.intrinsics
    for width in (0.7, 0.9, 1.2):
        sc = door_world(robot, width)
        starts = sample_door_starts(sc, robot, np.random.default_rng(int(width * 100)), args.door_starts)
        rec = RecognitionProbe(sc.world, robot, uncertainty=EXACT if mode == "exact" else OFF)
        truth_sensor = GeometricSensor(sc.world, K, robot.camera.max_range_m)
        for start in starts:
            run = door_servoing_run(GEOMETRIC, start, width, max_time_s=60.0)  # the poses: a geometric run
            for _, x, y, th, pan in run.episode.trajectory[::args.step]:
                wTc = world_T_camera(x, y, th, pan, tilt, robot.camera.offset_m)
                truth = truth_sensor.true_measurement(0.0, wTc, {sc.door_id})
                a, b = truth.point(sc.door_id, 0), truth.point(sc.door_id, 1)
                if a is None or b is None or x > -0.05:  # both posts, from the front
                    continue
                in_view = inside(a.uv, K, 10) and inside(b.uv, K, 10)
                bx, by, bth = believed(rng, x, y, th, mode)
                m, _, dt = recognise(rec, robot, (x, y, th, pan), (bx, by, bth, pan), tilt, {sc.door_id})
                tally.frames += 1
                tally.seconds.append(dt)
                fa, fb = m.point(sc.door_id, 0), m.point(sc.door_id, 1)
                if fa is None or fb is None:
                    tally.mis += bool(in_view)
                    continue
                errs = [float(np.linalg.norm(fa.uv - a.uv)), float(np.linalg.norm(fb.uv - b.uv))]
                tally.err += errs
                tally.mis += max(errs) > 3.0
    return tally


def two_doors(robot, n, rng):
    """Two identical doorways 1.5 m apart in one wall; poses in front seeing both; each recognised from the off
    belief: counts of right / ambiguous / not found / wrong."""
    near = box(-6.0, -4.0, 0.0, 4.0)
    far = box(0.1, -4.0, 6.1, 4.0)
    free = near.union(box(0.0, -1.2, 0.1, -0.3)).union(box(0.0, 0.3, 0.1, 1.2)).union(far)
    plan = FloorPlan(free, (Doorway("D1", (0.0, -1.2), (0.0, -0.3)),
                                                      Doorway("D2", (0.0, 0.3), (0.0, 1.2))), name="two doors")
    world = World(plan, post_height_m=true_post_height_m(robot))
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
        if any(p is None or not inside(p.uv, K, 10) for pair in posts.values() for p in pair):
            continue
        done += 1
        bx, by, bth = believed(rng, x, y, th, "off")
        m, _, _ = recognise(rec, robot, (x, y, th, 0.0), (bx, by, bth, 0.0), tilt, None)
        for d, (a, b) in posts.items():
            fa, fb = m.point(d, 0), m.point(d, 1)
            if fa is None:
                counts[m.why_missing(d) or "not_found"] += 1
            elif max(np.linalg.norm(fa.uv - a.uv), np.linalg.norm(fb.uv - b.uv)) <= 3.0:
                counts["right"] += 1
            else:
                counts["wrong"] += 1
    return counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step", type=int, default=15, help="every STEP-th frame of each run (default 15)")
    ap.add_argument("--door-starts", type=int, default=20, help="door sweep starts per width (default 20)")
    ap.add_argument("--two-doors", type=int, default=100, help="poses seeing two identical doors (default 100)")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--markdown", action="store_true", help="(the table is markdown either way)")
    args = ap.parse_args()
    robot = rendered_camera(robot_for_sensor(default_robot_config(), "rendered"), args.width, args.height)
    t0 = time.perf_counter()
    print(f"{args.width}x{args.height}, every {args.step}th frame; rendered with the sensor's default image noise "
          "and blur; errors in px against the geometric projection from the true pose\n")
    print("| features, belief | frames | median error px | p95 error px | theta p95 deg | misdetections | "
          "recognition ms/frame |")
    print("|---|---|---|---|---|---|---|")
    for mode in ("exact", "off"):
        rng = np.random.default_rng(7)
        print(wall_frames(robot, args, mode, rng).row(f"wall line ends, {mode}"), flush=True)
        print(door_frames(robot, args, mode, rng).row(f"door posts, {mode}"), flush=True)
    counts = two_doors(robot, args.two_doors, np.random.default_rng(11))
    print(f"\ntwo identical doors in view ({args.two_doors} poses, belief off by {OFF_XY_M:g} m / {OFF_THETA_DEG:g} deg), "
          f"per door: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
