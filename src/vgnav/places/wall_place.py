"""The place of a wall (MODEL.md 6): where at least ``min_length_m`` of its wall/floor line is seen.

From a robot position p the tilted camera sees the floor from ``near_m``
(the floor distance of the image's bottom edge, from the camera's height
and tilt) out to ``range_m``; the base can turn, so any direction. The
wall is visible from p when some piece of its floor line at least
``min_length_m`` long lies wholly in that annulus and is unoccluded.

Construction: the points that see a whole piece are the intersection of
the visibility polygons of points along it (sampled every ``step_m`` or a
little less, so that a piece is exactly ``min_length_m``), each
``inset_m`` off the wall (4 cm: clear of the 1 cm staircases that
HouseExpo's slanted walls leave within the 3 cm simplification, which
would otherwise occlude grazing sight lines); intersected with the range
discs of the piece's ends, less the piece's ``near_m`` buffer, united over
pieces sliding along the wall by that step from both of its ends, and
clipped to free space shrunk by the robot's radius. :func:`in_wall_place` is the point-wise test of the definition.
The footprint's angular width is not a constraint here: with the base free
to turn and a 60 deg field of view, a piece within range and beyond
``near_m`` can be framed unless it is both short and very close (then it
subtends more than the field of view); that refinement is left to the
strategy's start-up search.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
import shapely.ops
from shapely.geometry import LineString, Point

from vgnav.floorplan.model import FloorPlan
from vgnav.places.visibility import visibility_polygon

__all__ = ["WallPlaceParams", "camera_near_distance", "wall_place_region", "in_wall_place"]


@dataclass(frozen=True)
class WallPlaceParams:
    """Lengths in metres; :meth:`for_robot` takes the radius, range and near distance from a robot."""

    robot_radius_m: float = 0.2
    min_length_m: float = 1.0
    range_m: float = 10.0
    near_m: float = 0.53
    step_m: float = 0.1
    inset_m: float = 0.04

    @classmethod
    def for_robot(cls, robot) -> "WallPlaceParams":
        """``robot``'s radius, range and :func:`camera_near_distance`; the rest as given here."""
        return cls(robot_radius_m=robot.base.radius_m, range_m=robot.camera.max_range_m,
                   near_m=camera_near_distance(robot))


def camera_near_distance(robot) -> float:
    """Floor distance from the optical centre's foot to the image's bottom edge, with the wall-following tilt."""
    K = robot.camera.intrinsics
    below = robot.tilt_rad("wall_following") + math.atan((K.height_px - K.cy_px) / K.fy_px)
    if below >= math.pi / 2:
        return 0.0
    return robot.camera.height_m / math.tan(below)


def _points_at(plan: FloorPlan, start, end, s, inset, normal):
    """Points of the wall at arc lengths ``s`` (m from ``start``), each ``inset`` into free space.

    The wall comes from the simplified outline, which may pass up to the
    simplification tolerance outside the raw free space; a point that falls
    outside goes to the nearest point of free space and ``inset`` further in
    along the normal. ``inside`` is False where even that fails (then no
    piece through it counts as seen).
    """
    a, b = np.asarray(start, float), np.asarray(end, float)
    u = (b - a) / np.linalg.norm(b - a)
    normal = np.asarray(normal, float)
    pts = a + np.asarray(s, float)[:, None] * u + inset * normal
    F = plan.free_space
    inside = shapely.covers(F, shapely.points(pts))
    for i in np.flatnonzero(~inside):
        near = np.asarray(shapely.ops.nearest_points(F, Point(pts[i]))[0].coords[0])
        pts[i] = near + inset * normal
        inside[i] = F.covers(Point(pts[i]))
    return pts, inside


def _samples(plan: FloorPlan, start, end, step, inset, normal):
    """Points along the wall every ``step`` or a little less, both ends included: ``(s, points, inside)``."""
    length = math.dist(start, end)
    s = np.linspace(0.0, length, max(1, int(math.ceil(length / step))) + 1)
    return (s, *_points_at(plan, start, end, s, inset, normal))


