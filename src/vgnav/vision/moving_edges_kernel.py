"""Moving edges' loops, compiled (numba): the sites along a predicted edge, their grey-level steps, the robust
line fit and the runs of sites (:mod:`vgnav.vision.moving_edges`, after ViSP's vpMe).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["SPACING_PX", "INLIER_PX", "GAP_PX", "MIN_SITES", "MIN_INLIER_FRACTION", "CORNER_GAIN_PX2", "site_edges",
           "edge_sites_fit", "edge_line"]

SPACING_PX = 16  # a site every this many pixels along the line, between its ends' dense stretches
INLIER_PX = 1.5  # a site's edge this near the fitted line is on it
GAP_PX = 2  # sites with the edge this far apart (px) are one run (a site lost to texture or noise)
MIN_SITES = 6
MIN_INLIER_FRACTION = 0.7  # of the sites within the predicted extent
CORNER_GAIN_PX2 = 1.0  # the squared residual (px^2) the line past a corner must explain


@njit(cache=True)
def _sites(p0_a: float, p1_a: float, along_px: float, limit: int) -> np.ndarray:
    """Site pixel indices along the dominant axis (sorted) over the predicted extent ``[p0_a, p1_a]`` grown by
    ``along_px``: every pixel within ``along_px`` of either end, every ``SPACING_PX`` between."""
    lo, hi = min(p0_a, p1_a), max(p0_a, p1_a)
    first, last = max(0, math.floor(lo - along_px)), min(limit - 1, math.ceil(hi + along_px))
    if last < first:
        return np.zeros(0, np.int64)
    end_lo, end_hi = math.floor(lo + along_px), math.ceil(hi - along_px)  # the dense stretches' inner limits
    take = np.zeros(last - first + 1, np.bool_)
    for i in range(first, min(last, end_lo) + 1):
        take[i - first] = True
    for i in range(max(first, end_hi), last + 1):
        take[i - first] = True
    for i in range(end_lo + SPACING_PX, end_hi - SPACING_PX // 2, SPACING_PX):
        if first < i < last:
            take[i - first] = True
    return np.flatnonzero(take).astype(np.int64) + first


@njit(cache=True)
def _line_sites(p, ax, along_px, limit_a, limit_b, g, length, extra):
    """:func:`track_line`'s sites for the prediction ``p`` (2, 2) along image axis ``ax``: their pixels
    (:func:`_sites`, and the pixels ``extra``), the prediction across at their pixel centres, and where each
    profile of ``length`` starts (``g + 1`` before the prediction, inside the image)."""
    bx = 1 - ax
    idx = _sites(p[0, ax], p[1, ax], along_px, limit_a)
    if extra.shape[0]:
        idx = np.unique(np.concatenate((idx, extra)))
    slope = (p[1, bx] - p[0, bx]) / (p[1, ax] - p[0, ax])
    b_pred = p[0, bx] + (idx + 0.5 - p[0, ax]) * slope
    start = np.empty(idx.shape[0], np.int64)
    for k in range(idx.shape[0]):
        start[k] = min(max(np.int64(math.floor(b_pred[k])) - g - 1, 0), limit_b - length)
    return idx, b_pred, start


@njit(cache=True)
def _fit(s, t, use):
    """Least squares ``t = c0 + c1 s`` over the sites ``use``: ``(c0, c1)``."""
    n, sx, sy, sxx, sxy = 0, 0.0, 0.0, 0.0, 0.0
    for i in range(s.shape[0]):
        if use[i]:
            n += 1
            sx += s[i]
            sy += t[i]
            sxx += s[i] * s[i]
            sxy += s[i] * t[i]
    den = n * sxx - sx * sx
    if n == 0:
        return 0.0, 0.0
    if abs(den) < 1e-12:
        return sy / n, 0.0
    c1 = (n * sxy - sx * sy) / den
    return (sy - c1 * sx) / n, c1


@njit(cache=True)
def site_edges(grey, start, b_pred, gate_px, min_step, polarity):
    """Per site (row ``k`` of ``grey`` (N, L), a profile from pixel ``start[k]``): the strongest grey-level step
    between neighbouring pixels whose boundary lies within ``gate_px`` of ``b_pred[k]``, of the sign ``polarity``
    (+1 brighter onwards, -1 darker, 0 either), at least ``min_step`` grey levels. ``(t, has, sign)``: its
    position (the boundary, refined by a parabola through the steps either side), whether there is one, its sign."""
    n, length = grey.shape
    t = np.zeros(n)
    has = np.zeros(n, np.bool_)
    sign = np.zeros(n)
    for k in range(n):
        best, kb = -1.0, -1
        for q in range(length - 1):
            bnd = start[k] + q + 1.0
            if abs(bnd - b_pred[k]) > gate_px:
                continue
            step = float(grey[k, q + 1]) - float(grey[k, q])
            if polarity * step < 0.0:
                continue
            m = abs(step)
            if m > best:
                best, kb = m, q
        if kb < 0 or best < min_step:
            continue
        has[k] = True
        sign[k] = 1.0 if grey[k, kb + 1] > grey[k, kb] else -1.0
        delta = 0.0  # sub-pixel: a parabola through the step magnitudes either side of the peak
        if kb >= 1 and kb + 2 < length:
            ym = abs(float(grey[k, kb]) - float(grey[k, kb - 1]))
            yp = abs(float(grey[k, kb + 2]) - float(grey[k, kb + 1]))
            den = ym - 2.0 * best + yp
            if den < 0.0:
                delta = min(0.5, max(-0.5, 0.5 * (ym - yp) / den))
        t[k] = start[k] + kb + 1.0 + delta
    return t, has, sign


@njit(cache=True)
def _robust_fit(s, t, has, b_pred, min_n, rounds):
    """The line ``t = c0 + c1 s`` through the sites ``has``: from the prediction ``b_pred`` shifted by the sites' median
    offset (those within ``2 INLIER_PX`` of it), then ``rounds`` times least squares on the sites within ``INLIER_PX``
    of the last fit, and once more on the final inliers. ``(ok, c0, c1, inliers)``; not ``ok`` when fewer than
    ``min_n`` sites are left at any step."""
    off = t - b_pred
    inl = has & (np.abs(off - np.median(off[has])) <= 2 * INLIER_PX)
    c0, c1 = 0.0, 0.0
    for _ in range(rounds):
        if inl.sum() < min_n:
            return False, 0.0, 0.0, inl
        c0, c1 = _fit(s, t, inl)
        inl = has & (np.abs(t - c0 - c1 * s) <= INLIER_PX)
    if inl.sum() < min_n:
        return False, 0.0, 0.0, inl
    c0, c1 = _fit(s, t, inl)
    return True, c0, c1, inl


@njit(cache=True)
def edge_sites_fit(grey, start, idx, b_pred, gate_px, min_step, lo_p, hi_p, limit, reach_px, open_ends=False):
    """The core of :func:`track_line`: from the sites' grey profiles ``grey`` (N, L) (site ``k`` at pixel
    ``idx[k]`` of the line's dominant axis, its profile from pixel ``start[k]`` across, the prediction at
    ``b_pred[k]``), ``(code, first, last, c0, c1)``: a :data:`DECLINED` code (0: found), the run's end pixels
    along the axis and the fitted line ``b = c0 + c1 a`` (``a`` the pixel coordinate along the axis, continuous).
    ``lo_p``, ``hi_p``: the predicted extent along the axis; ``limit``: the image's size along it; ``reach_px``:
    how far in from an end a corner is looked for (:func:`_corner`); ``open_ends``: an end whose run reaches the
    outermost site is found there (as on the image's border), not declined."""
    n = grey.shape[0]
    s = idx + 0.5
    t, has, sign = site_edges(grey, start, b_pred, gate_px, min_step, 0.0)
    if _keep_major_polarity(has, sign) < MIN_SITES:
        return 2, 0, 0, 0.0, 0.0
    # the fit: from the prediction shifted by the median offset, then least squares on the inliers
    ok, c0, c1, inl = _robust_fit(s, t, has, b_pred, MIN_SITES, 4)
    if not ok:
        return 3, 0, 0, 0.0, 0.0
    run_a, run_b = _best_run(idx, inl, lo_p, hi_p)
    first, last = idx[run_a], idx[run_b]
    inside, inside_on = _extent_on_run(idx, inl, first, last, lo_p, hi_p)
    if inside_on < MIN_INLIER_FRACTION * max(1.0, inside):
        return 4, 0, 0, 0.0, 0.0
    keep = np.zeros(n, np.bool_)
    for k in range(run_a, run_b + 1):
        keep[k] = inl[k]
    res = t - (c0 + c1 * s)
    code, first, last = _run_ends(idx, res, keep, run_a, run_b, first, last, limit, reach_px, open_ends)
    if code != 0:
        return code, first, last, 0.0, 0.0
    for k in range(n):
        keep[k] = keep[k] and idx[k] >= first and idx[k] <= last
    if keep.sum() < MIN_SITES:
        return 3, 0, 0, 0.0, 0.0
    c0, c1 = _fit(s, t, keep)
    return 0, first, last, c0, c1


@njit(cache=True)
def _keep_major_polarity(has, sign):
    """One polarity along the line (module docstring): the sites ``has`` whose step's ``sign`` is not the majority's
    (brighter onwards on a tie) dropped from ``has`` (in place); the count of sites left."""
    pos = 0
    neg = 0
    for k in range(has.shape[0]):
        if has[k]:
            if sign[k] > 0:
                pos += 1
            else:
                neg += 1
    major = 1.0 if pos >= neg else -1.0
    count = 0
    for k in range(has.shape[0]):
        if has[k] and sign[k] != major:
            has[k] = False
        if has[k]:
            count += 1
    return count


@njit(cache=True)
def _best_run(idx, inl, lo_p, hi_p):
    """The run of sites on the line (``inl``) overlapping the predicted extent ``[lo_p, hi_p]`` (px along the axis)
    most, the first of equal overlap: ``(run_a, run_b)``, its first and last sites. Sites with the edge more than
    ``GAP_PX`` apart are one run only when no site between them lacks it (coarse sites are ``SPACING_PX`` apart)."""
    n = idx.shape[0]
    best_overlap, run_a, run_b = -np.inf, -1, -1
    a = -1
    prev = -1
    for k in range(n + 1):
        if k < n and not inl[k]:
            continue
        if k < n and prev >= 0 and not (k - prev > 1 and idx[k] - idx[prev] > GAP_PX):
            prev = k
            continue
        if a >= 0:  # the run a..prev ends
            ov = min(idx[prev] + 1.0, hi_p) - max(float(idx[a]), lo_p)
            if ov > best_overlap:
                best_overlap, run_a, run_b = ov, a, prev
        a = k
        prev = k
    return run_a, run_b


@njit(cache=True)
def _extent_on_run(idx, inl, first, last, lo_p, hi_p):
    """``(inside, inside_on)`` (px): the predicted extent ``[lo_p, hi_p]``'s pixels the sites stand for, and those of
    them on the run ``first`` to ``last`` (px along the axis) and its line (``inl``), each site standing for the
    pixels half-way to its neighbours (a coarse site for ``SPACING_PX``, a dense one for one)."""
    n = idx.shape[0]
    inside = 0.0
    inside_on = 0.0
    for k in range(n):
        if idx[k] >= math.floor(lo_p) and idx[k] <= math.ceil(hi_p):
            w = 0.5 * (idx[min(k + 1, n - 1)] - idx[max(k - 1, 0)])
            inside += w
            if inl[k] and idx[k] >= first and idx[k] <= last:
                inside_on += w
    return inside, inside_on


@njit(cache=True)
def _run_ends(idx, res, keep, run_a, run_b, first, last, limit, reach_px, open_ends):
    """``(code, first, last)``: the run's end pixels ``first``, ``last`` (along the axis, sites ``run_a``, ``run_b``)
    each found to a pixel where it was predicted, at a corner (the next wall's floor line turning off this one:
    :func:`_corner` cuts the run back to it, from the residuals ``res`` (px) of the sites ``keep``), or where the
    site a pixel beyond lacks the edge, or on the image's border (``limit`` px); ``code`` 6 (the last end) or 5
    (the first) where an end is not found, with the run's end pixels (where to look again, :func:`track_line`)."""
    n = idx.shape[0]
    if last != limit - 1:
        cut = _corner(idx, res, keep, run_b, -1, reach_px)
        if cut == last and not (run_b < n - 1 and idx[run_b + 1] == last + 1) and not (open_ends and run_b == n - 1):
            return 6, first, last
        last = cut
    if first != 0:
        cut = _corner(idx, res, keep, run_a, 1, reach_px)
        if cut == first and not (run_a > 0 and idx[run_a - 1] == first - 1) and not (open_ends and run_a == 0):
            return 5, first, last
        first = cut
    return 0, first, last


@njit(cache=True)
def _corner(idx, res, keep, end_k: int, inward: int, reach_px: float) -> int:
    """The end pixel of a run ending at site ``end_k``, moved inwards (``inward``: +1 from the first end, -1 from the
    last) to a corner when there is one: of the kept sites within ``reach_px`` of the end, taken from the end
    inwards, the split after which the outer ``m >= 3`` sites' residuals ``res`` grow from zero at it (another floor
    line turning off this one) or keep an offset (a thick wall's jamb a pixel or two behind the post), explaining at
    least ``CORNER_GAIN_PX2`` of their squares, the most of all splits."""
    end = idx[end_k]
    order = np.empty(idx.shape[0], np.int64)
    m_all = 0
    k = end_k
    while 0 <= k < idx.shape[0] and abs(idx[k] - end) <= reach_px:
        if keep[k]:
            order[m_all] = k
            m_all += 1
        k += inward
    best, cut = CORNER_GAIN_PX2, end
    for m in range(3, m_all - 2):  # the m outermost sites past the corner
        x0 = float(idx[order[m]])
        n, sxx, sxy, sy = 0, 0.0, 0.0, 0.0
        for q in range(m):
            x = abs(float(idx[order[q]]) - x0)
            r = res[order[q]]
            n += 1
            sxx += x * x
            sxy += x * r
            sy += r
        # a turn (the residual growing from zero at the corner) or a step (a constant offset past it)
        gain = max(sxy * sxy / sxx if sxx > 0 else 0.0, sy * sy / n)
        if gain > best:
            best, cut = gain, idx[order[m]]
    return cut


@njit(cache=True)
def _segment_sites(first, last, a_a, a_b, slope, g, last_start):
    """:func:`_across`'s sites, every pixel ``first`` to ``last`` along the axis: their pixels, centres, the
    segment's prediction across there (through ``(a_a, a_b)`` with ``slope``), and where each profile starts (``g + 1``
    before the prediction, at most ``last_start``)."""
    idx = np.arange(first, last + 1)
    s = idx + 0.5
    b_pred = a_b + (s - a_a) * slope
    start = np.empty(idx.shape[0], np.int64)
    for k in range(idx.shape[0]):
        start[k] = min(max(np.int64(math.floor(b_pred[k])) - g - 1, 0), last_start)
    return idx, s, b_pred, start


@njit(cache=True)
def edge_line(grey, start, s, b_pred, gate_px, min_step, polarity):
    """:func:`_across`'s core: the sites' edges (:func:`site_edges`) and the line ``t = c0 + c1 s`` through them
    (:func:`_robust_fit`, three rounds). ``(n, c0, c1, s_lo, s_hi)``: the inliers' count (-1 with fewer than 3),
    the line, the inliers' extreme sites."""
    t, has, _ = site_edges(grey, start, b_pred, gate_px, min_step, polarity)
    if has.sum() < 3:
        return -1, 0.0, 0.0, 0.0, 0.0
    ok, c0, c1, inl = _robust_fit(s, t, has, b_pred, 3, 3)
    if not ok:
        return -1, 0.0, 0.0, 0.0, 0.0
    on = s[inl]
    return int(inl.sum()), c0, c1, on.min(), on.max()
