"""Recognition without ids: which detected image feature is which map landmark (data association).

The camera returns unlabelled line segments; every doorway looks like every other. A landmark is
recognised by *prediction and gating*: its features are projected from the robot's believed camera pose
(odometry and the map), and a detection is accepted only inside a gate round the prediction whose size comes
from the pose's uncertainty, propagated by sigma points (:func:`gate_from_uncertainty`: the predicted
features' 3-D points projected from the believed pose moved by ``+-k sigma`` in x, y and heading; the gate is
the largest image displacement, plus the detector's own error). Inside the gate:

- a wall/floor line: the segments collinear with it grouped (:func:`~vgnav.vision.detection.collinear_groups`);
  the longest group is the line, unless a second group as long (at least ``AMBIGUOUS_FRACTION`` of it) lies
  off that line: ``ambiguous``; nothing: ``not_found``;
- a doorway: each post's candidates (:func:`~vgnav.vision.detection.post_edges`: the door frame's inner
  vertical edges, the frame on the outer side) paired A with B; a pair is kept when its floor contacts,
  back-projected on the floor from the believed pose, are the doorway's width apart (within
  ``width_tolerance``); one pair is the doorway, none ``not_found``, two or more apart ``ambiguous`` (two
  identical doors in one gate give ``ambiguous``, never the wrong one).

Pure functions of arrays: the prediction itself (what the map says is in view) is the caller's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.vision.association_kernel import pinhole_project, sigma_displacements
from vgnav.vision.camera import CameraIntrinsics
from vgnav.vision.detection import match_line, post_edges

__all__ = ["NOT_FOUND", "AMBIGUOUS", "Gate", "gate_from_uncertainty", "associate_line",
           "associate_door", "door_pairs", "tracked_pair", "resolve_doors", "same_pair", "floor_point", "image_of",
           "pinhole_project", "AMBIGUOUS_FRACTION"]

NOT_FOUND, AMBIGUOUS = "not_found", "ambiguous"
AMBIGUOUS_FRACTION = 0.5  # a second line in the gate at least this long (relative to the first) makes it ambiguous


@dataclass(frozen=True)
class Gate:
    """Accept a detection within ``px`` pixels and ``deg`` degrees of the prediction."""

    px: float
    deg: float


MIN_GATE = Gate(4.0, 2.0)  # the detector's own error: the smallest gate

DEPTH_SLACK_M = 0.1  # the door model's own error in depth (a thick wall's faces, the frame)


@dataclass(frozen=True)
class DepthGate:
    """Accept a doorway's post pair when its feet, back-projected on the floor from the believed camera, lie at a
    mean horizontal distance within ``tol_m`` of the doorway's predicted ``distance_m``. The image gate is
    isotropic in pixels, but a depth error shrinks in the image with distance: a doorway twice as far seen
    through a nearer one's opening has posts a few pixels from the nearer one's, yet metres behind them. The
    feet's distance does not depend on the believed position or heading (only on the known tilt and height), so
    this gate is the position uncertainty plus the depth a pixel's error makes."""

    distance_m: float
    tol_m: float

    def accepts(self, pair_uv, wTc: np.ndarray, K: CameraIntrinsics) -> bool:
        return self.accepts_feet([floor_point(uv, wTc, K) for uv in pair_uv], wTc)

    def accepts_feet(self, feet, wTc: np.ndarray) -> bool:
        """:meth:`accepts` for the feet already back-projected on the floor (x, y each; None for a ray not going
        down)."""
        if any(f is None for f in feet):
            return False
        ex, ey = float(wTc[0, 3]), float(wTc[1, 3])
        d = sum(math.hypot(float(f[0]) - ex, float(f[1]) - ey) for f in feet) / len(feet)
        return abs(d - self.distance_m) <= self.tol_m


def depth_gate(posts_w, wTc: np.ndarray, K: CameraIntrinsics, sigma_xy_m: float, k: float = 3.0,
               detector_px: float = MIN_GATE.px) -> DepthGate:
    """The :class:`DepthGate` of a doorway with posts ``posts_w`` (2, 2+, world) seen from the believed ``wTc``: its
    predicted distance ``d`` (the posts' mean horizontal distance), tolerance ``2 k sigma_xy`` (x and y summed, as
    :func:`gate_from_uncertainty` sums them) ``+ d^2 detector_px / (f_y h)`` (the depth of a floor point moved
    ``detector_px`` in the image, ``h`` the camera's height) ``+ DEPTH_SLACK_M``."""
    ex, ey, ez = (float(v) for v in np.asarray(wTc, float)[:3, 3])
    P = np.asarray(posts_w, float)[:, :2].tolist()
    d = sum(math.hypot(x - ex, y - ey) for x, y in P) / len(P)
    h = max(ez, 1e-3)
    return DepthGate(d, 2.0 * k * sigma_xy_m + d * d * detector_px / (K.fy_px * h) + DEPTH_SLACK_M)


