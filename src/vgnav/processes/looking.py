"""The looking processes of ``InitServo(door_i) := Search(s) || ServoC`` and of Servo's ``Track(s_d, s)``.

They run in :mod:`vgnav.language.runtime` and share values on ``ctx.values``:

- ``Search(s)`` (actuator: the base) proposes pan set-points under
  ``ctx.values["pan_setpoint"]`` that ServoC executes. Where to look is the
  strategies' search, :class:`~vgnav.strategies.search.SearchPlan`: from
  the current pan to one limit and then to the other, in steps of
  ``search_step_fov * hfov`` (0.8); when the directions the pan can reach
  (its range widened by the field of view) do not cover the full turn, the
  base turns by the missing angle after each sweep. It succeeds as soon as
  the landmark's features are in the frame (a door: both posts; a wall:
  its line, at least ``min_line_px`` long) and writes them under ``s``; it
  fails with ``features_lost`` after ``timeout_s``.
- ``ServoC`` (actuator: the pan; it never ends by itself) drives the pan
  towards the set-point Search proposes (with the strategies' law,
  :func:`~vgnav.strategies.search.pan_rate_towards`); once the features are found it
  keeps them centred with door servoing's own pan law: the task function
  on their image midpoint over the pan rate, eq. 7, with the base's
  command of this tick (as the base will apply it) fed forward
  (:func:`~vgnav.strategies.centring.centring_pan_rate`; depths from the
  landmark model, :class:`LandmarkGeometry`). The parts of a parallel
  composition tick in written order, so in ``Search(s) || ServoC`` and
  ``Track || ServoM || ServoC`` the base's command is known when ServoC
  ticks.
- ``Track(s_d, s)`` (no actuator; it never ends by itself) refreshes
  ``s`` from each frame and fails with ``features_lost`` when the features
  have been out of view for ``lost_after_s``; it holds the desired
  features ``s_d`` the servoing works towards (:class:`Setpoint`: a
  doorway's side, ``front`` or ``back``, for that side's setpoint; or a
  distance in metres on the door's axis) under ``("s_d", s)``, where
  ServoM reads them.

The pan, base turn and timing come from the robot's configuration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from vgnav.language.runtime import Context, Process
from vgnav.platform.landmark_geometry import elevated_point_depths
from vgnav.interfaces import Reason, Status, applied_base_rates
from vgnav.strategies.base import SearchOutcome
from vgnav.strategies.centring import centring_pan_rate
from vgnav.strategies.search import SearchParams, SearchPlan, pan_rate_towards

__all__ = ["Features", "LandmarkGeometry", "LookingParams", "Setpoint", "features_of", "Search", "ServoC", "Track",
           "STEP_INFO", "note_step"]

STEP_INFO = "step_info"  # ctx.values[STEP_INFO]: what the processes did this tick (their steps' infos, merged)


def note_step(ctx: Context, info: dict | None) -> None:
    """Add a process's step info to this tick's (``ctx.values[STEP_INFO]``; a later process's keys win, so a part
    that started within the tick, ServoM's successor Pass, adds to what its predecessor said)."""
    if info:
        ctx.values.setdefault(STEP_INFO, {}).update(info)


@dataclass(frozen=True)
class LookingParams:
    hfov_rad: float
    pan_min_rad: float
    pan_max_rad: float
    pan_rate_max_rad_s: float
    min_line_px: float  # a shorter wall line is not found (the robot's strategies.min_line_fraction of the width)
    base_turn_rate_rad_s: float = 0.5
    pan_gain_per_s: float = 2.0
    setpoint_tolerance_rad: float = math.radians(2.0)
    timeout_s: float = 40.0
    lost_after_s: float = 1.0
    search_step_fov: float = 0.8  # Search's set-points this share of hfov apart

    @property
    def search(self) -> SearchParams:
        """Search's :class:`~vgnav.strategies.search.SearchParams`: this pan range, field of view, set-point
        step and tolerance, base turn rate and timeout; ServoC's pan gain and rate limit."""
        return SearchParams(self.pan_min_rad, self.pan_max_rad, self.hfov_rad, step_fov=self.search_step_fov,
                            timeout_s=self.timeout_s, base_turn_rate_rad_s=self.base_turn_rate_rad_s,
                            setpoint_tolerance_rad=self.setpoint_tolerance_rad, pan_gain_per_s=self.pan_gain_per_s,
                            pan_rate_rad_s=self.pan_rate_max_rad_s)

    @classmethod
    def for_robot(cls, robot, **kw) -> "LookingParams":
        values = dict(min_line_px=robot.strategies.min_line_px(robot.camera.intrinsics))
        values.update(kw)
        return cls(hfov_rad=robot.camera.intrinsics.hfov_rad, pan_min_rad=robot.pan.min_rad,
                   pan_max_rad=robot.pan.max_rad, pan_rate_max_rad_s=robot.pan.max_rate_rad_s, **values)


@dataclass(frozen=True)
class LandmarkGeometry:
    """What ServoC needs to servo on a landmark's features: the robot (camera pose on the base, tilts, pan, the
    centring gain) and the landmark model's post height of a doorway (``post_height_m(door_id)``, metres above
    the floor). A door's points are its posts (depth from their elevation, at the door-servoing tilt); a
    wall's, its line's visible ends on the floor (at the wall-following tilt)."""

    robot: object
    post_height_m: Callable[[str], float]

    def points(self, feats: "Features"):
        """``(xy (N, 2), depths (N,), tilt)`` of the features' points; None where a depth is unknown."""
        cam_z = self.robot.camera.offset_m[2]
        if feats.landmark.startswith("door:"):
            xy = np.array([o.xy for o in feats.observations], float)
            tilt = self.robot.tilt_rad("door_servoing")
            dh = self.post_height_m(feats.landmark) - cam_z
        else:
            xy = np.asarray(feats.observations[0].ends_xy, float)
            tilt = self.robot.tilt_rad("wall_following")
            dh = -cam_z
        Z = elevated_point_depths(xy, dh, tilt)
        return (xy, Z, tilt) if np.all(np.isfinite(Z)) else None


@dataclass(frozen=True)
class Features:
    """A landmark's features in one frame: ``centre_x`` (normalized image abscissa of their centre)."""

    landmark: str
    t_s: float
    centre_x: float
    observations: tuple


def features_of(measurement, landmark: str, min_line_px: float | None = None) -> Features | None:
    """The landmark's features in ``measurement`` (a door needs both posts, a wall a line of at least
    ``min_line_px``, which a wall landmark must be given)."""
    if measurement is None:
        return None
    if landmark.startswith("door:"):
        a, b = measurement.point(landmark, 0), measurement.point(landmark, 1)
        if a is None or b is None:
            return None
        return Features(landmark, measurement.t_s, 0.5 * float(a.xy[0] + b.xy[0]), (a, b))
    if min_line_px is None:
        raise ValueError(f"features_of({landmark!r}): a wall's line needs its shortest usable length (min_line_px)")
    line = measurement.line(landmark)
    if line is None or np.linalg.norm(line.ends_uv[1] - line.ends_uv[0]) < min_line_px:
        return None
    return Features(landmark, measurement.t_s, float(line.ends_xy[:, 0].mean()), (line,))


def _clip(x, lim):
    return max(-lim, min(lim, x))


class Search(Process):
    """``Search(s)`` (paper 3.1): the one search's plan (:class:`~vgnav.strategies.search.SearchPlan`, from
    ``params.search``; first towards the pan's upper limit, the base turning left where it must) with its
    set-point under ``ctx.values["pan_setpoint"]`` for ServoC, its base turn (rad/s) commanded here."""

    actuators = frozenset({"base"})

    def __init__(self, landmark: str, output: str, params: LookingParams):
        super().__init__()
        self.landmark, self.output, self.params = landmark, output, params
        self.plan = SearchPlan(params.search, direction=1.0)
        self.outcome = SearchOutcome()

    def start(self, ctx: Context):
        self.plan.reset()
        self.outcome.reset()
        pan = ctx.proprio.pan_rad if ctx.proprio is not None else 0.0
        ctx.values["pan_setpoint"] = self.plan.start(ctx.t_s, pan).pan_setpoint_rad

    def tick(self, ctx: Context) -> Status:
        found = features_of(ctx.measurement, self.landmark, self.params.min_line_px)
        if found is not None:
            ctx.values[self.output] = found
            ctx.values.pop("pan_setpoint", None)
            ctx.command("base", (0.0, 0.0))
            return Status.SUCCEEDED
        self.outcome.note(ctx.measurement, self.landmark)
        note_step(ctx, {"phase": "search", "mode": "search"})
        pan = ctx.proprio.pan_rad if ctx.proprio is not None else 0.0
        w = ctx.proprio.w_rad_s if ctx.proprio is not None else 0.0
        look = self.plan.look(ctx.t_s, pan, w)
        if look is None:  # the plan's timeout: features_lost, or a camera's not_found / ambiguous
            ctx.command("base", (0.0, 0.0))
            return self.fail(self.outcome.reason())
        ctx.values["pan_setpoint"] = look.pan_setpoint_rad
        ctx.command("base", (0.0, look.base_w_rad_s))
        return Status.RUNNING

    def stop(self, ctx: Context):
        ctx.values.pop("pan_setpoint", None)


class ServoC(Process):
    actuators = frozenset({"pan"})
    terminates = False

    def __init__(self, params: LookingParams, geometry: LandmarkGeometry, target: str | None = None):
        super().__init__()
        self.params, self.geometry, self.target = params, geometry, target

    def tick(self, ctx: Context) -> Status:
        p = self.params
        w = ctx.proprio.w_rad_s if ctx.proprio is not None else 0.0
        pan = ctx.proprio.pan_rad if ctx.proprio is not None else 0.0
        setpoint = ctx.values.get("pan_setpoint")
        if setpoint is not None:  # Search proposes where to look: go there, holding against the base's turn
            ctx.command("pan", pan_rate_towards(setpoint, pan, w, p.pan_gain_per_s, p.pan_rate_max_rad_s))
            return Status.RUNNING
        # the features found (by Search, or refreshed by Track): centre them
        feats = next((v for v in ctx.values.values() if isinstance(v, Features)
                      and (self.target is None or v.landmark == self.target)), None)
        points = self.geometry.points(feats) if feats is not None and ctx.proprio is not None else None
        if points is None:
            ctx.command("pan", _clip(-w, p.pan_rate_max_rad_s))  # nothing to centre: hold the view's direction
            return Status.RUNNING
        robot = self.geometry.robot
        v_cmd, w_cmd = ctx.commands.get("base", (0.0, 0.0))  # the base's command of this tick (ticked before us)
        v, w = applied_base_rates(v_cmd, w_cmd, ctx.proprio, robot.base, robot.camera.frame_period_s)
        xy, Z, tilt = points
        rate, _ = centring_pan_rate(xy, Z, pan, tilt, robot.camera.offset_m, v, w,
                                     robot.strategies.centring_gain_per_s, p.pan_rate_max_rad_s)
        ctx.command("pan", rate)
        return Status.RUNNING


@dataclass(frozen=True)
class Setpoint:
    """The desired features ``s_d`` of door servoing, as the task language writes them: ``front`` / ``back``
    (the setpoint of that side of the doorway: the robot must start there), or a positive number (the
    setpoint that many metres from the doorway on its axis, on the side the robot is on)."""

    side: str | None = None
    distance_m: float | None = None

    @classmethod
    def parse(cls, s_d) -> "Setpoint":
        """From a task-language argument; raises TypeError (a task error) for anything else."""
        if s_d in ("front", "back"):
            return cls(side=s_d)
        if isinstance(s_d, (int, float)) and not isinstance(s_d, bool) and math.isfinite(s_d) and s_d > 0:
            return cls(distance_m=float(s_d))
        raise TypeError(f"s_d must be front, back or a distance in metres, got {s_d!r}")


class Track(Process):
    terminates = False

    def __init__(self, landmark: str | None, output: str, params: LookingParams, desired: Setpoint | None = None):
        """``landmark`` None: the one whose features ``output`` holds when Track starts (``Track(s_d, s)``);
        ``desired``: the ``s_d`` it holds for the servoing (under ``("s_d", output)``)."""
        super().__init__()
        self.landmark, self.output, self.params, self.desired = landmark, output, params, desired
        self.last_seen = None

    def start(self, ctx: Context):
        self.last_seen = ctx.t_s
        if self.desired is not None:
            ctx.values[("s_d", self.output)] = self.desired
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
        elif ctx.t_s - self.last_seen > self.params.lost_after_s and not ctx.values.get(("on_estimate", self.landmark)):
            return self.fail(Reason.FEATURES_LOST)  # (unless the servo drives on its estimate meanwhile)
        return Status.RUNNING
