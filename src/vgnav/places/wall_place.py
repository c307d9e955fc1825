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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
import shapely.ops
from shapely.geometry import LineString, Point, Polygon, box
from shapely.geometry.polygon import orient

from vgnav.floorplan.model import FloorPlan
from vgnav.places.visibility import visibility_polygon

__all__ = ["WallPlaceParams", "WALL_SIDES", "camera_near_distance", "corridor_width", "following_distance", "piece_lengths",
           "wall_band", "direction_region", "wall_place_region", "in_wall_place", "following_stop_before",
           "following_setpoints", "wall_stop_before", "approach_directions", "approach_blocked"]

WALL_SIDES = ("right", "left")  # right: travel from the wall's start to its end (wall on the right); left: back


@dataclass(frozen=True)
class WallPlaceParams:
    """Lengths in metres, angles in radians; :meth:`for_robot` takes them from a robot and its strategy
    configuration (:class:`~vgnav.robot.StrategyConfig`), the numbers wall following runs with."""

    clearance_m: float = 0.25
    min_length_m: float = 1.0
    min_angle_rad: float = math.radians(12.4)
    range_m: float = 10.0
    near_m: float = 0.53
    wall_distance_m: float = 1.5
    stop_before_m: float = 1.0
    min_run_m: float = 1.0
    approach_rad: float = math.radians(50.0)
    step_m: float = 0.2
    inset_m: float = 0.04
    approach_margin_m: float = 0.1  # the way to the line keeps this beyond the clearance (it bends where it joins)

    @classmethod
    def for_robot(cls, robot) -> "WallPlaceParams":
        """``robot``'s clearance (radius + safety margin), range and :func:`camera_near_distance`; the shortest usable image line's angle
        (``strategies.min_line_fraction`` of the width) and wall following's distance, stop-before, run and
        approach angle from its strategy configuration."""
        cfg, K = robot.strategies, robot.camera.intrinsics
        return cls(clearance_m=robot.base.clearance_m, range_m=robot.camera.max_range_m,
                   near_m=camera_near_distance(robot),
                   min_angle_rad=2.0 * math.atan(cfg.min_line_px(K) / (2.0 * K.fx_px)),
                   wall_distance_m=cfg.wall_distance_m, stop_before_m=cfg.stop_before_m,
                   min_run_m=cfg.min_run_m, approach_rad=cfg.approach_rad)


def camera_near_distance(robot) -> float:
    """Floor distance from the optical centre's foot to the image's bottom edge, with the wall-following tilt."""
    K = robot.camera.intrinsics
    below = robot.tilt_rad("wall_following") + math.atan((K.height_px - K.cy_px) / K.fy_px)
    if below >= math.pi / 2:
        return 0.0
    return robot.camera.height_m / math.tan(below)


def corridor_width(free_space, start, end, reach_m: float, samples: int = 5, slack_m: float = 0.05,
                   max_skew_deg: float = 20.0) -> float:
    """The free width across the wall ``start``-``end`` (free space on its left) where an opposite wall runs
    with it (a corridor), in metres; ``inf`` where none does within ``reach_m``. The shortest of ``samples``
    rays cast along the inward normal from points spread over the wall's middle 60 %: the stretch of free
    space the ray crosses first, from ``slack_m`` behind the line on (the landmark line is the outline
    simplified, and the real wall can lie a centimetre or two inside it), to an opposite wall within
    ``max_skew_deg`` of parallel (a wall that meets this one at an acute corner does not make a corridor)."""
    a, b = np.asarray(start, float), np.asarray(end, float)
    edges = _boundary_edges(free_space)
    d = (b - a) / np.linalg.norm(b - a)
    n = np.array([-d[1], d[0]])
    width = math.inf
    for t in np.linspace(0.2, 0.8, samples):
        o = a + t * (b - a)
        inside = LineString([o - slack_m * n, o + reach_m * n]).intersection(free_space)
        spans = sorted(sorted(float((q - o) @ n) for q in shapely.get_coordinates(g))
                       for g in getattr(inside, "geoms", [inside]) if not g.is_empty and g.length > 0)
        # the free stretch that begins at the wall (not one behind a thin wall, which ends before the line)
        first = next((s for s in spans if s[0] <= slack_m and s[-1] > slack_m), None)
        if first is None or first[-1] >= reach_m - 1e-9:
            continue
        hit = o + first[-1] * n  # a corridor's opposite wall runs with this one, an acute corner's does not
        k = int(np.argmin(_segment_distances(edges, hit)))
        e = edges[k, 1] - edges[k, 0]
        if abs(e[0] * d[1] - e[1] * d[0]) <= math.sin(math.radians(max_skew_deg)) * np.linalg.norm(e):
            width = min(width, max(0.0, first[-1]))
    return width


