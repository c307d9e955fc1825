"""The rendered camera's cost against the geometric sensor's, side by side in one run (issue 14).

:func:`frame_costs`: per frame, over the poses of a navigation seen at the wall-following tilt, the median time
(ms) of rendering the whole image and of line segment detection on it (what a whole camera frame costs), and of
recognition as a run does it (:class:`~vgnav.perception.recognition.Recognition`: rendered and detected only in
the windows round the predicted features' gates, then associated), with the share of the image's pixels it
rendered. :func:`route_setup` and :func:`route_time`: the demo route (:data:`START` to :data:`GOAL`, R1 to R3 on
the default office) timed with a sensor; :func:`best_runs` the fastest of repeated runs, the sensors
alternating; :func:`route_lines` the table of the route's wall clock and its ratios to the geometric run. Used
by ``benchmarks/rendered_speed.py``.
"""

from __future__ import annotations

import time

import numpy as np

from vgnav.io import default_robot_config
from vgnav.perception.camera_models import rendered_camera, robot_for_sensor
from vgnav.platform.frames import world_T_camera
from vgnav.sim.sensors import RecognitionProbe
from vgnav.sim.setup import navigation_setup
from vgnav.vision.detection import line_segments

__all__ = [
    "FRAME_HEAD",
    "GOAL",
    "SIZES",
    "START",
    "Shaded",
    "best_runs",
    "frame_costs",
    "frame_line",
    "route_lines",
    "route_setup",
    "route_setups",
    "route_time",
]

START, GOAL = (3.5, 2.5, 0.0), "15,2.5,90"
SIZES = ((320, 240), (640, 480))
FRAME_HEAD = ("| image | whole frame: render ms | whole frame: LSD ms | recognition (windows) ms | pixels rendered |\n"
              "|---|---|---|---|---|")


class Shaded(list):
    """The pixels shaded in each frame ``camera`` captured (:attr:`RenderedFrame.pixels_shaded`), read when the
    next frame is captured (or :meth:`flush`), so that no frame is held longer than the sensor holds it (the
    camera's ``capture`` is wrapped: a rendered frame counts its pixels as they are read, and the camera keeps no
    count of its own)."""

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


def frame_costs(poses, size, every) -> list[float]:
    """Render, LSD and recognition median ms over every ``every``-th of ``poses`` (x, y, theta, pan) at ``size``
    (W, H), and the share of pixels the recognition rendered."""
    robot = rendered_camera(robot_for_sensor(default_robot_config(), "rendered"), *size)
    nav = navigation_setup("default", robot)
    probe = RecognitionProbe(nav.world, robot, robot_map=nav.robot_map)
    renderer = probe.camera._renderer
    frames = Shaded(probe.camera)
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


def frame_line(size, costs) -> str:
    r, d, g, shaded = costs
    return f"| {size[0]}x{size[1]} | {r:.1f} | {d:.1f} | {g:.1f} | {100 * shaded:.0f} % |"


def route_setup(sensor, size=None):
    """The demo's navigation with ``sensor`` (the rendered camera at ``size``), the frames' shaded-pixel counts
    (rendered only) and the size."""
    robot = default_robot_config() if size is None else rendered_camera(default_robot_config(), *size)
    nav = navigation_setup("default", robot, sensor=sensor)
    frames = Shaded(nav.sensor.model) if sensor == "rendered" else []
    return nav, frames, size


def route_setups() -> dict:
    """The geometric sensor and the rendered camera at each of :data:`SIZES`."""
    return {"geometric": route_setup("geometric"),
            **{f"rendered {w}x{h}": route_setup("rendered", (w, h)) for w, h in SIZES}}


def route_time(setup):
    """One run of the demo route on a prebuilt set-up: wall seconds, the result, the share of pixels rendered. The
    rendered camera's generator is seeded afresh, so that every run is the same run (the same images, the same
    route)."""
    nav, frames, size = setup
    if isinstance(frames, Shaded):
        frames.flush()
        nav.sensor.perception.rng = nav.sensor.model.rng = np.random.default_rng(0)
    frames.clear()
    t = time.perf_counter()
    r = nav.navigate(START, GOAL)
    wall = time.perf_counter() - t
    if isinstance(frames, Shaded):
        frames.flush()
    shaded = np.mean(frames) / (size[0] * size[1]) if size is not None else 1.0
    return wall, r, shaded


def best_runs(setups: dict, repeat: int) -> dict:
    """After a warm-up run of each (imports, compiled kernels, first-use caches), ``repeat`` rounds of one run per
    set-up in turn; each set-up's fastest run (:func:`route_time`)."""
    for s in setups.values():
        route_time(s)
    best = {}
    for _ in range(repeat):
        for name, s in setups.items():
            run = route_time(s)
            if name not in best or run[0] < best[name][0]:
                best[name] = run
    return best


def route_lines(best: dict, repeat: int) -> list[str]:
    """The route's table: wall seconds, ticks, ms a tick, pixels rendered, status and the ratios to geometric."""
    wall_g, geo, _ = best["geometric"]
    frames = len(geo.trajectory)
    lines = [f"\nthe route's wall clock, fastest of {repeat} runs each, alternating sensors:\n",
             "| sensor | run wall s | ticks | ms / tick | pixels rendered | status | run x geometric | tick x geometric |",
             "|---|---|---|---|---|---|---|---|",
             f"| geometric | {wall_g:.1f} | {frames} | {1000 * wall_g / frames:.2f} | - | {geo.status.value} | 1 | 1 |"]
    for name in (n for n in best if n != "geometric"):
        wall, r, shaded = best[name]
        n = len(r.trajectory)
        lines.append(f"| {name} | {wall:.1f} | {n} | {1000 * wall / n:.2f} | {100 * shaded:.0f} % | "
                     f"{r.status.value} | {wall / wall_g:.1f} | {wall / wall_g * frames / n:.1f} |")
    return lines
