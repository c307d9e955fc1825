"""Moving edges: a tracked landmark found again by short profiles across its predicted edges, not by detecting a
window round it.

A landmark recognised in the last frames is predicted within a few pixels
(:class:`~vgnav.perception.recognition.Recognition` moves the map's prediction by the last innovation). As in ViSP's
moving-edge tracker (vpMe, vpMeLine), it is then found again by looking across its predicted edges only: at
*sites* along an edge, a profile of grey levels across it, ``gate_px`` either side of the prediction, gives the
edge as the strongest grey-level step. The edge is the least-squares fit of the sites' steps, outliers (over
``INLIER_PX`` off) left out.

A wall/floor line (:func:`track_line`): the steps of the polarity most sites have (a door frame's dark strip
beside a post turns the step round: it is not the wall's floor line, and the line ends there, as a line segment
detector's does). Sites run along the line's dominant image axis (a profile is a pixel column for a line nearer
horizontal, a row otherwise), one every ``SPACING_PX`` and one every pixel within ``along_px`` of each predicted
end, so that the line's ends are found to a pixel: an end is where the run of sites with the edge stops (gaps of
up to ``GAP_PX`` bridged), on the image's border when the run reaches it, or at a corner where the next floor
line turns off (:func:`_corner`).

A door post (:func:`track_post`): its inner vertical edge, the frame's side darker, and the wall's floor line
beside it, meeting at the post's floor contact.

The tracker only confirms: it returns None, and the caller detects the landmark afresh (line segments in a
window), whenever the edge is not clearly there. For a line: when fewer than ``MIN_SITES`` sites or less than
``MIN_INLIER_FRACTION`` of the predicted extent carry it, when the fit is off the prediction by more than the
gate, or when an end is not found to a pixel. An end not where predicted is looked for once more: where the run
stops between two sparse sites (an occluder, the door frame's strip before a post seen from near), at every
pixel between them; where the edge runs on past the last site (a corner too shallow to see), twice as far, and
there, when it still runs on, the end is put at the last site (the image shows none nearer).

``read(axis, index, start, length)`` gives the grey profiles (N, length) uint8: profile ``k`` from pixel
``start[k]`` along axis ``1 - axis`` at pixel ``index[k]`` of ``axis`` (a rendered frame renders just those
pixels, :meth:`RenderedFrame.profiles <vgnav.sim.render.RenderedFrame.profiles>`; a camera image is sliced).
Pixels are vgnav's continuous ones (:mod:`vgnav.vision.camera`): pixel ``i`` spans ``[i, i + 1]``.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.vision.camera import CameraIntrinsics
from vgnav.vision.detection import DetectedLine
from vgnav.vision.lines_kernel import line_scalar
from vgnav.vision.moving_edges_kernel import (GAP_PX, INLIER_PX, MIN_INLIER_FRACTION, MIN_SITES, SPACING_PX, _line_sites, _segment_sites, edge_line, edge_sites_fit)

__all__ = ["track_line", "track_post", "SPACING_PX", "MIN_STEP", "INLIER_PX", "GAP_PX", "MIN_SITES",
           "MIN_INLIER_FRACTION"]

MIN_STEP = 8  # grey levels (of 255): the smallest step between neighbouring pixels that is an edge


_NO_SITES = np.zeros(0, np.int64)

DECLINED = ("", "too few sites", "edge at too few sites", "too few inliers", "inlier fraction", "first end not found",
            "last end not found")
"""The reasons :func:`track_line` declines, by :func:`edge_sites_fit`'s code (0: found)."""


