"""Wall following (paper 2.2, MODEL.md 5): servo on the wall/floor line seen by a tilted camera.

Feature: the image line ``s = (rho, theta)`` of the wall/floor line,
mapped to a *virtual camera at pan 0* (a pure rotation about the optical
centre, exact and depth-free: :func:`~vgnav.platform.floor.virtual_pan_rotation`),
so the pan head may look wherever it needs to. The desired ``s_d`` is the
projection of the wall line from the desired relative pose (aligned, at
``distance_m``, pan 0). The line lies on the floor, the plane
``(A, B, C, D) = (cRb e_z, dz)`` of the virtual camera, which gives its
interaction matrix ``L(s)`` (:func:`~vgnav.vision.features.line_interaction_matrix`).

The image law is a task function (:class:`~vgnav.servo.ServoTask`) on
``(rho, theta)`` over the turn rate ``w``, with the forward speed ``v``
held at its set value and fed forward (aligned with the wall, ``v`` does
not move the line: ``L J`` is singular in ``v``, so ``v`` cannot be
servoed). How ``C`` is chosen: near the goal the line depends on the
lateral and heading errors ``(y_e, psi_e)`` through
``M = d s / d(y_e, psi_e) = L(s_d) [T_lat, J_w]`` (``T_lat`` the camera
screw of a unit sideways step away from the wall, ``J_w`` the platform
Jacobian's ``w`` column), and the robot moves as ``dy_e/dt = sigma v sin(psi_e)``,
``dpsi_e/dt = w`` (``sigma = +1`` for a wall on the right, ``-1`` on the
left). The designed response is the linear feedback
``w = -sigma a^2 v y_e - 2 a v psi_e``, critically damped in distance
travelled: ``y_e'' + 2 a y_e' + a^2 y_e = 0``, ``y_e ~ (1 + a s) e^(-a s)``
(``a`` = ``convergence_rate_per_m``). With ``L`` at the desired value
(``C L(s_d) J_w = 1``, ``L(s_d) J_v = 0``) the task law
``w = -(C L J_w)^-1 (lambda e + C L J_v v)`` is exactly that feedback for

``C = [sigma a / 2, 1] M^-1``  (``e ~ sigma (a/2) y_e + psi_e``),  ``lambda = 2 a v``.

(``L`` at the current line would make ``de/dt = -lambda e`` hold exactly,
but ``C L(s) J_w`` then crosses zero 20-30 deg off the wall's direction:
the desired value keeps the positivity condition over the whole image mode.)
The positivity condition ``C L(s) J_w > 0``, at the current line, is
checked and reported (``CLJ``, ``positive``) on every tick of the image law.

Modes (each tick's ``mode`` in the step's info; the run's metres per mode
are ``mode_distance_m`` in the JSON of ``vgnav servo wall``):

- ``image``: the image law above, while the heading error is under
  45 deg and the lateral law is not saturated.
- ``pose``: far from aligned the image error no longer tells the way to
  turn, and far off the line the linear law would face the wall: steer on
  the pose ``(y_e, psi_e)`` back-projected from the line onto the floor,
  heading for the line at most ``approach_rad`` steeply
  (``w = -k_psi (psi_e - psi_ref)``, ``psi_ref = -sat(k_y y_e / k_psi, approach_rad)``).
- ``odometry``: a line shorter in the image than ``min_line_fraction`` of
  its width is too short to steer on: hold the wall estimated in the
  odometry frame; and the finish, on odometry to ``stop_before_m`` before
  the end.
- ``search`` / ``coasting``: the line out of view (sweep the pan / keep the
  last command through a brief loss).

``v`` is the set speed while the heading error is under 45 deg, falls
linearly to 0 at 90 deg and stays 0 beyond (turn in place, never back).
The pan turns the camera towards the wall's direction (``pan -> -psi_e``,
so 0 once aligned) and sweeps while the line is not in view.

The end: when the visible line ahead is shorter than ``end_length_m`` on
the floor (its far end is the wall's end), the robot finishes on
odometry, holding the wall line estimated in the odometry frame, and stops
``stop_before_m`` before the end; when it saw the end so late that the
stop point is already behind it (it joined the line near the end), it
stops and backs up to it along the line (``max_back_m`` at most; further
is ``stop_point_passed``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.geometry.angles import wrap_angle
from vgnav.geometry.se2 import rot2, se2_apply
from vgnav.platform.floor import (
    floor_line_from_image_line,
    floor_plane_in_camera,
    floor_points_from_image,
    image_line_of_floor_line,
    virtual_pan_rotation,
)
from vgnav.platform.frames import base_R_camera
from vgnav.platform.kinematics import platform_jacobian
from vgnav.robot import RobotConfig
from vgnav.servo import ConstantGain, ServoTask
from vgnav.strategies.base import (
    Command,
    Proprioception,
    ProprioceptionHistory,
    Reason,
    Status,
    StrategyStep,
    applied_base_rates,
)
from vgnav.strategies.search import PanSearch, SearchParams
from vgnav.vision.features import LineFeature
from vgnav.vision.lines import nearest_line_representation, rotate_line

__all__ = ["WallFollowingParams", "WallFollowing", "wall_line_in_base", "desired_wall_line"]

ROOM_BUFFER_M = 0.05  # room_speed keeps this beyond the clearance: the stop takes v^2 / (2 a) = 0.04 m from 0.2 m/s
MIN_TURN_RATE_RAD_S = 0.2  # room_speed counts a slower turn as this fast (a turn just begun)


@dataclass(frozen=True)
class WallFollowingParams:
    """Tuning of wall following (SI units). What the place graph and the planner must agree on (distance,
    speed, stop-before, approach angle, convergence rate, end length, shortest usable line) comes from the
    robot's :class:`~vgnav.robot.StrategyConfig` (:meth:`for_robot`); the rest is the strategy's own."""

    distance_m: float                # desired distance from the wall
    speed_m_s: float                 # set forward speed
    stop_before_m: float             # stop this far before the wall's end
    spatial_rate_per_m: float        # a: convergence rate per metre travelled
    approach_rad: float              # far from the line, head for it at most this steeply
    end_length_m: float              # visible line shorter than this: the end is near
    min_image_length_px: float       # a shorter visible line steers on the odometry-frame estimate
    side: str = "right"              # which side the wall is on
    pan_gain_per_s: float = 3.0
    search_rate_rad_s: float = 1.0
    lost_after_s: float = 0.5        # line unseen this long: search
    filter_time_s: float = 0.5       # time constant of the odometry-frame wall estimate
    not_converging_after_m: float = 20.0
    converged_m: float = 0.25        # nearer the line than this, the pan looks along the way
    error_filter_s: float = 0.1          # time constant of the low-pass on the image line (pixel noise)
    image_heading_limit_rad: float = math.radians(60.0)  # the image law is tried below this heading error
    bridge_max_m: float = 3.0            # across a doorway gap to the next wall in line: give up after this far
    max_back_m: float = 1.0              # the end seen so late the stop point is behind: back up to it, this far at most
    across_m: float = math.inf           # a corridor's free width, the wall to the opposite one (the map's; inf: open)

    def __post_init__(self):
        if self.side not in ("right", "left"):
            raise ValueError("side must be 'right' or 'left'")

    @classmethod
    def for_robot(cls, robot: RobotConfig, **overrides) -> "WallFollowingParams":
        """The robot's strategy configuration, with ``overrides`` (e.g. ``side``, a corridor's ``distance_m``)."""
        c = robot.strategies
        values = dict(distance_m=c.wall_distance_m, speed_m_s=c.wall_speed_m_s, stop_before_m=c.stop_before_m,
                      spatial_rate_per_m=c.convergence_rate_per_m, approach_rad=c.approach_rad,
                      end_length_m=c.end_length_m, min_image_length_px=c.min_line_px(robot.camera.intrinsics))
        values.update(overrides)
        return cls(**values)


def wall_line_in_base(lateral_error_m: float, heading_error_rad: float, distance_m: float, side: str):
    """Two floor points (base frame) of the wall line for a robot ``y_e`` away from its desired line, turned ``psi_e``.

    In the wall's frame (x along the travel direction) the wall is at
    ``y = -(d + y_e)`` (right) or ``+(d + y_e)`` (left); the base frame is
    that frame rotated by ``psi_e``.
    """
    sgn = -1.0 if side == "right" else 1.0
    y = sgn * (distance_m + lateral_error_m)
    pts = np.array([[0.0, y], [5.0, y]])
    return pts @ rot2(-heading_error_rad).T  # rotate by -psi_e


def desired_wall_line(robot: RobotConfig, params: WallFollowingParams):
    """``(rho_d, theta_d)``: the wall line projected from the desired pose (aligned, at the distance, pan 0)."""
    tilt = robot.tilt_rad("wall_following")
    a, b = wall_line_in_base(0.0, 0.0, params.distance_m, params.side)
    return image_line_of_floor_line(a, b, 0.0, tilt, robot.camera.offset_m)


class WallFollowing:
    """Follow ``wall_id`` on its ``side`` at ``distance_m`` to its end; a :class:`~vgnav.strategies.base.Strategy`."""

    def __init__(self, wall_id: str, robot: RobotConfig, params: WallFollowingParams | None = None):
        self.wall_id = wall_id
        self.robot = robot
        self.params = params or WallFollowingParams.for_robot(robot)
        p = self.params
        self.tilt_rad = robot.tilt_rad("wall_following")
        self._hfov_rad = robot.camera.intrinsics.hfov_rad
        self.offset_m = robot.camera.offset_m
        self.s_d = np.array(desired_wall_line(robot, p))
        # the virtual pan-0 camera is fixed to the base: its screw is J [v, w] (pan rate 0), the line on the floor
        self.floor_plane = floor_plane_in_camera(self.tilt_rad, self.offset_m)
        self.J_vw = platform_jacobian(0.0, self.tilt_rad, self.offset_m)[:, :2]
        # away from a right wall is to the left of the path (turn right to return), from a left one to the right
        self._side_sign = 1.0 if p.side == "right" else -1.0
        a, v = p.spatial_rate_per_m, p.speed_m_s
        self.k_y = self._side_sign * a**2 * v
        self.k_psi = 2.0 * a * v
        # the task: e = C (s - s_d), C = [sigma a / 2, 1] M^-1, lambda = 2 a v, L at s_d (module docstring)
        desired = LineFeature(float(self.s_d[0]), float(self.s_d[1]), self.floor_plane)
        self.C = np.array([[0.5 * self._side_sign * a, 1.0]]) @ np.linalg.inv(self.error_jacobian())
        self.task = ServoTask([desired], gain=ConstantGain(2.0 * a * v), interaction="desired",
                              jacobian=self.J_vw[:, [1]], input_names=("w",), combination=self.C)
        self.phase = "following"
        self._last_seen_t = -math.inf
        self._seen_since_t = math.inf  # since when the line has been in view without a search
        self._search = PanSearch(SearchParams.sweep(robot, p.search_rate_rad_s),
                                 direction=-1.0 if p.side == "right" else 1.0)
        self._line_odom = None  # filtered (alpha, c) of the wall line in the odometry frame
        self._end_s = None
        self._start_travel = None
        self._last_command = Command()
        self._s_f = None  # the low-passed virtual-camera line (rho, theta)
        self._history = ProprioceptionHistory()
        self._last_psi_e = math.pi
        self._pending: list[str] = []  # walls in line beyond this one (across doorway gaps) to follow on to
        self._bridge_from_m = None      # travel where the last gap was entered (the next wall not yet seen)

    # --- geometry from one measurement ---------------------------------------------------

    def error_jacobian(self) -> np.ndarray:
        """``M = d s / d(y_e, psi_e)`` at the goal: ``L(s_d) [T_lat, J_w]``.

        ``T_lat`` is the virtual camera's screw for a unit step of the base
        away from the wall (to its left for a right wall, ``+y``; to its
        right for a left one), ``J_w`` the screw of a unit turn about the
        base's origin (the platform Jacobian at pan 0).
        """
        away_b = np.array([0.0, self._side_sign, 0.0])
        T_lat = np.concatenate([base_R_camera(0.0, self.tilt_rad).T @ away_b, np.zeros(3)])
        return self.desired_interaction_matrix() @ np.column_stack([T_lat, self.J_vw[:, 1]])

    def desired_interaction_matrix(self) -> np.ndarray:
        """``L(s_d)`` (2 x 6), the desired line's interaction matrix on the floor plane."""
        return LineFeature(float(self.s_d[0]), float(self.s_d[1]), self.floor_plane).interaction_matrix()

    def relative_pose(self, line, pan_rad: float):
        """``(y_e, psi_e, floor_ends)`` of the robot relative to the wall, from one line observation.

        The wall line on the floor is the back-projection of the image line
        (:func:`~vgnav.platform.floor.floor_line_from_image_line`), oriented
        along the travel direction (the robot left of a right wall, right of
        a left one): ``psi_e`` is the robot's heading relative to it,
        ``y_e`` its distance less the desired one. ``floor_ends`` (2, 2) are
        the visible part's ends on the floor, base frame, in travel order.
        """
        floor = floor_line_from_image_line(line.rho, line.theta, pan_rad, self.tilt_rad, self.offset_m)
        q = floor_points_from_image(line.ends_xy, pan_rad, self.tilt_rad, self.offset_m)
        if floor is None or not np.all(np.isfinite(q)):
            return None
        n, c = floor  # n . q = c on the wall line
        if c > 0:
            n, c = -n, -c  # n now points from the wall to the robot (origin): n . 0 - c > 0
        # travel direction: n is its left normal for a right wall, its right normal for a left one
        u = np.array([n[1], -n[0]]) if self.params.side == "right" else np.array([-n[1], n[0]])
        dist = -c
        if (q[1] - q[0]) @ u < 0:
            q = q[::-1]
        return dist - self.params.distance_m, -math.atan2(u[1], u[0]), q

    # --- the control law ------------------------------------------------------------------

    def virtual_line(self, rho: float, theta: float, pan_rad: float) -> np.ndarray:
        """The line ``(rho, theta)`` seen at ``pan_rad`` as the virtual pan-0 camera sees it, in the representation
        nearest ``s_d``."""
        rho0, theta0 = rotate_line(rho, theta, virtual_pan_rotation(pan_rad, self.tilt_rad))
        return np.array(nearest_line_representation(rho0, theta0, *self.s_d))

    def image_law(self, s, v_m_s: float):
        """The task-function command for the virtual-camera line ``s = (rho, theta)`` at forward speed
        ``v_m_s`` (fed forward): a :class:`~vgnav.servo.ServoCommand` whose ``u[0]`` is ``w``."""
        feature = LineFeature(float(s[0]), float(s[1]), self.floor_plane)
        return self.task.command([feature], feedforward_screw=self.J_vw[:, 0] * v_m_s)

    def speed(self, heading_error_rad: float) -> float:
        """Set speed below 45 deg of heading error, linearly to 0 at 90 deg, 0 beyond."""
        a = abs(heading_error_rad)
        return self.params.speed_m_s * min(1.0, max(0.0, (math.pi / 2 - a) / (math.pi / 4)))

    def room_speed(self, v_m_s: float, w_rad_s: float, y_e: float, psi_e: float) -> float:
        """``v`` capped so that the robot, heading towards the wall, turns parallel to it before it comes within
        its clearance (radius + safety margin) of it: turning at ``|w|`` from ``psi`` off the wall's direction,
        it closes ``(v / |w|) (1 - cos psi)`` on the wall, so ``v <= room |w| / (1 - cos psi)``, ``room`` the
        robot's distance from the wall (``distance_m + y_e``) less the clearance and ``ROOM_BUFFER_M``.
        Re-evaluated every frame, the cap falls to 0 as the room does: in a narrow corridor, facing a wall,
        the robot turns in place. Heading away from the wall, the room is to a corridor's other side
        (``across_m`` less the robot's distance from the wall); in an open room that is not capped."""
        toward = -self._side_sign * psi_e  # > 0: heading towards the wall
        if v_m_s <= 0.0 or toward == 0.0:
            return v_m_s
        off_m = self.params.distance_m + y_e  # the robot's distance from the wall
        room = off_m if toward > 0 else self.params.across_m - off_m  # to the wall, or to a corridor's other side
        if not math.isfinite(room):
            return v_m_s
        closing = (1.0 - math.cos(min(abs(toward), math.pi / 2))) / max(abs(w_rad_s), MIN_TURN_RATE_RAD_S)
        room -= self.robot.base.clearance_m + ROOM_BUFFER_M
        return min(v_m_s, max(room, 0.0) / closing) if closing > 1e-12 else v_m_s

    def _pan_rate(self, target_rad: float, pan_rad: float, feedforward: float = 0.0) -> float:
        pan = self.robot.pan
        target = pan.clip(target_rad)
        rate = self.params.pan_gain_per_s * (target - pan_rad) + feedforward
        return float(np.clip(rate, -pan.max_rate_rad_s, pan.max_rate_rad_s))

    # --- the odometry-frame estimate of the wall ------------------------------------------

    def _update_line_odom(self, y_e, psi_e, proprio: Proprioception, dt: float):
        """Low-pass the wall line ``(alpha, c)`` in the odometry frame: direction ``alpha``, ``n . p = c`` on it."""
        alpha = proprio.odom_theta_rad - psi_e
        n = np.array([-math.sin(alpha), math.cos(alpha)])
        p = np.array([proprio.odom_x_m, proprio.odom_y_m])
        d = self.params.distance_m + y_e
        c = n @ p - (d if self.params.side == "right" else -d)  # right wall: the robot is left of it, n . p = c + d
        if self._line_odom is None or abs(psi_e) > math.radians(20):
            self._line_odom = (alpha, c)
            return
        a0, c0 = self._line_odom
        k = min(1.0, dt / self.params.filter_time_s)
        alpha_f = a0 + k * wrap_angle(alpha - a0)
        self._line_odom = (alpha_f, c0 + k * (c - c0))

    def _errors_from_odometry(self, proprio: Proprioception):
        alpha, c = self._line_odom
        n = np.array([-math.sin(alpha), math.cos(alpha)])
        p = np.array([proprio.odom_x_m, proprio.odom_y_m])
        d = (n @ p - c) if self.params.side == "right" else (c - n @ p)
        return d - self.params.distance_m, wrap_angle(proprio.odom_theta_rad - alpha), alpha, p

    # --- update ---------------------------------------------------------------------------

    def update(self, measurement, proprio: Proprioception) -> StrategyStep:
        p = self.params
        dt = self.robot.camera.frame_period_s
        if self._start_travel is None:
            self._start_travel = proprio.travel_m
        self._history.record(proprio)
        line = measurement.line(self.wall_id) if measurement is not None else None
        # a frame is read with the pan and odometry of its capture (latency)
        cap = self._history.at(measurement.t_s) if measurement is not None else proprio

        if self.phase == "finishing":
            return self._finish(proprio, line, cap=cap)
        if self._bridge_from_m is not None:
            if line is not None and np.linalg.norm(line.ends_uv[1] - line.ends_uv[0]) >= p.min_image_length_px:
                self._bridge_from_m = None  # the next wall in line is in view: follow it
                self._last_seen_t = self._seen_since_t = proprio.t_s
            else:
                return self._bridge(proprio)

        searching = proprio.t_s - self._last_seen_t >= p.lost_after_s
        if line is not None and searching and np.linalg.norm(line.ends_uv[1] - line.ends_uv[0]) < p.min_image_length_px:
            line = None  # a sliver at the image's edge is not enough to find the wall by: search on
        if line is None:
            if not searching:
                # a brief loss: keep turning as commanded; keep driving only if aligned with the wall and
                # following it for a while already (not on a first glimpse)
                last = self._last_command
                settled = self._last_seen_t - self._seen_since_t >= p.lost_after_s
                v = last.v_m_s if abs(self._last_psi_e) < math.pi / 4 and settled else 0.0
                return StrategyStep(Command(v, last.w_rad_s, last.pan_rate_rad_s),
                                    info={"phase": "coasting", "mode": "coasting"})
            return self._search.step(proprio, {"mode": "search"}, measurement, self.wall_id)
        pose = self.relative_pose(line, cap.pan_rad)
        if pose is None:  # only the horizon of the line is in view: keep searching
            return self._search.step(proprio, {"mode": "search"}, measurement, self.wall_id)
        self._search.reset()
        if searching:
            self._seen_since_t = proprio.t_s
        self._last_seen_t = proprio.t_s
        y_e, psi_e, floor_ends = pose
        s_now = self.virtual_line(line.rho, line.theta, cap.pan_rad)
        if self._s_f is None or abs(psi_e) > math.pi / 4:
            self._s_f = s_now
        else:
            k = min(1.0, dt / p.error_filter_s)
            s_ref = self._s_f
            self._s_f = s_ref + k * np.array([s_now[0] - s_ref[0], wrap_angle(s_now[1] - s_ref[1])])
        image_length_px = float(np.linalg.norm(line.ends_uv[1] - line.ends_uv[0]))
        reliable = image_length_px >= p.min_image_length_px or self._line_odom is None
        saturated = abs(self.k_y * y_e / self.k_psi) > p.approach_rad
        servo = None
        if reliable and not saturated and abs(psi_e) < p.image_heading_limit_rad:
            v = self.speed(psi_e)
            servo = self.image_law(self._s_f, v)
        if servo is not None and servo.positive:
            w, steer = float(servo.u[0]), "image"
        elif reliable or saturated:
            # far from aligned the image law loses its positivity (the image error no longer tells the way to
            # turn), and far from the line the linear law would face the wall: steer on the pose estimate,
            # heading for the line
            w, steer = self._odometry_turn_rate(y_e, psi_e), "pose"
            # slow down while the heading is far from the approach heading: 0 at 45 deg from it, full speed on it
            v = p.speed_m_s * max(0.0, 1.0 - abs(wrap_angle(psi_e - self._approach_heading(y_e))) / (math.pi / 4))
        else:  # too short a line to steer on: hold the wall estimated in the odometry frame
            y_o, psi_o, _, _ = self._errors_from_odometry(proprio)
            w, steer = self._odometry_turn_rate(y_o, psi_o), "odometry"
            v = self.speed(psi_e)
        limit = self.robot.base.max_turn_rate_rad_s
        w = min(max(w, -limit), limit)
        v = self.room_speed(v, w, *((y_e, psi_e) if steer != "odometry" else (y_o, psi_o)))
        if reliable:
            self._update_line_odom(y_e, psi_e, cap, dt)
        # look along the wall: pan -> -psi_e, with the base's turn (as it will be applied) fed forward
        _, w_applied = applied_base_rates(v, w, proprio, self.robot.base, dt)
        # (far off the line, look 45 deg towards the wall instead: along it the wall would be out of view)
        look = -psi_e if steer != "pose" else -psi_e - self._side_sign * math.pi / 4
        # and, while still off the line, never so far off its visible part that it slides out of the image
        # (near a wall's end, looking along the way, the little wall left is out of view)
        if abs(y_e) > p.converged_m:
            mid = floor_ends.mean(axis=0)
            keep = 0.5 * self._hfov_rad - math.radians(10.0)
            seen_at = math.atan2(mid[1], mid[0])
            off = wrap_angle(look - seen_at)
            look = seen_at + (off if abs(off) <= keep else math.copysign(keep, off))
        pan_rate = self._pan_rate(look, proprio.pan_rad, feedforward=-w_applied)
        self._last_psi_e = psi_e
        error = self._s_f - self.s_d
        info = {"phase": "following", "mode": steer, "y_e": y_e, "psi_e": psi_e, "e_rho": float(error[0]),
                "e_theta": float(wrap_angle(error[1])), "image_length_px": image_length_px, "steer": steer}
        if servo is not None:
            info.update(task_error=float(servo.task_error[0]), CLJ=float(servo.CLJ[0, 0]), positive=servo.positive)

        visible_m = float(np.linalg.norm(floor_ends[1] - floor_ends[0]))
        far_ahead = floor_ends[1][0] > 0
        if (visible_m < p.end_length_m and abs(psi_e) < math.radians(10) and far_ahead
                and self._is_true_end(line, floor_ends, cap.pan_rad)):
            if self._pending:  # a doorway gap: the line goes on with the next wall
                info["wall_end_passed"] = self.wall_id
                self._next_wall(proprio)
                self._last_command = Command(v, w, pan_rate)
                return StrategyStep(self._last_command, info=info)
            self._end_s = self._along(floor_ends[1], cap)
            remaining = self._end_s - p.stop_before_m - self._along(np.zeros(2), proprio)
            if remaining < -p.max_back_m:  # the end came into view too late to stop where asked
                info.update(wall_end_detected=True, remaining_m=remaining)
                return StrategyStep(Command(), Status.FAILED, Reason.STOP_POINT_PASSED, info)
            self.phase = "finishing"
            info["wall_end_detected"] = True
            return self._finish(proprio, line, info, cap=cap)

        if proprio.travel_m - self._start_travel > p.not_converging_after_m and abs(y_e) > 0.1:
            return StrategyStep(Command(), Status.FAILED, Reason.NOT_CONVERGING, info)
        self._last_command = Command(v, w, pan_rate)
        if pan_rate != 0:
            self._search.direction = math.copysign(1.0, pan_rate)
        return StrategyStep(self._last_command, info=info)

    def continue_along(self, walls, proprio: Proprioception) -> None:
        """Follow on past the end just seen, along ``walls`` (the walls in line beyond it, across doorway gaps,
        :func:`~vgnav.floorplan.landmarks.wall_chain`), to the last one's end (``Stop(corner:C)``)."""
        self._pending = list(walls)
        if self._pending:
            self.phase = "following"
            self._end_s = None
            self._next_wall(proprio)

    def _next_wall(self, proprio: Proprioception) -> None:
        self.wall_id = self._pending.pop(0)
        self._bridge_from_m = proprio.travel_m

    def _bridge(self, proprio: Proprioception) -> StrategyStep:
        """Across a doorway gap: hold the wall line estimated in the odometry frame until the next wall is seen."""
        p = self.params
        y_o, psi_o, _, _ = self._errors_from_odometry(proprio)
        info = {"phase": "following", "mode": "odometry", "bridging": True, "y_e": y_o, "psi_e": psi_o}
        if proprio.travel_m - self._bridge_from_m > p.bridge_max_m:
            return StrategyStep(Command(), Status.FAILED, Reason.FEATURES_LOST, info)
        limit = self.robot.base.max_turn_rate_rad_s
        w = min(max(self._odometry_turn_rate(y_o, psi_o), -limit), limit)
        v = self.speed(psi_o)
        _, w_applied = applied_base_rates(v, w, proprio, self.robot.base, self.robot.camera.frame_period_s)
        self._last_command = Command(v, w, self._pan_rate(-psi_o, proprio.pan_rad, feedforward=-w_applied))
        return StrategyStep(self._last_command, info=info)

    def _is_true_end(self, line, floor_ends, pan_rad: float) -> bool:
        """Whether the far end of the visible line is the wall's end, not a cut by the image border or the range.

        Occlusion cuts cannot be told from ends in one image; the landmark
        model's wall is followed to where it is seen to stop.
        """
        K = self.robot.camera.intrinsics
        q = floor_points_from_image(line.ends_xy, pan_rad, self.tilt_rad, self.offset_m)
        j = int(np.argmin(np.linalg.norm(q - floor_ends[1], axis=1)))  # the image end of the far floor point
        u, v = line.ends_uv[j]
        if min(u, K.width_px - u, v, K.height_px - v) <= 2.0:
            return False
        far_3d = np.array([floor_ends[1][0], floor_ends[1][1], 0.0]) - np.asarray(self.offset_m, float)
        return float(np.linalg.norm(far_3d)) < self.robot.camera.max_range_m - 0.1

    def _along(self, point_b, proprio: Proprioception) -> float:
        """Coordinate along the odometry-frame wall direction of a base-frame point."""
        alpha = self._line_odom[0]
        q = se2_apply((proprio.odom_x_m, proprio.odom_y_m, proprio.odom_theta_rad), point_b)
        return float(q @ np.array([math.cos(alpha), math.sin(alpha)]))

    def _finish(self, proprio: Proprioception, line, info=None, cap=None) -> StrategyStep:
        """Drive on odometry along the estimated wall line to ``stop_before_m`` before its end, then stop."""
        p = self.params
        info = dict(info or {}, phase="finishing", mode="odometry")
        cap = cap or proprio
        if line is not None:
            pose = self.relative_pose(line, cap.pan_rad)
            if pose is not None and np.linalg.norm(pose[2][1] - pose[2][0]) < 2 * p.end_length_m:
                # refine the end while it is still in view
                self._end_s = 0.8 * self._end_s + 0.2 * self._along(pose[2][1], cap)
        y_e, psi_e, alpha, pos = self._errors_from_odometry(proprio)
        s_now = float(pos @ np.array([math.cos(alpha), math.sin(alpha)]))
        remaining = self._end_s - p.stop_before_m - s_now
        info.update(y_e=y_e, psi_e=psi_e, remaining_m=remaining)
        decel = 0.8 * self.robot.base.max_accel_m_s2
        # on to the stop point; past it (the end came into view late, at most max_back_m), back along the line
        v = math.copysign(min(p.speed_m_s, math.sqrt(2 * decel * abs(remaining))), remaining)
        if abs(remaining) <= 0.005 or (remaining < 0 and proprio.v_m_s > 1e-6):
            v = 0.0  # arrived, or still running on: stop first
            if abs(remaining) <= 0.005 and abs(proprio.v_m_s) < 1e-6:
                return StrategyStep(Command(), Status.SUCCEEDED, None, info)
        w = self._odometry_turn_rate(y_e, psi_e) if v > 0 else 0.0
        return StrategyStep(Command(v, w, self._pan_rate(0.0, proprio.pan_rad)), info=info)

    def _approach_heading(self, y_e: float) -> float:
        """``psi_ref = -sat(k_y y_e / k_psi, approach_rad)``: the heading error the lateral law asks for."""
        a = self.params.approach_rad
        return -min(max(self.k_y * y_e / self.k_psi, -a), a)

    def _odometry_turn_rate(self, y_e: float, psi_e: float) -> float:
        """``w = -k_psi (psi_e - psi_ref)``: near the line ``-k_y y_e - k_psi psi_e`` (``k_y`` signed by the side),
        the law the image gains reproduce near the goal; farther off, the lateral term saturates so the robot
        heads for the line at ``approach_rad`` instead of turning to face the wall."""
        return -self.k_psi * wrap_angle(psi_e - self._approach_heading(y_e))
