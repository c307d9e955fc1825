"""Moving edges against line segments on the same frames, both against the truth (issue 14).

The demo's route (:data:`START` to :data:`GOAL`, R1 to R3 on the default office) run with the rendered camera
(:func:`tracking_setup`); at every frame where a landmark is tracked, what the tracker found and what line
segments in the track gate's windows found are each compared with the noiseless geometric projection from the
true pose (:func:`end_errors`: a wall line's end points, px, and theta, deg; a doorway's posts' floor contacts,
px) and kept in a :class:`TrackingRecord`, with the tracker's declines by reason. :func:`tracking_lines` writes
the run, the table and theta's figures. Used by ``benchmarks/tracking_accuracy.py`` (which watches the
recognition's tracker calls).
"""

from __future__ import annotations

import collections
import math

import numpy as np

from vgnav.io import default_robot_config
from vgnav.perception.camera_models import rendered_camera
from vgnav.sim.evaluation.records import counts_text
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.setup import navigation_setup

__all__ = [
    "FINDERS",
    "GOAL",
    "START",
    "TrackingRecord",
    "end_errors",
    "error_row",
    "tracking_lines",
    "tracking_setup",
]

START, GOAL = (3.5, 2.5, 0.0), "15,2.5,90"
FINDERS = ("tracker", "windows")
"""What found a tracked feature: the moving-edges tracker, or line segments in its track gate's windows."""


def tracking_setup(width_px: int, height_px: int, noise_px: float):
    """The demo's navigation with the rendered camera of ``width_px`` x ``height_px`` and ``noise_px`` feature
    noise, and the truth: the rendered world's own geometry (posts at their floor contacts) projected from the
    true pose."""
    robot = rendered_camera(default_robot_config(), width_px, height_px)
    nav = navigation_setup("default", robot, sensor="rendered", noise_px=noise_px)
    rec = nav.sensor.perception
    return nav, GeometricSensor(nav.world, rec.intrinsics, rec.max_range_m)


def _theta_deg(uv):
    d = uv[1] - uv[0]
    return math.degrees(math.atan2(d[1], d[0])) % 180.0


def end_errors(found_uv, true_uv):
    """Each found end's distance (px) to the true end nearer to it, and theta's error (deg)."""
    f, t = np.asarray(found_uv, float), np.asarray(true_uv, float)
    if np.linalg.norm(f[0] - t[0]) + np.linalg.norm(f[1] - t[1]) > np.linalg.norm(f[0] - t[1]) + np.linalg.norm(
            f[1] - t[0]):
        t = t[::-1]
    dth = abs((_theta_deg(f) - _theta_deg(t) + 90.0) % 180.0 - 90.0)
    return list(np.linalg.norm(f - t, axis=1)), dth


class TrackingRecord:
    """Per finder: the line ends' errors (px), theta's errors (deg) and the posts' errors (px); the tracker's
    declines by reason and the tracked lines and doorways."""

    def __init__(self):
        self.ends = collections.defaultdict(list)
        self.theta = collections.defaultdict(list)
        self.posts = collections.defaultdict(list)
        self.declined = collections.Counter()
        self.tracked = collections.Counter()


def error_row(name, v) -> str:
    """A table row: how many errors, their median, 95th percentile and largest (px), the share over 3 px."""
    v = np.asarray(v, float)
    if not len(v):
        return f"| {name} | 0 | - | - | - | - |"
    return (f"| {name} | {len(v)} | {np.median(v):.2f} | {np.percentile(v, 95):.2f} | {v.max():.2f} | "
            f"{100 * np.mean(v > 3.0):.1f} % |")


def tracking_lines(result, width_px: int, height_px: int, out: TrackingRecord) -> list[str]:
    """The route's outcome and what was tracked and declined, the errors' table, theta's median and p95."""
    lines = [f"demo route, rendered {width_px}x{height_px}: {result.status.value}, {len(result.trajectory)} frames; "
             f"tracked {out.tracked['lines']} lines and {out.tracked['doorways']} doorways; declined: "
             + (counts_text(out.declined.most_common()) or "none") + "\n",
             "| errors against the geometric projection | n | median px | p95 px | max px | over 3 px |",
             "|---|---|---|---|---|---|"]
    lines += [error_row(f"line ends, {name}", out.ends[name]) for name in FINDERS]
    lines += [error_row(f"door posts, {name}", out.posts[name]) for name in FINDERS]
    for name in FINDERS:
        v = np.asarray(out.theta[name])
        if len(v):
            lines.append(f"\ntheta, {name}: median {np.median(v):.3f} deg, p95 {np.percentile(v, 95):.3f} deg")
    return lines
