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

The paper's own law (its eq. 6, ``law="paper"``) is the same task function with the ``theta`` term left out:
``C = [1, 0]``, ``e = rho - rho_d``, so ``w = -k_p (rho - rho_d)`` (the set ``v`` fed forward, which at
``s_d`` moves no line); ``k_p`` is ``paper_gain_per_s``, by default the designed law's own ``rho``
coefficient (``lambda C_rho / C L(s_d) J_w``). Near the goal ``rho`` moves with both errors,
``d rho = M_11 y_e + M_12 psi_e``, so this closes the loop on one fixed mixture of them: with the default
robot ``M_12 / M_11`` is about 14 m, and the slow mode decays by e only every 13 m travelled (MODEL.md 5:
"far too slowly"); no ``k_p`` does better than critical damping at ``2 M_11 / M_12`` per metre.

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

from vgnav.geometry.se2 import rot2
from vgnav.interfaces import Command, Proprioception, Reason, Status, StrategyStep
from vgnav.platform.floor import floor_plane_in_camera, image_line_of_floor_line
from vgnav.platform.frames import base_R_camera
from vgnav.platform.kinematics import platform_jacobian
from vgnav.robot import RobotConfig
from vgnav.servo import ConstantGain, ServoTask
from vgnav.strategies import wall_following_kernel as kernel
from vgnav.strategies.base import ProprioceptionHistory
from vgnav.strategies.search import PanSearch, SearchParams
from vgnav.strategies.wall_records import (CONSTANTS, LINE, REASON_OF, STATUS_OF, STEER_NAMES, STEP, Phase,
                                           StepKind, new_state, record)
from vgnav.vision.features import LineFeature

__all__ = ["LAWS", "WallFollowingParams", "WallFollowing", "wall_line_in_base", "desired_wall_line"]


