"""The places of a wall (MODEL.md 6, paper Fig. 7): the bands along it from which wall following takes it up
and has room to run.

**Lock-on.** Wall following takes up a wall when it sees enough of its
wall/floor line to steer on: a *piece* ``[q_i, q_j]`` of the line that is

- at least ``min_length_m`` long, and unoccluded (every sample point of it
  in line of sight, each ``inset_m`` off the wall: clear of the 1 cm
  staircases HouseExpo's slanted walls leave within the 3 cm
  simplification);
- within ``range_m`` (both ends) and wholly beyond ``near_m``, the floor
  distance of the image's bottom edge at the wall-following tilt
  (:func:`camera_near_distance`);
- seen under at least ``min_angle_rad``, the angle of the shortest image
  line the strategy takes up: ``2 atan(l_min / (2 f_x))``, ``l_min`` =
  ``min_line_fraction`` of the image width (a line seen end-on or from far
  off is a sliver it does not lock on to).

By the inscribed angle theorem the points that see a piece of length ``l``
under at least ``gamma`` fill a disc on the free side, centre the piece's
midpoint ``+ n (l/2) cot(gamma)``, radius ``l / (2 sin gamma)`` (its
horopter, as for a doorway's posts): so the lock-on region is a union of
discs cut by visibility, a band along the wall that widens with the wall's
length. Pieces slide along the wall sample by sample (``step_m`` or a little
less), with lengths ``min_length_m * 2^(j/2)`` up to the wall's length and
the whole wall.

**Room to run.** A wall has two places, one per travel direction:
``right`` (the wall on the robot's right: from its start to its end) and
``left`` (back). Each is the part of the band from which following that
way works: the stop point (``distance_m`` off the wall, ``stop_before_m``
before the end it runs to) lies at least

``min_run_m + |t - distance_m| cot(approach_rad)``

ahead along the wall, ``t`` the robot's distance off the wall's line: the
strategy heads for its line at most ``approach_rad`` steeply, joins it that
far on, and then runs ``min_run_m``. Clipped to free space shrunk by the
robot's clearance, radius + safety margin (and to the wall's room, so that following never starts on
the far side of a doorway). :func:`in_wall_place` is the point-wise test of
this definition.

**Computation.** Visibility polygons of the sample points on free space
cut to a convex window round the wall (exact there: for a convex window
``B`` holding the observer, ``V_F(q) n B = V_(F n B)(q)``), the seen region
of a piece the intersection of its samples' polygons (built up from shorter
pieces), each piece's region that intersected with its horopter disc and
range discs less its near buffer, united over pieces.

Wall following's setpoints along a wall are :mod:`~vgnav.places.wall_setpoints`, its approach to the line
:mod:`~vgnav.places.wall_approach`, the parameters :mod:`~vgnav.places.wall_frame`.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
import shapely.ops
from shapely.geometry import LineString, Point, Polygon, box

from vgnav.floorplan.model import FloorPlan
from vgnav.places.visibility import visibility_polygon
from vgnav.places.wall_approach import approach_blocked, approach_directions, cones, direction_region
from vgnav.places.wall_frame import WallPlaceParams, wall_frame
from vgnav.places.wall_setpoints import (wall_stop_before)

__all__ = ["piece_lengths", "wall_band", "wall_place_region", "in_wall_place"]


def piece_lengths(length_m: float, params: WallPlaceParams) -> list[float]:
    """The lengths of the pieces a wall's band is built from: ``min_length_m * 2^(j/2)`` below the wall's
    length, and the whole wall; none for a wall shorter than ``min_length_m``."""
    if length_m < params.min_length_m - 1e-9:
        return []
    out, j = [], 0
    while params.min_length_m * 2 ** (j / 2) < length_m - 1e-9:
        out.append(params.min_length_m * 2 ** (j / 2))
        j += 1
    return out + [length_m]


def _inward_normal(plan: FloorPlan, start, end) -> np.ndarray:
    a, b, d, _ = wall_frame(start, end)
    n = np.array([-d[1], d[0]])
    mid = 0.5 * (a + b)
    F = plan.free_space
    # the side whose probe lies in (or nearest to) free space; the left one on a tie
    return n if F.distance(Point(mid + 0.05 * n)) <= F.distance(Point(mid - 0.05 * n)) else -n


def _points_at(plan: FloorPlan, start, end, s, inset, normal):
    """Points of the wall at arc lengths ``s`` (m from ``start``), each ``inset`` into free space.

    The wall comes from the simplified outline, which may pass up to the simplification tolerance outside
    the raw free space; a point that falls outside goes to the nearest point of free space and ``inset``
    further in along the normal. ``inside`` is False where even that fails (no piece through it counts).
    """
    a, _, u, _ = wall_frame(start, end)
    normal = np.asarray(normal, float)
    pts = a + np.asarray(s, float)[:, None] * u + inset * normal
    F = plan.free_space
    inside = shapely.covers(F, shapely.points(pts))
    for i in np.flatnonzero(~inside):
        near = np.asarray(shapely.ops.nearest_points(F, Point(pts[i]))[0].coords[0])
        pts[i] = near + inset * normal
        inside[i] = F.covers(Point(pts[i]))
    return pts, inside


def _samples(length_m: float, step_m: float) -> np.ndarray:
    """Arc lengths along the wall, evenly spaced at ``step_m`` or a little less, both ends included."""
    return np.linspace(0.0, length_m, max(1, int(math.ceil(length_m / step_m - 1e-9))) + 1)


def _reach(params: WallPlaceParams, length_m: float) -> tuple[float, float]:
    """How far the band can reach out from the wall's line and beyond its ends: the whole wall's horopter
    disc, ``(l/2) cot(gamma/2)`` out and ``l/(2 sin gamma) - l/2`` past an end, capped by the range."""
    g = params.min_angle_rad
    out = 0.5 * length_m / math.tan(0.5 * g)
    past = 0.5 * length_m / math.sin(g) - 0.5 * length_m
    return min(out, params.range_m), min(past, params.range_m)


def _rect(a, d, n, s0, s1, t0, t1) -> Polygon:
    """The rectangle ``s0 <= s <= s1, t0 <= t <= t1`` in the wall's frame (origin a, along d, out n)."""
    return Polygon([a + s * d + t * n for s, t in ((s0, t0), (s1, t0), (s1, t1), (s0, t1))])


