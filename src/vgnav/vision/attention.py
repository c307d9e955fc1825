"""Where in the image the detector looks: windows round the predicted features' gates.

A tracker looks for a feature near where it is predicted (ViSP's moving-edge trackers search along the
predicted contour only); the rest of the image is not read. Here the windows are axis-aligned rectangles of
pixels ``[x0, x1) x [y0, y1)`` (vgnav pixels, :mod:`vgnav.vision.camera`) in which the line segment detector
runs:

* a wall/floor line's gate, a band ``gate`` px either side of the predicted line and ``along`` px beyond its
  ends, is covered by one box, or for a steep line by *tiles* along its dominant image axis (a diagonal
  line's bounding box would be most of the image): as many equal tiles as make the least area. Each tile
  *owns* its part of that axis and reads ``overlap_px`` more on either side, so that the detector's border
  effects fall outside the part it owns; its segments are clipped to the part it owns
  (:func:`clip_segments`), and the pieces of one edge from neighbouring tiles meet end to end.
* a doorway's posts: one box round the predicted floor contacts, the points up the posts and the floor lines
  beyond them, grown by the gate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Window", "line_windows", "box_around", "clip_segments"]

TILE_PX = 40  # the shortest tile (px along the line's axis)
OVERLAP_PX = 12
TILE_COST_PX = 2000  # a tile's overhead and its boundary's risk (a piece of the line cut short), as pixels
MARGIN_PX = 6  # read this far beyond a gate (the detector's support round an edge)


@dataclass(frozen=True)
class Window:
    """Pixels ``[x0, x1) x [y0, y1)``; the segments found in it are kept where their ``axis`` coordinate (0: u,
    1: v) lies in ``[own_lo, own_hi)`` (all of them when ``axis`` is None)."""

    x0: int
    y0: int
    x1: int
    y1: int
    axis: int | None = None
    own_lo: float = -math.inf
    own_hi: float = math.inf

    @property
    def area(self) -> int:
        return max(0, self.x1 - self.x0) * max(0, self.y1 - self.y0)


def _clipped(x0, y0, x1, y1, width: int, height: int, **own) -> Window | None:
    x0, y0 = max(0, int(math.floor(x0))), max(0, int(math.floor(y0)))
    x1, y1 = min(width, int(math.ceil(x1))), min(height, int(math.ceil(y1)))
    return Window(x0, y0, x1, y1, **own) if x1 > x0 and y1 > y0 else None


def box_around(points_uv, grow_px: float, width: int, height: int) -> Window | None:
    """The window round image points (N, 2; NaN rows ignored) grown by ``grow_px``, clipped to the image; None
    when nothing of it is in the image."""
    p = np.asarray(points_uv, float).reshape(-1, 2)
    p = p[np.all(np.isfinite(p), axis=1)]
    if not len(p):
        return None
    if not math.isfinite(grow_px):  # an unbounded gate: the whole image
        return Window(0, 0, width, height)
    lo, hi = p.min(axis=0) - grow_px, p.max(axis=0) + grow_px
    return _clipped(lo[0], lo[1], hi[0], hi[1], width, height)


def line_windows(ends_uv, gate_px: float, along_px: float, width: int, height: int, tile_px: int = TILE_PX,
                 overlap_px: int = OVERLAP_PX, margin_px: float = MARGIN_PX) -> list[Window]:
    """Tiles covering the gate of a line predicted at ``ends_uv`` (2, 2, px): ``gate_px`` + ``margin_px`` either
    side of it, from ``along_px`` before its first end to ``along_px`` past its second (module docstring)."""
    p = np.asarray(ends_uv, float)
    d = p[1] - p[0]
    length = float(np.hypot(*d))
    if not length > 0 or not np.all(np.isfinite(p)):
        return []
    if not (math.isfinite(gate_px) and math.isfinite(along_px)):  # an unbounded gate: the whole image
        return [Window(0, 0, width, height)]
    d = d / length
    ax = 0 if abs(d[0]) >= abs(d[1]) else 1  # the dominant axis: the tiles run along it
    bx = 1 - ax
    half = gate_px + margin_px
    n = np.array([-d[1], d[0]])
    ends = [p[0] - along_px * d, p[1] + along_px * d]
    corners = np.array([e + s * half * n for e in ends for s in (-1.0, 1.0)])
    limit = (width, height)
    lo, hi = max(0.0, corners[:, ax].min()), min(float(limit[ax]), corners[:, ax].max())
    slope = d[bx] / d[ax]  # b per a along the line
    half_b = half / abs(d[ax])  # the band's half-width measured along b
    b_lo, b_hi = corners[:, bx].min(), corners[:, bx].max()

    def tiles(n: int) -> list[Window]:
        out, step = [], (hi - lo) / n
        for k in range(n):
            own_lo, own_hi = lo + k * step, (lo + (k + 1) * step if k < n - 1 else hi)
            r0, r1 = own_lo - overlap_px, own_hi + overlap_px
            b_at = p[0][bx] + (np.array([r0, r1]) - p[0][ax]) * slope
            b0, b1 = max(b_at.min() - half_b, b_lo), min(b_at.max() + half_b, b_hi)
            own = {"axis": ax, "own_lo": -math.inf if k == 0 else own_lo, "own_hi": math.inf if k == n - 1 else own_hi}
            w = (_clipped(r0, b0, r1, b1, width, height, **own) if ax == 0
                 else _clipped(b0, r0, b1, r1, width, height, **own))
            if w is not None:
                out.append(w)
        return out

    if not hi > lo:
        return []
    # as many tiles as make the least area, each tile beyond the first counted as TILE_COST_PX more pixels
    best = None
    for n in range(1, max(1, int((hi - lo) // tile_px)) + 1):
        t = tiles(n)
        cost = sum(w.area for w in t) + TILE_COST_PX * (n - 1)
        if best is None or cost < best[0]:
            best = (cost, t)
    return best[1]


def clip_segments(segments: np.ndarray, window: Window) -> np.ndarray:
    """``segments`` (N, 4: u0, v0, u1, v1) cut to the part of ``window``'s axis it owns; those with nothing
    there left out."""
    if window.axis is None or not len(segments):
        return segments
    k = window.axis
    s = np.asarray(segments, float)
    a0, a1 = s[:, k], s[:, 2 + k]
    lo, hi = window.own_lo, window.own_hi
    keep = (np.maximum(a0, a1) > lo) & (np.minimum(a0, a1) < hi)
    s, a0, a1 = s[keep], a0[keep], a1[keep]
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lo = np.where(a1 != a0, (lo - a0) / (a1 - a0), -np.inf)
        t_hi = np.where(a1 != a0, (hi - a0) / (a1 - a0), np.inf)
    t0 = np.clip(np.maximum(0.0, np.minimum(t_lo, t_hi)), 0.0, 1.0)
    t1 = np.clip(np.minimum(1.0, np.maximum(t_lo, t_hi)), 0.0, 1.0)
    start, delta = s[:, :2], s[:, 2:] - s[:, :2]
    return np.hstack([start + t0[:, None] * delta, start + t1[:, None] * delta])