LAWS = ("designed", "paper")
"""Wall following's image laws: the designed task function on ``(rho, theta)``, or the paper's eq. 6 on ``rho``."""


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
    law: str = "designed"                # the image law: "designed" (rho and theta) or "paper" (eq. 6, rho alone)
    paper_gain_per_s: float | None = None  # the paper law's k_p (rad/s per unit of rho; None: the designed law's)

    def __post_init__(self):
        if self.side not in ("right", "left"):
            raise ValueError("side must be 'right' or 'left'")
        if self.law not in LAWS:
            raise ValueError(f"law must be one of {', '.join(LAWS)}, got {self.law!r}")
        if self.paper_gain_per_s is not None and not (math.isfinite(self.paper_gain_per_s) and self.paper_gain_per_s > 0):
            raise ValueError(f"paper_gain_per_s must be a positive number, got {self.paper_gain_per_s!r}")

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
    """Follow ``wall_id`` on its ``side`` at ``distance_m`` to its end; a :class:`~vgnav.interfaces.ports.Strategy`.

    The image law is :attr:`task`, a :class:`~vgnav.servo.ServoTask` on the wall line (a
    :class:`~vgnav.vision.features.LineFeature` of the virtual pan-0 camera) over the turn rate, its numbers the
    :attr:`constants` record's. Each :meth:`update` steps the tick
    (:func:`~vgnav.strategies.wall_following_tick.wall_following_tick`, compiled) on this strategy's records
    (:mod:`~vgnav.strategies.wall_records`: ``constants``, ``state``, the search's plan); the frame's latency (the
    capture's proprioception) and the bridge across a doorway gap are read here.
    """

    def __init__(self, wall_id: str, robot: RobotConfig, params: WallFollowingParams | None = None):
        self.wall_id = wall_id
        self.robot = robot
        self.params = params or WallFollowingParams.for_robot(robot)
        p = self.params
        self.tilt_rad = robot.tilt_rad("wall_following")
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
        desired = LineFeature(float(self.s_d[0]), float(self.s_d[1]), self.floor_plane)
        self.C, gain_per_s = self.combination()
        self.task = ServoTask([desired], gain=ConstantGain(gain_per_s), interaction="desired",
                              jacobian=self.J_vw[:, [1]], input_names=("w",), combination=self.C)
        self._search = PanSearch(SearchParams.sweep(robot, p.search_rate_rad_s),
                                 direction=-1.0 if p.side == "right" else 1.0)
        self._history = ProprioceptionHistory()
        self._pending: list[str] = []  # walls in line beyond this one (across doorway gaps) to follow on to
        self._bridge_from_m = None      # travel where the last gap was entered (the next wall not yet seen)
        self.constants = wall_constants(self)
        self.state = new_state()
        self._step_record = record(STEP)
        self._line = record(LINE)

    @property
    def search_plan(self):
        """The sweep's :class:`~vgnav.strategies.search.SearchPlan` (its state record is stepped by the tick)."""
        return self._search.plan

    @property
    def phase(self) -> str:
        """``following`` or ``finishing`` (on odometry to the stop point)."""
        return "finishing" if self.state.phase == Phase.FINISHING else "following"

    @phase.setter
    def phase(self, value: str) -> None:
        if value not in ("following", "finishing"):
            raise ValueError(f"phase must be 'following' or 'finishing', got {value!r}")
        self.state.phase = Phase.FINISHING if value == "finishing" else Phase.FOLLOWING

    # --- geometry from one measurement ---------------------------------------------------

    def combination(self) -> tuple[np.ndarray, float]:
        """The task's ``C`` (1 x 2) and ``lambda`` (1/s), L at ``s_d`` (module docstring): the designed law's
        ``C = [sigma a / 2, 1] M^-1``, ``lambda = 2 a v``; the paper's (eq. 6) ``C = [1, 0]`` and the ``lambda``
        that makes ``w = -k_p (rho - rho_d)``: ``lambda = k_p L_rho(s_d) J_w``."""
        p = self.params
        a, v = p.spatial_rate_per_m, p.speed_m_s
        C = np.array([[0.5 * self._side_sign * a, 1.0]]) @ np.linalg.inv(self.error_jacobian())
        gain = 2.0 * a * v
        if p.law == "designed":
            return C, gain
        L_rho_Jw = float(self.desired_interaction_matrix()[0] @ self.J_vw[:, 1])
        designed_k_p = gain * C[0, 0] / float(C[0] @ self.desired_interaction_matrix() @ self.J_vw[:, 1])
        k_p = designed_k_p if p.paper_gain_per_s is None else math.copysign(p.paper_gain_per_s, designed_k_p)
        return np.array([[1.0, 0.0]]), k_p * L_rho_Jw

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
        None when only the line's horizon is in view.
        """
        ends = np.ascontiguousarray(line.ends_xy, float)
        ok, y_e, psi_e, *q = kernel.relative_pose(self.constants, float(line.rho), float(line.theta), ends,
                                                  float(pan_rad))
        return (y_e, psi_e, np.array(q).reshape(2, 2)) if ok else None

    # --- the control law ------------------------------------------------------------------

    def virtual_line(self, rho: float, theta: float, pan_rad: float) -> np.ndarray:
        """The line ``(rho, theta)`` seen at ``pan_rad`` as the virtual pan-0 camera sees it
        (:func:`~vgnav.platform.floor.virtual_pan_rotation`), in the representation nearest ``s_d``."""
        return np.array(kernel.virtual_line(self.constants, float(rho), float(theta), float(pan_rad)))

    def image_law(self, s, v_m_s: float):
        """The task-function command of :attr:`task` for the virtual-camera line ``s = (rho, theta)`` at forward
        speed ``v_m_s`` (fed forward): a :class:`~vgnav.servo.ServoCommand` whose ``u[0]`` is ``w``. The tick
        computes the same law on its records (:func:`~vgnav.strategies.wall_following_tick.image_law`, tested
        equal)."""
        feature = LineFeature(float(s[0]), float(s[1]), self.floor_plane)
        return self.task.command([feature], feedforward_screw=self.J_vw[:, 0] * v_m_s)

    def speed(self, heading_error_rad: float) -> float:
        """Set speed below 45 deg of heading error, linearly to 0 at 90 deg, 0 beyond."""
        return kernel.speed(self.constants, float(heading_error_rad))

    def room_speed(self, v_m_s: float, w_rad_s: float, y_e: float, psi_e: float) -> float:
        """``v`` capped so that the robot, heading towards the wall, turns parallel to it before it comes within
        its clearance (radius + safety margin) of it: turning at ``|w|`` from ``psi`` off the wall's direction,
        it closes ``(v / |w|) (1 - cos psi)`` on the wall, so ``v <= room |w| / (1 - cos psi)``, ``room`` the
        robot's distance from the wall (``distance_m + y_e``) less the clearance and ``ROOM_BUFFER_M``
        (:mod:`~vgnav.strategies.wall_following_tick`). Re-evaluated every frame, the cap falls to 0 as the
        room does: in a narrow corridor, facing a wall, the robot turns in place. Heading away from the wall,
        the room is to a corridor's other side (``across_m`` less the robot's distance from the wall); in an
        open room that is not capped."""
        return kernel.room_speed(self.constants, float(v_m_s), float(w_rad_s), float(y_e), float(psi_e))

    # --- update ---------------------------------------------------------------------------

    def update(self, measurement, proprio: Proprioception) -> StrategyStep:
        p, S = self.params, self.state
        if math.isnan(S.start_travel_m):
            S.start_travel_m = proprio.travel_m
        self._history.record(proprio)
        line = measurement.line(self.wall_id) if measurement is not None else None
        # a frame is read with the pan and odometry of its capture (latency)
        cap = self._history.at(measurement.t_s) if measurement is not None else proprio
        if self.phase != "finishing" and self._bridge_from_m is not None:
            if line is not None and np.linalg.norm(line.ends_uv[1] - line.ends_uv[0]) >= p.min_image_length_px:
                self._bridge_from_m = None  # the next wall in line is in view: follow it
                S.last_seen_s = S.seen_since_s = proprio.t_s
            else:
                return self._bridge(proprio)
        plan = self.search_plan
        kernel.wall_following_tick(self.constants, S, plan.state, plan.params_record, proprio.record(),
                                   cap.record(), self._line_record(line), bool(self._pending), self._step_record)
        return self._step(self._step_record, measurement, proprio)

    def _line_record(self, line):
        """The frame's wall line as the tick's :data:`~vgnav.strategies.wall_records.LINE` record."""
        ln = self._line
        ln.seen = line is not None
        if line is not None:
            ln.rho, ln.theta_rad = line.rho, line.theta
            ln.ends_xy[:] = line.ends_xy
            ln.ends_uv[:] = line.ends_uv
        return ln

    def _step(self, out, measurement, proprio) -> StrategyStep:
        """The tick's step record as a :class:`StrategyStep` with its info (the values logs, plots and tests
        read)."""
        if out.seen:
            self._search.outcome.reset()
        command = Command(float(out.v_m_s), float(out.w_rad_s), float(out.pan_rate_rad_s))
        if out.kind == StepKind.COASTING:
            return StrategyStep(command, info={"phase": "coasting", "mode": "coasting"})
        if out.kind == StepKind.SEARCH:
            self._search.outcome.note(measurement, self.wall_id)
            info = {"mode": "search", "phase": "search"}
            if STATUS_OF[out.status] is Status.FAILED:
                return StrategyStep(Command(), Status.FAILED, self._search.outcome.reason(), info)
            return StrategyStep(command, info=info)
        info = self._following_info(out) if out.kind == StepKind.FOLLOWING or out.from_following else {}
        if out.kind == StepKind.FINISHING:
            info.update(phase="finishing", mode="odometry", y_e=float(out.y_e_m), psi_e=float(out.psi_e_rad),
                        remaining_m=float(out.remaining_m))
        elif out.end_passed:
            info["wall_end_passed"] = self.wall_id
            self._next_wall(proprio)
        elif out.end_detected:
            info["remaining_m"] = float(out.remaining_m)
        status, reason = STATUS_OF[out.status], REASON_OF[out.reason]
        return StrategyStep(command if status is Status.RUNNING else Command(), status, reason, info)

    @staticmethod
    def _following_info(out) -> dict:
        """A following tick's info: its mode (how it steered), the errors, the line's length, the task's values."""
        steer = STEER_NAMES[out.steer]
        info = {"phase": "following", "mode": steer, "y_e": float(out.y_e_m), "psi_e": float(out.psi_e_rad),
                "e_rho": float(out.e_rho), "e_theta": float(out.e_theta_rad),
                "image_length_px": float(out.image_length_px), "steer": steer}
        if out.servoed:
            info.update(task_error=float(out.task_error), CLJ=float(out.clj), positive=bool(out.positive))
        if out.end_detected:
            info["wall_end_detected"] = True
        return info

    def continue_along(self, walls, proprio: Proprioception) -> None:
        """Follow on past the end just seen, along ``walls`` (the walls in line beyond it, across doorway gaps,
        :func:`~vgnav.floorplan.landmarks.wall_chain`), to the last one's end (``Stop(corner:C)``)."""
        self._pending = list(walls)
        if self._pending:
            self.phase = "following"
            self.state.end_along_m = np.nan
            self._next_wall(proprio)

    def _next_wall(self, proprio: Proprioception) -> None:
        self.wall_id = self._pending.pop(0)
        self._bridge_from_m = proprio.travel_m

    def _bridge(self, proprio: Proprioception) -> StrategyStep:
        """Across a doorway gap: hold the wall line estimated in the odometry frame until the next wall is seen."""
        P, S = self.constants, self.state
        pro = proprio.record()
        y_o, psi_o, _, _, _ = kernel.errors_from_odometry(P, S, pro)
        info = {"phase": "following", "mode": "odometry", "bridging": True, "y_e": y_o, "psi_e": psi_o}
        if proprio.travel_m - self._bridge_from_m > self.params.bridge_max_m:
            return StrategyStep(Command(), Status.FAILED, Reason.FEATURES_LOST, info)
        limit = self.robot.base.max_turn_rate_rad_s
        w = min(max(kernel.odometry_turn_rate(P, y_o, psi_o), -limit), limit)
        v = kernel.speed(P, psi_o)
        _, w_applied = kernel.applied_rates(P, v, w, pro)
        rate = kernel.pan_rate(P, -psi_o, proprio.pan_rad, w_applied)
        S.command_v_m_s, S.command_w_rad_s, S.command_pan_rad_s = v, w, rate
        return StrategyStep(Command(v, w, rate), info=info)