def following_distance(free_space, start, end, desired_m: float, samples: int = 5, slack_m: float = 0.05,
                       max_skew_deg: float = 20.0, clearance_m: float | None = None, step_m: float = 0.05,
                       stop_before_m: float | None = None, side: str | None = None) -> float:
    """Wall following's desired distance for the wall ``start``-``end`` (free space on its left): the
    desired one ``desired_m`` (the robot's ``strategies.wall_distance_m``), or half the free width across
    the wall where that is narrower (a corridor, :func:`corridor_width` within ``2 desired_m + 1``), so that
    the robot keeps to the middle rather than brushing the opposite wall. With ``clearance_m`` (the robot's radius
    plus safety margin) the line followed, the wall's line offset by the distance, must keep that clear of
    every obstacle along the wall (pillars, a protruding corner) up to the stop point, ``stop_before_m``
    before the end it runs to (``side`` ``right``: the wall's end, ``left``: its start; without ``side`` up
    to both), and from ``clearance_m + slack_m`` after the other end: else the distance shrinks by
    ``step_m`` until it does (not below ``clearance_m + step_m``)."""
    a, b = np.asarray(start, float), np.asarray(end, float)
    d = (b - a) / np.linalg.norm(b - a)
    n = np.array([-d[1], d[0]])
    dist = float(min(desired_m, 0.5 * corridor_width(free_space, start, end, 2.0 * desired_m + 1.0, samples,
                                                     slack_m, max_skew_deg)))
    if clearance_m is None:
        return dist
    length = float(np.linalg.norm(b - a))
    far = clearance_m + slack_m
    stop = far if stop_before_m is None else stop_before_m
    s0, s1 = (far, length - stop) if side == "right" else (stop, length - far) if side == "left" else (stop, length - stop)
    if s1 - s0 < 1e-6:
        s0 = s1 = 0.5 * (s0 + s1)
    boundary = free_space.boundary
    while dist > clearance_m + step_m + 1e-9:
        path = LineString([a + s0 * d + dist * n, a + max(s1, s0 + 1e-6) * d + dist * n])
        if free_space.covers(path) and boundary.distance(path) >= clearance_m - 1e-9:
            break
        dist -= step_m
    return dist


def following_stop_before(free_space, start, end, side: str, distance_m: float, stop_before_m: float,
                          clearance_m: float, min_run_m: float = 0.0, step_m: float = 0.1) -> float | None:
    """How far before the end it runs to (``side`` ``right``: the wall's end, ``left``: its start) wall
    following stops: ``stop_before_m`` (the robot's ``strategies.stop_before_m``), or more, in ``step_m``
    steps, where the stop point (``distance_m`` off the wall) would lie nearer than ``clearance_m`` to a
    wall (a wall's end in an acute corner, or a passage that narrows). None when no stop point with at
    least ``min_run_m`` of the wall behind it is clear: the wall cannot be followed that way."""
    a, b = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(b - a))
    d = (b - a) / length
    n = np.array([-d[1], d[0]])
    tip, back = (b, -d) if side == "right" else (a, d)
    boundary = free_space.boundary
    s = stop_before_m
    while s <= length - min_run_m + 1e-9:
        q = Point(*(tip + s * back + distance_m * n))
        if free_space.covers(q) and boundary.distance(q) >= clearance_m:
            return float(s)
        s += step_m
    return None


