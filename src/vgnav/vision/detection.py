"""Image features detected in camera images: line segments (OpenCV's LSD), the wall/floor line fitted to
the segments a prediction gates.

Coordinates are vgnav's continuous pixels (:mod:`vgnav.vision.camera`: pixel ``i`` spans ``[i, i + 1]``);
OpenCV puts pixel centres at integers, so its coordinates are shifted by half a pixel on the way out.
A line is fitted by total least squares to the end points of the segments that lie within ``gate_px``
of the predicted line and within ``gate_deg`` of its direction, each end point weighted by its segment's
length; the result is the normalized ``(rho, theta)`` the strategies servo on
(:func:`~vgnav.vision.lines.line_through_image_points`) and the extreme ends of the segments used.
OpenCV is imported only when an image is processed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.vision.camera import CameraIntrinsics
from vgnav.vision.lines import line_through_image_points

__all__ = ["DetectedLine", "line_segments", "fit_line", "match_line", "collinear_groups", "post_edges", "PostFoot"]

OPENCV_CENTRE_PX = 0.5  # OpenCV's pixel centre (i, j) is vgnav's (i + 0.5, j + 0.5)


@dataclass(frozen=True)
class DetectedLine:
    """A line fitted to image segments: normalized ``(rho, theta)``, its end points in pixels (2, 2) and
    normalized (2, 2), the image length it was fitted on (px) and the segments used (K, 4)."""

    rho: float
    theta: float
    ends_uv: np.ndarray
    ends_xy: np.ndarray
    length_px: float
    segments: np.ndarray


MIN_SEGMENT_PX = 10.0
"""The shortest line segment the detector reports (px): a line imaged shorter cannot be found."""


def line_segments(image: np.ndarray, min_length_px: float = MIN_SEGMENT_PX) -> np.ndarray:
    """The straight edges of ``image`` (H, W, 3 RGB or H, W grey, uint8) by OpenCV's line segment detector:
    (N, 4) rows ``u0, v0, u1, v1`` in vgnav pixels, those shorter than ``min_length_px`` left out."""
    import cv2

    grey = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    found = cv2.createLineSegmentDetector().detect(np.ascontiguousarray(grey))[0]
    if found is None:
        return np.zeros((0, 4))
    segs = found.reshape(-1, 4).astype(float) + OPENCV_CENTRE_PX
    length = np.hypot(segs[:, 2] - segs[:, 0], segs[:, 3] - segs[:, 1])
    return segs[length >= min_length_px]


def fit_line(segments: np.ndarray, intrinsics: CameraIntrinsics) -> DetectedLine | None:
    """The line through ``segments`` (K, 4, pixels) by total least squares on their end points weighted by
    length: through the weighted centroid along the principal direction; None for no segment."""
    if len(segments) == 0:
        return None
    ends = segments.reshape(-1, 2)
    length = np.repeat(np.hypot(segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1]), 2)
    w = length / length.sum()
    c = w @ ends
    cov = (ends - c).T @ ((ends - c) * w[:, None])
    _, vecs = np.linalg.eigh(cov)
    d = vecs[:, 1]
    s = (ends - c) @ d
    ends_uv = np.array([_to_border(c, d, s.min(), intrinsics), _to_border(c, d, s.max(), intrinsics)])
    ends_xy = intrinsics.to_normalized(ends_uv)
    rho, theta = line_through_image_points(ends_xy[0], ends_xy[1])
    return DetectedLine(rho, theta, ends_uv, ends_xy, float(length.sum() / 2), segments)


BORDER_PX = 2.0
"""A detected end this near the image's edge is where the image cuts the line: it is moved along the line
onto the edge (the detector stops a pixel or so short of it)."""


def _to_border(c: np.ndarray, d: np.ndarray, s: float, K: CameraIntrinsics) -> np.ndarray:
    end = c + s * d
    w, h = K.width_px, K.height_px
    if min(end[0], w - end[0], end[1], h - end[1]) > BORDER_PX:
        return end
    step = d if s >= 0 else -d  # outwards along the line
    with np.errstate(divide="ignore", invalid="ignore"):
        ts = [t for t in ((0 - end[0]) / step[0], (w - end[0]) / step[0], (0 - end[1]) / step[1],
                          (h - end[1]) / step[1]) if np.isfinite(t) and t >= 0]
    t = min(ts) if ts else 0.0
    return end + step * t if t <= 2 * BORDER_PX else end


def match_line(segments: np.ndarray, predicted_ends_uv, intrinsics: CameraIntrinsics, gate_px: float = 6.0,
               gate_deg: float = 3.0, groups_out: list | None = None, along_px: float | None = None) -> DetectedLine | None:
    """The line among ``segments`` that a prediction (its end points in pixels, (2, 2)) expects: of the
    segments both of whose ends lie within ``gate_px`` of the predicted line and whose direction is within
    ``gate_deg`` of it, the longest collinear group (:func:`collinear_groups`), fitted (:func:`fit_line`);
    None when none passes the gate. ``groups_out``, when given, receives every group, longest first.

    ``along_px``: the predicted segment's extent matters too: segments wholly more than ``along_px`` beyond
    either predicted end are left out, and of the group the piece without a gap (:func:`_chain_on`) that
    overlaps the prediction most is fitted (a collinear wall beyond a doorway's gap, or beyond the wall's end,
    is not this wall)."""
    p = np.asarray(predicted_ends_uv, float)
    d = p[1] - p[0]
    if not np.linalg.norm(d) > 0 or len(segments) == 0:
        return None
    d = d / np.linalg.norm(d)
    n = np.array([-d[1], d[0]])
    a, b = segments[:, :2], segments[:, 2:]
    off_a, off_b = (a - p[0]) @ n, (b - p[0]) @ n
    sd = b - a
    cos = np.abs(sd @ d) / np.maximum(np.linalg.norm(sd, axis=1), 1e-12)
    ok = (np.abs(off_a) <= gate_px) & (np.abs(off_b) <= gate_px) & (cos >= math.cos(math.radians(gate_deg)))
    span = float(np.linalg.norm(p[1] - p[0]))
    if along_px is not None:
        s_a, s_b = (a - p[0]) @ d, (b - p[0]) @ d
        ok &= (np.maximum(s_a, s_b) >= -along_px) & (np.minimum(s_a, s_b) <= span + along_px)
    groups = sorted(collinear_groups(segments[ok]), key=lambda g: -_length(g).sum())
    if groups_out is not None:
        groups_out.extend(groups)
    if not groups:
        return None
    best = groups[0] if along_px is None else _chain_on(groups[0], p[0], d, span)
    return fit_line(best, intrinsics)


GAP_PX = 4.0
"""Collinear segments more than this far apart along their line are separate pieces (a doorway's gap)."""


def _chain_on(group: np.ndarray, origin, d, span: float) -> np.ndarray:
    """Of a collinear ``group``, the run of segments without a gap over ``GAP_PX`` that overlaps the predicted
    extent ``[0, span]`` (along ``d`` from ``origin``) most: a wall's own piece, not the collinear wall beyond a
    doorway or past its end."""
    s0 = (group[:, :2] - origin) @ d
    s1 = (group[:, 2:] - origin) @ d
    lo, hi = np.minimum(s0, s1), np.maximum(s0, s1)
    order = np.argsort(lo)
    chains, current, reach = [], [order[0]], hi[order[0]]
    for k in order[1:]:
        if lo[k] > reach + GAP_PX:
            chains.append(current)
            current = []
        current.append(k)
        reach = max(reach, hi[k])
    chains.append(current)
    overlap = [max(0.0, min(hi[c].max(), span) - max(lo[c].min(), 0.0)) for c in chains]
    return group[chains[int(np.argmax(overlap))]]


def _length(segments: np.ndarray) -> np.ndarray:
    return np.hypot(segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1])


