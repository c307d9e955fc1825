"""The sonar ring's echoes, compiled (numba): a fan of rays per beam cast against the obstacle pieces, and the
diffraction echoes of their convex corners.

:mod:`vgnav.sim.sonar` states the ring (its mounts, its constants, the sensor that holds a reading); this module is
its loops. A beam from the transducer ``e`` along the unit axis ``u`` hears two kinds of echo:

- specular (:func:`specular_range`): its cone is sampled by ``n_rays`` rays at ``beam_rad * (k / (n_rays - 1) -
  1/2)`` from its axis (``k = 0 .. n_rays - 1``, the cone's edges included). Each ray meets the nearest piece at
  range ``t`` (m, from the transducer: :func:`vgnav.sim.raycast_kernel._hit`, the renderer's ray-segment law) at
  incidence ``i``, the angle between the ray ``q`` and the piece's normal ``n``: ``cos i = |q . n| = |q x (b - a)|
  / |b - a|``. The nearest piece occludes whatever lies behind it; it echoes when ``i <= max_incidence_rad`` (a
  smooth wall met more obliquely reflects the pulse away) and ``min_range_m <= t <= max_range_m`` (nearer, the echo
  returns while the transducer still rings; farther, it is too weak);
- diffraction (:func:`corner_range`): an end point ``v`` of the pieces (a vertex of the free space's boundary or a
  panel's end) echoes at ``d = |v - e|`` when it lies in the cone (``(v - e) . u >= d cos(beam_rad / 2)``), at
  ``min_range_m <= d <= corner_range_m`` (a weak echo, heard near only), in sight (no piece crosses the path
  nearer than ``d - _VERTEX_TOL_M``: the pieces that end at ``v`` meet it at ``d``) and is convex seen from ``e``:
  the free wedge at ``v`` that holds the direction ``e - v``, between the nearest pieces leaving ``v`` either
  side of it, is wider than ``pi + _FLAT_TOL_RAD`` (a door post, a pillar's edge, a panel's end: an edge that
  diffracts; a reflex corner, whose nearest point is on a face, and a vertex on a straight wall do not).

The beam reads the nearest echo of either kind, plus its noise ``noise_m * z`` (``z`` a standard normal draw):
``inf`` when none.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.sim.raycast_kernel import _hit

__all__ = ["sonar_ranges", "specular_range", "corner_range", "clearance_from_echoes"]

_VERTEX_TOL_M = 1e-6  # a piece passing this near a vertex ends at it or runs through it
_FLAT_TOL_RAD = 1e-3  # a free wedge within this of a straight angle is a straight wall, no edge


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
def specular_range(ex, ey, axis_rad, edges, near, beam_rad, n_rays, max_incidence_rad, min_range_m, max_range_m):
    """The beam's nearest specular echo (m, ``inf`` for none), from (ex, ey) along the world bearing ``axis_rad``:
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
def _free_wedge_rad(vx, vy, ux, uy, edges, near):
    """The angle (rad, at most 2 pi) of the free wedge at the vertex (vx, vy) that holds the unit direction
    (ux, uy): from the nearest piece leaving (vx, vy) clockwise of it to the nearest counter-clockwise. A piece
    leaves the vertex toward each of its ends farther than ``_VERTEX_TOL_M`` when it passes within that of it."""
    base = math.atan2(uy, ux)
    ccw, cw = 2.0 * math.pi, 2.0 * math.pi
    for j in range(near.shape[0]):
        k = near[j]
        ax, ay, bx, by = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
        abx, aby = bx - ax, by - ay
        s = min(max(((vx - ax) * abx + (vy - ay) * aby) / max(abx * abx + aby * aby, 1e-300), 0.0), 1.0)
        if math.hypot(ax + s * abx - vx, ay + s * aby - vy) > _VERTEX_TOL_M:
            continue
        for ox, oy in ((ax, ay), (bx, by)):
            if math.hypot(ox - vx, oy - vy) > _VERTEX_TOL_M:
                d = (math.atan2(oy - vy, ox - vx) - base) % (2.0 * math.pi)
                ccw, cw = min(ccw, d), min(cw, 2.0 * math.pi - d)
    return min(ccw + cw, 2.0 * math.pi)


