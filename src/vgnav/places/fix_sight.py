"""Where landmark fixes are to be had: the last stretch's odometry budget, predicted from the map.

The last stretch to a pose (:class:`~vgnav.navigation.goto.GoTo`)
runs on pose fixes and odometry in between: a doorway's posts within
``door_range_m`` give a full fix, as do two wall lines at an angle of at
least ``min_angle_rad``; one wall line (or parallel ones) fixes the
heading and the position across it. Odometry since the last full fix has
one budget: each metre with no fix spends ``1 / max_m`` of it, each metre
with a line in view ``1 / max_along_m``.

:class:`FixSight` tells from the floor plan alone which of these a point
has: a wall (of at least ``MIN_WALL_M``) is in view when one of its marks
(:func:`wall_marks`, points at most ``MARK_SPACING_M`` apart along it) is
within ``range_m``, in front of it and in sight (the segment to it in the
free space); a doorway when its middle is within ``door_range_m`` and in
sight. :meth:`FixSight.spent` adds the budget up along a path from a full
fix. It is a prediction (it assumes the pan finds the landmark), used by
the planner to offer a long last stretch only where fixes come
(:func:`~vgnav.places.planning.plan_route`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

__all__ = ["WALLS_FIX_MIN_ANGLE_RAD", "FIX_NEAR_M", "FIX_FAR_M", "MARK_SPACING_M", "MIN_WALL_M", "CACHE_GRID_M", "FULL", "ACROSS", "NONE",
           "wall_marks", "FixSight", "path_points", "sight_lines_clear"]

WALLS_FIX_MIN_ANGLE_RAD = math.radians(30.0)
"""Two wall lines in view whose directions differ by at least this fix the whole pose (MODEL.md 6: a corner's two
wall lines fix the pose; the least squares across both lines is well posed); lines all alike (one wall, or
parallel ones, ``|u x v| < sin`` of it) fix the heading and the position across the nearest only. The one
threshold of :func:`~vgnav.perception.fixes.walls_fix` (a frame's fix), the recognizer's confirmation
(:class:`~vgnav.perception.recognition.Recognition`) and :class:`FixSight` (the fixes predicted from the map)."""

FIX_NEAR_M = 2.0
"""A frame's fix has weight 1 from landmarks this near (m); it falls with the square of their distance beyond
(:mod:`vgnav.perception.fixes`)."""

FIX_FAR_M = 5.0
"""Fixes from a doorway's posts farther than this (m) are not used (two points: their bearings too close): the
executor's (:func:`~vgnav.perception.fixes.door_fix`) and the planner's (:class:`FixSight`'s ``door_range_m``)."""

MARK_SPACING_M = 1.0  # a wall is looked for at points this far apart along it
MIN_WALL_M = 1.0  # shorter walls are not used for fixes
CACHE_GRID_M = 0.1  # points are judged at the nearest node of a grid this fine (and remembered)
FULL, ACROSS, NONE = 0, 1, 2  # what a point's view fixes: the pose, the heading and across one line, nothing


def wall_marks(wall) -> np.ndarray:
    """Points 2 cm in front of ``wall`` (a landmark with ``start``, ``end``, ``normal``, ``length_m``) at most
    ``MARK_SPACING_M`` apart (at least three): the middles of equal pieces of it, where the robot looks for
    its line."""
    n = max(3, int(np.ceil(wall.length_m / MARK_SPACING_M)))
    t = (np.arange(n) + 0.5) / n
    return np.asarray(wall.start, float) + np.outer(t, np.asarray(wall.end, float) - wall.start) \
        + 0.02 * np.asarray(wall.normal, float)


def sight_lines_clear(region, eyes, points) -> np.ndarray:
    """Whether each point is seen from its eye (``eyes``: one point or one per point) in ``region`` (a
    prepared, slightly grown free space): the segment, its end pulled 2 cm towards the eye, lies in it."""
    pts = np.atleast_2d(np.asarray(points, float))
    eyes = np.broadcast_to(np.asarray(eyes, float), pts.shape)
    d = eyes - pts
    n = np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12)
    pulled = pts + d / n * np.minimum(0.02, 0.5 * n)
    return np.asarray(shapely.covers(region, shapely.linestrings(np.stack([eyes, pulled], 1))))


def path_points(path_xy, step_m: float = 0.5) -> np.ndarray:
    """The polyline ``path_xy`` sampled at most ``step_m`` apart (its vertices included)."""
    path = [np.asarray(p, float) for p in path_xy]
    pts = [path[0]]
    for a, b in zip(path, path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step_m)))
        pts.extend(a + (b - a) * t for t in np.linspace(0.0, 1.0, n + 1)[1:])
    return np.array(pts)


