"""Where a doorway's frame is: the strip of wall, ``FRAME_WIDTH_M`` wide, beside each post.

A door frame lies on the wall round an opening, in line with the doorway: on every wall piece that runs
along the doorway's direction (within about 11 deg) and comes within the frame's width of a post. The
rendered camera sees a post as the frame's long vertical edge, so a post with no such wall piece facing the
viewer (a corridor's side wall meeting the opening square on, or the far face of a thick wall) shows
nothing to find. The renderer draws the frame from :func:`frame_walls`; the door places ask
:func:`posts_framed` of the side they are built on, so a place never promises posts the camera cannot see.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from shapely import points

from vgnav.floorplan.model import Doorway, FloorPlan

FRAME_WIDTH_M = 0.06  # the frame's width on the wall round each opening (m)
FRAME_ALIGN_COS = 0.98  # a framed wall piece runs along the doorway within acos(0.98) = 11.5 deg
FACE_PROBE_M = 0.01  # a framed piece faces a side when free space lies this far off it on that side

__all__ = ["FRAME_WIDTH_M", "frame_walls", "posts_framed"]


def frame_walls(a: np.ndarray, b: np.ndarray, posts: np.ndarray, post_dir: np.ndarray,
                width_m: float = FRAME_WIDTH_M) -> list[np.ndarray]:
    """Per wall segment ``a[i] -> b[i]`` ((n, 2) each, m), the indices of the ``posts`` ((m, 2)) it frames: those
    within ``width_m`` of it whose doorway direction ``post_dir`` ((m, 2), unit) it runs along."""
    posts = np.asarray(posts, float).reshape(-1, 2)
    post_dir = np.asarray(post_dir, float).reshape(-1, 2)
    out = []
    for p, q in zip(np.asarray(a, float), np.asarray(b, float)):
        ab = q - p
        if not len(posts):
            out.append(np.zeros(0, int))
            continue
        t = np.clip(((posts - p) @ ab) / max(ab @ ab, 1e-12), 0, 1)
        d = np.linalg.norm(posts - (p + t[:, None] * ab), axis=1)
        along = np.abs(post_dir @ ab) / max(np.linalg.norm(ab), 1e-12)
        out.append(np.flatnonzero((d <= width_m + 1e-9) & (along > FRAME_ALIGN_COS)))
    return out


def _wall_segments(plan: FloorPlan) -> tuple[np.ndarray, np.ndarray]:
    fs = plan.free_space
    polys = getattr(fs, "geoms", [fs])
    a, b = [], []
    for poly in polys:
        for ring in [poly.exterior, *poly.interiors]:
            c = np.asarray(ring.coords, float)
            a.append(c[:-1])
            b.append(c[1:])
    return np.concatenate(a), np.concatenate(b)


@lru_cache(maxsize=1024)
def posts_framed(plan: FloorPlan, door: Doorway, side: float, width_m: float = FRAME_WIDTH_M) -> bool:
    """Whether each post of ``door`` (one face of a doorway) has its frame on a wall piece that faces ``side``
    (+1 the side ``door.normal`` points to, -1 the other): a framed piece (:func:`frame_walls`) with free space
    ``FACE_PROBE_M`` off it towards that side, at a point of it within ``width_m`` of the post. Remembered per
    plan, door and side (the place's pointwise test asks it at every point)."""
    a, b = _wall_segments(plan)
    posts = np.array([door.post_a, door.post_b], float)
    framing = frame_walls(a, b, posts, np.array([door.direction, door.direction]), width_m)
    probe = FACE_PROBE_M * side * door.normal
    seen = [False, False]
    for i, idx in enumerate(framing):
        for k in idx:
            if not seen[k] and _faces(plan, a[i], b[i], posts[k], probe, width_m):
                seen[k] = True
    return all(seen)


def _faces(plan: FloorPlan, p: np.ndarray, q: np.ndarray, post: np.ndarray, probe: np.ndarray,
           width_m: float) -> bool:
    """Free space just off segment ``p -> q`` along ``probe``, at a point of it within ``width_m`` of ``post``."""
    ab = q - p
    t0 = float(np.clip(((post - p) @ ab) / max(ab @ ab, 1e-12), 0, 1))
    ts = np.clip(t0 + np.linspace(-1, 1, 9) * width_m / max(float(np.linalg.norm(ab)), 1e-12), 0, 1)
    pts = p + ts[:, None] * ab
    near = np.linalg.norm(pts - post, axis=1) <= width_m + 1e-9
    return bool(np.any(plan.free_space.contains(points(pts[near] + probe))))