def following_setpoints(free_space, start, end, side: str, desired_m: float, stop_before_m: float,
                        clearance_m: float) -> tuple[float, float | None]:
    """``(distance_m, stop_before_m)`` wall following runs the wall ``start``-``end`` with on ``side``:
    :func:`following_distance` (its line clear up to that side's stop) and :func:`following_stop_before` at
    that distance (None: no clear stop point). What the place graph's edges and the strategy both use."""
    distance = following_distance(free_space, start, end, desired_m, clearance_m=clearance_m,
                                  stop_before_m=stop_before_m, side=side)
    return distance, following_stop_before(free_space, start, end, side, distance, stop_before_m, clearance_m)


def wall_stop_before(free_space, start, end, side: str, params: WallPlaceParams,
                     distance_m: float | None = None) -> float | None:
    """:func:`following_stop_before` with ``params``' stop-before, clearance and run (``distance_m`` default
    the params' wall distance): what places, graph edges and the strategy stop at."""
    return following_stop_before(free_space, start, end, side,
                                 params.wall_distance_m if distance_m is None else distance_m,
                                 params.stop_before_m, params.clearance_m, params.min_run_m)


def _boundary_edges(polygon) -> np.ndarray:
    """The boundary's segments, (M, 2, 2)."""
    rings = [polygon.exterior, *polygon.interiors] if polygon.geom_type == "Polygon" else \
        [r for g in polygon.geoms for r in (g.exterior, *g.interiors)]
    return np.concatenate([np.stack([np.asarray(r.coords)[:-1], np.asarray(r.coords)[1:]], axis=1) for r in rings])


def _segment_distances(edges: np.ndarray, p: np.ndarray) -> np.ndarray:
    a, b = edges[:, 0], edges[:, 1]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * ab - p, axis=1)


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


def _frame(start, end):
    a, b = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(b - a))
    d = (b - a) / length
    return a, b, d, length


def _inward_normal(plan: FloorPlan, start, end) -> np.ndarray:
    a, b, d, _ = _frame(start, end)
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
    a, _, u, _ = _frame(start, end)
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
    a, b, d, length = _frame(start, end)
    lengths = piece_lengths(length, params)
    if not lengths:
        return Polygon()
    free = plan.free_space if outline is None else outline
    n = _inward_normal(plan, start, end)
    out_m, past_m = _reach(params, length)
    window = _rect(a, d, n, -past_m, length + past_m, -0.2, out_m)
    local = shapely.clip_by_rect(free, *window.bounds).intersection(window)
    parts = [g for g in getattr(local, "geoms", [local]) if g.geom_type == "Polygon" and not g.is_empty]
    corners = shapely.get_coordinates(free.boundary)
    corners = corners[shapely.contains_xy(window, corners[:, 0], corners[:, 1])]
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
        qa, qb = pts[i], pts[i + k]
        disc, centre, radius = _horopter_disc(qa, qb, n, params.min_angle_rad)
        region = shapely.intersection_all([va, vb, disc])
        if region.is_empty:
            continue
        inner = corners[(np.hypot(*(corners - centre).T) < radius) & ((corners - qa) @ n > 1e-9)]
        if len(inner):
            region = region.difference(shapely.union_all(_cones(inner, qa, qb, 2.0 * radius)))
        if not far:
            region = region.intersection(_disc(qa, params.range_m)).intersection(_disc(qb, params.range_m))
        region = region.difference(LineString([qa, qb]).buffer(params.near_m, 4))
        if not region.is_empty:
            pieces.append(region)
    if not pieces:
        return Polygon()
    band = shapely.union_all(pieces)
    if shrunk is None:  # the free space shrunk by the clearance near the band (where it is the whole one's)
        x0, y0, x1, y1 = band.bounds
        grow = params.clearance_m + 0.1
        shrunk = plan.free_space.intersection(box(x0 - grow, y0 - grow, x1 + grow, y1 + grow)).buffer(
            -params.clearance_m)
    else:
        shrunk = shapely.clip_by_rect(shrunk, *band.bounds)
    return band.intersection(shrunk)