def wall_constants(strategy: WallFollowing):
    """The :data:`~vgnav.strategies.wall_records.CONSTANTS` record of ``strategy``: its tuning, its robot's camera
    and limits, its task's numbers (``s_d``, ``C``, ``lambda``, ``C L(s_d) J_w`` and ``C L(s_d) J_v``, the floor
    plane, ``J_w``) and the pose law's gains."""
    p, robot, P = strategy.params, strategy.robot, record(CONSTANTS)
    b, pan, cam = robot.base, robot.pan, robot.camera
    P.distance_m, P.speed_m_s, P.stop_before_m = p.distance_m, p.speed_m_s, p.stop_before_m
    P.approach_rad, P.end_length_m, P.min_image_length_px = p.approach_rad, p.end_length_m, p.min_image_length_px
    P.side_sign = 1.0 if p.side == "right" else -1.0
    P.pan_gain_per_s, P.lost_after_s, P.filter_time_s = p.pan_gain_per_s, p.lost_after_s, p.filter_time_s
    P.not_converging_after_m, P.converged_m, P.error_filter_s = p.not_converging_after_m, p.converged_m, \
        p.error_filter_s
    P.image_heading_limit_rad, P.max_back_m, P.across_m = p.image_heading_limit_rad, p.max_back_m, p.across_m
    P.tilt_rad, P.hfov_rad, P.offset_m = strategy.tilt_rad, cam.intrinsics.hfov_rad, [float(v) for v in cam.offset_m]
    P.width_px, P.height_px, P.max_range_m = cam.intrinsics.width_px, cam.intrinsics.height_px, cam.max_range_m
    P.frame_period_s = cam.frame_period_s
    P.rho_d, P.theta_d = strategy.s_d
    P.combination = strategy.C[0]
    P.gain_per_s = strategy.task.gain(0.0)
    L_d = strategy.desired_interaction_matrix()
    P.clj_desired = float((strategy.C @ L_d @ strategy.J_vw[:, 1])[0])
    P.clj_v = float((strategy.C @ L_d @ strategy.J_vw[:, 0])[0])
    P.floor_plane, P.j_w = strategy.floor_plane, strategy.J_vw[:, 1]
    P.k_y, P.k_psi = strategy.k_y, strategy.k_psi
    P.max_speed_m_s, P.max_turn_rate_rad_s, P.max_accel_m_s2, P.max_turn_accel_rad_s2 = \
        b.max_speed_m_s, b.max_turn_rate_rad_s, b.max_accel_m_s2, b.max_turn_accel_rad_s2
    P.clearance_m = b.clearance_m
    P.pan_min_rad, P.pan_max_rad, P.pan_max_rate_rad_s = pan.min_rad, pan.max_rad, pan.max_rate_rad_s
    return P
