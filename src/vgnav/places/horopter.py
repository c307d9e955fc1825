"""Visual angles of a doorway and their loci, the horopters (MODEL.md 6; inscribed angle theorem).

A doorway AB of width ``w`` is seen under the visual angle ``alpha`` from
every point of a circular arc through A and B: centre ``M + n (w/2) cot(alpha)``
(M the midpoint, n the unit normal towards the side) and radius
``w / (2 sin(alpha))``; the angle is larger inside the circle.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["door_visual_angles", "visual_angle", "largest_visual_angle", "setpoint_distance", "horopter",
           "min_post_distance"]


def visual_angle(p, a, b) -> float:
    """The angle (rad) under which segment a-b is seen from p (2-D points)."""
    u, v = np.asarray(a, float) - p, np.asarray(b, float) - p
    return float(abs(math.atan2(u[0] * v[1] - u[1] * v[0], u @ v)))


def largest_visual_angle(hfov_rad: float, tilt_rad: float = 0.0) -> float:
    """The largest visual angle at which two posts at camera height both fit the image: ``2 atan(tan(hfov/2) cos(phi))``."""
    return 2.0 * math.atan(math.tan(hfov_rad / 2.0) * math.cos(tilt_rad))


def setpoint_distance(width_m: float, visual_angle_rad: float) -> float:
    """On the door's axis the visual angle is ``alpha`` at distance ``(w/2) / tan(alpha/2)``."""
    return 0.5 * width_m / math.tan(0.5 * visual_angle_rad)


def horopter(a, b, visual_angle_rad: float, side_normal) -> tuple[np.ndarray, float]:
    """``(centre, radius)`` of the circle from which AB is seen under ``visual_angle_rad`` on the ``side_normal`` side."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    w = float(np.linalg.norm(b - a))
    n = np.asarray(side_normal, float) / np.linalg.norm(side_normal)
    return 0.5 * (a + b) + n * (0.5 * w / math.tan(visual_angle_rad)), 0.5 * w / math.sin(visual_angle_rad)


def door_visual_angles(robot) -> tuple[float, float]:
    """``(alpha_max, alpha_setpoint)`` for door servoing with ``robot``: the largest usable visual angle (the
    strategy configuration's ``max_visual_angle_rad``, capped by what fits the image at the door-servoing
    tilt, :func:`largest_visual_angle`) and the setpoint's, ``door_setpoint_margin_rad`` below it. The door
    places, the place graph's setpoints and door servoing all take them from here."""
    cfg = robot.strategies
    alpha_max = min(cfg.max_visual_angle_rad, largest_visual_angle(robot.camera.intrinsics.hfov_rad,
                                                                     robot.tilt_rad("door_servoing")))
    return alpha_max, alpha_max - cfg.door_setpoint_margin_rad


def min_post_distance(robot, post_height_m: float) -> float:
    """The horizontal distance (m) under which a post ``post_height_m`` high leaves the image at the
    door-servoing tilt: ``|h - z_c| / tan(theta)``, ``z_c`` the camera's height and ``theta`` the angle from
    the optical axis's elevation to the image's top edge (bottom edge for a post below the camera), minus the
    tilt. Door servoing fails when nearer; door places leave that disc round each post out."""
    K = robot.camera.intrinsics
    tilt = robot.tilt_rad("door_servoing")
    dh = post_height_m - float(robot.camera.offset_m[2])
    edge = (math.atan(K.cy_px / K.fy_px) - tilt if dh > 0 else math.atan((K.height_px - K.cy_px) / K.fy_px) + tilt)
    return abs(dh) / math.tan(edge) if edge > 0 else math.inf
