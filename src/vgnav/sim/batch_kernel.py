"""One episode of a wall-following batch, compiled (numba): :mod:`vgnav.sim.batch`'s closed loop.

Each tick as the one closed loop of a single run (:func:`~vgnav.processes.loop.run_process` on the simulated body:
:mod:`vgnav.sim.body`): the true state recorded, the disc's clearance logged and the safety monitor's stop
(``too_close``), the camera's frame of the attended wall, the proprioception (from the encoders), the strategy's tick, then the command
held by the safety monitor (:mod:`vgnav.sim.safety`, compiled) and applied for a frame. Its arguments are records (numpy structured scalars, their fields by name): the strategy's (its constants, state,
search plan and search parameters: :mod:`vgnav.strategies.wall_records`), the :data:`SCENE` (the attended wall, the
camera, the robot's disc and limits), the obstacles' edges, the start, the noise, and the :data:`OUTCOME` it fills.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.geometry.occlusion_kernel import distance_and_inside
from vgnav.perception.sight_kernel import floor_stretch_image, line_of_pixels, longest_unoccluded, visible_wall_part
from vgnav.platform.kernels import camera_pose_into
from vgnav.sim.robot import LIMITS
from vgnav.sim.robot_kernel import base_step, odometry
from vgnav.sim.safety import HOLD_MAX_S
from vgnav.sim.safety_kernel import braking_reach, held, probe_point
from vgnav.strategies.wall_following_kernel import wall_following_tick
from vgnav.strategies.wall_records import StepStatus
from vgnav.sim.wheels import ENC_THETA, ENC_X, ENC_Y

__all__ = ["SCENE", "OUTCOME", "TIMEOUT", "TOO_CLOSE", "episode"]

TIMEOUT = 4  # the batch's reason codes beyond the strategy's (StepReason): max_time_s ran out,
TOO_CLOSE = 5  # the safety monitor stopped the robot, or held it too long

SCENE = np.dtype([
    # the attended wall: its ends, length, direction, and the inset of the sight lines off it into the room
    ("wall_start", "f8", (2,)), ("wall_end", "f8", (2,)), ("wall_length_m", "f8"), ("wall_direction", "f8", (2,)),
    ("wall_inset", "f8", (2,)),
    # the camera: the image's normalized bounds, the intrinsics, its range, the sight's occlusion sampling
    ("bounds", "f8", (4,)), ("fx_px", "f8"), ("fy_px", "f8"), ("cx_px", "f8"), ("cy_px", "f8"),
    ("max_range_m", "f8"), ("occlusion_step_m", "f8"), ("refine_tol_m", "f8"),
    ("tilt_rad", "f8"), ("offset_m", "f8", (3,)), ("pan_offset_rad", "f8"),  # the true camera's tilt, offset, pan zero
    # the robot
    ("radius_m", "f8"), ("limits", LIMITS), ("frame_period_s", "f8"), ("max_ticks", "i8"),
    ("safety_margin_m", "f8"),           # the safety monitor's margin
])
"""What an episode sees of its world (:func:`~vgnav.sim.batch.run_wall_following_batch` fills it)."""

OUTCOME = np.dtype([
    ("status", "i8"), ("reason", "i8"),  # StepStatus and StepReason (or TIMEOUT)
    ("steps", "i8"),                     # control ticks that commanded the robot
    ("x_m", "f8"), ("y_m", "f8"), ("theta_rad", "f8"), ("travel_m", "f8"),
    ("min_clearance_m", "f8"), ("contacts", "i8"), ("rows", "i8"),
])
"""How an episode ended, and the rows of its trajectory it wrote."""


@njit(cache=True)
def _clearance(x, y, edges, boundary, radius):
    """The disc's clearance from the walls (m; negative inside a wall), as the contact log records it."""
    d, inside = distance_and_inside(x, y, edges, boundary)
    return (d if inside or d == 0.0 else -d) - radius


@njit(cache=True)
def _camera_frames(scene, x, y, theta, pan, wTc, cTw):
    """``wTc`` and its inverse ``cTw`` (written in place) of the camera at the base pose and pan."""
    o = scene.offset_m
    camera_pose_into(wTc, x, y, theta, pan + scene.pan_offset_rad, scene.tilt_rad, o[0], o[1], o[2])
    for i in range(3):
        for j in range(3):
            cTw[i, j] = wTc[j, i]
    for i in range(3):
        cTw[i, 3] = -(wTc[0, i] * wTc[0, 3] + wTc[1, i] * wTc[1, 3] + wTc[2, i] * wTc[2, 3])
    cTw[3, 0], cTw[3, 1], cTw[3, 2], cTw[3, 3] = 0.0, 0.0, 0.0, 1.0


