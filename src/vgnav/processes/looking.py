"""The looking processes of ``InitServo(door_i) := Search(s) || ServoC`` and of Servo's ``Track(s_d, s)``.

They run in :mod:`vgnav.language.runtime` and share values on ``ctx.values``:

- ``Search(s)`` (actuator: the base) proposes pan set-points under
  ``ctx.values["pan_setpoint"]`` that ServoC executes: from the current pan
  to one limit and then to the other, in steps of ``0.8 * hfov``. When the
  directions the pan can reach (its range widened by the field of view) do
  not cover the full turn, the base turns by the missing angle after each
  sweep. It succeeds as soon as the landmark's features are in the frame
  (a door: both posts; a wall: its line, at least ``min_line_px`` long)
  and writes them under ``s``; it fails with ``features_lost`` after
  ``timeout_s``.
- ``ServoC`` (actuator: the pan; it never ends by itself) drives the pan
  towards the set-point Search proposes; once the features are found it
  keeps them centred: pan rate ``-k atan(x)`` for the features' centre at
  normalized image abscissa x, plus the base's applied turn rate fed
  back (``-w``) so the view holds while the base turns.
- ``Track(landmark, s)`` (no actuator; it never ends by itself) refreshes
  ``s`` from each frame and fails with ``features_lost`` when the features
  have been out of view for ``lost_after_s``.

The pan, base turn and timing come from the robot's configuration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.language.runtime import Context, Process
from vgnav.strategies.base import Reason, Status

__all__ = ["Features", "LookingParams", "features_of", "Search", "ServoC", "Track"]


@dataclass(frozen=True)
class LookingParams:
    hfov_rad: float
    pan_min_rad: float
    pan_max_rad: float
    pan_rate_max_rad_s: float
    base_turn_rate_rad_s: float = 0.5
    pan_gain_per_s: float = 2.0
    setpoint_tolerance_rad: float = math.radians(2.0)
    timeout_s: float = 40.0
    lost_after_s: float = 1.0
    min_line_px: float = 120.0

    @classmethod
    def for_robot(cls, robot, **kw) -> "LookingParams":
        return cls(hfov_rad=robot.camera.intrinsics.hfov_rad, pan_min_rad=robot.pan.min_rad,
                   pan_max_rad=robot.pan.max_rad, pan_rate_max_rad_s=robot.pan.max_rate_rad_s, **kw)


@dataclass(frozen=True)
class Features:
    """A landmark's features in one frame: ``centre_x`` (normalized image abscissa of their centre)."""

    landmark: str
    t_s: float
    centre_x: float
    observations: tuple


def features_of(measurement, landmark: str, min_line_px: float = 120.0) -> Features | None:
    """The landmark's features in ``measurement`` (a door needs both posts, a wall a long enough line)."""
    if measurement is None:
        return None
    if landmark.startswith("door:"):
        a, b = measurement.point(landmark, 0), measurement.point(landmark, 1)
        if a is None or b is None:
            return None
        return Features(landmark, measurement.t_s, 0.5 * float(a.xy[0] + b.xy[0]), (a, b))
    line = measurement.line(landmark)
    if line is None or np.linalg.norm(line.ends_uv[1] - line.ends_uv[0]) < min_line_px:
        return None
    return Features(landmark, measurement.t_s, float(line.ends_xy[:, 0].mean()), (line,))


def _clip(x, lim):
    return max(-lim, min(lim, x))


