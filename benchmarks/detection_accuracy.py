"""Wall/floor line detection in rendered images against the geometric sensor on the same poses (issue 14).

The four runs of the paper's Fig. 4 are run with the geometric sensor; every STEP-th frame's camera pose is
rendered (vgnav.sim.render) and the wall/floor line detected (vgnav.vision.detection.match_line, gated by
the geometric line); the ends' errors (px), theta's (deg), the frames where a line of 120 px or more was
in view and nothing was found, and the detection time are printed.

    python benchmarks/detection_accuracy.py [--step 15] [--noise 0] [--blur 0] [--width 640 --height 480]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from vgnav.io import default_robot_config
from vgnav.platform.frames import world_T_camera
from vgnav.sim.experiments import wall_following_run
from vgnav.sim.render import Renderer, RenderOptions
from vgnav.sim.sensor import GeometricSensor
from vgnav.vision.camera import CameraIntrinsics
from vgnav.vision.detection import line_segments, match_line

FIGURE4 = ((-30.0, 1.0), (-120.0, 0.5), (0.0, -1.0), (-90.0, 1.0))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step", type=int, default=15)
    ap.add_argument("--noise", type=float, default=0.0, help="pixel noise sigma, grey levels")
    ap.add_argument("--blur", type=float, default=0.0, help="blur sigma, px")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    args = ap.parse_args()
    robot = default_robot_config()
    K = CameraIntrinsics.from_fov(args.width, args.height, robot.camera.intrinsics.hfov_rad)
    rng = np.random.default_rng(5)
    ends, thetas, missed, frames, t_render, t_detect = [], [], 0, 0, [], []
    for h, o in FIGURE4:
        run = wall_following_run(robot, h, o)
        sc = run.scenario
        renderer = Renderer(sc.world, K, RenderOptions(pixel_noise_px=args.noise, blur_px=args.blur))
        sensor = GeometricSensor(sc.world, K, robot.camera.max_range_m)  # the same camera, noiseless
        for _, x, y, th, pan in run.episode.trajectory[::args.step]:
            wTc = world_T_camera(x, y, th, pan, robot.tilt_rad("wall_following"), robot.camera.offset_m)
            truth = sensor.true_measurement(0.0, wTc).line(sc.wall_id)
            if truth is None:
                continue
            frames += 1
            t = time.perf_counter()
            img = renderer.render(wTc, rng)
            t_render.append(time.perf_counter() - t)
            t = time.perf_counter()
            det = match_line(line_segments(img), truth.ends_uv, K)
            t_detect.append(time.perf_counter() - t)
            if det is None:
                missed += np.linalg.norm(truth.ends_uv[1] - truth.ends_uv[0]) >= 120
                continue
            ends += [min(np.linalg.norm(e - q) for q in det.ends_uv) for e in truth.ends_uv]
            thetas.append(abs(math.degrees(math.remainder(det.theta - truth.theta, math.pi))))
    ends, thetas = np.array(ends), np.array(thetas)
    print(f"{frames} frames at {args.width}x{args.height}, noise {args.noise:g}, blur {args.blur:g}")
    print(f"ends: median {np.median(ends):.3f} px, p95 {np.percentile(ends, 95):.3f} px, over 3 px "
          f"{100 * np.mean(ends > 3):.1f} %; theta p95 {np.percentile(thetas, 95):.4f} deg; missed {missed}")
    print(f"render {1000 * np.median(t_render):.1f} ms, detection {1000 * np.median(t_detect):.1f} ms a frame (median)")


if __name__ == "__main__":
    main()
