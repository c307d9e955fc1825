"""Search (paper 3.1, ``InitServo(door_i) := Search(s) || ServoC``): where to look until the landmark is seen.

One search for the strategies and for the task language. :class:`SearchPlan`
(pure: no image, no actuator) says where to look next: pan set-points from
the current pan to one limit (``direction``) and then to the other, a
fraction ``step_fov`` of the horizontal field of view apart (``None``: the
limits only, a sweep); when the directions the pan can reach (its range
widened by the field of view) do not cover the full turn, the base turns
by the missing angle after each sweep; after ``timeout_s`` it gives up
(``features_lost``), so nothing waits forever. Whether the landmark is
seen is its users' business; a sighting ends the search (``reset``).

Its users drive the pan towards the set-point with one law,
:func:`pan_rate_towards` (the set-point error times a gain, the base's
turn subtracted so the view holds its direction, clipped to a rate):

- :class:`PanSearch`, the strategies' (wall following and door servoing,
  ``vgnav servo wall`` / ``servo door``, and within ``vgnav run``'s
  ``FollowWall``): it commands pan and base itself;
- :class:`vgnav.processes.looking.Search`, the task language's (``vgnav
  run``'s ``InitServo``): it commands the base and proposes the set-point,
  which ServoC executes.

The strategies keep the sweep they had: :meth:`SearchParams.sweep`, the
limits only at their search rate (1 rad/s), giving up after one sweep
there and back; the task language looks in steps of ``0.8 * hfov`` for
``timeout_s`` (40 s) at the robot's pan rate.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from vgnav.interfaces import Command, Proprioception, Status, StrategyStep
from vgnav.strategies.base import SearchOutcome
from vgnav.platform.kernels import pan_rate_towards
from vgnav.strategies.search_kernel import plan_look, plan_start
from vgnav.strategies.search_plan import SEARCH, new_plan

__all__ = ["Look", "PanSearch", "SearchParams", "SearchPlan", "pan_rate_towards", "plan_look", "plan_start", "new_plan"]


@dataclass(frozen=True)
class SearchParams:
    """Where to look and for how long (radians, seconds): the pan's range ``[pan_min_rad, pan_max_rad]`` and
    the camera's horizontal field of view ``hfov_rad``; set-points ``step_fov * hfov_rad`` apart (``None``: the
    limits only, a sweep), reached within ``setpoint_tolerance_rad``; the base turns at ``base_turn_rate_rad_s``
    for what the pan cannot see; give up after ``timeout_s``. ``pan_gain_per_s`` and ``pan_rate_rad_s`` are
    :func:`pan_rate_towards`'s gain and clip for the user that drives the pan."""

    pan_min_rad: float
    pan_max_rad: float
    hfov_rad: float
    step_fov: float | None = 0.8
    timeout_s: float = 40.0
    base_turn_rate_rad_s: float = 0.5
    setpoint_tolerance_rad: float = math.radians(2.0)
    pan_gain_per_s: float = 2.0
    pan_rate_rad_s: float = 2.0

    def __post_init__(self):
        if not self.pan_max_rad >= self.pan_min_rad:
            raise ValueError("pan_max_rad must not be below pan_min_rad")
        if self.step_fov is not None and not self.step_fov > 0:
            raise ValueError("step_fov must be positive (or None: the limits only)")

    @property
    def base_turn_rad(self) -> float:
        """What the pan cannot see (rad): the full turn less the pan's range widened by the field of view."""
        return max(0.0, 2.0 * math.pi - ((self.pan_max_rad - self.pan_min_rad) + self.hfov_rad))

    def record(self):
        """These parameters as the :data:`~vgnav.strategies.search_plan.SEARCH` record :func:`plan_look` takes
        (``step_fov`` NaN for None)."""
        r = np.zeros(1, SEARCH).view(np.recarray)[0]
        r.pan_min_rad, r.pan_max_rad, r.hfov_rad = self.pan_min_rad, self.pan_max_rad, self.hfov_rad
        r.step_fov = math.nan if self.step_fov is None else self.step_fov
        r.timeout_s, r.base_turn_rate_rad_s = self.timeout_s, self.base_turn_rate_rad_s
        r.setpoint_tolerance_rad, r.pan_gain_per_s, r.pan_rate_rad_s = (self.setpoint_tolerance_rad,
                                                                       self.pan_gain_per_s, self.pan_rate_rad_s)
        r.base_turn_rad = self.base_turn_rad
        return r

    @classmethod
    def sweep(cls, robot, rate_rad_s: float, **kw) -> "SearchParams":
        """The strategies' search (paper 3.1: the pan head swept until the landmark is seen): straight from limit
        to limit of ``robot.pan`` at ``rate_rad_s`` (rad/s), giving up after a sweep there and back (``2 * range
        / rate``, s), the base's turn for what the pan cannot see (``base_turn_rad / base_turn_rate_rad_s``) and
        1 s more. The pan's gain is one per frame period (1/s), its tolerance 1 mrad: full rate until a frame
        from the limit, there in the next, then the other way; a sweep at a constant rate."""
        values = dict(pan_min_rad=robot.pan.min_rad, pan_max_rad=robot.pan.max_rad,
                      hfov_rad=robot.camera.intrinsics.hfov_rad, step_fov=None, setpoint_tolerance_rad=1e-3,
                      pan_gain_per_s=1.0 / robot.camera.frame_period_s, pan_rate_rad_s=rate_rad_s)
        values.update(kw)
        p = cls(**values)
        if "timeout_s" not in kw:
            turn_s = p.base_turn_rad / p.base_turn_rate_rad_s if p.base_turn_rad > 0 else 0.0
            p = dataclasses.replace(p, timeout_s=2.0 * (p.pan_max_rad - p.pan_min_rad) / rate_rad_s + turn_s + 1.0)
        return p


