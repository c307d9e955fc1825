"""One tick of wall following, as laws on records: the relative pose, the image law, the pose law, the end, the finish.

The law and its modes are :mod:`vgnav.strategies.wall_following`'s (its module docstring). Here they are written
once, as plain functions on the records of :mod:`vgnav.strategies.wall_records` (``P`` the constants, ``S`` the
state, ``line`` the frame's wall line, ``pro`` / ``cap`` the proprioception now and at the frame's capture,
``out`` the step) and on the search's plan (:mod:`vgnav.strategies.search_plan`); they run as they are from
Python, and :mod:`vgnav.strategies.wall_following_kernel` compiles the same functions for
:class:`~vgnav.strategies.wall_following.WallFollowing` and for the batch (:mod:`vgnav.sim.batch`).
"""

from __future__ import annotations

import math

from vgnav.geometry.angles import wrap_scalar
from vgnav.interfaces.motion import limited_rates
from vgnav.platform.camera_axes import base_R_camera_rows
from vgnav.platform.pan_head import pan_rate_towards
from vgnav.strategies.search_plan import plan_look
from vgnav.strategies.wall_records import Phase, Steer, StepKind, StepReason, StepStatus
from vgnav.vision.line_interaction import line_interaction_rows, row_dot
from vgnav.vision.line_laws import line_scalar, nearest_line_scalar

__all__ = ["wall_following_tick", "relative_pose", "virtual_line", "image_law", "speed", "room_speed",
           "odometry_turn_rate", "errors_from_odometry", "pan_rate", "applied_rates", "QUARTER", "ROOM_BUFFER_M",
           "MIN_TURN_RATE_RAD_S"]

QUARTER = math.pi / 4
ROOM_BUFFER_M = 0.05  # room_speed keeps this beyond the clearance: the stop takes v^2 / (2 a) = 0.04 m from 0.2 m/s
MIN_TURN_RATE_RAD_S = 0.2  # room_speed counts a slower turn as this fast (a turn just begun)


# --- geometry from one measurement -----------------------------------------------------------

def floor_point(R, x, y, offset):
    """The floor point (base frame) under the normalized image point ``(x, y)`` (``R`` = bRc's nine floats, the
    optical centre at ``offset``); NaN above the horizon."""
    d0 = R[0] * x + R[1] * y + R[2]
    d1 = R[3] * x + R[4] * y + R[5]
    d2 = R[6] * x + R[7] * y + R[8]
    if not d2 < -1e-12:
        return math.nan, math.nan
    lam = -offset[2] / d2
    return offset[0] + lam * d0, offset[1] + lam * d1


def relative_pose(P, rho, theta, ends_xy, pan_rad):
    """``(ok, y_e, psi_e, q0x, q0y, q1x, q1y)`` from one line observation (WallFollowing.relative_pose): the
    back-projected floor line ``n . q = c`` oriented along the travel direction, ``q0, q1`` the visible part's
    ends (``ends_xy``, normalized) on the floor (base frame) in travel order. ``ok`` False: only the horizon of
    the line is in view."""
    R = base_R_camera_rows(pan_rad, P.tilt_rad)
    c_t, s_t = math.cos(theta), math.sin(theta)
    N0 = R[0] * c_t + R[1] * s_t - R[2] * rho
    N1 = R[3] * c_t + R[4] * s_t - R[5] * rho
    N2 = R[6] * c_t + R[7] * s_t - R[8] * rho
    k = math.hypot(N0, N1)
    nan = math.nan
    if k < 1e-12:
        return False, nan, nan, nan, nan, nan, nan
    o = P.offset_m
    nx, ny, c = N0 / k, N1 / k, (N0 * o[0] + N1 * o[1] + N2 * o[2]) / k
    ax, ay = floor_point(R, ends_xy[0, 0], ends_xy[0, 1], o)
    bx, by = floor_point(R, ends_xy[1, 0], ends_xy[1, 1], o)
    if not (math.isfinite(ax) and math.isfinite(ay) and math.isfinite(bx) and math.isfinite(by)):
        return False, nan, nan, nan, nan, nan, nan
    if c > 0:
        nx, ny, c = -nx, -ny, -c  # n now points from the wall to the robot
    # travel direction: n's left normal for a right wall, its right normal for a left one
    ux, uy = (ny, -nx) if P.side_sign > 0 else (-ny, nx)
    if (bx - ax) * ux + (by - ay) * uy < 0:
        ax, ay, bx, by = bx, by, ax, ay
    return True, -c - P.distance_m, -math.atan2(uy, ux), ax, ay, bx, by