@njit(cache=True)
def _in_sight(ex, ey, vx, vy, d, edges, near):
    """Whether no piece of ``edges[near]`` crosses the path from (ex, ey) to (vx, vy), ``d`` (m) long, nearer than
    ``d - _VERTEX_TOL_M`` (the pieces that end at, or pass through, the point meet it at ``d``)."""
    qx, qy = (vx - ex) / d, (vy - ey) / d
    for j in range(near.shape[0]):
        k = near[j]
        if _hit(ex, ey, qx, qy, edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]) < d - _VERTEX_TOL_M:
            return False
    return True


@njit(cache=True)
def corner_range(ex, ey, axis_rad, edges, near, beam_rad, min_range_m, corner_range_m, ox, oy):
    """The beam's nearest diffraction echo (m, ``inf`` for none), from (ex, ey) along the world bearing
    ``axis_rad``: the nearest end point ``v`` of the pieces ``edges[near]`` (all those within ``corner_range_m`` of
    the transducer) in the cone as the ring's centre ``o`` sees it (``angle(axis, v - o) <= beam_rad / 2``: a near
    corner's weak echo reaches the transducer off its main lobe, so that the ring, whose beams are 22.5 deg apart,
    hears a corner at any bearing), at ``min_range_m <= d = |v - e| <= corner_range_m``, in sight of the transducer
    and convex seen from it (module docstring)."""
    cx, cy = math.cos(axis_rad), math.sin(axis_rad)
    cos_half = math.cos(0.5 * beam_rad)
    best = math.inf
    for j in range(near.shape[0]):
        k = near[j]
        for vx, vy in ((edges[k, 0], edges[k, 1]), (edges[k, 2], edges[k, 3])):
            dx, dy = vx - ex, vy - ey
            d = math.hypot(dx, dy)
            qx, qy = vx - ox, vy - oy
            if d < min_range_m or d > corner_range_m or d >= best or qx * cx + qy * cy < cos_half * math.hypot(qx, qy):
                continue
            if not _in_sight(ex, ey, vx, vy, d, edges, near):
                continue
            if _free_wedge_rad(vx, vy, -dx / d, -dy / d, edges, near) > math.pi + _FLAT_TOL_RAD:
                best = d
    return best


@njit(cache=True)
def sonar_ranges(x, y, theta, mounts, edges, noise, noise_m, beam_rad, n_rays, max_incidence_rad, min_range_m,
                 max_range_m, corner_range_m, out):
    """The ring's readings (m) into ``out`` (n,), ``inf`` where a beam has no echo, for the robot at (x, y) heading
    ``theta`` (rad): transducer ``i`` at ``mounts[i] = (x_r, y_r, bearing_r)`` in the robot frame (x forward,
    y left), so at ``(x, y) + R(theta) (x_r, y_r)`` facing ``theta + bearing_r``, reads the nearest of its specular
    and its corner echoes (module docstring); ``noise`` (n,) standard normal draws scaled by ``noise_m`` and added
    to the beams that echo. ``edges`` (M, 4): the pieces (x0, y0, x1, y1)."""
    c, s = math.cos(theta), math.sin(theta)
    ring = 0.0
    for i in range(mounts.shape[0]):
        ring = max(ring, math.hypot(mounts[i, 0], mounts[i, 1]))
    near = _near_edges(x, y, ring + max_range_m, edges)
    near_corner = _near_edges(x, y, ring + corner_range_m, edges)
    for i in range(mounts.shape[0]):
        ex = x + c * mounts[i, 0] - s * mounts[i, 1]
        ey = y + s * mounts[i, 0] + c * mounts[i, 1]
        axis = theta + mounts[i, 2]
        r = specular_range(ex, ey, axis, edges, near, beam_rad, n_rays, max_incidence_rad, min_range_m,
                           max_range_m)
        r = min(r, corner_range(ex, ey, axis, edges, near_corner, beam_rad, min_range_m, corner_range_m, x, y))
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