@dataclass(frozen=True)
class Look:
    """Where to look this tick: the pan's set-point (rad) and the base's turn rate (rad/s; 0: stand still)."""

    pan_setpoint_rad: float
    base_w_rad_s: float = 0.0


class SearchPlan:
    """Where to look next until the landmark is seen (:mod:`module docstring <vgnav.strategies.search>`);
    ``direction`` (+1: towards ``pan_max_rad``, left; -1: right) is where it looks first, and the way the base
    turns. Its state is a record (:func:`new_plan`) stepped by the compiled :func:`plan_look`, the one the
    strategies' kernels step too."""

    def __init__(self, params: SearchParams, direction: float = 1.0):
        self.params = params
        self.params_record = params.record()  # the values plan_look takes
        self.state = new_plan(direction)

    @property
    def direction(self) -> float:
        return float(self.state.direction)

    @direction.setter
    def direction(self, value: float) -> None:
        self.state.direction = value

    def reset(self) -> None:
        """The landmark was seen: the next look starts afresh (from the pan of then, with a new timeout)."""
        self.state.started = False

    @property
    def started(self) -> bool:
        return bool(self.state.started)

    @property
    def setpoints(self) -> list[float]:
        """The set-points of the look under way, in order."""
        return [float(v) for v in self.state.setpoints[:self.state.n_setpoints]]

    @property
    def turning(self) -> bool:
        return bool(self.state.turning)

    def start(self, t_s: float, pan_rad: float) -> Look:
        """Begin at time ``t_s`` (s) from ``pan_rad``: the set-points from there to the first limit, then to the
        other."""
        return Look(float(plan_start(self.state, self.params_record, float(t_s), float(pan_rad))))

    def look(self, t_s: float, pan_rad: float, w_rad_s: float) -> Look | None:
        """Where to look at time ``t_s`` (s), the pan at ``pan_rad`` and the base turning at ``w_rad_s`` (measured,
        rad/s): the next set-point once the pan is within tolerance of this one; after the last, the base's turn
        (if the pan cannot see all round) and the set-points back the other way. None: time is up, give up."""
        going_on, setpoint, w = plan_look(self.state, self.params_record, float(t_s), float(pan_rad), float(w_rad_s))
        return Look(setpoint, w) if going_on else None


class PanSearch:
    """The strategies' search (paper 3.1): the :class:`SearchPlan`'s set-point, the pan driven there by
    :func:`pan_rate_towards` with the params' gain and rate, the base turning only where the plan says (else
    still); fails when the plan gives up, with the reason of :class:`~vgnav.strategies.base.SearchOutcome`
    (``features_lost``; with a camera ``not_found`` or ``ambiguous``). ``direction`` (+1 left, -1 right) is
    where the next search looks first."""

    def __init__(self, params: SearchParams, direction: float = 1.0):
        self.plan = SearchPlan(params, direction)
        self.outcome = SearchOutcome()

    @property
    def direction(self) -> float:
        return self.plan.direction

    @direction.setter
    def direction(self, value: float) -> None:
        self.plan.direction = value

    def reset(self) -> None:
        """The landmark was seen: the next search starts afresh."""
        self.plan.reset()
        self.outcome.reset()

    def step(self, proprio: Proprioception, info: dict, measurement=None, landmark_id: str | None = None) -> StrategyStep:
        """The search's command this tick; ``measurement`` (this tick's, of the landmark ``landmark_id``) tells
        why it failed, when it does."""
        p = self.plan.params
        self.outcome.note(measurement, landmark_id)
        look = self.plan.look(proprio.t_s, proprio.pan_rad, proprio.w_rad_s)
        info = {**info, "phase": "search"}
        if look is None:
            return StrategyStep(Command(), Status.FAILED, self.outcome.reason(), info)
        rate = pan_rate_towards(look.pan_setpoint_rad, proprio.pan_rad, proprio.w_rad_s, p.pan_gain_per_s,
                                p.pan_rate_rad_s)
        return StrategyStep(Command(0.0, look.base_w_rad_s, rate), info=info)