@dataclass
class FixSight:
    """The fixes the floor plan offers (see the module's text). ``free_space``: the map's free space (sight
    lines); ``walls``, ``doorway_middles``: the landmarks; ranges in m."""

    free_space: object
    walls: list
    doorway_middles: np.ndarray
    range_m: float = 10.0
    door_range_m: float = FIX_FAR_M
    min_angle_rad: float = WALLS_FIX_MIN_ANGLE_RAD

    def __post_init__(self):
        self._region = self.free_space.buffer(1e-6)
        shapely.prepare(self._region)
        walls = [w for w in self.walls if w.length_m >= MIN_WALL_M]
        marks = [wall_marks(w) for w in walls]
        self._marks = np.concatenate(marks) if marks else np.zeros((0, 2))
        self._owner = np.concatenate([np.full(len(m), i) for i, m in enumerate(marks)]) if marks else np.zeros(0, int)
        self._normals = np.array([w.normal for w in walls], float).reshape(-1, 2)
        self._dirs = np.array([w.direction for w in walls], float).reshape(-1, 2)
        self._doors = np.asarray(self.doorway_middles, float).reshape(-1, 2)
        self._cache: dict[tuple[int, int], int] = {}

    def _in_sight(self, eyes: np.ndarray, pts: np.ndarray) -> np.ndarray:
        return sight_lines_clear(self._region, eyes, pts)

    def kinds(self, points) -> np.ndarray:
        """For each point: ``FULL`` (a doorway, or two walls at an angle, in view), ``ACROSS`` (walls in view,
        all alike) or ``NONE``; each point as the nearest of a ``CACHE_GRID_M`` grid has it (kept)."""
        pts = np.atleast_2d(np.asarray(points, float))
        keys = [tuple(k) for k in np.round(pts / CACHE_GRID_M).astype(np.int64).tolist()]
        todo = sorted({k for k in keys if k not in self._cache})
        if todo:
            for k, kind in zip(todo, self._kinds(np.array(todo, float) * CACHE_GRID_M)):
                self._cache[k] = int(kind)
        return np.array([self._cache[k] for k in keys], int)

    def _kinds(self, pts: np.ndarray) -> np.ndarray:
        out = np.full(len(pts), NONE)
        if len(self._doors):
            dist = np.linalg.norm(pts[:, None] - self._doors[None], axis=2)
            i, j = np.nonzero(dist <= self.door_range_m)
            if len(i):
                seen = self._in_sight(pts[i], self._doors[j])
                out[np.unique(i[seen])] = FULL
        if not len(self._marks):
            return out
        rest = np.flatnonzero(out != FULL)
        if not len(rest):
            return out
        p = pts[rest]
        d = p[:, None] - self._marks[None]  # point - mark
        near = (np.linalg.norm(d, axis=2) <= self.range_m) & (np.einsum("pmk,mk->pm", d, self._normals[self._owner]) > 0)
        i, j = np.nonzero(near)
        seen = np.zeros(near.shape, bool)
        if len(i):
            seen[i, j] = self._in_sight(p[i], self._marks[j])
        sin_min = math.sin(self.min_angle_rad)
        for k, row in enumerate(seen):
            walls = np.unique(self._owner[row])
            if not len(walls):
                continue
            u = self._dirs[walls]
            cross = np.abs(u[:, None, 0] * u[None, :, 1] - u[:, None, 1] * u[None, :, 0])
            out[rest[k]] = FULL if cross.max() >= sin_min else ACROSS
        return out

    def spent(self, path_xy, max_m: float, max_along_m: float, step_m: float = 0.5) -> float:
        """The odometry budget a drive along ``path_xy`` (from a full fix) spends at its most: each metre
        between points with no fix ``1 / max_m``, with walls in view ``1 / max_along_m``, none where the
        pose is fixed; the budget starts afresh at each full fix. Above 1 the drive runs out of fixes."""
        pts = path_points(path_xy, step_m)
        if len(pts) < 2:
            return 0.0
        kind = self.kinds(pts)
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        worst = spent = 0.0
        for m, k in zip(seg, np.maximum(kind[:-1], kind[1:])):  # a segment is as good as its worse end
            spent = 0.0 if k == FULL else spent + m / (max_along_m if k == ACROSS else max_m)
            worst = max(worst, spent)
        return worst
