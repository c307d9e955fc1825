"""Pose fixes from landmarks (MODEL.md 6: a landmark's features fix the pose): what one frame's features say of the
robot's pose in the map frame.

A doorway's posts give a full fix (:func:`door_fix`); wall/floor lines in view fix the heading and the position across
them, two at an angle the whole pose (:func:`walls_fix`); :func:`best_fix` takes the best of several. Each returns
``fix(ctx, estimate) -> PoseFix | None`` for a process's context (its measurement and proprioception), the
:class:`~vgnav.interfaces.ports.PoseFix` weighted by the landmarks' distance (depth from elevation degrades with it).
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.geometry.se2 import rot2
from vgnav.interfaces import PoseFix
from vgnav.places.fix_sight import FIX_FAR_M, FIX_NEAR_M, WALLS_FIX_MIN_ANGLE_RAD
from vgnav.platform.floor import floor_points_from_image
from vgnav.platform.landmark_geometry import elevated_points_in_base, pose_from_point_pair

__all__ = ["FIX_NEAR_M", "FIX_FAR_M", "door_fix", "walls_fix", "best_fix", "fix_normal"]


def door_fix(robot_cfg, landmark_map, door_id: str, tilt_rad: float | None = None):
    """A pose fix from a doorway's posts (MODEL.md: its features fix the pose): ``fix(ctx) -> PoseFix`` (full)
    in the world frame, or None when the posts are not both in this frame or are farther than ``FIX_FAR_M``.

    The posts' floor positions in the base frame (bearings, and depth from their elevation) against their
    known world positions give the base's pose by the 2-D rigid transform that maps one pair onto the other.
    The fix's weight falls with the square of the posts' distance beyond ``FIX_NEAR_M`` (depth from
    elevation degrades with distance). ``tilt_rad``: the camera's tilt while the fix is used (default: door
    servoing's, the tilt the last stretch runs with).
    """
    door = landmark_map.landmark(door_id)
    dh = float(door.posts[0, 2]) - float(robot_cfg.camera.offset_m[2])  # the posts' height above the camera
    tilt = robot_cfg.tilt_rad("door_servoing") if tilt_rad is None else tilt_rad
    offset = robot_cfg.camera.offset_m

    def fix(ctx, estimate=None):
        m = ctx.measurement
        a, b = (m.point(door_id, 0), m.point(door_id, 1)) if m is not None else (None, None)
        if a is None or b is None:
            return None
        got = elevated_points_in_base(np.array([a.xy, b.xy], float), dh, ctx.proprio.pan_rad, tilt, offset)
        if got is None:
            return None
        a_b, b_b = got[0]
        faces = door.faces if door.faces is not None else door.posts[None]
        for face in faces:  # the camera sees the face on its own side: keep the face that agrees with that
            x, y, th = pose_from_point_pair(a_b, b_b, face[0, :2], face[1, :2])
            t = np.array([x, y])
            if len(faces) == 1 or np.allclose(door.posts_facing(t)[:, :2], face[:, :2]):
                reach = 0.5 * float(np.linalg.norm(a_b) + np.linalg.norm(b_b))
                return PoseFix(t, th, min(1.0, (FIX_NEAR_M / reach) ** 2)) if reach <= FIX_FAR_M else None
        return None
    return fix


def walls_fix(robot_cfg, landmark_map, wall_ids, min_angle_rad: float = WALLS_FIX_MIN_ANGLE_RAD, tilt_rad: float | None = None):
    """A pose fix from wall/floor lines in view (MODEL.md: a corner's two wall lines fix the pose):
    ``fix(ctx, estimate) -> PoseFix`` or None.

    Each line's visible ends, back-projected onto the floor, give its direction and offset in the base
    frame (the offset from the nearer end, within the camera's ``max_range_m``); against the wall's known
    world line that fixes the heading (up to a half turn, resolved by the current estimate) and the
    position across the wall. Lines whose directions differ by at least ``min_angle_rad`` fix the position
    by least squares (a full :class:`~vgnav.interfaces.ports.PoseFix`); lines all alike (one wall, or parallel ones) fix the heading and
    the position across the nearest of them (a :class:`~vgnav.interfaces.ports.PoseFix` with its ``normal``). The weight falls with the
    nearer ends' mean distance beyond ``FIX_NEAR_M``. ``tilt_rad`` as for :func:`door_fix`.
    """
    walls = {w: landmark_map.landmark(w) for w in wall_ids}
    tilt = robot_cfg.tilt_rad("door_servoing") if tilt_rad is None else tilt_rad
    offset = robot_cfg.camera.offset_m
    far_m = robot_cfg.camera.max_range_m

    def fix(ctx, estimate=None):
        m = ctx.measurement
        if m is None or estimate is None:
            return None
        _, th_est = estimate
        seen = []
        for wid, w in walls.items():
            line = m.line(wid)
            if line is None:
                continue
            q = floor_points_from_image(line.ends_xy, ctx.proprio.pan_rad, tilt, offset)
            if not np.all(np.isfinite(q)) or np.linalg.norm(q[1] - q[0]) < 0.5:
                continue
            if np.linalg.norm(q[1]) < np.linalg.norm(q[0]):
                q = q[::-1]  # the nearer end first: its depth is the better
            if np.linalg.norm(q[0]) > far_m:
                continue
            phi_b = math.atan2(*(q[1] - q[0])[::-1])
            phi_w = math.atan2(*(w.end - w.start)[::-1])
            th = phi_w - phi_b
            th = min((th, th + math.pi), key=lambda t: abs(math.remainder(t - th_est, math.tau)))
            seen.append((w, q, th))
        if not seen:
            return None
        dirs = [w.direction for w, _, _ in seen]
        if max(abs(float(u[0] * v[1] - u[1] * v[0])) for u in dirs for v in dirs) < math.sin(min_angle_rad):
            w, q, th = min(seen, key=lambda s: float(np.linalg.norm(s[1][0])))  # across the nearest line only
            n = np.asarray(w.normal, float)
            xy = np.asarray(estimate[0], float)
            xy = xy + n * (n @ w.start - n @ (rot2(th) @ q[0]) - n @ xy)
            return PoseFix(xy, th, min(1.0, (FIX_NEAR_M / float(np.linalg.norm(q[0]))) ** 2), n)
        th = th_est + float(np.mean([math.remainder(t - th_est, math.tau) for _, _, t in seen]))
        R = rot2(th)
        A = np.array([w.normal for w, _, _ in seen])
        rhs = np.array([w.normal @ w.start - w.normal @ (R @ q[0]) for w, q, _ in seen])
        t, *_ = np.linalg.lstsq(A, rhs, rcond=None)
        reach = float(np.mean([np.linalg.norm(q[0]) for _, q, _ in seen]))
        return PoseFix(t, th, min(1.0, (FIX_NEAR_M / reach) ** 2))
    return fix


def best_fix(*fixes):
    """Of ``fixes``, the one that fixes the pose best this frame: ``fix(ctx, estimate) -> PoseFix`` or None; a full
    fix before a fix across one line, then the highest weight (the nearest landmarks)."""
    fixes = [f for f in fixes if f is not None]

    def fix(ctx, estimate=None):
        got = [g for g in (f(ctx, estimate) for f in fixes) if g is not None]
        return max(got, key=lambda g: (fix_normal(g) is None, g[2])) if got else None
    return fix if fixes else None


def fix_normal(got):
    """A fix's ``normal`` (None: a full fix; a plain ``(xy, theta, weight)`` triple is one)."""
    return got[3] if len(got) > 3 else None