def track_line(read, predicted_ends_uv, K: CameraIntrinsics, gate_px: float, along_px: float,
               min_step: float = MIN_STEP, why: list | None = None, reach_again: bool = True,
               extra_sites: np.ndarray | None = None) -> DetectedLine | None:
    """The line predicted at ``predicted_ends_uv`` (2, 2, px) found again across it (module docstring), or None
    when the tracker cannot confirm it. ``gate_px``: how far either side of the prediction its edge may be;
    ``along_px``: how far beyond each predicted end it may reach. ``why``, when given, receives the reason it
    declined (:data:`DECLINED`, or ``off the gate``). An end not found where predicted is looked for once more
    (``reach_again``): one the edge runs on past (the line's end moved along it by more than ``along_px``: a jamb,
    a frame seen edge-on beyond a post, a corner too shallow to see) with twice the reach, and there, when the
    edge still runs on past the last site, the end is put at it (the image shows no end nearer: as on the
    image's border); one short of the dense stretch (the run stopping between two sparse sites: the door frame's
    strip before a post seen from near, an occluder) with a site at every pixel between those two
    (``extra_sites``)."""

    def decline(reason: str):
        if why is not None:
            why.append(reason)
        return None

    p = np.ascontiguousarray(predicted_ends_uv, float)
    (pu0, pv0), (pu1, pv1) = p.tolist()
    du, dv = pu1 - pu0, pv1 - pv0
    if not (math.isfinite(pu0 + pv0 + pu1 + pv1) and math.hypot(du, dv) > 0 and math.isfinite(gate_px)):
        return decline("no line")
    ax = 0 if abs(du) >= abs(dv) else 1
    limit_a, limit_b = (K.width_px, K.height_px) if ax == 0 else (K.height_px, K.width_px)
    g = math.ceil(gate_px)
    length = 2 * g + 4
    if limit_b < length:
        return decline("narrow image")
    extra = _NO_SITES if extra_sites is None else np.asarray(extra_sites, np.int64)
    idx, b_pred, start = _line_sites(p, ax, float(along_px), int(limit_a), int(limit_b), g, length, extra)
    if len(idx) < MIN_SITES:
        return decline("too few sites")
    grey = read(ax, idx, start, length)
    pa0, pa1 = (pu0, pu1) if ax == 0 else (pv0, pv1)
    lo_p, hi_p = min(pa0, pa1), max(pa0, pa1)
    code, first, last, c0, c1 = edge_sites_fit(grey, start, idx, b_pred, float(gate_px), float(min_step), lo_p, hi_p,
                                               int(limit_a), float(2 * along_px + 1))
    if code in (5, 6):
        outermost, gap = _end_not_found(code, first, last, idx)
        if reach_again and outermost:  # the edge runs on past the dense stretch: once more, twice as far
            return track_line(read, predicted_ends_uv, K, gate_px, 2 * along_px, min_step, why, reach_again=False)
        if reach_again:  # the run stops between two sparse sites: once more with every pixel between them
            return track_line(read, predicted_ends_uv, K, gate_px, along_px, min_step, why, reach_again=False,
                              extra_sites=np.concatenate([extra, gap]))
        if outermost:  # the edge runs on past the last site even so: the end is put there
            code, first, last, c0, c1 = edge_sites_fit(grey, start, idx, b_pred, float(gate_px), float(min_step),
                                                       lo_p, hi_p, int(limit_a), float(2 * along_px + 1), True)
    if code:
        return decline(DECLINED[code])
    ends = _run_ends_uv(first, last, c0, c1, ax, limit_a, pa0 > pa1)
    norm = math.hypot(du, dv)
    if max(abs((u - pu0) * -dv + (v - pv0) * du) / norm for u, v in ends) > gate_px:
        return decline("off the gate")  # the fitted line outside the gate round the prediction
    return _detected_line(ends, K)


def _end_not_found(code: int, first: int, last: int, idx: np.ndarray) -> tuple[bool, np.ndarray | None]:
    """For an end :func:`edge_sites_fit` did not find (``code`` 6: the last, at pixel ``last``; 5: the first, at
    ``first``; sites ``idx``, px along the axis): ``(outermost, gap)``, whether the run reaches the outermost site
    on that side (the edge runs on past it), else the pixels between the run's end and the next site beyond it
    (None when outermost)."""
    end, k = (last, int(np.searchsorted(idx, last))) if code == 6 else (first, int(np.searchsorted(idx, first)))
    outermost = k == (len(idx) - 1 if code == 6 else 0)
    if outermost:
        return True, None
    other = int(idx[k + 1] if code == 6 else idx[k - 1])
    return False, (np.arange(end + 1, other) if code == 6 else np.arange(other + 1, end))


