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

__all__ = ["DetectedLine", "line_segments", "fit_line", "match_line", "collinear_groups"]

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


def line_segments(image: np.ndarray, min_length_px: float = 10.0) -> np.ndarray:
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
               gate_deg: float = 3.0) -> DetectedLine | None:
    """The line among ``segments`` that a prediction (its end points in pixels, (2, 2)) expects: of the
    segments both of whose ends lie within ``gate_px`` of the predicted line and whose direction is within
    ``gate_deg`` of it, the longest collinear group (:func:`collinear_groups`), fitted (:func:`fit_line`);
    None when none passes the gate."""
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
    groups = collinear_groups(segments[ok])
    if not groups:
        return None
    return fit_line(max(groups, key=lambda g: _length(g).sum()), intrinsics)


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