def virtual_line(P, rho, theta, pan_rad):
    """The line seen at ``pan_rad`` as the virtual pan-0 camera sees it (``l_v = vRc l``), in the representation
    nearest ``s_d``."""
    R = base_R_camera_rows(pan_rad, P.tilt_rad)
    R0 = base_R_camera_rows(0.0, P.tilt_rad)
    c_t, s_t, m = math.cos(theta), math.sin(theta), -rho
    b0 = R[0] * c_t + R[1] * s_t + R[2] * m  # the line's plane normal in the base frame
    b1 = R[3] * c_t + R[4] * s_t + R[5] * m
    b2 = R[6] * c_t + R[7] * s_t + R[8] * m
    # in the virtual camera: vRc l = R0^T (R l)
    rho0, theta0 = line_scalar(R0[0] * b0 + R0[3] * b1 + R0[6] * b2, R0[1] * b0 + R0[4] * b1 + R0[7] * b2,
                               R0[2] * b0 + R0[5] * b1 + R0[8] * b2)
    return nearest_line_scalar(rho0, theta0, P.rho_d, P.theta_d)


# --- the laws ----------------------------------------------------------------------------------

def image_law(P, rho, theta, v_m_s):
    """The task law (WallFollowing.task, one input ``w``) for the virtual-camera line ``(rho, theta)`` at forward
    speed ``v_m_s``: ``w = -(lambda e + C L(s_d) J_v v) / (C L(s_d) J_w)``, ``e = C (s - s_d)``. Returns
    ``(w, e, C L(s) J_w, positive)``: the positivity condition at the current line, as ServoTask's command."""
    a_rho, a_theta = nearest_line_scalar(rho, theta, P.rho_d, P.theta_d)
    C = P.combination
    e = C[0] * (a_rho - P.rho_d) + C[1] * wrap_scalar(a_theta - P.theta_d)
    w = (-P.gain_per_s * e - P.clj_v * v_m_s) / P.clj_desired
    plane = P.floor_plane
    L_rho, L_theta = line_interaction_rows(a_rho, a_theta, plane[0], plane[1], plane[2], plane[3])
    clj = C[0] * row_dot(L_rho, P.j_w) + C[1] * row_dot(L_theta, P.j_w)
    return w, e, clj, clj * P.clj_desired > 0


def speed(P, heading_error_rad):
    """Set speed below 45 deg of heading error, linearly to 0 at 90 deg, 0 beyond."""
    a = abs(heading_error_rad)
    return P.speed_m_s * min(1.0, max(0.0, (math.pi / 2 - a) / QUARTER))


def room_speed(P, v_m_s, w_rad_s, y_e, psi_e):
    """The speed capped so the turn under way ends before the wall (WallFollowing.room_speed)."""
    toward = -P.side_sign * psi_e  # > 0: heading towards the wall
    if v_m_s <= 0.0 or toward == 0.0:
        return v_m_s
    off_m = P.distance_m + y_e
    room = off_m if toward > 0 else P.across_m - off_m
    if not math.isfinite(room):
        return v_m_s
    closing = (1.0 - math.cos(min(abs(toward), math.pi / 2))) / max(abs(w_rad_s), MIN_TURN_RATE_RAD_S)
    room -= P.clearance_m + ROOM_BUFFER_M
    return min(v_m_s, max(room, 0.0) / closing) if closing > 1e-12 else v_m_s