def _run_ends_uv(first: int, last: int, c0: float, c1: float, ax: int, limit_a, reverse: bool) -> list:
    """The fitted line ``b = c0 + c1 a`` at the run's outer pixel boundaries (``first`` to ``last`` along axis ``ax``,
    the image's edge where the run reaches it: ``limit_a`` px), as two ``(u, v)`` image points (px), in the
    prediction's order (``reverse``: its first end lies further along the axis)."""
    a_lo = 0.0 if first == 0 else float(first)  # the run's outer pixel boundaries
    a_hi = float(limit_a) if last == limit_a - 1 else float(last + 1)
    ends = [(a_lo, c0 + c1 * a_lo), (a_hi, c0 + c1 * a_hi)]
    if ax == 1:
        ends = [(b, a) for a, b in ends]
    if reverse:
        ends = ends[::-1]  # in the prediction's order
    return ends


def _detected_line(ends: list, K: CameraIntrinsics) -> DetectedLine:
    """The :class:`DetectedLine` through the image points ``ends`` (two ``(u, v)``, px): its normalized ends and
    ``(rho, theta)`` (:func:`~vgnav.vision.lines.line_through_image_points`, in floats), its length (px)."""
    (u0, v0), (u1, v1) = ends
    x0, y0 = (u0 - K.cx_px) / K.fx_px, (v0 - K.cy_px) / K.fy_px
    x1, y1 = (u1 - K.cx_px) / K.fx_px, (v1 - K.cy_px) / K.fy_px
    rho, theta = line_scalar(y0 - y1, x1 - x0, x0 * y1 - y0 * x1)  # line_through_image_points, in floats
    ends_uv = np.array(ends)
    return DetectedLine(rho, theta, ends_uv, np.array([[x0, y0], [x1, y1]]), math.hypot(u1 - u0, v1 - v0),
                        ends_uv.reshape(1, 4))


# --- a doorway's posts ---------------------------------------------------------------------------------------

POST_LOOK_PX = 40.0  # how far (px) up the post, and along the floor line beside it, the sites run from the contact
POST_CLEAR_PX = 3.0  # ... starting this far from the predicted contact (the corner itself is neither edge's)
MIN_POST_SITES = 12  # rows on which the post's edge must be found
MIN_FLOOR_SITES = 6  # columns (or rows) on which the floor line beside it must be


