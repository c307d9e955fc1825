"""The sonar ring's echoes, compiled (numba): a fan of rays per beam cast against the obstacle pieces.

:mod:`vgnav.sim.sonar` states the ring (its mounts, its constants, the sensor that holds a reading); this module is
its loops. A beam's cone is sampled by ``n_rays`` rays from its transducer, at ``beam_rad * (k / (n_rays - 1) -
1/2)`` from its axis (``k = 0 .. n_rays - 1``, the cone's edges included). Each ray meets the nearest piece at range
``t`` (m, from the transducer: :func:`vgnav.sim.raycast_kernel._hit`, the renderer's ray-segment law) at incidence
``i``, the angle between the ray ``q`` and the piece's normal ``n``: ``cos i = |q . n| = |q x (b - a)| / |b - a|``.
The nearest piece occludes whatever lies behind it; it echoes when ``i <= max_incidence_rad`` (a smooth wall met
more obliquely reflects the pulse away) and ``min_range_m <= t <= max_range_m`` (nearer, the echo returns while
the transducer still rings; farther, it is too weak). The beam reads the shortest echo of its rays, plus its noise
``noise_m * z`` (``z`` a standard normal draw): ``inf`` when no ray echoes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.sim.raycast_kernel import _hit

__all__ = ["sonar_ranges", "beam_range", "clearance_from_echoes"]


@njit(cache=True)
def _near_edges(x, y, reach_m, edges):
    """The indices of the pieces whose bounding box meets the square of half-side ``reach_m`` about (x, y)."""
    keep = np.empty(edges.shape[0], np.int64)
    m = 0
    for k in range(edges.shape[0]):
        ax, ay, bx, by = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
        if max(ax, bx) < x - reach_m or min(ax, bx) > x + reach_m:
            continue
        if max(ay, by) < y - reach_m or min(ay, by) > y + reach_m:
            continue
        keep[m] = k
        m += 1
    return keep[:m]


@njit(cache=True)
def _ray_echo(ex, ey, qx, qy, edges, near, cos_max_incidence, min_range_m, max_range_m):
    """The range (m) of the echo along the unit ray (qx, qy) from (ex, ey): the nearest piece of ``edges[near]``,
    if met at ``cos i >= cos_max_incidence`` within ``[min_range_m, max_range_m]``; else ``inf``."""
    best_t, best_cos = math.inf, 0.0
    for j in range(near.shape[0]):
        k = near[j]
        ax, ay, bx, by = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
        t = _hit(ex, ey, qx, qy, ax, ay, bx, by)
        if t == math.inf or t > best_t:
            continue
        abx, aby = bx - ax, by - ay
        cos_i = abs(qx * aby - qy * abx) / max(math.hypot(abx, aby), 1e-300)
        if t < best_t or cos_i > best_cos:  # at a corner (a tie) the squarer piece answers
            best_t, best_cos = t, cos_i
    if best_cos >= cos_max_incidence and min_range_m <= best_t <= max_range_m:
        return best_t
    return math.inf


@njit(cache=True)
def beam_range(ex, ey, axis_rad, edges, near, beam_rad, n_rays, max_incidence_rad, min_range_m, max_range_m):
    """The noiseless reading (m, ``inf`` for none) of the beam from (ex, ey) along the world bearing ``axis_rad``:
    the shortest echo of its ``n_rays`` rays across the cone ``beam_rad`` wide (module docstring)."""
    cos_max = math.cos(max_incidence_rad)
    first, step = (-0.5 * beam_rad, beam_rad / (n_rays - 1)) if n_rays > 1 else (0.0, 0.0)
    best = math.inf
    for k in range(n_rays):
        a = axis_rad + first + step * k
        r = _ray_echo(ex, ey, math.cos(a), math.sin(a), edges, near, cos_max, min_range_m, max_range_m)
        best = min(best, r)
    return best


@njit(cache=True)
def sonar_ranges(x, y, theta, mounts, edges, noise, noise_m, beam_rad, n_rays, max_incidence_rad, min_range_m,
                 max_range_m, out):
    """The ring's readings (m) into ``out`` (n,), ``inf`` where a beam has no echo, for the robot at (x, y) heading
    ``theta`` (rad): transducer ``i`` at ``mounts[i] = (x_r, y_r, bearing_r)`` in the robot frame (x forward,
    y left), so at ``(x, y) + R(theta) (x_r, y_r)`` facing ``theta + bearing_r``; ``noise`` (n,) standard normal
    draws scaled by ``noise_m`` and added to the beams that echo. ``edges`` (M, 4): the pieces (x0, y0, x1, y1)."""
    c, s = math.cos(theta), math.sin(theta)
    reach = max_range_m
    for i in range(mounts.shape[0]):
        reach = max(reach, math.hypot(mounts[i, 0], mounts[i, 1]) + max_range_m)
    near = _near_edges(x, y, reach, edges)
    for i in range(mounts.shape[0]):
        ex = x + c * mounts[i, 0] - s * mounts[i, 1]
        ey = y + s * mounts[i, 0] + c * mounts[i, 1]
        r = beam_range(ex, ey, theta + mounts[i, 2], edges, near, beam_rad, n_rays, max_incidence_rad,
                       min_range_m, max_range_m)
        out[i] = r + noise_m * noise[i] if r < math.inf else math.inf
    return out


@njit(cache=True)
def clearance_from_echoes(echo_xy, probe_dx, probe_dy, radius_m):
    """The clearance (m) the echoes give the disc of ``radius_m`` centred at (probe_dx, probe_dy), in the frame of
    the echo points ``echo_xy`` (m, 2): ``min_j |echo_j - probe| - radius_m``; ``inf`` without echoes."""
    best = math.inf
    for j in range(echo_xy.shape[0]):
        best = min(best, math.hypot(echo_xy[j, 0] - probe_dx, echo_xy[j, 1] - probe_dy))
    return best - radius_m