def _piece_starts(n_samples: int, spacing_m: float, lengths) -> list[tuple[int, int]]:
    """The pieces ``(k, i)``: samples ``i .. i + k``, for each length (``k`` samples apart, the least that
    spans it), sliding by half their length (a sample at least) and ending at the last sample too."""
    out = []
    for piece_m in lengths:
        k = min(n_samples - 1, max(1, int(math.ceil(piece_m / spacing_m - 1e-9))))
        starts = list(range(0, n_samples - k, max(1, k // 2)))
        if starts[-1] != n_samples - 1 - k:
            starts.append(n_samples - 1 - k)
        out += [(k, i) for i in starts]
    return out


def _window_within_range(window: Polygon, pts: np.ndarray, range_m: float) -> bool:
    """Whether every point of the window lies within ``range_m`` of every sample (no range disc needed)."""
    corners = np.asarray(window.exterior.coords)
    return bool(np.all(np.linalg.norm(corners[:, None, :] - pts[None, :, :], axis=2) <= range_m))


def _disc(centre, radius_m: float, sagitta_m: float = 0.005) -> Polygon:
    """A disc as a polygon inscribed in its circle, within ``sagitta_m`` of it (``r (1 - cos(pi / 4q))``)."""
    quad = max(4, int(math.ceil(math.pi / (4.0 * math.acos(max(-1.0, 1.0 - sagitta_m / radius_m))))))
    return Point(centre).buffer(radius_m, quad)


def _horopter_disc(qa, qb, n, gamma: float):
    """Where the piece ``qa``-``qb`` is seen under at least ``gamma``: its horopter disc on the side ``n``
    (:func:`_disc`), with its centre and radius."""
    w = float(np.linalg.norm(qb - qa))
    centre = 0.5 * (qa + qb) + n * (0.5 * w / math.tan(gamma))
    radius = 0.5 * w / math.sin(gamma)
    return _disc(centre, radius), centre, radius


def wall_band(plan: FloorPlan, start, end, params: WallPlaceParams, outline=None, shrunk=None):
    """The lock-on region of the wall ``start``-``end`` (free space on its left), both travel directions:
    where some piece of it is seen whole, within range, beyond the near distance and under at least
    ``min_angle_rad`` (the module's text); clipped to free space shrunk by the robot's clearance (``shrunk``,
    when the caller has it already).

    Sight lines are traced in ``outline`` (default: the plan's free space), the simplified outline the walls
    were extracted from when given: HouseExpo's 1 cm staircases, gone there, would make every visibility
    polygon jagged. A piece ``[q_a, q_b]`` is seen whole from p exactly when p sees both ends and no boundary
    vertex lies inside the triangle ``p q_a q_b``; the p that have vertex v inside that triangle fill the cone
    at v between the directions ``v - q_a`` and ``v - q_b``; and a triangle with p in the piece's horopter
    disc lies in that disc. So the piece's region is ``V(q_a) n V(q_b) n disc`` less the cones of the
    boundary vertices in the disc."""
    a, b, d, length = wall_frame(start, end)
    lengths = piece_lengths(length, params)
    if not lengths:
        return Polygon()
    free = plan.free_space if outline is None else outline
    n = _inward_normal(plan, start, end)
    out_m, past_m = _reach(params, length)
    window = _rect(a, d, n, -past_m, length + past_m, -0.2, out_m)
    parts, corners = _free_in_window(free, window)
    s = _samples(length, params.step_m)
    pts, inside = _points_at(plan, start, end, s, params.inset_m, n)
    run = np.concatenate([[0], np.cumsum(inside)])
    vis: dict[int, object] = {}

    def seen_end(i: int):
        if i not in vis:
            part = next((g for g in parts if g.covers(Point(pts[i]))), None)
            vis[i] = visibility_polygon(part, pts[i]) if part is not None else None
        return vis[i]

    pieces = []
    far = _window_within_range(window, pts, params.range_m)
    for k, i in _piece_starts(len(s), length / (len(s) - 1), lengths):
        if run[i + k + 1] - run[i] < k + 1:
            continue  # part of the piece is not in free space
        va, vb = seen_end(i), seen_end(i + k)
        if va is None or vb is None:
            continue
        region = _piece_region(pts[i], pts[i + k], va, vb, n, corners, params, far)
        if not region.is_empty:
            pieces.append(region)
    if not pieces:
        return Polygon()
    return _clipped_to_shrunk(shapely.union_all(pieces), plan, params, shrunk)


def _free_in_window(free, window: Polygon) -> tuple[list, np.ndarray]:
    """``(parts, corners)``: the polygons of the free space ``free`` within the (convex) ``window`` round a wall,
    where visibility polygons are exact, and the vertices (M, 2, m) of ``free``'s boundary inside the window."""
    local = shapely.clip_by_rect(free, *window.bounds).intersection(window)
    parts = [g for g in getattr(local, "geoms", [local]) if g.geom_type == "Polygon" and not g.is_empty]
    corners = shapely.get_coordinates(free.boundary)
    corners = corners[shapely.contains_xy(window, corners[:, 0], corners[:, 1])]
    return parts, corners


def _piece_region(qa, qb, va, vb, n, corners: np.ndarray, params: WallPlaceParams, far: bool):
    """Where the piece ``qa``-``qb`` (its ends' visibility polygons ``va``, ``vb``; ``n`` into free space) is seen
    whole under at least ``min_angle_rad`` (:func:`wall_band`): ``V(q_a) n V(q_b) n disc`` less the cones of the
    boundary vertices ``corners`` in the horopter disc, within ``range_m`` of both ends (unless ``far``: the
    whole window is), less the ``near_m`` buffer round the piece. Empty when nowhere."""
    disc, centre, radius = _horopter_disc(qa, qb, n, params.min_angle_rad)
    region = shapely.intersection_all([va, vb, disc])
    if region.is_empty:
        return region
    inner = corners[(np.hypot(*(corners - centre).T) < radius) & ((corners - qa) @ n > 1e-9)]
    if len(inner):
        region = region.difference(shapely.union_all(cones(inner, qa, qb, 2.0 * radius)))
    if not far:
        region = region.intersection(_disc(qa, params.range_m)).intersection(_disc(qb, params.range_m))
    return region.difference(LineString([qa, qb]).buffer(params.near_m, 4))


def _clipped_to_shrunk(band, plan: FloorPlan, params: WallPlaceParams, shrunk=None):
    """The band clipped to the free space shrunk by the robot's clearance (``clearance_m``): ``shrunk`` (cut to the
    band's bounds) when the caller has it, else the plan's free space near the band shrunk here (where it is the
    whole one's)."""
    if shrunk is None:  # the free space shrunk by the clearance near the band (where it is the whole one's)
        x0, y0, x1, y1 = band.bounds
        grow = params.clearance_m + 0.1
        shrunk = plan.free_space.intersection(box(x0 - grow, y0 - grow, x1 + grow, y1 + grow)).buffer(
            -params.clearance_m)
    else:
        shrunk = shapely.clip_by_rect(shrunk, *band.bounds)
    return band.intersection(shrunk)


def wall_place_region(plan: FloorPlan, start, end, params: WallPlaceParams, room=None, side: str = "right",
                      distance_m: float | None = None, band=None, shrunk=None):
    """The place of the wall ``start``-``end`` for travel on ``side`` (``right``: towards its end): the band
    (:func:`wall_band`, or ``band`` when already built) where following that way has room to run
    (:func:`direction_region`, with the desired ``distance_m`` and the stop of :func:`wall_stop_before`;
    empty where no stop point is clear) and the way to the line is clear (less :func:`approach_blocked`
    on ``shrunk``, free space shrunk by the clearance, computed when not given, shrunk further by
    ``approach_margin_m``: the way bends off the straight approach where it joins the line; and on ``shrunk``
    itself, for poses within that margin of an obstacle whose way closes in on it); within ``room`` when
    given."""
    if band is None:
        band = wall_band(plan, start, end, params)
    if band.is_empty:
        return band
    stop = wall_stop_before(plan.free_space, start, end, side, params, distance_m)
    if stop is None:
        return Polygon()
    normal = _inward_normal(plan, start, end)
    region = band.intersection(direction_region(start, end, normal, side, params, distance_m, stop_before_m=stop))
    if region.is_empty:
        return region
    if shrunk is None:
        shrunk = plan.free_space.buffer(-params.clearance_m)
    dist = params.wall_distance_m if distance_m is None else distance_m
    # the longest approach from the region: from its pose farthest off the line, at approach_rad
    t = (shapely.get_coordinates(region) - np.asarray(start, float)) @ normal
    back = max(float(t.max()) - dist, dist - float(t.min()), 0.0) / math.sin(params.approach_rad) + 1.0
    # the free space near the region only: every boundary segment an approach from the region can meet lies
    # within that reach of it, and the window's own sides, shrunk by the margin, stay beyond it (so the work per
    # wall does not grow with the map)
    reach = back + params.approach_margin_m + 1.0
    x0, y0, x1, y1 = region.bounds
    near = shrunk.intersection(box(x0 - reach, y0 - reach, x1 + reach, y1 + reach))
    kept = near.buffer(-params.approach_margin_m) if params.approach_margin_m > 0 else near
    blocked = approach_blocked(kept, start, end, normal, side, dist, params.approach_rad, params.range_m, region,
                               params.approach_margin_m, back_m=back)
    if params.approach_margin_m > 0:  # from within the margin of an obstacle, a way that closes in on it
        band = region.difference(kept)  # (within CLOSING_IN_RAD of the obstacle's direction, it runs on)
        if not band.is_empty:
            blocked = blocked.union(approach_blocked(near, start, end, normal, side, dist, params.approach_rad,
                                                     params.range_m, band, params.approach_margin_m,
                                                     back_m=params.approach_margin_m / math.sin(CLOSING_IN_RAD)))
    if not blocked.is_empty:
        region = _polygonal(region.difference(blocked))
    return _polygonal(region.intersection(room)) if room is not None else region


CLOSING_IN_RAD = math.radians(5.0)  # a way from within the approach margin closing in more shallowly is not asked about


def _polygonal(geom):
    """The polygons of ``geom`` (a difference or intersection can leave stray lines and points beside them)."""
    if geom.geom_type in ("Polygon", "MultiPolygon"):
        return geom
    polys = [g for g in getattr(geom, "geoms", []) if g.geom_type in ("Polygon", "MultiPolygon") and not g.is_empty]
    return shapely.union_all(polys) if polys else Polygon()


def in_wall_place(plan: FloorPlan, start, end, params: WallPlaceParams, p, side: str | None = None,
                  distance_m: float | None = None, resolution_m: float = 0.01) -> bool:
    """The definition at ``p``: the band's (some piece of one of :func:`piece_lengths` wholly seen, within
    range, beyond ``near_m``, under at least ``min_angle_rad``) and, with ``side``, room to run that way
    with the straight way to the line (:func:`approach_blocked`) clear by the clearance and ``approach_margin_m``."""
    p = np.asarray(p, float)
    F = plan.free_space
    if not F.covers(Point(p)) or F.boundary.distance(Point(p)) < params.clearance_m:
        return False
    a, b, d, length = wall_frame(start, end)
    n = _inward_normal(plan, start, end)
    if side is not None:
        dist = params.wall_distance_m if distance_m is None else distance_m
        stop = wall_stop_before(F, start, end, side, params, distance_m)
        if stop is None:
            return False
        s_p, t_p = float((p - a) @ d), float((p - a) @ n)
        ahead = (length - stop - s_p) if side == "right" else (s_p - stop)
        if t_p < 0 or ahead < params.min_run_m + abs(t_p - dist) / math.tan(params.approach_rad) - 1e-9:
            return False
        if abs(t_p - dist) > params.approach_margin_m:  # the way to the line runs into no obstacle (approach_blocked)
            down, up = approach_directions(start, end, n, side, params.approach_rad)
            run_m = (abs(t_p - dist) - params.approach_margin_m) / math.sin(params.approach_rad)
            way = shapely.points(p + np.linspace(0.0, run_m, max(2, int(run_m / resolution_m) + 1))[:, None]
                                 * (down if t_p > dist else up))
            gap = shapely.distance(F.boundary, way)
            inside = shapely.covers(F, way)
            kept = (gap >= params.clearance_m + params.approach_margin_m) & inside
            if np.any(kept[:-1] & ~kept[1:]):
                return False
            if not kept[0]:  # within the margin of an obstacle: the first stretch must not close in on it
                first = np.linspace(0.0, run_m, len(gap)) <= params.approach_margin_m / math.sin(CLOSING_IN_RAD)
                clear = (gap >= params.clearance_m) & inside
                if np.any((clear[:-1] & ~clear[1:])[first[1:]]):
                    return False
    s = _samples(length, resolution_m)
    pts, inside = _points_at(plan, start, end, s, params.inset_m, n)
    dist_to = np.linalg.norm(pts - p, axis=1)
    ok = inside & (dist_to <= params.range_m)
    if ok.any():
        lines = shapely.linestrings(np.stack([np.broadcast_to(p, pts[ok].shape), pts[ok]], axis=1))
        ok[np.flatnonzero(ok)] = shapely.covers(F, lines)
    run = np.concatenate([[0], np.cumsum(ok)])
    coarse = _samples(length, params.step_m)  # the pieces of the region's construction, at this resolution
    scale = (len(s) - 1) / (len(coarse) - 1)
    for piece_m in piece_lengths(length, params):
        pieces = _piece_starts(len(coarse), length / (len(coarse) - 1), [piece_m])
        i = np.unique([int(round(i0 * scale)) for _, i0 in pieces])
        k = int(round(pieces[0][0] * scale))  # the piece's span, in samples at this resolution
        i = i[i + k < len(s)]  # (rounded to this resolution, a last piece can reach past the wall's end)
        i = i[run[i + k + 1] - run[i] == k + 1]  # samples i..i+k all seen
        if not len(i):
            continue
        u, v = pts[i] - p, pts[i + k] - p
        angle = np.abs(np.arctan2(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0], np.einsum("ij,ij->i", u, v)))
        near = shapely.distance(shapely.linestrings(np.stack([pts[i], pts[i + k]], axis=1)), Point(p))
        if np.any((angle >= params.min_angle_rad - 1e-9) & (near >= params.near_m)):
            return True
    return False