@njit(cache=True)
def _see_wall(scene, edges, wTc, cTw, sigma, rng, line):
    """The geometric sensor's frame of the attended wall into the ``line`` record: its visible part, the longest
    run of it clear of the obstacles, its image, pixel noise on its ends (in the single sensor's order of draws)
    and the line through them."""
    line.seen = False
    s, e, u, n = scene.wall_start, scene.wall_end, scene.wall_direction, scene.wall_inset
    t0, t1 = visible_wall_part(cTw, s[0], s[1], e[0], e[1], scene.wall_length_m, wTc[0, 3], wTc[1, 3], wTc[2, 3],
                               scene.bounds, 1e-3, scene.max_range_m)
    if math.isnan(t0):
        return
    ok, t0, t1 = longest_unoccluded(wTc[0, 3], wTc[1, 3], s[0], s[1], u[0], u[1], n[0], n[1], t0, t1, edges,
                                    scene.occlusion_step_m, scene.refine_tol_m)
    if not ok:
        return
    uv, xy = line.ends_uv, line.ends_xy
    rho, theta = floor_stretch_image(cTw, s[0], s[1], u[0], u[1], t0, t1, scene.fx_px, scene.fy_px, scene.cx_px,
                                     scene.cy_px, uv, xy)
    if sigma > 0:  # the four ends' noise in the order of the single sensor's (2, 2) draw
        for i in range(2):
            for j in range(2):
                uv[i, j] += rng.normal(0.0, sigma)
        rho, theta = line_of_pixels(uv, scene.fx_px, scene.fy_px, scene.cx_px, scene.cy_px, xy)
    line.seen, line.rho, line.theta_rad = True, rho, theta


@njit(cache=True)
def _write_row(rows, outcome, t, x, y, theta, pan):
    if rows.shape[0] > 0:
        k = outcome.rows
        rows[k, 0], rows[k, 1], rows[k, 2], rows[k, 3], rows[k, 4] = t, x, y, theta, pan
        outcome.rows = k + 1


@njit(cache=True)
def _held_speed(scene, edges, boundary, x, y, theta, v_now, v_cmd, w_cmd, clearance):
    """The safety monitor's speed command (:func:`~vgnav.sim.body.held_speed`, its laws compiled)."""
    if v_cmd == 0.0:
        return 0.0
    lim = scene.limits
    v, reach = braking_reach(v_cmd, v_now, lim.max_speed_m_s, lim.max_accel_m_s2, scene.frame_period_s)
    if clearance - reach >= scene.safety_margin_m:  # no wall within reach: nothing to check
        return v_cmd
    px, py = probe_point(x, y, theta, v, w_cmd, reach)
    return held(v_cmd, _clearance(px, py, edges, boundary, scene.radius_m), clearance, scene.safety_margin_m)


@njit(cache=True)
def episode(strategy, scene, edges, boundary, start, sigma, rng, rows, scratch, outcome, wheels):
    """One episode to its end (the single run's loop, module docstring) from ``start = (x, y, theta)``:
    ``strategy`` the records ``(constants, state, plan, search)``, ``scratch`` the records ``(line, proprio,
    step)`` it writes each tick, ``rows`` (max_ticks + 2, 5) filled when it has rows, ``outcome`` filled;
    ``wheels`` the run's wheels as :func:`~vgnav.sim.robot_kernel.base_step` takes them: ``(motion, encoders,
    sills, rng_right, rng_left, rng_sills)``, the encoders starting at ``start``."""
    P, S, plan, search = strategy
    line, pro, out = scratch
    motion, enc, sills, rng_r, rng_l, rng_sill = wheels
    dt = scene.frame_period_s
    x, y, theta = start
    x0, y0, th0 = x, y, theta
    pan, v, w, t, travel, held_s = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    touching = False
    wTc, cTw = np.empty((4, 4)), np.empty((4, 4))
    outcome.status, outcome.reason, outcome.steps, outcome.rows = StepStatus.FAILED, TIMEOUT, 0, 0
    outcome.min_clearance_m, outcome.contacts = math.inf, 0
    for _ in range(scene.max_ticks + 1):
        _write_row(rows, outcome, t, x, y, theta, pan)
        clearance = _clearance(x, y, edges, boundary, scene.radius_m)  # the contact log
        outcome.min_clearance_m = min(outcome.min_clearance_m, clearance)
        if clearance < 0 and not touching:
            outcome.contacts += 1
        touching = clearance < 0
        if clearance < scene.safety_margin_m:  # the safety monitor's stop
            outcome.reason = TOO_CLOSE
            break
        _camera_frames(scene, x, y, theta, pan, wTc, cTw)
        _see_wall(scene, edges, wTc, cTw, sigma, rng, line)
        # proprioception: odometry from the start, the pan encoder, the applied speeds
        pro.odom_x_m, pro.odom_y_m = odometry(x0, y0, th0, enc[ENC_X], enc[ENC_Y])  # the encoders'
        pro.t_s, pro.odom_theta_rad, pro.pan_rad, pro.v_m_s, pro.w_rad_s, pro.travel_m = t, enc[ENC_THETA] - th0, \
            pan, v, w, travel
        wall_following_tick(P, S, plan, search, pro, pro, line, False, out)
        if out.status != StepStatus.RUNNING:
            outcome.status, outcome.reason = out.status, out.reason
            break
        outcome.steps += 1
        v_held = _held_speed(scene, edges, boundary, x, y, theta, v, out.v_m_s, out.w_rad_s, clearance)
        held_s = held_s + dt if v_held != out.v_m_s else 0.0
        if held_s > HOLD_MAX_S:  # commanded on into the wall: refused
            outcome.reason = TOO_CLOSE
            break
        x, y, theta, pan, _, v, w = base_step(x, y, theta, pan, v, w, v_held, out.w_rad_s, out.pan_rate_rad_s,
                                              scene.limits, dt, motion, enc, sills, rng_r, rng_l, rng_sill)
        t += dt
        travel += abs(v) * dt
    else:
        _write_row(rows, outcome, t, x, y, theta, pan)
    outcome.x_m, outcome.y_m, outcome.theta_rad, outcome.travel_m = x, y, theta, travel
