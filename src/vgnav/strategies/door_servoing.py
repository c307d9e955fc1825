"""Door servoing (paper 2.3, MODEL.md 5): reach a point in front of a doorway, align, pass through.

Features: the images of the doorway's two posts A and B (points at a
known height above the camera, the landmark model together with the
doorway's width). Pan and base are decoupled:

- ServoC, the pan, keeps the image midpoint ``x_m = (x_A + x_B) / 2``
  centred: the task function on ``x_m`` over the pan rate, eq. 7, with the
  base's ``(v, w)`` fed forward (:func:`~vgnav.strategies.centring.centring_pan_rate`,
  the one pan law of ``vgnav servo door`` and of ServoC under ``vgnav run``);
- ServoM, the base, follows a holonomic velocity ``V = k (P - p)``
  towards the setpoint ``P`` on the door's axis, projected on the heading
  (``v = V . h``, reversing allowed) while the base turns towards its line
  (``w = k_w angle(h, +-V)``). ``P`` lies where the visual angle is
  ``margin`` below the largest whose two posts fit the image; a guard
  pushes away from the door whenever the visual angle nears that largest
  one, so the posts stay in view.

Depth: a post ``dh`` above the optical centre images at
``y = -dh / Z`` (tilt 0), so ``Z = -dh / y``; its bearing gives the rest
(:func:`~vgnav.platform.landmark_geometry.elevated_points_in_base`).
The door's pose is low-passed in the odometry frame (it does not move),
which also carries the pass through the door once the posts leave the
view. A *near* setpoint, nearer than where both posts still fit the image
(a doorway off a corridor narrower than the usual setpoint distance plus
the robot's clearance: the place graph moves its setpoint nearer,
:func:`~vgnav.places.door_place.door_pass`), is approached without the
guards that keep the posts in view; once they leave it (seen at least
``NEAR_ESTIMATE_FRAMES`` frames), the approach goes on to the setpoint on
the odometry-frame door estimate. Phases: search (sweep the pan until both posts are seen), approach,
align (turn to the door's axis), pass, done once the centre is
``pass_m`` beyond the near face.

Door servoing is run as the paper composes it (MODEL.md 7): ``RelPosition(door, s_d) : Pass(door)``, that is
``(Search(s) || ServoC) : (Track(s_d, s) || ServoM || ServoC) : Pass(door)`` (:mod:`vgnav.processes`), under
``vgnav servo door`` as under ``vgnav run``. :class:`DoorServoing` is what ServoM and Pass share of one doorway: its
geometry, its :class:`DoorState` (the door estimate, the phase) and their laws, :meth:`DoorServoing.approach` for
ServoM (the base only) and :meth:`DoorServoing.align_and_pass` for Pass (base and pan); the pan's law while the
posts are centred is ServoC's (:func:`~vgnav.strategies.centring.centring_pan_rate`).

Modes (each tick's ``mode``; the run's metres per mode are
``mode_distance_m`` in the JSON of ``vgnav servo door``): ``image`` while
both posts are in view (the pan on the image law, the base on the posts'
pose: door servoing's base law is position-based, as the paper's), and
``odometry`` where the image law cannot work: the posts out of view (a
relook at the estimated door, the pass once they leave the image), driven
on the odometry-frame door estimate; ``search`` while sweeping for them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vgnav.geometry.angles import wrap_angle
from vgnav.geometry.se2 import se2_apply, se2_apply_inverse
from vgnav.places.horopter import (door_visual_angles, largest_visual_angle, min_post_distance, setpoint_distance,
                                   visual_angle)
from vgnav.platform.landmark_geometry import elevated_point_depths, elevated_points_in_base
from vgnav.robot import RobotConfig
from vgnav.interfaces import Command, Proprioception, Reason, Status, StrategyStep, applied_base_rates
from vgnav.platform.pan_head import pan_rate_towards
from vgnav.strategies.base import ProprioceptionHistory
from vgnav.strategies.centring import centring_pan_rate

__all__ = ["DoorServoingParams", "DoorServoing", "DoorState", "DoorSighting", "largest_visual_angle",
           "setpoint_distance", "visual_angle"]

NEAR_ESTIMATE_FRAMES = 10  # a near setpoint's approach goes on without the posts once seen this often (filter: 0.3 s)


@dataclass(frozen=True)
class DoorServoingParams:
    """Tuning of door servoing (SI units). The pass distance and the pan's centring gain come from the robot's
    :class:`~vgnav.robot.StrategyConfig` (:meth:`for_robot`), as do the visual angles (the setpoint's margin
    below the largest usable angle: :func:`~vgnav.places.horopter.door_visual_angles`)."""

    pass_m: float                        # done once the centre is this far past the near face
    pan_gain_per_s: float                # the pan's task-function gain (ServoC)
    guard_margin_rad: float = math.radians(3.0)      # push away when the angle comes this close to the largest
    approach_gain_per_s: float = 0.6
    turn_gain_per_s: float = 1.5
    pass_speed_m_s: float = 0.25
    position_tolerance_m: float = 0.03   # the approach ends this close to the (estimated) setpoint
    align_tolerance_rad: float = math.radians(1.5)
    filter_time_s: float = 0.3           # time constant of the odometry-frame door estimate
    post_distance_margin: float = 1.3     # keep posts this many times their vertical-view limit away
    post_guard_gain_per_s: float = 2.0
    relook_s: float = 3.0                # posts lost this long or less: ServoM backs off a post too close
    approach_timeout_s: float = 90.0
    min_setpoint_m: float = 0.1          # a near setpoint (posts out of view there) no nearer than this
    pass_timeout_s: float = 30.0         # align and pass must be done within this

    @classmethod
    def for_robot(cls, robot: RobotConfig, **overrides) -> "DoorServoingParams":
        """The robot's strategy configuration, with ``overrides`` (e.g. a thick wall's longer ``pass_m``)."""
        values = dict(pass_m=robot.strategies.pass_m, pan_gain_per_s=robot.strategies.centring_gain_per_s)
        values.update(overrides)
        return cls(**values)


@dataclass
class DoorState:
    """What door servoing remembers of one doorway between ticks (its fields by name).

    ``phase``: ``search`` (the posts not yet seen), ``approach`` (ServoM), ``align`` and ``pass`` (Pass);
    ``door_odom``: the posts' estimate ``(A, B)`` in the odometry frame, low-passed (None before the first
    sighting); ``front_sign``: which side of the door the robot servoes on, fixed at the first frame; the last
    sighting's time, the frames the estimate was updated from, when the approach and the alignment began; the
    odometry pose at which the setpoint was ``reached``.
    """

    phase: str = "search"
    door_odom: tuple | None = None
    front_sign: float | None = None
    last_seen_t_s: float = -math.inf
    seen_frames: int = 0
    approach_started_t_s: float | None = None
    align_started_t_s: float | None = None
    reached: tuple | None = None
    history: ProprioceptionHistory = field(default_factory=ProprioceptionHistory, repr=False)


@dataclass(frozen=True)
class DoorSighting:
    """One frame of the doorway: the posts' observations ``a``, ``b`` (None when out of view), and their
    base-frame floor positions ``posts`` (None unless both were seen with a depth)."""

    a: object = None
    b: object = None
    posts: list | None = None

    @property
    def both(self) -> bool:
        return self.a is not None and self.b is not None


class DoorServoing:
    """Door servoing on ``door_id`` (posts A, B of ``width_m`` at ``post_height_m``): what ServoM and Pass share
    (module docstring). Each tick the running process :meth:`observe` s the frame, then runs its law:
    :meth:`approach` (ServoM) or :meth:`align_and_pass` (Pass)."""

    @classmethod
    def on_robot(cls, door_id: str, width_m: float, robot: RobotConfig, params: DoorServoingParams | None = None):
        """Door servoing on a doorway of ``width_m`` whose posts are where ``robot``'s camera sees them
        (:attr:`~vgnav.robot.RobotConfig.door_post_height_m`)."""
        return cls(door_id, width_m, float(robot.door_post_height_m), robot, params)

    def __init__(self, door_id: str, width_m: float, post_height_m: float, robot: RobotConfig,
                 params: DoorServoingParams | None = None, setpoint_for_side=None):
        self.door_id = door_id
        self.width_m = width_m
        self.robot = robot
        self.params = params or DoorServoingParams.for_robot(robot)
        self.tilt_rad = robot.tilt_rad("door_servoing")
        self.offset_m = np.asarray(robot.camera.offset_m, float)
        self.dh_m = post_height_m - self.offset_m[2]
        self.alpha_max, self.alpha_setpoint = door_visual_angles(robot)
        # a post dh above the camera leaves the image's top edge closer than dh / tan(vfov_top)
        self.min_post_distance_m = min_post_distance(robot, post_height_m)
        self.setpoint_distance_m = setpoint_distance(width_m, self.alpha_setpoint)
        self.state = DoorState()
        self.required_side = None  # "front" / "back": the side the robot must servo on (RelPosition's s_d)
        self.last_centring = None  # the last ServoCommand of the pan's task (eq. 7), while Pass centres the posts
        self._setpoint_for_side = setpoint_for_side  # side -> setpoint distance (m) the map leaves room for

    @property
    def phase(self) -> str:
        return self.state.phase

    @phase.setter
    def phase(self, value: str) -> None:
        if value not in ("search", "approach", "align", "pass"):
            raise ValueError(f"phase must be search, approach, align or pass, got {value!r}")
        self.state.phase = value

    @property
    def reached(self):
        """The odometry pose at which the setpoint was reached (None before)."""
        return self.state.reached

    @property
    def near_setpoint(self) -> bool:
        """Whether the setpoint is nearer than where both posts still fit the image: across (a doorway off a
        narrow corridor, its visual angle there beyond the largest usable one) or up and down (the posts nearer
        than the post guard keeps them, ``post_distance_margin`` times their vertical-view limit: a narrow
        doorway whose posts' feet leave the image's bottom edge before its setpoint). The approach then ends on
        the odometry-frame door estimate once the posts leave the view."""
        across = setpoint_distance(self.width_m, self.alpha_max - self.params.guard_margin_rad) > self.setpoint_distance_m
        post_at_setpoint = math.hypot(self.setpoint_distance_m, self.width_m / 2)
        return across or post_at_setpoint < self.params.post_distance_margin * self.min_post_distance_m

    def set_desired(self, side: str | None = None, distance_m: float | None = None) -> None:
        """The task's ``s_d``: servo on ``side`` (``front``: the side the doorway's normal points to, A to B
        turned +90 deg; ``back``: the other), failing ``wrong_side`` if the robot is not there; and/or to the
        setpoint ``distance_m`` from the doorway on its axis (default: ``setpoint_for_side(side)`` when given,
        the distance the map leaves room for; else where the visual angle is the configuration's margin below
        the largest usable one)."""
        if side not in (None, "front", "back"):
            raise ValueError(f"side must be front or back, got {side!r}")
        self.required_side = side
        if distance_m is None and side is not None and self._setpoint_for_side is not None:
            distance_m = self._setpoint_for_side(side)
        if distance_m is not None:
            self.setpoint_distance_m = float(distance_m)

    def desired_post_images(self) -> np.ndarray:
        """``s_d``: the posts' normalized images (2, 2) from the desired pose (at the setpoint, facing the door, pan 0)."""
        from vgnav.platform.floor import image_of_floor_points

        h = self.width_m / 2
        d = self.setpoint_distance_m
        # the posts in the base frame at the setpoint: ahead at d, A on the right (y = -h), B on the left
        eye = [self.offset_m[0], self.offset_m[1], -self.dh_m]  # floor points then sit dh above the eye
        P = image_of_floor_points([[d, -h], [d, h]], 0.0, self.tilt_rad, eye)
        return P[:, :2] / P[:, 2:3]

    # --- measurement -> door in the base frame ----------------------------------------------

    def posts_in_base(self, xy_a, xy_b, pan_rad: float):
        """Base-frame floor positions of posts A and B from their normalized images (depth from the elevation);
        None when either has no depth (:func:`~vgnav.platform.landmark_geometry.elevated_points_in_base`)."""
        found = elevated_points_in_base([xy_a, xy_b], self.dh_m, pan_rad, self.tilt_rad, self.offset_m)
        return None if found is None else list(found[0])

    def observe(self, measurement, proprio: Proprioception) -> DoorSighting:
        """This frame's posts (read with the pan and odometry of the frame's capture: latency), the door
        estimate updated from them when both were seen with a depth."""
        S = self.state
        obs_a = measurement.point(self.door_id, 0) if measurement is not None else None
        obs_b = measurement.point(self.door_id, 1) if measurement is not None else None
        S.history.record(proprio)
        cap = S.history.at(measurement.t_s) if measurement is not None else proprio  # capture-time pan, odometry
        both = obs_a is not None and obs_b is not None
        posts = self.posts_in_base(obs_a.xy, obs_b.xy, cap.pan_rad) if both else None
        if posts is not None:
            self._update_door(*posts, cap)
            S.last_seen_t_s = proprio.t_s
            S.seen_frames += 1
        return DoorSighting(obs_a, obs_b, posts)

    def _to_odom(self, p_b, proprio: Proprioception):
        return se2_apply((proprio.odom_x_m, proprio.odom_y_m, proprio.odom_theta_rad), p_b)

    def _to_base(self, p_o, proprio: Proprioception):
        return se2_apply_inverse((proprio.odom_x_m, proprio.odom_y_m, proprio.odom_theta_rad), p_o)

    def _update_door(self, a_b, b_b, proprio: Proprioception):
        S = self.state
        a_o, b_o = self._to_odom(a_b, proprio), self._to_odom(b_b, proprio)
        if S.door_odom is None:
            S.door_odom = (a_o, b_o)
            return
        k = min(1.0, self.robot.camera.frame_period_s / self.params.filter_time_s)
        a0, b0 = S.door_odom
        S.door_odom = (a0 + k * (a_o - a0), b0 + k * (b_o - b0))

    def door_frame(self, proprio: Proprioception):
        """Door midpoint ``M``, unit normal ``n`` towards the robot's side, axis through the door ``-n`` (base frame)."""
        S = self.state
        a, b = (self._to_base(p, proprio) for p in S.door_odom)
        m = 0.5 * (a + b)
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([-d[1], d[0]])
        if S.front_sign is None:  # fixed while the robot is in front of the door, kept after it passes
            S.front_sign = 1.0 if n @ (-m) >= 0 else -1.0
        return a, b, m, S.front_sign * n

    # --- ServoM: the base to the setpoint -------------------------------------------------------

    def approach(self, sighting: DoorSighting, proprio: Proprioception) -> StrategyStep:
        """ServoM's law (the base only; the pan is ServoC's): the holonomic velocity towards the setpoint on the
        door's axis, guarded to keep the posts in view, projected on the heading; on to a near setpoint on the
        door estimate once the posts have left the view; a post too close backed off from while the posts are
        briefly lost. Done (the phase ``align``) within ``position_tolerance_m`` of the setpoint."""
        p, S = self.params, self.state
        info = {"phase": S.phase}
        if sighting.posts is None:
            if S.phase == "approach" and self.near_setpoint and S.seen_frames >= NEAR_ESTIMATE_FRAMES:
                return self._approach_on_odometry(proprio, info)
            if S.door_odom is not None and proprio.t_s - S.last_seen_t_s < p.relook_s:
                a, b, _, _ = self.door_frame(proprio)  # a post too close to be in view: back off from it
                v, w = self._base_towards(self._post_guard(a, b))
                return StrategyStep(Command(v, w), info={**info, "lost": True, "mode": "odometry"})
            return StrategyStep(Command(), info={**info, "mode": "search"})  # nothing estimated yet: hold still
        if S.phase == "search":
            S.phase, S.approach_started_t_s = "approach", proprio.t_s
        a, b, m, n = self.door_frame(proprio)
        if self.required_side is not None and (S.front_sign > 0) != (self.required_side == "front"):
            return StrategyStep(Command(), Status.FAILED, Reason.WRONG_SIDE, {**info, "side": self.required_side})
        near = self.near_setpoint
        if near and self.setpoint_distance_m < p.min_setpoint_m:
            return StrategyStep(Command(), Status.FAILED, Reason.SETPOINT_OUT_OF_VIEW, info)
        target = m + n * self.setpoint_distance_m
        V = p.approach_gain_per_s * target
        alpha = visual_angle(np.zeros(2), a, b)
        if not near:  # keep both posts in the image on the way: back away from the door, and from a post
            if alpha > self.alpha_max - p.guard_margin_rad:
                V = V + 0.3 * (-m / np.linalg.norm(m))
            V = V + self._post_guard(a, b)
        v, w = self._base_towards(V, math.atan2(m[1], m[0]), alpha)
        v, w = applied_base_rates(v, w, proprio, self.robot.base, self.robot.camera.frame_period_s)
        info.update(distance_to_setpoint_m=float(np.linalg.norm(target)), visual_angle_deg=math.degrees(alpha),
                    x_m=float(0.5 * (sighting.a.xy[0] + sighting.b.xy[0])), mode="image")
        return self._approach_step(target, Command(v, w), proprio, info)

    def _approach_step(self, target, command: Command, proprio: Proprioception, info: dict) -> StrategyStep:
        """The approach's end: the setpoint reached (on to ``align``), the approach's timeout, or on."""
        p, S = self.params, self.state
        if np.linalg.norm(target) < p.position_tolerance_m:
            S.phase = "align"
            S.reached = (proprio.odom_x_m, proprio.odom_y_m, proprio.odom_theta_rad)
            info["setpoint_reached"] = True
            return StrategyStep(Command(), info=info)
        if proprio.t_s - S.approach_started_t_s > p.approach_timeout_s:
            return StrategyStep(Command(), Status.FAILED, Reason.NOT_CONVERGING, info)
        return StrategyStep(command, info=info)

    def _approach_on_odometry(self, proprio: Proprioception, info: dict) -> StrategyStep:
        """A near setpoint's approach once the posts have left the view: on to the setpoint on the
        odometry-frame door estimate, then align and pass as usual."""
        p = self.params
        a, b, m, n = self.door_frame(proprio)
        target = m + n * self.setpoint_distance_m
        v, w = self._base_towards(p.approach_gain_per_s * target)
        v, w = applied_base_rates(v, w, proprio, self.robot.base, self.robot.camera.frame_period_s)
        info.update(mode="odometry", near_setpoint=True, distance_to_setpoint_m=float(np.linalg.norm(target)))
        return self._approach_step(target, Command(v, w), proprio, info)

    def _post_guard(self, a, b) -> np.ndarray:
        """Push away from a post closer than its vertical-view limit (with a margin), so it stays in the image."""
        safe = self.params.post_distance_margin * self.min_post_distance_m
        V = np.zeros(2)
        for post in (a, b):
            d = float(np.linalg.norm(post))
            if d < safe:
                V -= self.params.post_guard_gain_per_s * (safe - d) * post / d
        return V

    def _base_towards(self, V, door_bearing_rad: float | None = None, visual_angle_rad: float = 0.0):
        """Project the holonomic velocity on the heading, turn the base towards its line.

        Reversing is allowed (the back turns towards ``V``) when the pan can
        still hold the door in view from the heading that results, i.e. the
        door's bearing from it plus half the visual angle stays within the
        pan limit plus half the field of view (less 5 deg).
        """
        vmax = self.robot.base.max_speed_m_s
        speed = float(np.linalg.norm(V))
        if speed > vmax:
            V = V * (vmax / speed)
        if np.linalg.norm(V) < 1e-9:
            return 0.0, 0.0
        bearing = math.atan2(V[1], V[0])
        if abs(bearing) > math.pi / 2:
            back = wrap_angle(bearing + math.pi)
            if door_bearing_rad is None or abs(wrap_angle(door_bearing_rad - back)) + visual_angle_rad / 2 <= (
                min(self.robot.pan.max_rad, -self.robot.pan.min_rad) + self.robot.camera.intrinsics.hfov_rad / 2
                - math.radians(5.0)
            ):
                bearing = back
        return float(V[0]), self._clip_w(self.params.turn_gain_per_s * bearing)

    # --- Pass: align with the door's axis, drive through ----------------------------------------

    def align_and_pass(self, sighting: DoorSighting, proprio: Proprioception) -> StrategyStep:
        """Pass's law: turn to the door's axis, then drive through it on the odometry-frame door estimate,
        the pan centring the posts while they are seen (ServoC's law), else turned back to 0."""
        p, S = self.params, self.state
        info = {"phase": S.phase}
        a, b, m, n = self.door_frame(proprio)
        axis = -n
        heading_err = math.atan2(axis[1], axis[0])  # robot heading is +x in its own frame
        lateral = float(axis[0] * -m[1] - axis[1] * -m[0])  # signed offset of the robot from the door's axis (left positive)
        along = float(-(m @ axis))  # robot position along the axis, relative to the near face (negative before it)
        info.update(heading_error_deg=math.degrees(heading_err), lateral_m=lateral, along_m=along)
        if S.align_started_t_s is None:
            S.align_started_t_s = proprio.t_s
        if proprio.t_s - S.align_started_t_s > p.pass_timeout_s:
            return StrategyStep(Command(), Status.FAILED, Reason.TIMEOUT, info)
        if S.phase == "align":
            if abs(heading_err) < p.align_tolerance_rad and abs(proprio.w_rad_s) < 0.05:
                S.phase = "pass"
            else:
                w = self._clip_w(p.turn_gain_per_s * heading_err)
                return StrategyStep(Command(0.0, w, self._pass_pan_rate(sighting, proprio, 0.0, w, info)), info=info)
        if along >= p.pass_m:
            if abs(proprio.v_m_s) < 1e-6:
                return StrategyStep(Command(), Status.SUCCEEDED, None, {**info, "passed": True})
            return StrategyStep(Command(0.0, 0.0, self._pass_pan_rate(sighting, proprio, 0.0, 0.0, info)), info=info)
        # line following along the door's axis: w = -k_y y - k_psi psi (heading error is -psi)
        a_rate = 2.0
        v = p.pass_speed_m_s
        decel = 0.8 * self.robot.base.max_accel_m_s2
        v = min(v, math.sqrt(2 * decel * max(p.pass_m - along, 0.0)) + 0.02)
        w = self._clip_w(a_rate * a_rate * v * (-lateral) + 2 * a_rate * v * heading_err)
        return StrategyStep(Command(v, w, self._pass_pan_rate(sighting, proprio, v, w, info)), info=info)

    def _pass_pan_rate(self, sighting: DoorSighting, proprio: Proprioception, v: float, w: float, info: dict) -> float:
        """Pass's pan: the posts centred while they are seen (ServoC's law, the base's applied motion fed
        forward), else turned back to 0 (the pan head's law)."""
        v, w = applied_base_rates(v, w, proprio, self.robot.base, self.robot.camera.frame_period_s)
        if sighting.both and sighting.posts is not None:
            xy_a, xy_b = sighting.a.xy, sighting.b.xy
            rate, self.last_centring = centring_pan_rate(
                [xy_a, xy_b], elevated_point_depths([xy_a, xy_b], self.dh_m, self.tilt_rad), proprio.pan_rad,
                self.tilt_rad, self.offset_m, v, w, self.params.pan_gain_per_s, self.robot.pan.max_rate_rad_s)
            c = self.last_centring
            info.update(mode="image", CLJ=float(c.CLJ[0, 0]), positive=c.positive)
            return rate
        info["mode"] = "odometry"
        return pan_rate_towards(0.0, proprio.pan_rad, w, self.params.pan_gain_per_s, self.robot.pan.max_rate_rad_s)

    def _clip_w(self, w: float) -> float:
        limit = self.robot.base.max_turn_rate_rad_s
        return float(min(max(w, -limit), limit))
