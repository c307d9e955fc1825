"""The stretch of each wall/floor line a camera images and has in range, compiled (numba).

Per wall, the floor segment ``S``-``E`` (z = 0) in the camera frame (``P = cTw S``): clipped to depth
``Z >= min_depth_m``, projected (``x = X / Z``), clipped to the image rectangle (Liang-Barsky), its visible ends
taken back to the segment by the ray through each (the point ``P1 + s d`` nearest the ray ``lambda (x, y, 1)``),
then cut to the floor points within ``max_range_m`` of the optical centre. This is
:func:`vgnav.vision.lines.project_segments` and the sensor's range clip for a whole map's walls in one call,
element by element (the numpy path costs its fixed overhead per call, most of a frame on a small map); the two
agree to rounding (tests).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vgnav.geometry.occlusion_kernel import segments_blocked, triangle_blocked
from vgnav.vision.lines_kernel import line_scalar
from vgnav.vision.kernels import pinhole, to_pixels

__all__ = ["visible_wall_parts", "visible_wall_part", "visible_posts", "longest_unoccluded", "floor_stretch_image", "line_of_pixels"]


@njit(cache=True)
def visible_wall_parts(cTw, starts, ends, lengths, eye, bounds, min_depth_m, max_range_m):
    """(N, 2): for each wall (``starts``, ``ends`` (N, 2) floor points, ``lengths`` (N,) m) the parameters
    ``t0 <= t1`` (m from its start) of the stretch imaged and within range, NaN where there is none; ``eye`` (3,)
    the optical centre in the world, ``bounds`` the normalized image rectangle ``(x0, x1, y0, y1)``. A wall no
    point of which is within range is skipped first."""
    n = starts.shape[0]
    out = np.full((n, 2), np.nan)
    for k in range(n):
        out[k, 0], out[k, 1] = visible_wall_part(cTw, starts[k, 0], starts[k, 1], ends[k, 0], ends[k, 1], lengths[k],
                                                 eye[0], eye[1], eye[2], bounds, min_depth_m, max_range_m)
    return out


@njit(cache=True)
def visible_wall_part(cTw, sx, sy, ex_, ey_, length, eye_x, eye_y, eye_z, bounds, min_depth_m, max_range_m):
    """:func:`visible_wall_parts` of one wall, from ``(sx, sy)`` to ``(ex_, ey_)``: ``(t0, t1)``, NaN for none."""
    nan = math.nan
    dx, dy = ex_ - sx, ey_ - sy
    if not _nearest_within_range(sx, sy, dx, dy, eye_x, eye_y, eye_z, max_range_m):
        return nan, nan
    # camera frame
    p10 = cTw[0, 0] * sx + cTw[0, 1] * sy + cTw[0, 3]
    p11 = cTw[1, 0] * sx + cTw[1, 1] * sy + cTw[1, 3]
    p12 = cTw[2, 0] * sx + cTw[2, 1] * sy + cTw[2, 3]
    p20 = cTw[0, 0] * ex_ + cTw[0, 1] * ey_ + cTw[0, 3]
    p21 = cTw[1, 0] * ex_ + cTw[1, 1] * ey_ + cTw[1, 3]
    p22 = cTw[2, 0] * ex_ + cTw[2, 1] * ey_ + cTw[2, 3]
    # degenerate: the line through the optical centre
    nx = p11 * p22 - p12 * p21
    ny = p12 * p20 - p10 * p22
    nz = p10 * p21 - p11 * p20
    if not math.hypot(nx, ny) > 1e-12 * max(math.sqrt(nx * nx + ny * ny + nz * nz), 1e-300):
        return nan, nan
    d0, d1, d2 = p20 - p10, p21 - p11, p22 - p12
    z1, z2, dz = p12, p22, p22 - p12
    t_cross = (min_depth_m - z1) / dz if dz != 0.0 else 0.0  # (used only where dz is nonzero)
    t_lo = 0.0 if z1 >= min_depth_m else (t_cross if dz > 0 else math.inf)
    t_hi = 1.0 if z2 >= min_depth_m else (t_cross if dz < 0 else -math.inf)
    if not t_lo <= t_hi:
        return nan, nan  # behind the camera
    az, bz = z1 + t_lo * dz, z1 + t_hi * dz
    ax, ay = (p10 + t_lo * d0) / az, (p11 + t_lo * d1) / az
    bx, by = (p10 + t_hi * d0) / bz, (p11 + t_hi * d1) / bz
    inside, u_lo, u_hi = _clip_to_image(ax, ay, bx, by, bounds[0], bounds[1], bounds[2], bounds[3])
    if not inside or not u_lo <= u_hi:
        return nan, nan  # outside the image
    s_lo = _segment_at_ray(p10, p11, p12, d0, d1, d2, ax + u_lo * (bx - ax), ay + u_lo * (by - ay))
    s_hi = _segment_at_ray(p10, p11, p12, d0, d1, d2, ax + u_hi * (bx - ax), ay + u_hi * (by - ay))
    t0 = min(s_lo, s_hi) * length
    t1 = max(s_lo, s_hi) * length
    return _range_clip(sx, sy, dx, dy, length, eye_x, eye_y, eye_z, t0, t1, max_range_m)


@njit(cache=True)
def _nearest_within_range(sx, sy, dx, dy, eye_x, eye_y, eye_z, max_range_m):
    """Whether some point of the floor segment from ``(sx, sy)`` along ``(dx, dy)`` (m) is within ``max_range_m`` of
    the eye ``(eye_x, eye_y, eye_z)``: the segment's point nearest it, by the 3-D distance."""
    t = ((eye_x - sx) * dx + (eye_y - sy) * dy) / max(dx * dx + dy * dy, 1e-300)
    t = min(max(t, 0.0), 1.0)
    cx, cy = sx + t * dx - eye_x, sy + t * dy - eye_y
    return math.sqrt(cx * cx + cy * cy + eye_z * eye_z) <= max_range_m