def approach_heading(P, y_e):
    """``psi_ref = -sat(k_y y_e / k_psi, approach_rad)``: head for the line at most ``approach_rad`` steeply."""
    a = P.approach_rad
    return -min(max(P.k_y * y_e / P.k_psi, -a), a)


def odometry_turn_rate(P, y_e, psi_e):
    """``w = -k_psi (psi_e - psi_ref)``, ``psi_ref = -sat(k_y y_e / k_psi, approach_rad)``."""
    return -P.k_psi * wrap_scalar(psi_e - approach_heading(P, y_e))


def pan_rate(P, target_rad, pan_rad, base_w_rad_s):
    """The pan towards ``target_rad`` (clipped to its range) at the pan gain, the base's turn ``base_w_rad_s``
    fed forward, rate-clipped (:func:`~vgnav.platform.pan_head.pan_rate_towards`)."""
    target = min(max(target_rad, P.pan_min_rad), P.pan_max_rad)
    return pan_rate_towards(target, pan_rad, base_w_rad_s, P.pan_gain_per_s, P.pan_max_rate_rad_s)


def applied_rates(P, v_cmd, w_cmd, pro):
    """The ``(v, w)`` the base will apply next period (:func:`~vgnav.interfaces.motion.limited_rates`)."""
    return limited_rates(pro.v_m_s, pro.w_rad_s, v_cmd, w_cmd, P.max_speed_m_s, P.max_turn_rate_rad_s,
                         P.max_accel_m_s2, P.max_turn_accel_rad_s2, P.frame_period_s)


# --- the odometry-frame estimate of the wall ----------------------------------------------------

def update_line_odometry(P, S, y_e, psi_e, cap, dt):
    """Low-pass the wall line ``(alpha, c)`` in the odometry frame: direction ``alpha``, ``n . p = c`` on it."""
    alpha = cap.odom_theta_rad - psi_e
    nx, ny = -math.sin(alpha), math.cos(alpha)
    d = P.distance_m + y_e
    c = nx * cap.odom_x_m + ny * cap.odom_y_m - (d if P.side_sign > 0 else -d)
    if not S.has_odometry_line or abs(psi_e) > math.radians(20.0):
        S.has_odometry_line, S.line_alpha_rad, S.line_c_m = True, alpha, c
        return
    k = min(1.0, dt / P.filter_time_s)
    a0, c0 = S.line_alpha_rad, S.line_c_m
    S.line_alpha_rad, S.line_c_m = a0 + k * wrap_scalar(alpha - a0), c0 + k * (c - c0)


def errors_from_odometry(P, S, pro):
    """``(y_e, psi_e, alpha, x, y)``: the errors against the odometry-frame wall line, and the odometry position."""
    alpha, c = S.line_alpha_rad, S.line_c_m
    nx, ny = -math.sin(alpha), math.cos(alpha)
    x, y = pro.odom_x_m, pro.odom_y_m
    d = (nx * x + ny * y - c) if P.side_sign > 0 else (c - (nx * x + ny * y))
    return d - P.distance_m, wrap_scalar(pro.odom_theta_rad - alpha), alpha, x, y


def along(S, bx, by, pro):
    """Coordinate along the odometry-frame wall direction of a base-frame point."""
    c, s = math.cos(pro.odom_theta_rad), math.sin(pro.odom_theta_rad)
    qx, qy = c * bx - s * by + pro.odom_x_m, s * bx + c * by + pro.odom_y_m
    return qx * math.cos(S.line_alpha_rad) + qy * math.sin(S.line_alpha_rad)


def is_true_end(P, line, q1x, q1y, pan_rad):
    """Whether the far end of the visible line is the wall's end, not a cut by the image border or the range."""
    R = base_R_camera_rows(pan_rad, P.tilt_rad)
    xy, o = line.ends_xy, P.offset_m
    ax, ay = floor_point(R, xy[0, 0], xy[0, 1], o)
    bx, by = floor_point(R, xy[1, 0], xy[1, 1], o)
    j = 0 if math.hypot(ax - q1x, ay - q1y) <= math.hypot(bx - q1x, by - q1y) else 1
    u, v = line.ends_uv[j, 0], line.ends_uv[j, 1]
    if min(u, P.width_px - u, v, P.height_px - v) <= 2.0:
        return False
    dx, dy, dz = q1x - o[0], q1y - o[1], -o[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz) < P.max_range_m - 0.1