def _inward_normal(plan: FloorPlan, start, end) -> np.ndarray:
    a, b = np.asarray(start, float), np.asarray(end, float)
    d = (b - a) / np.linalg.norm(b - a)
    n = np.array([-d[1], d[0]])
    mid = 0.5 * (a + b)
    F = plan.free_space
    # the side whose probe lies in (or nearest to) free space; the left one on a tie
    return n if F.distance(Point(mid + 0.05 * n)) <= F.distance(Point(mid - 0.05 * n)) else -n


def wall_place_region(plan: FloorPlan, start, end, params: WallPlaceParams, room=None):
    """The region (possibly several parts) from which the wall ``start``-``end`` is visible.

    With ``room`` (the wall's room: free space cut at the doorways) the place stays in it, so following
    the wall never starts on the far side of a doorway.
    """
    length = math.dist(start, end)
    if length < params.min_length_m:
        return shapely.geometry.Polygon()
    normal = _inward_normal(plan, start, end)
    # pieces exactly min_length_m long, sliding by step (min_length_m / k), from the start and from the end
    k = max(1, int(math.ceil(params.min_length_m / params.step_m - 1e-9)))
    step = params.min_length_m / k
    starts = np.arange(0.0, length - params.min_length_m + 1e-9, step)
    starts = np.unique(np.round(np.concatenate([starts, length - params.min_length_m - starts]), 9))
    s = np.unique(np.round((starts[:, None] + step * np.arange(k + 1)).ravel(), 9))
    pts, inside = _points_at(plan, start, end, s, params.inset_m, normal)
    vis = {round(float(si), 9): visibility_polygon(plan.free_space, p) if ok else shapely.geometry.Polygon()
           for si, p, ok in zip(s, pts, inside)}
    where = {round(float(si), 9): p for si, p in zip(s, pts)}
    pieces = []
    for s0 in starts:
        keys = [round(float(v), 9) for v in s0 + step * np.arange(k + 1)]
        region = shapely.intersection_all([vis[key] for key in keys])
        a, b = where[keys[0]], where[keys[-1]]
        region = region.intersection(Point(a).buffer(params.range_m, 64)).intersection(Point(b).buffer(params.range_m, 64))
        region = region.difference(LineString([a, b]).buffer(params.near_m, 32))
        if not region.is_empty:
            pieces.append(region)
    if not pieces:
        return shapely.geometry.Polygon()
    region = shapely.union_all(pieces).intersection(plan.free_space.buffer(-params.robot_radius_m))
    return region.intersection(room) if room is not None else region


def in_wall_place(plan: FloorPlan, start, end, params: WallPlaceParams, p, resolution_m: float = 0.01) -> bool:
    """The definition at p: some piece of at least ``min_length_m`` wholly seen, within range, beyond ``near_m``."""
    p = np.asarray(p, float)
    F = plan.free_space
    if not F.covers(Point(p)) or F.boundary.distance(Point(p)) < params.robot_radius_m:
        return False
    normal = _inward_normal(plan, start, end)
    s, pts, inside = _samples(plan, start, end, resolution_m, params.inset_m, normal)
    d = np.linalg.norm(pts - p, axis=1)
    ok = inside & (d <= params.range_m) & (d >= params.near_m)
    if ok.any():
        lines = shapely.linestrings(np.stack([np.broadcast_to(p, pts[ok].shape), pts[ok]], axis=1))
        seen = shapely.covers(F, lines)
        ok[np.flatnonzero(ok)] = seen
    # the longest run of good samples
    best = run = 0.0
    for i in range(1, len(s)):
        run = run + (s[i] - s[i - 1]) if ok[i] and ok[i - 1] else 0.0
        best = max(best, run)
    return best >= params.min_length_m - 1e-9