@njit(cache=True)
def _clip_to_image(ax, ay, bx, by, bx0, bx1, by0, by1):
    """Liang-Barsky: the image segment ``(ax, ay)``-``(bx, by)`` (normalized) clipped to the rectangle
    ``[bx0, bx1] x [by0, by1]``, ``(inside, u_lo, u_hi)``: not ``inside`` when it is parallel to an edge and outside
    it, else the parameters (0 at a, 1 at b) of the part inside, none where ``u_lo > u_hi``."""
    ux, uy = bx - ax, by - ay
    u_lo, u_hi, inside = 0.0, 1.0, True
    for e in range(4):
        if e == 0:
            p, q = -ux, ax - bx0
        elif e == 1:
            p, q = ux, bx1 - ax
        elif e == 2:
            p, q = -uy, ay - by0
        else:
            p, q = uy, by1 - ay
        if p == 0.0:
            if q < 0.0:
                inside = False
        elif p < 0.0:
            u_lo = max(u_lo, q / p)
        else:
            u_hi = min(u_hi, q / p)
    return inside, u_lo, u_hi


@njit(cache=True)
def _segment_at_ray(p10, p11, p12, d0, d1, d2, rx, ry):
    """A visible end back on the segment ``P1 + s d`` (camera frame, m): ``s`` of its point nearest the ray
    ``lambda (rx, ry, 1)`` through the image point ``(rx, ry)`` (normalized), an end of the wall itself (0 or 1)
    exactly when within 1e-12 of it (rounding would move the occlusion test's sample grid)."""
    dd = d0 * d0 + d1 * d1 + d2 * d2
    dp = d0 * p10 + d1 * p11 + d2 * p12
    dr = d0 * rx + d1 * ry + d2
    rr = rx * rx + ry * ry + 1.0
    rp = rx * p10 + ry * p11 + p12
    s = (-dp * rr + dr * rp) / (dd * rr - dr * dr)
    return 0.0 if abs(s) <= 1e-12 else (1.0 if abs(s - 1.0) <= 1e-12 else s)


@njit(cache=True)
def _range_clip(sx, sy, dx, dy, length, eye_x, eye_y, eye_z, t0, t1, max_range_m):
    """The stretch ``[t0, t1]`` (m from the wall's start ``(sx, sy)``, along ``(dx, dy)`` of norm ``length``) cut to
    the floor points within ``max_range_m`` of the eye, ``|S + t dir - eye|^2 <= r^2``: ``(lo, hi)``, NaN where
    no more than 1e-6 m is left."""
    r2 = max_range_m * max_range_m
    ox, oy = (sx - eye_x), (sy - eye_y)
    dirx, diry = dx / length, dy / length
    b = ox * dirx + oy * diry
    c = ox * ox + oy * oy + eye_z * eye_z - r2
    disc = b * b - c
    if disc < 0.0:
        return math.nan, math.nan
    lo, hi = max(t0, -b - math.sqrt(disc)), min(t1, -b + math.sqrt(disc))
    if hi - lo > 1e-6:
        return lo, hi
    return math.nan, math.nan