def _across(read, K: CameraIntrinsics, a, b, gate_px: float, polarity: float, min_sites: int):
    """The edge along the image segment ``a``-``b`` (2-tuples of floats): sites at every pixel along its dominant
    axis, a profile across at each (:func:`site_edges`, of ``polarity``), the line fitted (:func:`edge_line`).
    ``(ax, c0, c1, s_lo, s_hi)``: the axis (0: u), the line ``b = c0 + c1 a`` across it and the extreme inlier
    sites' pixel centres along it; None with fewer than ``min_sites`` inliers."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    ax = 0 if abs(dx) >= abs(dy) else 1
    da, db = (dx, dy) if ax == 0 else (dy, dx)
    a_a, a_b = (a[0], a[1]) if ax == 0 else (a[1], a[0])
    limit_a, limit_b = (K.width_px, K.height_px) if ax == 0 else (K.height_px, K.width_px)
    g = math.ceil(gate_px)
    length = 2 * g + 4
    lo, hi = (a_a, a_a + da) if da >= 0 else (a_a + da, a_a)
    first, last = max(0, math.ceil(lo)), min(limit_a - 1, math.floor(hi))
    if last < first or limit_b < length:
        return None
    idx, s, b_pred, start = _segment_sites(first, last, a_a, a_b, db / da, g, limit_b - length)
    n, c0, c1, s_lo, s_hi = edge_line(read(ax, idx, start, length), start, s, b_pred, float(gate_px), float(MIN_STEP),
                                      float(polarity))
    return None if n < min_sites else (ax, c0, c1, s_lo, s_hi)


def _uv(ax: int, a: float, b: float) -> tuple[float, float]:
    return (a, b) if ax == 0 else (b, a)


def track_post(read, contact_uv, top_uv, outward_uv, floor_out_uv, K: CameraIntrinsics, gate_px: float,
               gate_deg: float):
    """A tracked door post found again across its two edges (as :func:`~vgnav.vision.detection.post_edges` defines
    the post: the door frame's inner vertical edge, the dark frame on the outer side, and the wall's floor line
    beside it): profiles across the predicted post (``contact_uv`` up towards ``top_uv``) on each pixel row from
    ``POST_CLEAR_PX`` to ``POST_LOOK_PX`` above the contact, the frame's side darker (``outward_uv``), and across the
    floor line beside it (towards ``floor_out_uv``) as far out; each edge fitted (:func:`edge_line`). The post's
    floor contact is where the two lines meet: ``(contact (2,), floor_ends_uv (2, 2))``, or None when either edge is
    not clearly there (fewer than ``MIN_POST_SITES`` / ``MIN_FLOOR_SITES`` sites on it), the post's direction is off
    the prediction by more than ``gate_deg`` (plus the angle a pixel makes over its length), or the contact is more
    than ``gate_px`` from the predicted one."""
    cx, cy = (float(v) for v in contact_uv)
    parts = []
    for far, frame_side in ((top_uv, True), (floor_out_uv, False)):
        fx, fy = (float(v) for v in far)
        vx, vy = fx - cx, fy - cy
        n = math.hypot(vx, vy)
        if not (n > POST_CLEAR_PX and math.isfinite(n)):
            return None
        vx, vy = vx / n, vy / n
        reach = min(n, POST_LOOK_PX)
        a, b = (cx + POST_CLEAR_PX * vx, cy + POST_CLEAR_PX * vy), (cx + reach * vx, cy + reach * vy)
        polarity = 0.0
        if frame_side:  # across the post: darker onwards when the frame lies onwards along the profile
            polarity = -1.0 if float(outward_uv[1 if abs(vx) >= abs(vy) else 0]) > 0 else 1.0
        got = _across(read, K, a, b, gate_px, polarity, MIN_POST_SITES if frame_side else MIN_FLOOR_SITES)
        if got is None:
            return None
        ax, c0, c1, s_lo, s_hi = got
        p0, p1 = _uv(ax, s_lo, c0 + c1 * s_lo), _uv(ax, s_hi, c0 + c1 * s_hi)
        if frame_side:
            ex, ey = p1[0] - p0[0], p1[1] - p0[1]
            length = math.hypot(ex, ey)
            cos = abs(ex * vx + ey * vy) / max(length, 1e-12)
            if cos < math.cos(math.radians(gate_deg) + math.atan(1.0 / max(length, 1.0))):
                return None
        parts.append((p0, p1))
    ((px, py), (qx, qy)), ((rx, ry), (wx, wy)) = parts  # the post's edge, the floor line
    d1x, d1y, d2x, d2y = qx - px, qy - py, wx - rx, wy - ry
    den = d1x * d2y - d1y * d2x
    if abs(den) < 1e-9:
        return None
    k = ((rx - px) * d2y - (ry - py) * d2x) / den
    foot = (px + k * d1x, py + k * d1y)
    if not math.hypot(foot[0] - cx, foot[1] - cy) <= gate_px:
        return None
    ox, oy = float(floor_out_uv[0]) - cx, float(floor_out_uv[1]) - cy
    floor = parts[1] if d2x * ox + d2y * oy >= 0 else parts[1][::-1]
    return np.array(foot), np.array(floor)
