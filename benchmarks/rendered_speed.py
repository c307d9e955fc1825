"""The rendered camera's cost against the geometric sensor's, side by side in one run (issue 14).

Per frame, over the frames of a navigation (the demo's route, R1 to R3 on the default office, run once with
the geometric sensor for the poses), every pose seen at the wall-following tilt, at 320 x 240 and
640 x 480: the median time of rendering the whole image and of line segment detection on it (what a whole
camera frame costs), and of recognition as a run does it (:class:`~vgnav.perception.recognition.Recognition`:
the frame rendered and detected only in the windows round the predicted features' gates, then associated),
with the share of the image's pixels it rendered. Then the demo route's wall-clock time with each sensor (the
rendered one at both sizes), its time per control tick, and the ratios to the geometric run.

    python benchmarks/rendered_speed.py [--every 10] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from vgnav.sim.setup import navigation_setup
from vgnav.platform.frames import world_T_camera
from vgnav.perception.camera_models import rendered_camera, robot_for_sensor
from vgnav.sim.sensors import RecognitionProbe
from vgnav.vision.detection import line_segments

START, GOAL = (3.5, 2.5, 0.0), "15,2.5,90"


class _Shaded(list):
    """The pixels shaded in each frame ``rec``'s camera captured (:attr:`RenderedFrame.pixels_shaded`), read when the
    next frame is captured (or :meth:`flush`), so that no frame is held longer than the sensor holds it."""

    def __init__(self, camera):
        super().__init__()
        self._held, capture = [], camera.capture

        def keep(wTc):
            self.flush()
            self._held.append(capture(wTc))
            return self._held[-1]
        camera.capture = keep

    def flush(self):
        while self._held:
            self.append(self._held.pop().pixels_shaded)


def frame_costs(poses, size, every):
    from vgnav.io import default_robot_config

    robot = rendered_camera(robot_for_sensor(default_robot_config(), "rendered"), *size)
    nav = navigation_setup("default", robot)
    probe = RecognitionProbe(nav.world, robot, robot_map=nav.robot_map)
    renderer = probe.camera._renderer
    frames = _Shaded(probe.camera)
    rng = np.random.default_rng(0)
    t_render, t_detect, t_recognise = [], [], []
    tilt = robot.tilt_rad("wall_following")
    probe.follow(np.eye(4))
    for x, y, th, pan in poses[::every]:
        wTc = world_T_camera(x, y, th, pan, tilt, robot.camera.offset_m)
        t = time.perf_counter()
        img = renderer.render(wTc, rng)
        t_render.append(time.perf_counter() - t)
        t = time.perf_counter()
        line_segments(img)
        t_detect.append(time.perf_counter() - t)
        probe.bTc = wTc  # believed where it is (the tracks kept from frame to frame)
        t = time.perf_counter()
        probe.measure(wTc)
        t_recognise.append(time.perf_counter() - t)
    frames.flush()
    shaded = np.mean(frames) / (size[0] * size[1])
    return [1000 * float(np.median(v)) for v in (t_render, t_detect, t_recognise)] + [shaded]


def route_setup(sensor, size=None):
    from vgnav.io import default_robot_config

    robot = default_robot_config() if size is None else rendered_camera(default_robot_config(), *size)
    nav = navigation_setup("default", robot, sensor=sensor)
    frames = _Shaded(nav.sensor.model) if sensor == "rendered" else []
    return nav, frames, size


def route_time(setup):
    """One run of the demo route on a prebuilt set-up: wall seconds, the result, the share of pixels rendered. The
    rendered camera's generator is seeded afresh, so that every run is the same run (the same images, the same
    route)."""
    nav, frames, size = setup
    if isinstance(frames, _Shaded):
        frames.flush()
        nav.sensor.perception.rng = nav.sensor.model.rng = np.random.default_rng(0)
    frames.clear()
    t = time.perf_counter()
    r = nav.navigate(START, GOAL)
    wall = time.perf_counter() - t
    if isinstance(frames, _Shaded):
        frames.flush()
    shaded = np.mean(frames) / (size[0] * size[1]) if size is not None else 1.0
    return wall, r, shaded


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every", type=int, default=10, help="every N-th frame of the route (default 10)")
    ap.add_argument("--repeat", type=int, default=3, help="runs of the route per sensor, alternating; the fastest "
                    "is reported (default 3)")
    args = ap.parse_args()
    setups = {"geometric": route_setup("geometric"), "rendered 320x240": route_setup("rendered", (320, 240)),
              "rendered 640x480": route_setup("rendered", (640, 480))}
    for s in setups.values():
        route_time(s)  # warm up (imports, compiled kernels, first-use caches)
    best = {}
    for _ in range(args.repeat):
        for name, s in setups.items():
            run = route_time(s)
            if name not in best or run[0] < best[name][0]:
                best[name] = run
    wall_g, geo, _ = best["geometric"]
    poses = [(x, y, th, pan) for _, x, y, th, pan in geo.trajectory]
    frames = len(poses)
    print(f"demo route: {frames} frames ({geo.time_s:.1f} s simulated)\n")
    print("| image | whole frame: render ms | whole frame: LSD ms | recognition (windows) ms | pixels rendered |")
    print("|---|---|---|---|---|")
    for size in ((320, 240), (640, 480)):
        r, d, g, shaded = frame_costs(poses, size, args.every)
        print(f"| {size[0]}x{size[1]} | {r:.1f} | {d:.1f} | {g:.1f} | {100 * shaded:.0f} % |", flush=True)
    print(f"\nthe route's wall clock, fastest of {args.repeat} runs each, alternating sensors:\n")
    print("| sensor | run wall s | ticks | ms / tick | pixels rendered | status | run x geometric | tick x geometric |")
    print("|---|---|---|---|---|---|---|---|")
    print(f"| geometric | {wall_g:.1f} | {frames} | {1000 * wall_g / frames:.2f} | - | {geo.status.value} | 1 | 1 |")
    for name in ("rendered 320x240", "rendered 640x480"):
        wall, r, shaded = best[name]
        n = len(r.trajectory)
        print(f"| {name} | {wall:.1f} | {n} | {1000 * wall / n:.2f} | {100 * shaded:.0f} % | "
              f"{r.status.value} | {wall / wall_g:.1f} | {wall / wall_g * frames / n:.1f} |", flush=True)


if __name__ == "__main__":
    main()