@njit(cache=True)
def visible_posts(cTw, eye, midpoints, normals, posts, fx, fy, cx, cy, width, height, max_range_m):
    """The door posts a camera images within range, before occlusion: per door the face on the eye's side (side
    0 where ``(eye - midpoint) . normal >= 0``, else 1; ``posts`` (D, 2, 2, 3) per door and side), each post in
    front of the camera (``Z > 1e-6``), inside the image (``0 <= u <= width``, ``0 <= v <= height``) and within
    ``max_range_m`` of the optical centre. Returns ``(index, side, xy, uv)``: ``index`` (K,) ``2 door + post``,
    ``side`` (D,), their normalized (K, 2) and pixel (K, 2) points (:func:`vgnav.vision.camera.project_points`'s
    test, element by element)."""
    d = posts.shape[0]
    side = np.empty(d, np.int64)
    index = np.empty(2 * d, np.int64)
    xy = np.empty((2 * d, 2))
    uv = np.empty((2 * d, 2))
    k = 0
    for i in range(d):
        s = 0 if (eye[0] - midpoints[i, 0]) * normals[i, 0] + (eye[1] - midpoints[i, 1]) * normals[i, 1] >= 0 else 1
        side[i] = s
        for j in range(2):
            px, py, pz = posts[i, s, j, 0], posts[i, s, j, 1], posts[i, s, j, 2]
            Z = cTw[2, 0] * px + cTw[2, 1] * py + cTw[2, 2] * pz + cTw[2, 3]
            if not Z > 1e-6:
                continue
            x, y = pinhole(cTw[0, 0] * px + cTw[0, 1] * py + cTw[0, 2] * pz + cTw[0, 3],
                           cTw[1, 0] * px + cTw[1, 1] * py + cTw[1, 2] * pz + cTw[1, 3], Z)
            u, v = to_pixels(x, y, fx, fy, cx, cy)
            if not (u >= 0.0 and u <= width and v >= 0.0 and v <= height):
                continue
            if not math.sqrt((px - eye[0]) ** 2 + (py - eye[1]) ** 2 + (pz - eye[2]) ** 2) <= max_range_m:
                continue
            index[k] = 2 * i + j
            xy[k, 0], xy[k, 1], uv[k, 0], uv[k, 1] = x, y, u, v
            k += 1
    return index[:k], side, xy[:k], uv[:k]


@njit(cache=True)
def _sees(ex, ey, px, py, edges):
    """The sight line from the eye to one point, clear of the obstacle pieces (the 1 mm nudge of
    :meth:`~vgnav.sim.world.World.line_of_sight`)."""
    target = np.empty((1, 2))
    target[0, 0], target[0, 1] = px, py
    return not segments_blocked(ex, ey, target, edges, 1e-3)[0]


@njit(cache=True)
def _pieces_near(edges, x_lo, x_hi, y_lo, y_hi):
    """The obstacle pieces (rows of ``edges``) whose bounding box meets the box ``[x_lo, x_hi] x [y_lo, y_hi]``."""
    keep = np.empty(edges.shape[0], np.int64)
    k = 0
    for i in range(edges.shape[0]):
        ax, ay, bx, by = edges[i, 0], edges[i, 1], edges[i, 2], edges[i, 3]
        if max(ax, bx) < x_lo or min(ax, bx) > x_hi or max(ay, by) < y_lo or min(ay, by) > y_hi:
            continue
        keep[k] = i
        k += 1
    out = np.empty((k, 4))
    for j in range(k):
        out[j] = edges[keep[j]]
    return out