def collinear_groups(segments: np.ndarray, tol_px: float = 2.0, tol_deg: float = 1.0) -> list[np.ndarray]:
    """``segments`` grouped into lines: greedily, the longest left and every segment whose ends lie within
    ``tol_px`` of its line and whose direction is within ``tol_deg`` of it (one image line found in pieces,
    an occluder or a doorway's gap between them)."""
    left = segments[np.argsort(-_length(segments))]
    groups = []
    while len(left):
        a, b = left[0, :2], left[0, 2:]
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([-d[1], d[0]])
        sd = left[:, 2:] - left[:, :2]
        cos = np.abs(sd @ d) / np.maximum(np.linalg.norm(sd, axis=1), 1e-12)
        near = ((np.abs((left[:, :2] - a) @ n) <= tol_px) & (np.abs((left[:, 2:] - a) @ n) <= tol_px)
                & (cos >= math.cos(math.radians(tol_deg))))
        near[0] = True
        groups.append(left[near])
        left = left[~near]
    return groups


VERTICAL_TOL_DEG, VERTICAL_TOL_PX = 1.0, 1.0
"""A post's edge runs to the verticals' vanishing point within this angle plus the angle its own end points' error
(px) subtends over its length (the vanishing point depends on the tilt alone, not on the believed pose)."""

