"""Where wall following runs along a wall: its distance off the wall (half a narrow corridor's width) and its stop
point before the end, as the place graph's edges and the strategy both take them (:mod:`vgnav.places.wall_place`)."""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import LineString, Point

from vgnav.places.wall_frame import WallPlaceParams, boundary_edges, segment_distances

__all__ = ["corridor_width", "following_distance", "following_stop_before", "following_setpoints", "wall_stop_before"]


def corridor_width(free_space, start, end, reach_m: float, samples: int = 5, slack_m: float = 0.05,
                   max_skew_deg: float = 20.0) -> float:
    """The free width across the wall ``start``-``end`` (free space on its left) where an opposite wall runs
    with it (a corridor), in metres; ``inf`` where none does within ``reach_m``. The shortest of ``samples``
    rays cast along the inward normal from points spread over the wall's middle 60 %: the stretch of free
    space the ray crosses first, from ``slack_m`` behind the line on (the landmark line is the outline
    simplified, and the real wall can lie a centimetre or two inside it), to an opposite wall within
    ``max_skew_deg`` of parallel (a wall that meets this one at an acute corner does not make a corridor)."""
    a, b = np.asarray(start, float), np.asarray(end, float)
    edges = boundary_edges(free_space)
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
        k = int(np.argmin(segment_distances(edges, hit)))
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