@njit(cache=True)
def longest_unoccluded(ex, ey, sx, sy, dx, dy, ox, oy, t0, t1, edges, step_m, tol_m):
    """``(ok, lo, hi)``: the longest run of the wall's stretch ``[t0, t1]`` (m from its start ``(sx, sy)`` along
    ``(dx, dy)``) seen from the eye ``(ex, ey)`` through points offset ``(ox, oy)`` into the room: the whole when
    its sight triangle is clear, else sampled every ``step_m`` and its ends bisected to ``tol_m``."""
    ax, ay = sx + t0 * dx + ox, sy + t0 * dy + oy
    bx, by = sx + t1 * dx + ox, sy + t1 * dy + oy
    if not triangle_blocked(ex, ey, ax, ay, bx, by, edges):
        return True, t0, t1
    # every sight line below lies in that triangle: only the pieces whose bounding box meets the triangle's can
    # cut one (the rest are rejected once here, not at each sample and bisection step)
    edges = _pieces_near(edges, min(ex, ax, bx), max(ex, ax, bx), min(ey, ay, by), max(ey, ay, by))
    n = max(2, int(math.ceil((t1 - t0) / step_m)) + 1)
    ts = np.empty(n)
    pts = np.empty((n, 2))
    h = (t1 - t0) / (n - 1)
    for i in range(n):
        ts[i] = t0 + i * h if i < n - 1 else t1
        pts[i, 0], pts[i, 1] = sx + ts[i] * dx + ox, sy + ts[i] * dy + oy
    blocked = segments_blocked(ex, ey, pts, edges, 1e-3)
    # the longest run of seen samples (the first of equal length)
    best, a, b, i = -1.0, -1, -1, 0
    while i < n:
        if blocked[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and not blocked[j + 1]:
            j += 1
        if ts[j] - ts[i] > best:
            best, a, b = ts[j] - ts[i], i, j
        i = j + 1
    if a < 0:
        return False, 0.0, 0.0
    if a == 0 and b == n - 1:
        return True, t0, t1
    lo, hi = ts[a], ts[b]
    for end in range(2):  # bisect each occluded end: inside seen, outside not
        if (end == 0 and a == 0) or (end == 1 and b == n - 1):
            continue
        inside, outside = (ts[a], ts[a - 1]) if end == 0 else (ts[b], ts[b + 1])
        for _ in range(60):
            if abs(outside - inside) < tol_m:
                break
            mid = 0.5 * (inside + outside)
            if _sees(ex, ey, sx + mid * dx + ox, sy + mid * dy + oy, edges):
                inside = mid
            else:
                outside = mid
        if end == 0:
            lo = inside
        else:
            hi = inside
    if not hi - lo > 1e-6:
        return False, 0.0, 0.0
    return True, lo, hi


@njit(cache=True)
def floor_stretch_image(cTw, sx, sy, dx, dy, t0, t1, fx, fy, cx, cy, uv, xy):
    """The image line ``(rho, theta)`` of the floor stretch ``[t0, t1]`` of a wall (its ends into the camera
    frame, then the image plane), its ends written to ``xy`` (normalized) and ``uv`` (pixels), (2, 2) each."""
    for j in range(2):
        t = t0 if j == 0 else t1
        px, py = sx + t * dx, sy + t * dy
        X = cTw[0, 0] * px + cTw[0, 1] * py + cTw[0, 3]
        Y = cTw[1, 0] * px + cTw[1, 1] * py + cTw[1, 3]
        Z = cTw[2, 0] * px + cTw[2, 1] * py + cTw[2, 3]
        xy[j, 0], xy[j, 1] = pinhole(X, Y, Z)
        uv[j, 0], uv[j, 1] = to_pixels(xy[j, 0], xy[j, 1], fx, fy, cx, cy)
    x1, y1, x2, y2 = xy[0, 0], xy[0, 1], xy[1, 0], xy[1, 1]
    return line_scalar(y1 - y2, x2 - x1, x1 * y2 - y1 * x2)


@njit(cache=True)
def line_of_pixels(uv, fx, fy, cx, cy, xy):
    """The image line through the pixel ends ``uv`` (2, 2) (noisy ones): ``xy`` (2, 2) written, ``(rho, theta)``
    returned."""
    for j in range(2):
        xy[j, 0], xy[j, 1] = (uv[j, 0] - cx) / fx, (uv[j, 1] - cy) / fy
    x1, y1, x2, y2 = xy[0, 0], xy[0, 1], xy[1, 0], xy[1, 1]
    return line_scalar(y1 - y2, x2 - x1, x1 * y2 - y1 * x2)
