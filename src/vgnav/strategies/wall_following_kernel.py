"""One tick of wall following, compiled (numba): the law, the relative pose, the end and the finish.

:class:`~vgnav.strategies.wall_following.WallFollowing` (the module docstring there gives the law and its
modes) keeps its state in a float array and steps it with :func:`wall_following_tick`; the batch
(:mod:`vgnav.sim.batch`) steps one such array per episode with the same function, inside its compiled loop.
So one episode of the batch and one run of the strategy are the same computation (issue 15, item 4).

The arrays (float64, the indices below):

- ``params`` (``P_SIZE``): the strategy's tuning, the robot's limits, the camera's geometry and the
  constants of the task law, written once by :func:`wall_following_params`;
- ``state`` (``S_SIZE``): the phase, the last sighting, the odometry-frame wall line ``(alpha, c)``, the
  end's coordinate, the last command, the low-passed image line; the search's plan is its own array
  (:func:`~vgnav.strategies.search.new_plan`);
- ``proprio`` and ``capture`` (``PRO_SIZE``): :class:`~vgnav.interfaces.motion.Proprioception` now and at the
  frame's capture, in its field order;
- ``line`` (``LINE_SIZE``): whether the wall's line was measured, ``rho, theta``, its ends ``x0 y0 x1 y1``
  (normalized) and ``u0 v0 u1 v1`` (pixels);
- ``out`` (``O_SIZE``): the command, the status and reason codes, and the values of the step's ``info``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.geometry.kernels import wrap_scalar
from vgnav.platform.kernels import base_R_camera_rows
from vgnav.platform.kernels import limited_rates
from vgnav.strategies.search_kernel import DIRECTION, GAIN, RATE, STARTED, pan_rate_towards, plan_look
from vgnav.vision.lines_kernel import line_scalar, nearest_line_scalar

__all__ = ["wall_following_tick", "wall_following_params", "new_state", "relative_pose", "virtual_line",
           "speed", "room_speed", "odometry_turn_rate", "errors_from_odometry", "image_law_w", "pan_rate",
           "applied_rates"]

# params
(DIST, SPEED, STOP_BEFORE, A_RATE, APPROACH, END_LEN, MIN_PX, SIDE, PAN_GAIN, LOST_AFTER, FILTER_T, NOT_CONV,
 CONVERGED, ERR_FILTER, IMG_HEAD_LIM, MAX_BACK, ACROSS, TILT, HFOV, OX, OY, OZ, RHO_D, THETA_D, K_Y, K_PSI, C0, C1,
 LAMBDA, CLJ_USED, CLJ_V, PL_A, PL_B, PL_C, PL_D, JW0, JW1, JW2, JW3, JW4, JW5, MAX_V, MAX_W, MAX_ACC, MAX_TACC,
 CLEARANCE, PAN_MIN, PAN_MAX, PAN_RATE, DT, WIDTH, HEIGHT, MAX_RANGE) = range(53)
P_SIZE = 53
# state
(PHASE, LAST_SEEN, SEEN_SINCE, HAS_ODOM, ALPHA, C_ODOM, END_S, START_TRAVEL, CMD_V, CMD_W, CMD_PAN, HAS_SF, SF_RHO,
 SF_THETA, LAST_PSI) = range(15)
S_SIZE = 15
FOLLOWING, FINISHING = 0.0, 1.0
# proprioception
T, OX_ODOM, OY_ODOM, OTH_ODOM, PAN, V_NOW, W_NOW, TRAVEL = range(8)
PRO_SIZE = 8
LINE_SIZE = 11
# out
(O_V, O_W, O_PAN, O_STATUS, O_REASON, O_KIND, O_STEER, O_Y, O_PSI, O_ERHO, O_ETH, O_LEN, O_SERVO, O_TASK_E, O_CLJ,
 O_POS, O_END_DET, O_REMAIN, O_END_PASSED, O_FROM_FOLLOWING, O_SEEN) = range(21)
O_SIZE = 21
# codes
RUNNING, SUCCEEDED, FAILED = 0.0, 1.0, 2.0
NO_REASON, SEARCH_GAVE_UP, NOT_CONVERGING, STOP_POINT_PASSED = 0.0, 1.0, 2.0, 3.0
KIND_FOLLOWING, KIND_FINISHING, KIND_COASTING, KIND_SEARCH = 0.0, 1.0, 2.0, 3.0
STEER_IMAGE, STEER_POSE, STEER_ODOMETRY = 0.0, 1.0, 2.0

QUARTER = math.pi / 4
ROOM_BUFFER_M = 0.05  # room_speed keeps this beyond the clearance: the stop takes v^2 / (2 a) = 0.04 m from 0.2 m/s
MIN_TURN_RATE_RAD_S = 0.2  # room_speed counts a slower turn as this fast (a turn just begun)


def wall_following_params(strategy) -> np.ndarray:
    """The ``params`` array of a :class:`~vgnav.strategies.wall_following.WallFollowing` (its tuning, its robot,
    its task's constants)."""
    p, robot = strategy.params, strategy.robot
    b, pan, cam = robot.base, robot.pan, robot.camera
    P = np.zeros(P_SIZE)
    P[DIST], P[SPEED], P[STOP_BEFORE], P[A_RATE] = p.distance_m, p.speed_m_s, p.stop_before_m, p.spatial_rate_per_m
    P[APPROACH], P[END_LEN], P[MIN_PX] = p.approach_rad, p.end_length_m, p.min_image_length_px
    P[SIDE] = 1.0 if p.side == "right" else -1.0
    P[PAN_GAIN], P[LOST_AFTER], P[FILTER_T], P[NOT_CONV] = p.pan_gain_per_s, p.lost_after_s, p.filter_time_s, \
        p.not_converging_after_m
    P[CONVERGED], P[ERR_FILTER], P[IMG_HEAD_LIM] = p.converged_m, p.error_filter_s, p.image_heading_limit_rad
    P[MAX_BACK], P[ACROSS] = p.max_back_m, p.across_m
    P[TILT], P[HFOV] = strategy.tilt_rad, cam.intrinsics.hfov_rad
    P[OX], P[OY], P[OZ] = (float(v) for v in cam.offset_m)
    P[RHO_D], P[THETA_D] = strategy.s_d
    P[K_Y], P[K_PSI] = strategy.k_y, strategy.k_psi
    P[C0], P[C1] = strategy.C[0]
    P[LAMBDA] = strategy.task.gain(0.0)
    L_d = strategy.desired_interaction_matrix()
    P[CLJ_USED] = float((strategy.C @ L_d @ strategy.J_vw[:, 1])[0])
    P[CLJ_V] = float((strategy.C @ L_d @ strategy.J_vw[:, 0])[0])
    P[PL_A:PL_D + 1] = strategy.floor_plane
    P[JW0:JW5 + 1] = strategy.J_vw[:, 1]
    P[MAX_V], P[MAX_W], P[MAX_ACC], P[MAX_TACC] = b.max_speed_m_s, b.max_turn_rate_rad_s, b.max_accel_m_s2, \
        b.max_turn_accel_rad_s2
    P[CLEARANCE] = b.clearance_m
    P[PAN_MIN], P[PAN_MAX], P[PAN_RATE] = pan.min_rad, pan.max_rad, pan.max_rate_rad_s
    P[DT] = cam.frame_period_s
    P[WIDTH], P[HEIGHT], P[MAX_RANGE] = cam.intrinsics.width_px, cam.intrinsics.height_px, cam.max_range_m
    return P


def new_state() -> np.ndarray:
    """A strategy's state before its first tick: following, nothing seen yet, no wall line estimated."""
    S = np.zeros(S_SIZE)
    S[PHASE] = FOLLOWING
    S[LAST_SEEN], S[SEEN_SINCE] = -math.inf, math.inf
    S[END_S], S[START_TRAVEL] = math.nan, math.nan
    S[LAST_PSI] = math.pi
    return S


# --- geometry from one measurement -----------------------------------------------------------

@njit(cache=True)
def _floor_point(R, x, y, ox, oy, oz):
    """The floor point (base frame) under the normalized image point ``(x, y)`` (``R`` = bRc's nine floats);
    NaN above the horizon."""
    d0 = R[0] * x + R[1] * y + R[2]
    d1 = R[3] * x + R[4] * y + R[5]
    d2 = R[6] * x + R[7] * y + R[8]
    if not d2 < -1e-12:
        return math.nan, math.nan
    lam = -oz / d2
    return ox + lam * d0, oy + lam * d1


@njit(cache=True)
def relative_pose(P, rho, theta, x0, y0, x1, y1, pan_rad):
    """``(ok, y_e, psi_e, q0x, q0y, q1x, q1y)`` from one line observation (WallFollowing.relative_pose): the
    back-projected floor line ``n . q = c`` oriented along the travel direction, ``q0, q1`` the visible part's
    ends on the floor (base frame) in travel order. ``ok`` False: only the horizon of the line is in view."""
    R = base_R_camera_rows(pan_rad, P[TILT])
    c_t, s_t = math.cos(theta), math.sin(theta)
    N0 = R[0] * c_t + R[1] * s_t - R[2] * rho
    N1 = R[3] * c_t + R[4] * s_t - R[5] * rho
    N2 = R[6] * c_t + R[7] * s_t - R[8] * rho
    k = math.hypot(N0, N1)
    nan = math.nan
    if k < 1e-12:
        return False, nan, nan, nan, nan, nan, nan
    nx, ny, c = N0 / k, N1 / k, (N0 * P[OX] + N1 * P[OY] + N2 * P[OZ]) / k
    ax, ay = _floor_point(R, x0, y0, P[OX], P[OY], P[OZ])
    bx, by = _floor_point(R, x1, y1, P[OX], P[OY], P[OZ])
    if not (math.isfinite(ax) and math.isfinite(ay) and math.isfinite(bx) and math.isfinite(by)):
        return False, nan, nan, nan, nan, nan, nan
    if c > 0:
        nx, ny, c = -nx, -ny, -c  # n now points from the wall to the robot
    # travel direction: n's left normal for a right wall, its right normal for a left one
    ux, uy = (ny, -nx) if P[SIDE] > 0 else (-ny, nx)
    if (bx - ax) * ux + (by - ay) * uy < 0:
        ax, ay, bx, by = bx, by, ax, ay
    return True, -c - P[DIST], -math.atan2(uy, ux), ax, ay, bx, by


@njit(cache=True)
def virtual_line(P, rho, theta, pan_rad):
    """The line seen at ``pan_rad`` as the virtual pan-0 camera sees it (``l_v = vRc l``), in the representation
    nearest ``s_d``."""
    R = base_R_camera_rows(pan_rad, P[TILT])
    R0 = base_R_camera_rows(0.0, P[TILT])
    c_t, s_t, m = math.cos(theta), math.sin(theta), -rho
    b0 = R[0] * c_t + R[1] * s_t + R[2] * m  # the line's plane normal in the base frame
    b1 = R[3] * c_t + R[4] * s_t + R[5] * m
    b2 = R[6] * c_t + R[7] * s_t + R[8] * m
    # in the virtual camera: vRc l = R0^T (R l)
    rho0, theta0 = line_scalar(R0[0] * b0 + R0[3] * b1 + R0[6] * b2, R0[1] * b0 + R0[4] * b1 + R0[7] * b2,
                                R0[2] * b0 + R0[5] * b1 + R0[8] * b2)
    return nearest_line_scalar(rho0, theta0, P[RHO_D], P[THETA_D])


@njit(cache=True)
def image_law_w(P, rho, theta, v_m_s):
    """The task law (module docstring of wall_following) for the virtual-camera line ``(rho, theta)`` at forward
    speed ``v_m_s``: ``w = -(lambda e + C L(s_d) J_v v) / (C L(s_d) J_w)``, ``e = C (s - s_d)``. Returns
    ``(w, e, C L(s) J_w, positive)``: the positivity condition at the current line (ServoTask's command)."""
    a_rho, a_theta = nearest_line_scalar(rho, theta, P[RHO_D], P[THETA_D])
    e = P[C0] * (a_rho - P[RHO_D]) + P[C1] * wrap_scalar(a_theta - P[THETA_D])
    w = (-P[LAMBDA] * e - P[CLJ_V] * v_m_s) / P[CLJ_USED]
    # L(s) J_w at the current line on the floor plane (Espiau, Chaumette and Rives 1992)
    c, s = math.cos(a_theta), math.sin(a_theta)
    A, B, Cp, D = P[PL_A], P[PL_B], P[PL_C], P[PL_D]
    lr, lt, q = (A * a_rho * c + B * a_rho * s + Cp) / D, (A * s - B * c) / D, 1.0 + a_rho * a_rho
    Lr = lr * c * P[JW0] + lr * s * P[JW1] - lr * a_rho * P[JW2] + q * s * P[JW3] - q * c * P[JW4]
    Lt = lt * c * P[JW0] + lt * s * P[JW1] - lt * a_rho * P[JW2] - a_rho * c * P[JW3] - a_rho * s * P[JW4] - P[JW5]
    clj = P[C0] * Lr + P[C1] * Lt
    return w, e, clj, clj * P[CLJ_USED] > 0


# --- the laws ----------------------------------------------------------------------------------

@njit(cache=True)
def speed(P, heading_error_rad):
    """Set speed below 45 deg of heading error, linearly to 0 at 90 deg, 0 beyond."""
    a = abs(heading_error_rad)
    return P[SPEED] * min(1.0, max(0.0, (math.pi / 2 - a) / QUARTER))


@njit(cache=True)
def room_speed(P, v_m_s, w_rad_s, y_e, psi_e):
    """The speed capped so the turn under way ends before the wall (WallFollowing.room_speed)."""
    toward = -P[SIDE] * psi_e  # > 0: heading towards the wall
    if v_m_s <= 0.0 or toward == 0.0:
        return v_m_s
    off_m = P[DIST] + y_e
    room = off_m if toward > 0 else P[ACROSS] - off_m
    if not math.isfinite(room):
        return v_m_s
    closing = (1.0 - math.cos(min(abs(toward), math.pi / 2))) / max(abs(w_rad_s), MIN_TURN_RATE_RAD_S)
    room -= P[CLEARANCE] + ROOM_BUFFER_M
    return min(v_m_s, max(room, 0.0) / closing) if closing > 1e-12 else v_m_s


@njit(cache=True)
def _approach_heading(P, y_e):
    a = P[APPROACH]
    return -min(max(P[K_Y] * y_e / P[K_PSI], -a), a)


@njit(cache=True)
def odometry_turn_rate(P, y_e, psi_e):
    """``w = -k_psi (psi_e - psi_ref)``, ``psi_ref = -sat(k_y y_e / k_psi, approach_rad)``."""
    return -P[K_PSI] * wrap_scalar(psi_e - _approach_heading(P, y_e))


@njit(cache=True)
def pan_rate(P, target_rad, pan_rad, feedforward):
    """The pan towards ``target_rad`` (clipped to its range) at the pan gain, ``feedforward`` added, rate-clipped."""
    target = min(max(target_rad, P[PAN_MIN]), P[PAN_MAX])
    rate = P[PAN_GAIN] * (target - pan_rad) + feedforward
    return min(max(rate, -P[PAN_RATE]), P[PAN_RATE])


@njit(cache=True)
def applied_rates(P, v_cmd, w_cmd, pro):
    """The ``(v, w)`` the base will apply next period (:func:`~vgnav.interfaces.motion.limited_rates`)."""
    return limited_rates(pro[V_NOW], pro[W_NOW], v_cmd, w_cmd, P[MAX_V], P[MAX_W], P[MAX_ACC], P[MAX_TACC], P[DT])


# --- the odometry-frame estimate of the wall ----------------------------------------------------

@njit(cache=True)
def _update_line_odom(P, S, y_e, psi_e, cap, dt):
    """Low-pass the wall line ``(alpha, c)`` in the odometry frame: direction ``alpha``, ``n . p = c`` on it."""
    alpha = cap[OTH_ODOM] - psi_e
    nx, ny = -math.sin(alpha), math.cos(alpha)
    d = P[DIST] + y_e
    c = nx * cap[OX_ODOM] + ny * cap[OY_ODOM] - (d if P[SIDE] > 0 else -d)
    if S[HAS_ODOM] == 0.0 or abs(psi_e) > math.radians(20.0):
        S[HAS_ODOM], S[ALPHA], S[C_ODOM] = 1.0, alpha, c
        return
    k = min(1.0, dt / P[FILTER_T])
    a0, c0 = S[ALPHA], S[C_ODOM]
    S[ALPHA], S[C_ODOM] = a0 + k * wrap_scalar(alpha - a0), c0 + k * (c - c0)


@njit(cache=True)
def errors_from_odometry(P, S, pro):
    """``(y_e, psi_e, alpha, x, y)``: the errors against the odometry-frame wall line, and the odometry position."""
    alpha, c = S[ALPHA], S[C_ODOM]
    nx, ny = -math.sin(alpha), math.cos(alpha)
    x, y = pro[OX_ODOM], pro[OY_ODOM]
    d = (nx * x + ny * y - c) if P[SIDE] > 0 else (c - (nx * x + ny * y))
    return d - P[DIST], wrap_scalar(pro[OTH_ODOM] - alpha), alpha, x, y


@njit(cache=True)
def _along(S, bx, by, pro):
    """Coordinate along the odometry-frame wall direction of a base-frame point."""
    c, s = math.cos(pro[OTH_ODOM]), math.sin(pro[OTH_ODOM])
    qx, qy = c * bx - s * by + pro[OX_ODOM], s * bx + c * by + pro[OY_ODOM]
    return qx * math.cos(S[ALPHA]) + qy * math.sin(S[ALPHA])


@njit(cache=True)
def _is_true_end(P, line, q1x, q1y, pan_rad):
    """Whether the far end of the visible line is the wall's end, not a cut by the image border or the range."""
    R = base_R_camera_rows(pan_rad, P[TILT])
    ax, ay = _floor_point(R, line[3], line[4], P[OX], P[OY], P[OZ])
    bx, by = _floor_point(R, line[5], line[6], P[OX], P[OY], P[OZ])
    j = 0 if math.hypot(ax - q1x, ay - q1y) <= math.hypot(bx - q1x, by - q1y) else 1
    u, v = line[7 + 2 * j], line[8 + 2 * j]
    if min(u, P[WIDTH] - u, v, P[HEIGHT] - v) <= 2.0:
        return False
    dx, dy, dz = q1x - P[OX], q1y - P[OY], -P[OZ]
    return math.sqrt(dx * dx + dy * dy + dz * dz) < P[MAX_RANGE] - 0.1


# --- the tick ------------------------------------------------------------------------------------

@njit(cache=True)
def _command(out, v, w, rate):
    out[O_V], out[O_W], out[O_PAN] = v, w, rate


@njit(cache=True)
def _search(plan, plan_params, pro, out):
    """The sweep while the line is out of view (:class:`~vgnav.strategies.search.PanSearch`'s step)."""
    out[O_KIND] = KIND_SEARCH
    going_on, setpoint, base_w = plan_look(plan, plan_params, pro[T], pro[PAN], pro[W_NOW])
    if not going_on:
        out[O_STATUS], out[O_REASON] = FAILED, SEARCH_GAVE_UP
        _command(out, 0.0, 0.0, 0.0)
        return
    _command(out, 0.0, base_w, pan_rate_towards(setpoint, pro[PAN], pro[W_NOW], plan_params[GAIN],
                                                 plan_params[RATE]))


@njit(cache=True)
def _finish(P, S, pro, cap, line, present, out):
    """Drive on odometry along the estimated wall line to ``stop_before_m`` before its end, then stop."""
    out[O_KIND] = KIND_FINISHING
    if present:
        ok, _, _, q0x, q0y, q1x, q1y = relative_pose(P, line[1], line[2], line[3], line[4], line[5], line[6],
                                                     cap[PAN])
        if ok and math.hypot(q1x - q0x, q1y - q0y) < 2 * P[END_LEN]:
            S[END_S] = 0.8 * S[END_S] + 0.2 * _along(S, q1x, q1y, cap)  # refine the end while in view
    y_e, psi_e, alpha, x, y = errors_from_odometry(P, S, pro)
    remaining = S[END_S] - P[STOP_BEFORE] - (x * math.cos(alpha) + y * math.sin(alpha))
    out[O_Y], out[O_PSI], out[O_REMAIN] = y_e, psi_e, remaining
    decel = 0.8 * P[MAX_ACC]
    v = math.copysign(min(P[SPEED], math.sqrt(2 * decel * abs(remaining))), remaining)
    if abs(remaining) <= 0.005 or (remaining < 0 and pro[V_NOW] > 1e-6):
        v = 0.0  # arrived, or still running on: stop first
        if abs(remaining) <= 0.005 and abs(pro[V_NOW]) < 1e-6:
            out[O_STATUS] = SUCCEEDED
            _command(out, 0.0, 0.0, 0.0)
            return
    w = odometry_turn_rate(P, y_e, psi_e) if v > 0 else 0.0
    _command(out, v, w, pan_rate(P, 0.0, pro[PAN], 0.0))


@njit(cache=True)
def wall_following_tick(P, S, plan, plan_params, pro, cap, line, has_pending, out):
    """One tick of :meth:`WallFollowing.update <vgnav.strategies.wall_following.WallFollowing.update>` but the
    bridge across a doorway gap (the caller's): ``state``, ``plan`` updated in place, the step in ``out``."""
    out[:] = 0.0
    out[O_REMAIN] = math.nan
    dt = P[DT]
    if math.isnan(S[START_TRAVEL]):
        S[START_TRAVEL] = pro[TRAVEL]
    present = line[0] != 0.0
    if S[PHASE] == FINISHING:
        _finish(P, S, pro, cap, line, present, out)
        return
    searching = pro[T] - S[LAST_SEEN] >= P[LOST_AFTER]
    length_px = math.hypot(line[9] - line[7], line[10] - line[8]) if present else 0.0
    if present and searching and length_px < P[MIN_PX]:
        present = False  # a sliver at the image's edge is not enough to find the wall by: search on
    if not present:
        if not searching:
            # a brief loss: keep turning as commanded; keep driving only if aligned and settled on the wall
            settled = S[LAST_SEEN] - S[SEEN_SINCE] >= P[LOST_AFTER]
            v = S[CMD_V] if abs(S[LAST_PSI]) < QUARTER and settled else 0.0
            out[O_KIND] = KIND_COASTING
            _command(out, v, S[CMD_W], S[CMD_PAN])
            return
        _search(plan, plan_params, pro, out)
        return
    ok, y_e, psi_e, q0x, q0y, q1x, q1y = relative_pose(P, line[1], line[2], line[3], line[4], line[5], line[6],
                                                       cap[PAN])
    if not ok:  # only the horizon of the line is in view: keep searching
        _search(plan, plan_params, pro, out)
        return
    plan[STARTED] = 0.0
    out[O_SEEN] = 1.0
    if searching:
        S[SEEN_SINCE] = pro[T]
    S[LAST_SEEN] = pro[T]
    s_rho, s_theta = virtual_line(P, line[1], line[2], cap[PAN])
    if S[HAS_SF] == 0.0 or abs(psi_e) > QUARTER:
        S[HAS_SF], S[SF_RHO], S[SF_THETA] = 1.0, s_rho, s_theta
    else:
        k = min(1.0, dt / P[ERR_FILTER])
        r0, t0 = S[SF_RHO], S[SF_THETA]
        S[SF_RHO], S[SF_THETA] = r0 + k * (s_rho - r0), t0 + k * wrap_scalar(s_theta - t0)
    reliable = length_px >= P[MIN_PX] or S[HAS_ODOM] == 0.0
    saturated = abs(P[K_Y] * y_e / P[K_PSI]) > P[APPROACH]
    servo, positive, w_img = False, False, 0.0
    if reliable and not saturated and abs(psi_e) < P[IMG_HEAD_LIM]:
        v = speed(P, psi_e)
        w_img, task_e, clj, positive = image_law_w(P, S[SF_RHO], S[SF_THETA], v)
        servo = True
        out[O_SERVO], out[O_TASK_E], out[O_CLJ], out[O_POS] = 1.0, task_e, clj, 1.0 if positive else 0.0
    y_s, psi_s = y_e, psi_e  # the errors the speed is capped by
    if servo and positive:
        w, steer = w_img, STEER_IMAGE
    elif reliable or saturated:
        # far from aligned, or far off the line: steer on the pose estimate, heading for the line
        w, steer = odometry_turn_rate(P, y_e, psi_e), STEER_POSE
        v = P[SPEED] * max(0.0, 1.0 - abs(wrap_scalar(psi_e - _approach_heading(P, y_e))) / QUARTER)
    else:  # too short a line to steer on: hold the wall estimated in the odometry frame
        y_s, psi_s, _, _, _ = errors_from_odometry(P, S, pro)
        w, steer = odometry_turn_rate(P, y_s, psi_s), STEER_ODOMETRY
        v = speed(P, psi_e)
    w = min(max(w, -P[MAX_W]), P[MAX_W])
    v = room_speed(P, v, w, y_s, psi_s)
    if reliable:
        _update_line_odom(P, S, y_e, psi_e, cap, dt)
    # look along the wall: pan -> -psi_e, with the base's turn (as it will be applied) fed forward
    _, w_applied = applied_rates(P, v, w, pro)
    look = -psi_e if steer != STEER_POSE else -psi_e - P[SIDE] * QUARTER
    if abs(y_e) > P[CONVERGED]:  # while off the line, keep its visible part in the image
        mx, my = 0.5 * (q0x + q1x), 0.5 * (q0y + q1y)
        keep = 0.5 * P[HFOV] - math.radians(10.0)
        seen_at = math.atan2(my, mx)
        off = wrap_scalar(look - seen_at)
        look = seen_at + (off if abs(off) <= keep else math.copysign(keep, off))
    rate = pan_rate(P, look, pro[PAN], -w_applied)
    S[LAST_PSI] = psi_e
    out[O_KIND], out[O_STEER], out[O_Y], out[O_PSI] = KIND_FOLLOWING, steer, y_e, psi_e
    out[O_ERHO], out[O_ETH], out[O_LEN] = S[SF_RHO] - P[RHO_D], wrap_scalar(S[SF_THETA] - P[THETA_D]), length_px

    visible_m = math.hypot(q1x - q0x, q1y - q0y)
    if (visible_m < P[END_LEN] and abs(psi_e) < math.radians(10.0) and q1x > 0
            and _is_true_end(P, line, q1x, q1y, cap[PAN])):
        if has_pending:  # a doorway gap: the line goes on with the next wall (the caller's)
            out[O_END_PASSED] = 1.0
            S[CMD_V], S[CMD_W], S[CMD_PAN] = v, w, rate
            _command(out, v, w, rate)
            return
        S[END_S] = _along(S, q1x, q1y, cap)
        remaining = S[END_S] - P[STOP_BEFORE] - _along(S, 0.0, 0.0, pro)
        out[O_END_DET] = 1.0
        if remaining < -P[MAX_BACK]:  # the end came into view too late to stop where asked
            out[O_REMAIN], out[O_STATUS], out[O_REASON] = remaining, FAILED, STOP_POINT_PASSED
            _command(out, 0.0, 0.0, 0.0)
            return
        S[PHASE] = FINISHING
        out[O_FROM_FOLLOWING] = 1.0
        _finish(P, S, pro, cap, line, True, out)
        return
    if pro[TRAVEL] - S[START_TRAVEL] > P[NOT_CONV] and abs(y_e) > 0.1:
        out[O_STATUS], out[O_REASON] = FAILED, NOT_CONVERGING
        _command(out, 0.0, 0.0, 0.0)
        return
    S[CMD_V], S[CMD_W], S[CMD_PAN] = v, w, rate
    _command(out, v, w, rate)
    if rate != 0:
        plan[DIRECTION] = math.copysign(1.0, rate)  # the next search looks the way the pan last turned