# --- the tick's parts ------------------------------------------------------------------------------

def command(out, v, w, rate):
    out.v_m_s, out.w_rad_s, out.pan_rate_rad_s = v, w, rate


def fail(out, reason):
    """Stop, failed for ``reason`` (a :class:`StepReason`)."""
    out.status, out.reason = StepStatus.FAILED, reason
    command(out, 0.0, 0.0, 0.0)


def search(plan, search_params, pro, out):
    """The sweep while the line is out of view (:class:`~vgnav.strategies.search.PanSearch`'s step)."""
    out.kind = StepKind.SEARCH
    going_on, setpoint, base_w = plan_look(plan, search_params, pro.t_s, pro.pan_rad, pro.w_rad_s)
    if not going_on:
        fail(out, StepReason.SEARCH_GAVE_UP)
        return
    command(out, 0.0, base_w, pan_rate_towards(setpoint, pro.pan_rad, pro.w_rad_s, search_params.pan_gain_per_s,
                                               search_params.pan_rate_rad_s))


def finish(P, S, pro, cap, line, present, out):
    """Drive on odometry along the estimated wall line to ``stop_before_m`` before its end, then stop."""
    out.kind = StepKind.FINISHING
    if present:
        ok, _, _, q0x, q0y, q1x, q1y = relative_pose(P, line.rho, line.theta_rad, line.ends_xy, cap.pan_rad)
        if ok and math.hypot(q1x - q0x, q1y - q0y) < 2 * P.end_length_m:
            S.end_along_m = 0.8 * S.end_along_m + 0.2 * along(S, q1x, q1y, cap)  # refine the end while in view
    y_e, psi_e, alpha, x, y = errors_from_odometry(P, S, pro)
    remaining = S.end_along_m - P.stop_before_m - (x * math.cos(alpha) + y * math.sin(alpha))
    out.y_e_m, out.psi_e_rad, out.remaining_m = y_e, psi_e, remaining
    decel = 0.8 * P.max_accel_m_s2
    v = math.copysign(min(P.speed_m_s, math.sqrt(2 * decel * abs(remaining))), remaining)
    if abs(remaining) <= 0.005 or (remaining < 0 and pro.v_m_s > 1e-6):
        v = 0.0  # arrived, or still running on: stop first
        if abs(remaining) <= 0.005 and abs(pro.v_m_s) < 1e-6:
            out.status = StepStatus.SUCCEEDED
            command(out, 0.0, 0.0, 0.0)
            return
    w = odometry_turn_rate(P, y_e, psi_e) if v > 0 else 0.0
    command(out, v, w, pan_rate(P, 0.0, pro.pan_rad, 0.0))


def coast_or_search(P, S, plan, search_params, pro, searching, out):
    """The line not in view: a brief loss keeps turning as commanded (and driving, if aligned and settled on the
    wall); a longer one searches."""
    if searching:
        search(plan, search_params, pro, out)
        return
    settled = S.last_seen_s - S.seen_since_s >= P.lost_after_s
    v = S.command_v_m_s if abs(S.last_psi_e_rad) < QUARTER and settled else 0.0
    out.kind = StepKind.COASTING
    command(out, v, S.command_w_rad_s, S.command_pan_rad_s)


def filter_line(P, S, line, cap, psi_e):
    """The line in the virtual pan-0 camera, low-passed against pixel noise (reset far from aligned)."""
    s_rho, s_theta = virtual_line(P, line.rho, line.theta_rad, cap.pan_rad)
    if not S.has_filtered_line or abs(psi_e) > QUARTER:
        S.has_filtered_line, S.filtered_rho, S.filtered_theta_rad = True, s_rho, s_theta
    else:
        k = min(1.0, P.frame_period_s / P.error_filter_s)
        r0, t0 = S.filtered_rho, S.filtered_theta_rad
        S.filtered_rho, S.filtered_theta_rad = r0 + k * (s_rho - r0), t0 + k * wrap_scalar(s_theta - t0)