POLARITY_OFFSETS_PX = (1.0, 2.5)  # the grey level is read this far either side of an edge (the best counts: a
# frame seen edge-on is a thin band)
MIN_CONTRAST = 12.0        # grey levels (of 255) by which the frame's side must be darker


def _side_contrast(grey: np.ndarray, segments: np.ndarray, side: np.ndarray) -> np.ndarray:
    """Per segment (K, 4): the mean grey on the side opposite ``side`` (a unit image vector) minus the mean on
    ``side``, read at each of ``POLARITY_OFFSETS_PX`` from the edge: the largest difference (NaN where a side is
    wholly outside the image). One read of ``grey`` for all of them."""
    h, w = grey.shape
    segs = np.asarray(segments, float).reshape(-1, 4)
    ts = np.linspace(0.2, 0.8, 7)
    pts = segs[:, None, :2] + ts[None, :, None] * (segs[:, None, 2:] - segs[:, None, :2])  # (K, 7, 2)
    offs = np.array([s * o for o in POLARITY_OFFSETS_PX for s in (-1.0, 1.0)])  # far side, frame side, ...
    q = pts[:, None, :, :] + offs[None, :, None, None] * np.asarray(side, float)  # (K, 4, 7, 2)
    ij = np.floor(q).astype(int)  # vgnav pixel i spans [i, i + 1]
    ok = (ij[..., 0] >= 0) & (ij[..., 0] < w) & (ij[..., 1] >= 0) & (ij[..., 1] < h)
    values = np.zeros(ok.shape)
    if ok.any():
        values[ok] = grey[ij[..., 1][ok], ij[..., 0][ok]]
    with np.errstate(invalid="ignore", divide="ignore"):
        means = (values * ok).sum(axis=2) / ok.sum(axis=2)  # (K, 4)
    diff = means[:, 0::2] - means[:, 1::2]
    return np.max(diff, axis=1)


def _intersect(p, d, q, e):
    """The point where line ``p + s d`` meets line ``q + t e`` (None when parallel)."""
    den = d[0] * e[1] - d[1] * e[0]
    if abs(den) < 1e-9:
        return None
    s = ((q[0] - p[0]) * e[1] - (q[1] - p[1]) * e[0]) / den
    return p + s * d


@dataclass(frozen=True)
class PostFoot:
    """A door post found in an image: its floor contact ``uv`` (pixels) and, when seen, the wall's floor line
    through it (``floor_ends_uv`` (2, 2), the line beside the post on the frame's side; None when not seen)."""

    uv: np.ndarray
    floor_ends_uv: np.ndarray | None