def _cones(vertices: np.ndarray, qa, qb, reach_m: float) -> list[Polygon]:
    """For each vertex v, the cone at v between the directions ``v - qa`` and ``v - qb`` (where v lies inside
    the triangle ``p qa qb``), as a fan ``reach_m`` deep (four sub-angles, so the chords stay beyond it)."""
    ua = vertices - qa
    ub = vertices - qb
    ta, tb = np.arctan2(ua[:, 1], ua[:, 0]), np.arctan2(ub[:, 1], ub[:, 0])
    sweep = np.remainder(tb - ta + np.pi, 2 * np.pi) - np.pi
    t = ta[:, None] + sweep[:, None] * np.linspace(0.0, 1.0, 5)[None, :]
    r = reach_m / np.cos(np.abs(sweep) / 8.0)
    fan = vertices[:, None, :] + r[:, None, None] * np.stack([np.cos(t), np.sin(t)], axis=2)
    rings = np.concatenate([vertices[:, None, :], fan], axis=1)
    return list(shapely.polygons(rings))


def direction_region(start, end, normal, side: str, params: WallPlaceParams, distance_m: float | None = None,
                     reach_m: float = 100.0, stop_before_m: float | None = None) -> Polygon:
    """Where following the wall ``start``-``end`` on ``side`` has room to run (the module's text): in the
    wall's frame (``s`` along it from ``start``, ``t`` off it along ``normal``), ``t >= 0`` and the stop point
    (``stop_before_m`` before the end, default the params') at least ``min_run_m + |t - distance_m|
    cot(approach_rad)`` ahead. A convex polygon ``reach_m`` deep."""
    a, _, d, length = _frame(start, end)
    n = np.asarray(normal, float)
    dist = params.wall_distance_m if distance_m is None else distance_m
    stop = params.stop_before_m if stop_before_m is None else stop_before_m
    c = 1.0 / math.tan(params.approach_rad)
    last = length - stop - params.min_run_m  # on the line: the farthest start, travelling right
    back = min(last - dist * c, last - (reach_m - dist) * c) - reach_m  # well behind, so the polygon stays convex
    st = [(last - dist * c, 0.0), (last, dist), (last - (reach_m - dist) * c, reach_m), (back, reach_m), (back, 0.0)]
    if side == "left":  # mirrored about the wall's middle
        st = [(length - s_, t_) for s_, t_ in st]
    return Polygon([a + s_ * d + t_ * n for s_, t_ in st])


