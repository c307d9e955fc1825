"""One episode of a wall-following batch, compiled (numba): :mod:`vgnav.sim.batch`'s closed loop."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.geometry.occlusion_kernel import distance_and_inside
from vgnav.perception.sight_kernel import floor_stretch_image, line_of_pixels, longest_unoccluded, visible_wall_part
from vgnav.platform.kernels import camera_pose_into
from vgnav.sim.robot_kernel import base_step, odometry
from vgnav.strategies import wall_following_kernel as kernel

__all__ = ["TIMEOUT", "episode"]

TIMEOUT = 4.0  # the batch's status code beyond the strategy's reasons: max_time_s ran out


@njit(cache=True)
def episode(P, S, plan, plan_params, x, y, theta, limits, wall, sx, sy, dx, dy, ox, oy, edges,
             boundary, bounds, max_range, step_m, tol_m, fx, fy, cx, cy, radius, tilt, cam, n_max, sigma, rng,
             rows):
    """One episode to its end (run_episode's loop); ``rows`` (n_max + 2, 5) filled when it has rows. Returns
    ``(status, reason, steps, x, y, theta, travel, min_clearance, contacts, rows_written)``."""
    dt = P[kernel.DT]
    x0, y0, th0 = x, y, theta
    pan, v, w, t, travel = 0.0, 0.0, 0.0, 0.0, 0.0
    min_clear, contacts, touching = math.inf, 0, False
    line = np.zeros(kernel.LINE_SIZE)
    pro = np.empty(kernel.PRO_SIZE)
    out = np.zeros(kernel.O_SIZE)
    uv, xy = np.empty((2, 2)), np.empty((2, 2))
    wTc, cTw = np.empty((4, 4)), np.empty((4, 4))
    record = rows.shape[0] > 0
    status, reason, steps, written = kernel.FAILED, TIMEOUT, 0, 0
    for _ in range(n_max + 1):
        if record:
            rows[written, 0], rows[written, 1], rows[written, 2], rows[written, 3], rows[written, 4] = t, x, y, theta, pan
            written += 1
        # the contact log: the disc's clearance (negative inside a wall)
        d, inside = distance_and_inside(x, y, edges, boundary)
        clearance = (d if inside or d == 0.0 else -d) - radius
        min_clear = min(min_clear, clearance)
        if clearance < 0 and not touching:
            contacts += 1
        touching = clearance < 0
        # the sensor's frame of the wall
        camera_pose_into(wTc, x, y, theta, pan, tilt, cam[0], cam[1], cam[2])
        for i in range(3):
            for j in range(3):
                cTw[i, j] = wTc[j, i]
        for i in range(3):
            cTw[i, 3] = -(wTc[0, i] * wTc[0, 3] + wTc[1, i] * wTc[1, 3] + wTc[2, i] * wTc[2, 3])
        cTw[3, 0], cTw[3, 1], cTw[3, 2], cTw[3, 3] = 0.0, 0.0, 0.0, 1.0
        line[0] = 0.0
        t0, t1 = visible_wall_part(cTw, wall[0], wall[1], wall[2], wall[3], wall[4], wTc[0, 3], wTc[1, 3], wTc[2, 3],
                                   bounds, 1e-3, max_range)
        if not math.isnan(t0):
            ok, t0, t1 = longest_unoccluded(wTc[0, 3], wTc[1, 3], sx, sy, dx, dy, ox, oy, t0, t1, edges, step_m, tol_m)
            if ok:
                rho, th_line = floor_stretch_image(cTw, sx, sy, dx, dy, t0, t1, fx, fy, cx, cy, uv, xy)
                if sigma > 0:  # the four ends' noise in the order of the single sensor's (2, 2) draw
                    for i in range(2):
                        for j in range(2):
                            uv[i, j] += rng.normal(0.0, sigma)
                    rho, th_line = line_of_pixels(uv, fx, fy, cx, cy, xy)
                line[0], line[1], line[2] = 1.0, rho, th_line
                line[3], line[4], line[5], line[6] = xy[0, 0], xy[0, 1], xy[1, 0], xy[1, 1]
                line[7], line[8], line[9], line[10] = uv[0, 0], uv[0, 1], uv[1, 0], uv[1, 1]
        # proprioception: odometry from the start, the pan encoder, the applied speeds
        odom_x, odom_y = odometry(x0, y0, th0, x, y)
        pro[0], pro[1], pro[2], pro[3], pro[4], pro[5], pro[6], pro[7] = t, odom_x, odom_y, theta - th0, pan, v, w, \
            travel
        kernel.wall_following_tick(P, S, plan, plan_params, pro, pro, line, False, out)
        if out[kernel.O_STATUS] != kernel.RUNNING:
            status, reason = out[kernel.O_STATUS], out[kernel.O_REASON]
            break
        steps += 1
        x, y, theta, pan, _, v, w = base_step(x, y, theta, pan, v, w, out[kernel.O_V], out[kernel.O_W],
                                              out[kernel.O_PAN], limits, dt)
        t += dt
        travel += abs(v) * dt
    else:
        if record:
            rows[written, 0], rows[written, 1], rows[written, 2], rows[written, 3], rows[written, 4] = t, x, y, theta, pan
            written += 1
    return status, reason, steps, x, y, theta, travel, min_clear, contacts, written