class Search(Process):
    actuators = frozenset({"base"})

    def __init__(self, landmark: str, output: str, params: LookingParams):
        super().__init__()
        self.landmark, self.output, self.params = landmark, output, params

    def start(self, ctx: Context):
        p = self.params
        self.t0 = self.t_last = ctx.t_s
        pan = ctx.proprio.pan_rad if ctx.proprio is not None else 0.0
        step = 0.8 * p.hfov_rad
        up = [float(v) for v in np.arange(pan, p.pan_max_rad, step)[1:]] + [p.pan_max_rad]
        down = [float(v) for v in np.arange(p.pan_max_rad, p.pan_min_rad, -step)[1:]] + [p.pan_min_rad]
        self.setpoints, self.k = up + down, 0
        reach = (p.pan_max_rad - p.pan_min_rad) + p.hfov_rad
        self.turn_rad = max(0.0, 2 * math.pi - reach)  # what the pan cannot see, turned by the base
        self.turned_rad, self.turning = 0.0, False
        ctx.values["pan_setpoint"] = self.setpoints[0]

    def tick(self, ctx: Context) -> Status:
        p = self.params
        dt, self.t_last = ctx.t_s - self.t_last, ctx.t_s
        found = features_of(ctx.measurement, self.landmark, p.min_line_px)
        if found is not None:
            ctx.values[self.output] = found
            ctx.values.pop("pan_setpoint", None)
            ctx.command("base", (0.0, 0.0))
            return Status.SUCCEEDED
        if ctx.t_s - self.t0 > p.timeout_s:
            ctx.command("base", (0.0, 0.0))
            return self.fail(Reason.FEATURES_LOST)
        pan = ctx.proprio.pan_rad if ctx.proprio is not None else 0.0
        w = 0.0
        if self.turning:  # the base turns the rest of the way round, then the pan sweeps back
            self.turned_rad += abs(ctx.proprio.w_rad_s if ctx.proprio is not None else 0.0) * dt
            if self.turned_rad >= self.turn_rad:
                self.turning, self.turned_rad = False, 0.0
                self.setpoints, self.k = self.setpoints[::-1], 0
            else:
                w = p.base_turn_rate_rad_s
        elif abs(pan - self.setpoints[self.k]) <= p.setpoint_tolerance_rad:
            if self.k + 1 < len(self.setpoints):
                self.k += 1
            elif self.turn_rad > 0:
                self.turning, w = True, p.base_turn_rate_rad_s
            else:
                self.setpoints, self.k = self.setpoints[::-1], min(1, len(self.setpoints) - 1)
        ctx.values["pan_setpoint"] = self.setpoints[self.k]
        ctx.command("base", (0.0, w))
        return Status.RUNNING

    def stop(self, ctx: Context):
        ctx.values.pop("pan_setpoint", None)


class ServoC(Process):
    actuators = frozenset({"pan"})
    terminates = False

    def __init__(self, params: LookingParams, target: str | None = None):
        super().__init__()
        self.params, self.target = params, target

    def tick(self, ctx: Context) -> Status:
        p = self.params
        w = ctx.proprio.w_rad_s if ctx.proprio is not None else 0.0
        pan = ctx.proprio.pan_rad if ctx.proprio is not None else 0.0
        setpoint = ctx.values.get("pan_setpoint")
        feats = None
        if setpoint is None:  # the features found (by Search, or refreshed by Track): centre them
            feats = next((v for v in ctx.values.values() if isinstance(v, Features)
                          and (self.target is None or v.landmark == self.target)), None)
        if setpoint is not None:
            rate = p.pan_gain_per_s * (setpoint - pan) - w
        elif feats is not None:
            rate = -p.pan_gain_per_s * math.atan(feats.centre_x) - w
        else:
            rate = -w
        ctx.command("pan", _clip(rate, p.pan_rate_max_rad_s))
        return Status.RUNNING


class Track(Process):
    terminates = False

    def __init__(self, landmark: str | None, output: str, params: LookingParams):
        """``landmark`` None: the one whose features ``output`` holds when Track starts (``Track(s_d, s)``)."""
        super().__init__()
        self.landmark, self.output, self.params = landmark, output, params
        self.last_seen = None

    def start(self, ctx: Context):
        self.last_seen = ctx.t_s
        if self.landmark is None:
            found = ctx.values.get(self.output)
            if not isinstance(found, Features):
                raise ValueError(f"Track: nothing found under {self.output!r} to track")
            self.landmark = found.landmark

    def tick(self, ctx: Context) -> Status:
        found = features_of(ctx.measurement, self.landmark, self.params.min_line_px)
        if found is not None:
            ctx.values[self.output] = found
            self.last_seen = ctx.t_s
        elif ctx.t_s - self.last_seen > self.params.lost_after_s:
            return self.fail(Reason.FEATURES_LOST)
        return Status.RUNNING