def approach_directions(start, end, normal, side: str, angle_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """The ways wall following heads for its line at ``angle_rad`` off the travel direction (``side``:
    right, from ``start`` to ``end``): ``(down, up)``, unit vectors from beyond the line (``t >
    distance_m``) and from between it and the wall."""
    _, _, d, _ = _frame(start, end)
    d = d if side == "right" else -d
    n = np.asarray(normal, float)
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return c * d - s * n, c * d + s * n


def approach_blocked(kept, start, end, normal, side: str, distance_m: float, approach_rad: float,
                     depth_m: float, within=None, margin_m: float = 0.0, back_m: float | None = None) -> Polygon:
    """Where the way to the line is not clear: the poses ``p`` (``t`` off the wall, up to ``depth_m``) whose
    straight approach, heading for the line ``t = distance_m`` at ``approach_rad``
    (:func:`approach_directions`), runs out of ``kept`` (the free space the approach must keep to) before it
    comes within ``margin_m`` of the line (nearer the line, the line's own clearance is what counts): a
    pillar or a protruding corner between the robot and the line.

    From beyond the line the approach runs down (``t`` falls towards ``distance_m``), so it is blocked
    exactly where it crosses a piece of ``kept``'s boundary that faces it (outward normal against the
    approach: it runs out through it) at ``t >= distance_m + margin_m``: the blocked poses are those pieces
    swept back against the approach direction, a parallelogram per boundary segment (and from between the
    line and the wall, the facing segments at ``t <= distance_m - margin_m`` swept back against the way up).
    ``within``: the region asked about (only segments within reach of its bounds are swept); ``back_m``: how
    far back they are swept (default: beyond any approach from within ``depth_m``).

    (The image law's critically damped approach from within a metre or so of the line comes in shallower
    than ``approach_rad``; sweeping a wedge down to half that angle took so much of the places, near every
    wall's far end, that fewer runs arrived: 178 of 210 on the shared maps against 186.)"""
    a = np.asarray(start, float)
    n = np.asarray(normal, float)
    down, up = approach_directions(start, end, n, side, approach_rad)
    if back_m is None:
        back_m = depth_m / math.sin(approach_rad) + 1.0  # longer than any approach from within depth_m
    edges = _boundary_edges(_oriented(kept))
    if within is not None:  # only segments an approach from ``within`` can reach
        x0, y0, x1, y1 = within.bounds
        lo, hi = edges.min(axis=1), edges.max(axis=1)
        edges = edges[(hi[:, 0] >= x0 - back_m) & (lo[:, 0] <= x1 + back_m) & (hi[:, 1] >= y0 - back_m)
                      & (lo[:, 1] <= y1 + back_m)]
    if not len(edges):
        return Polygon()
    step = edges[:, 1] - edges[:, 0]
    outward = np.stack([step[:, 1], -step[:, 0]], axis=1)  # free space on each segment's left (oriented rings)
    t = (edges - a) @ n - distance_m  # each end's height above the line
    parts = []
    for u, sign in ((down, 1.0), (up, -1.0)):  # beyond the line: segments above it; between: below
        h = sign * t - margin_m
        pick = ((h[:, 0] > 0) | (h[:, 1] > 0)) & (outward @ u > 0)
        seg, hs = edges[pick], h[pick]
        if not len(seg):
            continue
        # clip each segment to h >= 0
        f = np.clip(hs[:, 0] / np.where(hs[:, 0] != hs[:, 1], hs[:, 0] - hs[:, 1], 1.0), 0.0, 1.0)
        cut = seg[:, 0] + f[:, None] * (seg[:, 1] - seg[:, 0])
        p0 = np.where((hs[:, 0] >= 0)[:, None], seg[:, 0], cut)
        p1 = np.where((hs[:, 1] >= 0)[:, None], seg[:, 1], cut)
        w = back_m * u
        polys = shapely.polygons(np.stack([p0, p1, p1 - w, p0 - w, p0], axis=1))
        parts.extend(polys[shapely.area(polys) > 1e-9].tolist())
    return shapely.union_all(parts) if parts else Polygon()


def _oriented(geom):
    """``geom``'s polygons with their exteriors counter-clockwise and holes clockwise (free space on the
    left of every boundary segment)."""
    polys = [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon" and not g.is_empty]
    return shapely.MultiPolygon([orient(g, 1.0) for g in polys])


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
    a, b, d, length = _frame(start, end)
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
        i = i[run[i + k + 1] - run[i] == k + 1]  # samples i..i+k all seen
        if not len(i):
            continue
        u, v = pts[i] - p, pts[i + k] - p
        angle = np.abs(np.arctan2(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0], np.einsum("ij,ij->i", u, v)))
        near = shapely.distance(shapely.linestrings(np.stack([pts[i], pts[i + k]], axis=1)), Point(p))
        if np.any((angle >= params.min_angle_rad - 1e-9) & (near >= params.near_m)):
            return True
    return False
