"""The rendered camera's cost against the geometric sensor's, side by side in one run (issue 14).

Per frame, over the frames of a navigation (the demo's route, R1 to R3 on the default office, run once with
the geometric sensor for the poses): the median time of rendering, of line segment detection, and of
recognition (prediction and association), at 320 x 240 and 640 x 480, every pose seen at the wall-following
tilt. Then the demo route's wall-clock time
with each sensor (the rendered one at both sizes), and the ratio to the geometric run.

    python benchmarks/rendered_speed.py [--every 10]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from vgnav.navigation import navigation_setup
from vgnav.platform.frames import world_T_camera
from vgnav.sim.rendered_sensor import rendered_camera
from vgnav.vision.detection import line_segments

START, GOAL = (3.5, 2.5, 0.0), "15,2.5,90"


def frame_costs(poses, size, every):
    from vgnav.io import default_robot_config

    nav = navigation_setup("default", rendered_camera(default_robot_config(), *size), sensor="rendered")
    rec, robot = nav.sensor, nav.robot
    renderer = rec.camera._renderer
    rng = np.random.default_rng(0)
    t_render, t_detect, t_recognise = [], [], []
    tilt = robot.tilt_rad("wall_following")
    for x, y, th, pan in poses[::every]:
        wTc = world_T_camera(x, y, th, pan, tilt, robot.camera.offset_m)
        t = time.perf_counter()
        img = renderer.render(wTc, rng)
        t_render.append(time.perf_counter() - t)
        t = time.perf_counter()
        line_segments(img)
        t_detect.append(time.perf_counter() - t)
        rec.follow(lambda wTc=wTc: (wTc, 0.0))
        t = time.perf_counter()
        rec.measure(0.0, wTc)
        t_recognise.append(time.perf_counter() - t - t_render[-1] - t_detect[-1])
    return [1000 * float(np.median(v)) for v in (t_render, t_detect, t_recognise)]


def route_time(sensor, size=None):
    from vgnav.io import default_robot_config

    robot = default_robot_config() if size is None else rendered_camera(default_robot_config(), *size)
    nav = navigation_setup("default", robot, sensor=sensor)
    t = time.perf_counter()
    r = nav.navigate(START, GOAL)
    return time.perf_counter() - t, r


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every", type=int, default=10, help="every N-th frame of the route (default 10)")
    args = ap.parse_args()
    wall_g, geo = route_time("geometric")
    poses = [(x, y, th, pan) for _, x, y, th, pan in geo.trajectory]
    frames = len(poses)
    print(f"demo route: {frames} frames ({geo.time_s:.1f} s simulated)\n")
    print("| image | render ms | detect ms | recognise ms | all ms / frame |")
    print("|---|---|---|---|---|")
    for size in ((320, 240), (640, 480)):
        r, d, g = frame_costs(poses, size, args.every)
        print(f"| {size[0]}x{size[1]} | {r:.1f} | {d:.1f} | {g:.1f} | {r + d + g:.1f} |", flush=True)
    print("\n| sensor | run wall s | ms / frame | status | x geometric |")
    print("|---|---|---|---|---|")
    print(f"| geometric | {wall_g:.1f} | {1000 * wall_g / frames:.1f} | {geo.status.value} | 1 |", flush=True)
    for size in ((320, 240), (640, 480)):
        wall, r = route_time("rendered", size)
        n = len(r.trajectory)
        print(f"| rendered {size[0]}x{size[1]} | {wall:.1f} | {1000 * wall / n:.1f} | {r.status.value} | "
              f"{wall / wall_g * frames / n:.1f} (per frame) |", flush=True)


if __name__ == "__main__":
    main()
