"""Wall following (paper 2.2, MODEL.md 5): servo on the wall/floor line seen by a tilted camera.

Feature: the image line ``s = (rho, theta)`` of the wall/floor line,
mapped to a *virtual camera at pan 0* (a pure rotation about the optical
centre, exact and depth-free: :func:`~vgnav.platform.floor.virtual_pan_rotation`),
so the pan head may look wherever it needs to. The desired ``s_d`` is the
projection of the wall line from the desired relative pose (aligned, at
``distance_m``, pan 0).

Control:

- ``w = -k_rho (rho - rho_d) - k_theta wrap(theta - theta_d)``. Aligned
  with the wall the line's interaction with ``v`` vanishes (forward motion
  does not move it), so only ``w`` is servoed; the theta term is what
  makes it converge. The gains come from the desired-pose Jacobian
  ``M = d(rho, theta) / d(y_e, psi_e)`` so that near the goal
  ``w = -k_y y_e - k_psi psi_e`` with ``k_psi = 2 a v``, ``k_y = a^2 v``:
  critically damped in distance travelled, ``y_e ~ (1 + a s) e^(-a s)``.
- ``v`` is the set speed while the heading error is under 45 deg, falls
  linearly to 0 at 90 deg and stays 0 beyond (turn in place, never back).
  The heading and lateral errors ``psi_e, y_e`` are estimated by
  back-projecting the line onto the floor (the landmark model: the floor
  plane, the camera's height, tilt and pan).
- The pan turns the camera towards the wall's direction (``pan -> -psi_e``,
  so 0 once aligned) and sweeps while the line is not in view.

The end: when the visible line ahead is shorter than ``end_length_m`` on
the floor (its far end is the wall's end), the robot finishes on
odometry, holding the wall line estimated in the odometry frame, and stops
``stop_before_m`` before the end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.geometry.angles import wrap_angle
from vgnav.platform.floor import (
    floor_line_from_image_line,
    floor_points_from_image,
    image_line_of_floor_line,
    virtual_pan_rotation,
)
from vgnav.robot import RobotConfig
from vgnav.strategies.base import (
    Command,
    Proprioception,
    ProprioceptionHistory,
    Reason,
    Status,
    StrategyStep,
    applied_base_rates,
)
from vgnav.strategies.search import PanSearch
from vgnav.vision.lines import nearest_line_representation, rotate_line

__all__ = ["WallFollowingParams", "WallFollowing", "wall_line_in_base", "desired_wall_line"]


@dataclass(frozen=True)
class WallFollowingParams:
    """Tuning of wall following (SI units)."""

    distance_m: float = 1.5          # desired distance from the wall
    speed_m_s: float = 0.3           # set forward speed
    side: str = "right"              # which side the wall is on
    spatial_rate_per_m: float = 1.5  # a: convergence rate per metre travelled
    stop_before_m: float = 1.0       # stop this far before the wall's end
    end_length_m: float = 0.5        # visible line shorter than this: the end is near
    pan_gain_per_s: float = 3.0
    search_rate_rad_s: float = 1.0
    lost_after_s: float = 0.5        # line unseen this long: search
    filter_time_s: float = 0.5       # time constant of the odometry-frame wall estimate
    not_converging_after_m: float = 20.0
    approach_rad: float = math.radians(50.0)  # far from the line, head for it at most this steeply
    converged_m: float = 0.25        # nearer the line than this, the pan looks along the way
    min_image_length_px: float = 120.0  # a shorter visible line steers on the odometry-frame estimate
    error_filter_s: float = 0.1          # time constant of the low-pass on the image error (pixel noise)

    def __post_init__(self):
        if self.side not in ("right", "left"):
            raise ValueError("side must be 'right' or 'left'")


def wall_line_in_base(lateral_error_m: float, heading_error_rad: float, distance_m: float, side: str):
    """Two floor points (base frame) of the wall line for a robot ``y_e`` away from its desired line, turned ``psi_e``.

    In the wall's frame (x along the travel direction) the wall is at
    ``y = -(d + y_e)`` (right) or ``+(d + y_e)`` (left); the base frame is
    that frame rotated by ``psi_e``.
    """
    sgn = -1.0 if side == "right" else 1.0
    y = sgn * (distance_m + lateral_error_m)
    c, s = math.cos(-heading_error_rad), math.sin(-heading_error_rad)
    pts = np.array([[0.0, y], [5.0, y]])
    return pts @ np.array([[c, s], [-s, c]])  # rotate by -psi_e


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
        self.params = params or WallFollowingParams()
        p = self.params
        self.tilt_rad = robot.tilt_rad("wall_following")
        K = robot.camera.intrinsics
        self._hfov_rad = 2.0 * math.atan(0.5 * K.width_px / K.fx_px)
        self.offset_m = robot.camera.offset_m
        self.s_d = np.array(desired_wall_line(robot, p))
        # gains: w = -[k_y, k_psi] M^-1 (s - s_d), M = d s / d (y_e, psi_e) at the goal
        M = self._feature_jacobian()
        # away from a right wall is to the left of the path (turn right to return), from a left one to the right
        self._side_sign = 1.0 if p.side == "right" else -1.0
        self.k_y = self._side_sign * p.spatial_rate_per_m**2 * p.speed_m_s
        self.k_psi = 2.0 * p.spatial_rate_per_m * p.speed_m_s
        self.k_s = np.array([self.k_y, self.k_psi]) @ np.linalg.inv(M)  # (k_rho, k_theta)
        self.phase = "following"
        self._last_seen_t = -math.inf
        self._seen_since_t = math.inf  # since when the line has been in view without a search
        self._search = PanSearch(robot.pan, p.search_rate_rad_s, direction=-1.0 if p.side == "right" else 1.0)
        self._line_odom = None  # filtered (alpha, c) of the wall line in the odometry frame
        self._end_s = None
        self._start_travel = None
        self._last_command = Command()
        self._error_f = None
        self._history = ProprioceptionHistory()
        self._last_psi_e = math.pi

    # --- geometry from one measurement ---------------------------------------------------

    def _feature_jacobian(self, h: float = 1e-6) -> np.ndarray:
        def s_of(y_e, psi_e):
            a, b = wall_line_in_base(y_e, psi_e, self.params.distance_m, self.params.side)
            rho, theta = image_line_of_floor_line(a, b, 0.0, self.tilt_rad, self.offset_m)
            return np.array(nearest_line_representation(rho, theta, *self.s_d))

        M = np.empty((2, 2))
        M[:, 0] = (s_of(h, 0.0) - s_of(-h, 0.0)) / (2 * h)
        M[:, 1] = (s_of(0.0, h) - s_of(0.0, -h)) / (2 * h)
        return M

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

    def image_error(self, rho: float, theta: float, pan_rad: float) -> np.ndarray:
        """``s - s_d`` in the virtual pan-0 camera (theta wrapped, representation matched)."""
        rho0, theta0 = rotate_line(rho, theta, virtual_pan_rotation(pan_rad, self.tilt_rad))
        rho0, theta0 = nearest_line_representation(rho0, theta0, *self.s_d)
        return np.array([rho0 - self.s_d[0], wrap_angle(theta0 - self.s_d[1])])

    def turn_rate(self, error: np.ndarray) -> float:
        """``w = -k_rho e_rho - k_theta e_theta``."""
        return float(-(self.k_s @ error))

    def speed(self, heading_error_rad: float) -> float:
        """Set speed below 45 deg of heading error, linearly to 0 at 90 deg, 0 beyond."""
        a = abs(heading_error_rad)
        return self.params.speed_m_s * min(1.0, max(0.0, (math.pi / 2 - a) / (math.pi / 4)))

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
                return StrategyStep(Command(v, last.w_rad_s, last.pan_rate_rad_s), info={"phase": "coasting"})
            return self._search.step(proprio, {})
        pose = self.relative_pose(line, cap.pan_rad)
        if pose is None:  # only the horizon of the line is in view: keep searching
            return self._search.step(proprio, {})
        self._search.reset()
        if searching:
            self._seen_since_t = proprio.t_s
        self._last_seen_t = proprio.t_s
        y_e, psi_e, floor_ends = pose
        raw_error = self.image_error(line.rho, line.theta, cap.pan_rad)
        if self._error_f is None or abs(psi_e) > math.pi / 4:
            self._error_f = raw_error
        else:
            k = min(1.0, dt / p.error_filter_s)
            self._error_f = self._error_f + k * (raw_error - self._error_f)
        error = self._error_f
        image_length_px = float(np.linalg.norm(line.ends_uv[1] - line.ends_uv[0]))
        reliable = image_length_px >= p.min_image_length_px or self._line_odom is None
        if abs(psi_e) > math.pi / 4 or abs(self.k_y * y_e / self.k_psi) > p.approach_rad:
            # far from aligned the image error no longer tells the way to turn, and far from the line the
            # linear law would face the wall: steer on the pose estimate, heading for the line
            w, steer = self._odometry_turn_rate(y_e, psi_e), "pose"
        elif reliable:
            w, steer = self.turn_rate(error), "image"
        else:  # too short a line to steer on: hold the wall estimated in the odometry frame
            y_o, psi_o, _, _ = self._errors_from_odometry(proprio)
            w, steer = self._odometry_turn_rate(y_o, psi_o), "odometry"
        limit = self.robot.base.max_turn_rate_rad_s
        w = min(max(w, -limit), limit)
        if reliable:
            self._update_line_odom(y_e, psi_e, cap, dt)
        # slow down while the heading is far from what the law asks (far from the line: the approach heading)
        if steer == "pose":  # 0 at 45 deg from the approach heading, full speed on it
            v = p.speed_m_s * max(0.0, 1.0 - abs(wrap_angle(psi_e - self._approach_heading(y_e))) / (math.pi / 4))
        else:
            v = self.speed(psi_e)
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
        info = {"phase": "following", "y_e": y_e, "psi_e": psi_e, "e_rho": float(error[0]),
                "e_theta": float(error[1]), "image_length_px": image_length_px, "steer": steer}

        visible_m = float(np.linalg.norm(floor_ends[1] - floor_ends[0]))
        far_ahead = floor_ends[1][0] > 0
        if (visible_m < p.end_length_m and abs(psi_e) < math.radians(10) and far_ahead
                and self._is_true_end(line, floor_ends, cap.pan_rad)):
            self._end_s = self._along(floor_ends[1], cap)
            remaining = self._end_s - p.stop_before_m - self._along(np.zeros(2), proprio)
            if remaining < -0.05:  # the end came into view too late to stop where asked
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
        c, s = math.cos(proprio.odom_theta_rad), math.sin(proprio.odom_theta_rad)
        q = np.array([proprio.odom_x_m + c * point_b[0] - s * point_b[1], proprio.odom_y_m + s * point_b[0] + c * point_b[1]])
        return float(q @ np.array([math.cos(alpha), math.sin(alpha)]))

    def _finish(self, proprio: Proprioception, line, info=None, cap=None) -> StrategyStep:
        """Drive on odometry along the estimated wall line to ``stop_before_m`` before its end, then stop."""
        p = self.params
        info = dict(info or {}, phase="finishing")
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
        v = min(p.speed_m_s, math.sqrt(2 * decel * max(remaining, 0.0)))
        if remaining <= 0.005:
            v = 0.0
            if abs(proprio.v_m_s) < 1e-6:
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