def steer(P, S, pro, y_e, psi_e, reliable, out):
    """``(v, w, steer, y_s, psi_s)``: the image law while it holds (aligned within the limit, not saturated,
    positive), else the pose law heading for the line, else (too short a line) the odometry-frame wall; ``y_s,
    psi_s`` the errors the speed is then capped by."""
    saturated = abs(P.k_y * y_e / P.k_psi) > P.approach_rad
    servo, positive, w_img, v = False, False, 0.0, 0.0
    if reliable and not saturated and abs(psi_e) < P.image_heading_limit_rad:
        v = speed(P, psi_e)
        w_img, task_e, clj, positive = image_law(P, S.filtered_rho, S.filtered_theta_rad, v)
        servo = True
        out.servoed, out.task_error, out.clj, out.positive = True, task_e, clj, positive
    if servo and positive:
        return v, w_img, Steer.IMAGE, y_e, psi_e
    if reliable or saturated:  # far from aligned, or far off the line: steer on the pose, heading for the line
        v = P.speed_m_s * max(0.0, 1.0 - abs(wrap_scalar(psi_e - approach_heading(P, y_e))) / QUARTER)
        return v, odometry_turn_rate(P, y_e, psi_e), Steer.POSE, y_e, psi_e
    y_s, psi_s, _, _, _ = errors_from_odometry(P, S, pro)  # too short a line: hold the odometry-frame wall
    return speed(P, psi_e), odometry_turn_rate(P, y_s, psi_s), Steer.ODOMETRY, y_s, psi_s


def look_along(P, pro, y_e, psi_e, how, q0x, q0y, q1x, q1y, v, w):
    """The pan's rate: look along the wall (``pan -> -psi_e``; on the pose law a quarter turn towards the wall),
    keeping the line's visible part in the image while off the line, the base's turn (as it will be applied)
    fed forward."""
    _, w_applied = applied_rates(P, v, w, pro)
    look = -psi_e if how != Steer.POSE else -psi_e - P.side_sign * QUARTER
    if abs(y_e) > P.converged_m:  # while off the line, keep its visible part in the image
        mx, my = 0.5 * (q0x + q1x), 0.5 * (q0y + q1y)
        keep = 0.5 * P.hfov_rad - math.radians(10.0)
        seen_at = math.atan2(my, mx)
        off = wrap_scalar(look - seen_at)
        look = seen_at + (off if abs(off) <= keep else math.copysign(keep, off))
    return pan_rate(P, look, pro.pan_rad, w_applied)


def end_in_view(P, S, pro, cap, line, has_pending, q0x, q0y, q1x, q1y, psi_e, v, w, rate, out):
    """Whether the wall's end is in view ahead (the visible line shorter than ``end_length_m``, aligned, its far
    end the wall's): then past a doorway gap on to the next wall (the caller's), else finish to the stop point,
    or fail ``stop_point_passed`` when it came into view too late. True when it handled the tick."""
    visible_m = math.hypot(q1x - q0x, q1y - q0y)
    if not (visible_m < P.end_length_m and abs(psi_e) < math.radians(10.0) and q1x > 0
            and is_true_end(P, line, q1x, q1y, cap.pan_rad)):
        return False
    if has_pending:  # a doorway gap: the line goes on with the next wall (the caller's)
        out.end_passed = True
        S.command_v_m_s, S.command_w_rad_s, S.command_pan_rad_s = v, w, rate
        command(out, v, w, rate)
        return True
    S.end_along_m = along(S, q1x, q1y, cap)
    remaining = S.end_along_m - P.stop_before_m - along(S, 0.0, 0.0, pro)
    out.end_detected = True
    if remaining < -P.max_back_m:  # the end came into view too late to stop where asked
        out.remaining_m = remaining
        fail(out, StepReason.STOP_POINT_PASSED)
        return True
    S.phase = Phase.FINISHING
    out.from_following = True
    finish(P, S, pro, cap, line, True, out)
    return True


