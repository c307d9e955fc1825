"""How wall following comes to a wall's line: the directions it heads for the line in, the region each travel
direction's place allows, and what blocks the way (:mod:`vgnav.places.wall_place`)."""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon

from vgnav.places.wall_frame import WallPlaceParams, boundary_edges, oriented, wall_frame

__all__ = ["direction_region", "approach_directions", "approach_blocked", "cones"]


def cones(vertices: np.ndarray, qa, qb, reach_m: float) -> list[Polygon]:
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
    a, _, d, length = wall_frame(start, end)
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
    _, _, d, _ = wall_frame(start, end)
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
    edges = boundary_edges(oriented(kept))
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