def image_of(points_w: np.ndarray, wTc: np.ndarray, K: CameraIntrinsics) -> np.ndarray:
    """Pixels (N, 2) of world points (N, 3) seen from ``wTc`` (NaN behind the camera), pinhole."""
    P = np.ascontiguousarray(np.atleast_2d(np.asarray(points_w, float)))
    out = np.empty((P.shape[0], 2))
    pinhole_project(P, np.ascontiguousarray(wTc, float), K.fx_px, K.fy_px, K.cx_px, K.cy_px, out)
    return out


def gate_from_uncertainty(points_w, wTc: np.ndarray, K: CameraIntrinsics, sigma_xy_m: float, sigma_theta_rad: float,
                          k: float = 3.0, floor: Gate = MIN_GATE) -> Gate:
    """The gate round the image of ``points_w`` (N, 3, world) seen from the believed ``wTc`` when the base pose is
    uncertain by ``sigma_xy_m`` / ``sigma_theta_rad``: over the six sigma poses (x, y, heading each moved by
    ``+-k sigma``; the heading about the vertical through the optical centre), the largest displacement of
    the points' images (px) and of the direction between the first two (deg) along each axis, summed over
    the three axes (the errors may come together: 0.3 m off *and* 5 deg turned), added to ``floor``."""
    P = np.ascontiguousarray(np.atleast_2d(np.asarray(points_w, float)))
    wTc = np.ascontiguousarray(wTc, float)
    ok, px, deg = sigma_displacements(P, wTc, K.fx_px, K.fy_px, K.cx_px, K.cy_px, float(sigma_xy_m),
                                       float(sigma_theta_rad), float(k))
    if not ok:  # a point behind the camera from one of the poses: no bound
        return Gate(math.inf, 90.0)
    return Gate(floor.px + px, floor.deg + deg)


def associate_line(segments: np.ndarray, predicted_ends_uv, K: CameraIntrinsics, gate: Gate):
    """``(DetectedLine, None)`` for the wall/floor line predicted at ``predicted_ends_uv`` (2, 2, px), or
    ``(None, NOT_FOUND | AMBIGUOUS)`` (see the module's rules)."""
    found = match_line(segments, predicted_ends_uv, K, gate_px=gate.px, gate_deg=gate.deg, groups_out=(groups := []),
                       along_px=gate.px)
    if found is None:
        return None, NOT_FOUND
    best = found
    d = best.ends_uv[1] - best.ends_uv[0]
    n = np.array([-d[1], d[0]]) / max(np.linalg.norm(d), 1e-12)
    for g in groups[1:]:
        length = float(np.hypot(g[:, 2] - g[:, 0], g[:, 3] - g[:, 1]).sum())
        if length < AMBIGUOUS_FRACTION * best.length_px:
            continue
        off = np.abs((g.reshape(-1, 2) - best.ends_uv[0]) @ n)
        if off.max() > 3.0:
            return None, AMBIGUOUS
    return best, None


def floor_point(uv, wTc: np.ndarray, K: CameraIntrinsics) -> np.ndarray | None:
    """Where the ray through pixel ``uv`` meets the floor (x, y), or None when it does not go down."""
    x, y = (float(uv[0]) - K.cx_px) / K.fx_px, (float(uv[1]) - K.cy_px) / K.fy_px
    (r00, r01, r02, ex), (r10, r11, r12, ey), (r20, r21, r22, ez) = np.asarray(wTc, float)[:3].tolist()
    dz = r20 * x + r21 * y + r22
    if dz >= -1e-9:
        return None
    t = -ez / dz
    return np.array([ex + (r00 * x + r01 * y + r02) * t, ey + (r10 * x + r11 * y + r12) * t])


def vertical_vanishing_point(wTc: np.ndarray, K: CameraIntrinsics) -> np.ndarray:
    """The homogeneous image point (3,) where the images of the world's vertical lines meet: ``K wRc^T e_z``. It
    depends on the camera's tilt (and roll) only, not on its heading or position, so a believed pose with the
    right tilt gives it exactly."""
    d = np.asarray(wTc, float)[2, :3]  # wRc^T e_z
    return np.array([K.fx_px * d[0] + K.cx_px * d[2], K.fy_px * d[1] + K.cy_px * d[2], d[2]])


