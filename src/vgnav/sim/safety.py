"""The safety monitor's laws (the simulated body's, :mod:`vgnav.sim.body`), on floats.

The monitor stops the robot when its disc comes nearer a wall than the run's margin (``too_close``). Before that
it holds the base: a forward (or backward) speed command that would bring the disc within the margin before the
robot could brake is set to zero, the turn rate left as commanded. Where the disc would be: carried one frame at the
speed it will have (the command limited to the base's speed and acceleration) and then its braking distance
``v^2 / (2 a_max)`` (plus ``HOLD_SLACK_M``) along the commanded turn. Written once: the body calls these, and the
batch (:mod:`vgnav.sim.batch_kernel`) calls them compiled (:mod:`vgnav.sim.safety_kernel`).
"""

from __future__ import annotations

import math

__all__ = ["HOLD_MAX_S", "HOLD_SLACK_M", "braking_reach", "probe_point", "held"]

HOLD_MAX_S = 3.0  # the base held this long on end: the task drives into the wall, the run fails too_close
HOLD_SLACK_M = 0.01  # the disc is predicted this much beyond its braking distance


def braking_reach(v_cmd: float, v_now: float, max_speed_m_s: float, max_accel_m_s2: float, dt_s: float):
    """``(v, reach)``: the speed the base will have next frame under ``v_cmd`` (m/s) and how far (m) the disc
    goes before it can stand: one frame at ``v``, then the braking distance, then the slack."""
    v = min(max(v_cmd, -max_speed_m_s), max_speed_m_s)
    v = min(max(v, v_now - max_accel_m_s2 * dt_s), v_now + max_accel_m_s2 * dt_s)
    return v, abs(v) * dt_s + v * v / (2.0 * max_accel_m_s2) + HOLD_SLACK_M


def probe_point(x_m: float, y_m: float, theta_rad: float, v: float, w_cmd: float, reach_m: float):
    """Where the disc's centre would be after ``reach_m`` along the commanded turn ``w_cmd`` (backwards when
    ``v < 0``)."""
    heading = theta_rad + 0.5 * w_cmd * reach_m / max(abs(v), 1e-3) + (0.0 if v >= 0 else math.pi)
    return x_m + reach_m * math.cos(heading), y_m + reach_m * math.sin(heading)


def held(v_cmd: float, ahead_m: float, clearance_m: float, margin_m: float) -> float:
    """The speed command let through: 0 when the disc would be nearer a wall than the margin there (``ahead_m``)
    and nearer than it is now (``clearance_m``), else ``v_cmd``."""
    return 0.0 if ahead_m < margin_m and ahead_m < clearance_m else v_cmd