def follow(P, S, plan, pro, cap, line, length_px, searching, has_pending, out):
    """A tick with the line in view: the relative pose, the filtered line, the steering, the pan, the end."""
    ok, y_e, psi_e, q0x, q0y, q1x, q1y = relative_pose(P, line.rho, line.theta_rad, line.ends_xy, cap.pan_rad)
    if not ok:
        return False  # only the horizon of the line is in view: keep searching
    plan.started = False
    out.seen = True
    if searching:
        S.seen_since_s = pro.t_s
    S.last_seen_s = pro.t_s
    filter_line(P, S, line, cap, psi_e)
    reliable = length_px >= P.min_image_length_px or not S.has_odometry_line
    v, w, how, y_s, psi_s = steer(P, S, pro, y_e, psi_e, reliable, out)
    w = min(max(w, -P.max_turn_rate_rad_s), P.max_turn_rate_rad_s)
    v = room_speed(P, v, w, y_s, psi_s)
    if reliable:
        update_line_odometry(P, S, y_e, psi_e, cap, P.frame_period_s)
    rate = look_along(P, pro, y_e, psi_e, how, q0x, q0y, q1x, q1y, v, w)
    S.last_psi_e_rad = psi_e
    out.kind, out.steer, out.y_e_m, out.psi_e_rad = StepKind.FOLLOWING, how, y_e, psi_e
    out.e_rho, out.e_theta_rad = S.filtered_rho - P.rho_d, wrap_scalar(S.filtered_theta_rad - P.theta_d)
    out.image_length_px = length_px
    if end_in_view(P, S, pro, cap, line, has_pending, q0x, q0y, q1x, q1y, psi_e, v, w, rate, out):
        return True
    if pro.travel_m - S.start_travel_m > P.not_converging_after_m and abs(y_e) > 0.1:
        fail(out, StepReason.NOT_CONVERGING)
        return True
    S.command_v_m_s, S.command_w_rad_s, S.command_pan_rad_s = v, w, rate
    command(out, v, w, rate)
    if rate != 0:
        plan.direction = math.copysign(1.0, rate)  # the next search looks the way the pan last turned
    return True


def clear_step(out):
    """``out`` before a tick: no command, running, nothing measured (``remaining_m`` NaN)."""
    command(out, 0.0, 0.0, 0.0)
    out.status, out.reason, out.kind, out.steer = StepStatus.RUNNING, StepReason.NONE, StepKind.FOLLOWING, Steer.IMAGE
    out.y_e_m = out.psi_e_rad = out.e_rho = out.e_theta_rad = out.image_length_px = 0.0
    out.servoed = out.positive = out.end_detected = out.end_passed = out.from_following = out.seen = False
    out.task_error = out.clj = 0.0
    out.remaining_m = math.nan


def wall_following_tick(P, S, plan, search_params, pro, cap, line, has_pending, out):
    """One tick of :meth:`WallFollowing.update <vgnav.strategies.wall_following.WallFollowing.update>` but the
    bridge across a doorway gap (the caller's): the state ``S`` and the search's ``plan`` updated in place, the
    step in ``out``."""
    clear_step(out)
    if math.isnan(S.start_travel_m):
        S.start_travel_m = pro.travel_m
    present = line.seen
    if S.phase == Phase.FINISHING:
        finish(P, S, pro, cap, line, present, out)
        return
    searching = pro.t_s - S.last_seen_s >= P.lost_after_s
    length_px = math.hypot(line.ends_uv[1, 0] - line.ends_uv[0, 0],
                           line.ends_uv[1, 1] - line.ends_uv[0, 1]) if present else 0.0
    if present and searching and length_px < P.min_image_length_px:
        present = False  # a sliver at the image's edge is not enough to find the wall by: search on
    if not present:
        coast_or_search(P, S, plan, search_params, pro, searching, out)
        return
    if not follow(P, S, plan, pro, cap, line, length_px, searching, has_pending, out):
        search(plan, search_params, pro, out)