def door_pairs(grey: np.ndarray, segments: np.ndarray, predicted, wTc: np.ndarray, K: CameraIntrinsics,
               width_m: float, gate: Gate, width_tolerance: float = 0.2, depth: DepthGate | None = None) -> list:
    """The distinct post pairs (each (2, 2) pixels: the floor contacts of A and B) that fit a doorway predicted
    by ``predicted`` (a dict of (2, 2) pixel arrays: ``contacts``, the posts' floor contacts; ``tops``, points up
    each post; ``outward``, image directions from each contact towards its side of the frame; ``floor_out``,
    a point on the floor line of the wall beyond each post) inside ``gate``: each post's candidates
    (:func:`~vgnav.vision.detection.post_edges`) paired, a pair kept when its contacts, back-projected on the
    floor from ``wTc``, are ``width_m`` apart within ``width_tolerance`` (the floor distance does not depend
    on the believed heading or position, only on the known tilt and height), each post's frame is on the side
    away from the other post (an edge of the right polarity on the wrong side, such as the far frame's outer
    edge, is not this post), and the wall's floor line is seen
    at at least one post's corner, every such piece running along the line through both feet
    (:func:`_along_line`: the posts stand on one wall), and the floor runs on between them
    (:func:`_wall_between`: a doorway is a gap in the wall's floor line), and (given ``depth``) at the doorway's
    distance (:class:`DepthGate`)."""
    cands = []
    vp = vertical_vanishing_point(wTc, K)
    for i in range(2):
        c = post_edges(grey, segments, predicted["contacts"][i], predicted["tops"][i], predicted["outward"][i],
                       predicted["floor_out"][i], K, vp, gate.px, gate.deg)
        if not c:
            return []
        cands.append(c)
    pairs = []
    out_a, out_b = np.asarray(predicted["outward"][0], float), np.asarray(predicted["outward"][1], float)
    for fa in cands[0]:
        for fb in cands[1]:
            ua, ub = fa.uv, fb.uv
            if (ub - ua) @ out_a >= 0 or (ua - ub) @ out_b >= 0:
                continue  # each post's frame is on its outer side: the other post lies the other way
            a, b = floor_point(ua, wTc, K), floor_point(ub, wTc, K)
            if a is None or b is None:
                continue
            if depth is not None and not depth.accepts((ua, ub), wTc, K):
                continue
            # the posts stand on one wall: its floor line seen at a post's corner runs on to the other foot
            lines = [f.floor_ends_uv for f in (fa, fb) if f.floor_ends_uv is not None]
            if not lines or not all(_along_line(ln, ua, ub) for ln in lines):
                continue
            if _wall_between(grey, ua, ub):
                continue
            if abs(float(np.linalg.norm(b - a)) - width_m) <= width_tolerance * width_m:
                pair = np.array([ua, ub])
                if not any(same_pair(pair, q) for q in pairs):
                    pairs.append(pair)
    return pairs


ON_LINE_PX = 3.0  # the end-point precision of a detected floor line (px)


def _along_line(ends_uv, ua, ub) -> bool:
    """Whether the floor line piece ``ends_uv`` (2, 2) runs along the line through the two feet: its direction
    within the angle its own end-point precision allows (``atan(ON_LINE_PX / length)``) plus 1 deg of it."""
    (p0, q0), (p1, q1) = np.asarray(ends_uv, float).tolist()
    dx, dy = p1 - p0, q1 - q0
    ex, ey = float(ub[0]) - float(ua[0]), float(ub[1]) - float(ua[1])
    length = math.hypot(dx, dy)
    if length < 1e-9 or not math.hypot(ex, ey) > 0:
        return False
    angle = abs(math.remainder(math.atan2(dy, dx) - math.atan2(ey, ex), math.pi))
    return angle <= math.atan(ON_LINE_PX / length) + math.radians(1.0)


GAP_STEP = 12.0  # grey levels: a wall/floor edge across the line between two feet (no opening there)


def _wall_between(grey: np.ndarray, ua, ub) -> bool:
    """Whether the image between two feet shows a wall's floor line (a grey step of ``GAP_STEP`` or more between
    3 px above and 3 px below, at the median of points over the middle 60 %) rather than the floor running on
    through an opening: then the two are not one doorway's posts (a pillar between two doorways)."""
    h, w = grey.shape
    ts = np.linspace(0.2, 0.8, 9)
    p = np.asarray(ua, float) + ts[:, None] * (np.asarray(ub, float) - np.asarray(ua, float))
    i, j_up, j_down = p[:, 0].astype(int), (p[:, 1] - 3.0).astype(int), (p[:, 1] + 3.0).astype(int)
    ok = (i >= 0) & (i < w) & (j_up >= 0) & (j_down < h)
    if not ok.any():
        return False
    i, j_up, j_down = i[ok], j_up[ok], j_down[ok]
    values = np.asarray(grey[np.concatenate([j_up, j_down]), np.concatenate([i, i])], float)
    steps = np.abs(values[:len(i)] - values[len(i):])
    return float(np.median(steps)) >= GAP_STEP