def post_edges(grey: np.ndarray, segments: np.ndarray, contact_uv, top_uv, outward_uv, floor_out_uv,
               intrinsics: CameraIntrinsics, vertical_vp, gate_px: float, gate_deg: float,
               min_length_px: float = 15.0) -> list:
    """Candidate floor contacts of one door post (:class:`PostFoot`): a doorway's post is the inner vertical
    edge of its frame, the dark frame on the outer side. Predicted: the contact ``contact_uv``, a point
    ``top_uv`` up the post, the image direction ``outward_uv`` from the contact towards the frame, and
    ``floor_out_uv``, a point of the floor line of the wall beyond the post.

    Of ``segments`` running to ``vertical_vp`` (the homogeneous image point where the world's verticals meet,
    which depends on the camera's tilt alone) within ``VERTICAL_TOL_DEG`` plus the angle ``VERTICAL_TOL_PX``
    subtends over the segment, passing within ``gate_px`` of the contact,
    reaching down to within ``gate_px`` plus 30 % of the post's predicted image (up to ``top_uv``) of it, at
    least ``min_length_px`` long, with the outer side at least ``MIN_CONTRAST`` grey levels darker than the
    inner: each collinear group is one candidate. Its contact is the corner where its line meets the wall's
    floor line beside it (:func:`_floor_line_at`: segments on the frame's side, in the predicted floor line's
    direction, starting at the edge's line at or below its lowest end), else the group's lowest end."""
    c, t = np.asarray(contact_uv, float), np.asarray(top_uv, float)
    up = t - c
    if not np.linalg.norm(up) > 0 or len(segments) == 0:
        return []
    up = up / np.linalg.norm(up)
    n = np.array([-up[1], up[0]])
    out = np.asarray(outward_uv, float)
    side = n if out @ n >= 0 else -n  # the frame's side of the edge
    vp = np.asarray(vertical_vp, float)
    reach = gate_px + 0.3 * float(np.linalg.norm(t - c))  # the edge may stop short of the floor (the corner)
    idx = _post_segments(segments, c, up, n, vp, reach, gate_px, gate_deg, min_length_px)
    if not len(idx):
        return []
    idx = idx[_side_contrast(grey, segments[idx], side) >= MIN_CONTRAST]
    if not len(idx):
        return []
    floor_dir = np.asarray(floor_out_uv, float) - c
    floor_dir = floor_dir / max(float(np.linalg.norm(floor_dir)), 1e-12)
    found = [_group_foot(g, segments, vp, up, floor_dir, gate_deg, reach)
             for g in _vertical_groups(segments[idx], vp, c[1])]
    return _outermost(found, side, SAME_POST_PX)


def _post_segments(segments: np.ndarray, c, up, n, vp, reach: float, gate_px: float, gate_deg: float,
                   min_length_px: float) -> np.ndarray:
    """The indices of the ``segments`` (N, 4, px) that may be the post's edge (:func:`post_edges`): running to the
    verticals' vanishing point ``vp`` (homogeneous) within ``VERTICAL_TOL_DEG`` plus the angle ``VERTICAL_TOL_PX``
    subtends over each, within ``gate_px`` of the predicted contact ``c`` across the post (``n``, the unit normal to
    its direction ``up``) and within ``gate_deg`` of it at the far end, the lower end within ``-gate_px`` to
    ``reach`` px up the post from the contact, at least ``min_length_px`` long."""
    a, b = segments[:, :2], segments[:, 2:]
    sd = b - a
    length = np.linalg.norm(sd, axis=1)
    # a post is vertical: its image runs to the vanishing point of the verticals wherever it is
    to_vp = vp[:2][None, :] - 0.5 * (a + b) * vp[2]
    cos = np.abs(np.einsum("ij,ij->i", sd, to_vp)) / np.maximum(length * np.linalg.norm(to_vp, axis=1), 1e-12)
    cos_min = np.cos(np.radians(VERTICAL_TOL_DEG) + np.arctan(VERTICAL_TOL_PX / np.maximum(length, 1e-12)))
    off = np.abs((a - c) @ n)
    low = np.minimum((a - c) @ up, (b - c) @ up)  # the segment's lower end along the post (0 at the contact)
    ok = ((cos >= cos_min) & (off <= gate_px) & (low >= -gate_px) & (low <= reach)
          & (length >= min_length_px))
    ok &= (np.abs((b - c) @ n) <= gate_px + length * math.sin(math.radians(gate_deg)))
    return np.flatnonzero(ok)