def same_pair(p: np.ndarray, q: np.ndarray, tol_px: float = 3.0) -> bool:
    """Whether two post pairs (2, 2) are the same posts (each within ``tol_px``)."""
    return bool(np.max(np.linalg.norm(p - q, axis=1)) <= tol_px)


def resolve_doors(candidates: dict, gates: dict | None = None, wTc: np.ndarray | None = None,
                  K: CameraIntrinsics | None = None) -> dict:
    """Doorway id -> ``(pair, None)`` or ``(None, NOT_FOUND | AMBIGUOUS)`` from each doorway's candidate pairs.

    All doors look alike, so a doorway is named only when it has exactly one candidate pair and no other
    doorway in view could be that pair: none has it among its own candidates, nor (``gates``: doorway id ->
    ``(predicted contacts (2, 2), Gate)`` or ``(contacts, Gate, DepthGate)``, the depth judged from the believed
    ``wTc`` with intrinsics ``K``) has both its predicted posts within its gate of the pair's (its own detection
    may have missed it). Candidates but no such one: ``ambiguous``; none: ``not_found``."""
    gates = gates or {}
    out = {}

    def could_be(pair, g) -> bool:
        pred, gate = g[0], g[1]
        if not np.max(np.linalg.norm(pair - pred, axis=1)) <= gate.px:
            return False
        return len(g) < 3 or g[2] is None or wTc is None or g[2].accepts(pair, wTc, K)

    for door, pairs in candidates.items():
        if not pairs:
            out[door] = (None, NOT_FOUND)
            continue
        pair = pairs[0]
        shared = any(same_pair(pair, q) for other, qs in candidates.items() if other != door for q in qs)
        shared = shared or any(could_be(pair, g) for other, g in gates.items() if other != door)
        out[door] = (pair, None) if len(pairs) == 1 and not shared else (None, AMBIGUOUS)
    return out


def associate_door(grey: np.ndarray, segments: np.ndarray, predicted, wTc: np.ndarray, K: CameraIntrinsics,
                   width_m: float, gate: Gate, width_tolerance: float = 0.2):
    """``(contacts_uv (2, 2), None)`` for one doorway alone (:func:`door_pairs`, :func:`resolve_doors`), or
    ``(None, NOT_FOUND | AMBIGUOUS)``."""
    return resolve_doors({"door": door_pairs(grey, segments, predicted, wTc, K, width_m, gate, width_tolerance)})["door"]


def tracked_pair(read, predicted, wTc: np.ndarray, K: CameraIntrinsics, width_m: float, gate: Gate,
                 width_tolerance: float = 0.2, depth: DepthGate | None = None):
    """A tracked doorway's posts found again by moving edges (:func:`~vgnav.vision.moving_edges.track_post`, each
    in ``gate``, ``read`` giving the image's grey profiles), as :func:`door_pairs` would keep the pair: each post's
    frame on its outer side, the wall's floor line at both corners running along the line through the feet, the
    feet the doorway's width apart on the floor and (given ``depth``) at its distance. The floor running on between
    the feet (:func:`_wall_between`) was checked when the doorway was acquired and is not checked again here. The
    pair (2, 2), or None when the tracker cannot confirm it (the caller then detects the posts afresh)."""
    from vgnav.vision.moving_edges import track_post

    feet = []
    for i in range(2):
        got = track_post(read, predicted["contacts"][i], predicted["tops"][i], predicted["outward"][i],
                         predicted["floor_out"][i], K, gate.px, gate.deg)
        if got is None:
            return None
        feet.append(got)
    (ua, floor_a), (ub, floor_b) = feet
    (oax, oay), (obx, oby) = np.asarray(predicted["outward"], float).tolist()
    dx, dy = float(ub[0] - ua[0]), float(ub[1] - ua[1])
    if dx * oax + dy * oay >= 0 or -dx * obx - dy * oby >= 0:  # each post's frame on its outer side
        return None
    if not (_along_line(floor_a, ua, ub) and _along_line(floor_b, ua, ub)):
        return None
    a, b = floor_point(ua, wTc, K), floor_point(ub, wTc, K)
    if a is None or b is None or abs(math.hypot(*(b - a).tolist()) - width_m) > width_tolerance * width_m:
        return None
    if depth is not None and not depth.accepts_feet((a, b), wTc):
        return None
    return np.array([ua, ub])