def _group_foot(g: np.ndarray, segments: np.ndarray, vp, up, floor_dir, gate_deg: float, reach: float) -> PostFoot:
    """One candidate post from a group ``g`` of its edge's segments (px): the vertical through the group's
    length-weighted centre (its line to the vanishing point ``vp``), its contact the corner where that line meets
    the wall's floor line beside it (:func:`_floor_line_at`, among all ``segments``), else the group's lowest end
    along it."""
    ends = g.reshape(-1, 2)
    w = np.repeat(np.hypot(g[:, 2] - g[:, 0], g[:, 3] - g[:, 1]), 2)
    centre = (w @ ends) / w.sum()  # the vertical through the group's weighted centre: the line to the vanishing point
    d = vp[:2] - centre * vp[2]
    d = d / max(float(np.linalg.norm(d)), 1e-12)
    d = d if d @ up >= 0 else -d
    foot = centre + ((ends - centre) @ d).min() * d
    floor = _floor_line_at(segments, centre, d, foot, floor_dir, gate_deg + 5.0, reach)
    if floor is not None:
        x = _intersect(centre, d, floor[0], floor[1] - floor[0])
        if x is not None:
            foot = x
    return PostFoot(foot, floor)


def _vertical_groups(segments: np.ndarray, vp: np.ndarray, row_v: float, tol_px: float = 2.0) -> list[np.ndarray]:
    """Near-vertical ``segments`` grouped into the images of vertical lines: each segment's line to the vanishing
    point ``vp`` of the verticals (homogeneous) crosses the image row ``row_v`` at some ``u``; greedily, the
    longest segment left and every one crossing within ``tol_px`` of it (one edge found in pieces, whatever the
    pieces' own directions)."""
    mid = 0.5 * (segments[:, :2] + segments[:, 2:])
    to = vp[None, :2] - mid * vp[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u_at = mid[:, 0] + (row_v - mid[:, 1]) / to[:, 1] * to[:, 0]
    order = np.argsort(-_length(segments))
    left, groups = list(order), []
    while left:
        ref = u_at[left[0]]
        near = [k for k in left if abs(u_at[k] - ref) <= tol_px]
        near = near if left[0] in near else [left[0]] + near
        groups.append(segments[near])
        left = [k for k in left if k not in near]
    return groups


CORNER_PX = 3.0  # a floor line's corner lies this near the post's edge line
CORNER_GAP_PX = 20.0  # ... and its detected piece starts at most this far from the corner (the piece under the
# frame, a few pixels, is often too short for the detector)


def _floor_line_at(segments, centre, d, foot, floor_dir, tol_deg: float, reach: float):
    """The wall's floor line beside a post edge (the line ``centre + s d``, lowest detected end ``foot``): the
    longest collinear group of segments within ``tol_deg`` of ``floor_dir`` whose line meets the edge's line
    between ``reach`` below the foot and ``CORNER_PX`` above it, each starting within ``CORNER_GAP_PX`` of that
    corner and running away from it along ``floor_dir`` (the frame's side). Its end points (2, 2), or None."""
    if len(segments) == 0:
        return None
    a, b = segments[:, :2], segments[:, 2:]
    sd = b - a
    length = np.maximum(np.linalg.norm(sd, axis=1), 1e-12)
    cos = np.abs(sd @ floor_dir) / length
    near = []
    for k in np.flatnonzero(cos >= math.cos(math.radians(tol_deg))):
        x = _intersect(centre, d, a[k], sd[k])
        if x is None or not -reach <= (x - foot) @ d <= CORNER_PX:
            continue
        s0, s1 = sorted(((a[k] - x) @ floor_dir, (b[k] - x) @ floor_dir))
        if -CORNER_PX <= s0 <= CORNER_GAP_PX:  # starts at the corner (or past the frame's width) and runs away
            near.append(k)
    if not near:
        return None
    groups = collinear_groups(segments[near])
    best = max(groups, key=lambda g: _length(g).sum())
    ends = best.reshape(-1, 2)
    s = (ends - ends.mean(axis=0)) @ floor_dir
    return np.array([ends[np.argmin(s)], ends[np.argmax(s)]])


SAME_POST_PX = 10.0
"""Candidates of one post closer than this (px, across the post) are one doorway's: the frame's inner edge is the
outermost of them; the others are the jamb's far corner of a thick wall, seen inside the opening."""


def _outermost(feet: list, side: np.ndarray, within_px: float) -> list:
    """``feet`` (:class:`PostFoot`) with each cluster (closer than ``within_px`` across the post's direction)
    reduced to its foot farthest towards ``side`` (the frame)."""
    order = sorted(feet, key=lambda f: -(f.uv @ side))
    kept = []
    for f in order:
        if all(abs((f.uv - k.uv) @ side) > within_px for k in kept):
            kept.append(f)
    return kept
