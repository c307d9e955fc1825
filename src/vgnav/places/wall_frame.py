"""What a wall's places are built with: their parameters (:class:`WallPlaceParams`), the wall's frame, and
distances to the free space's boundary (:mod:`vgnav.places.wall_place`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry.polygon import orient

__all__ = ["WALL_SIDES", "WallPlaceParams", "camera_near_distance", "boundary_edges", "segment_distances", "wall_frame", "oriented"]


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


def boundary_edges(polygon) -> np.ndarray:
    """The boundary's segments, (M, 2, 2)."""
    rings = [polygon.exterior, *polygon.interiors] if polygon.geom_type == "Polygon" else \
        [r for g in polygon.geoms for r in (g.exterior, *g.interiors)]
    return np.concatenate([np.stack([np.asarray(r.coords)[:-1], np.asarray(r.coords)[1:]], axis=1) for r in rings])


def segment_distances(edges: np.ndarray, p: np.ndarray) -> np.ndarray:
    a, b = edges[:, 0], edges[:, 1]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * ab - p, axis=1)


def wall_frame(start, end):
    a, b = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(b - a))
    d = (b - a) / length
    return a, b, d, length


def oriented(geom):
    """``geom``'s polygons with their exteriors counter-clockwise and holes clockwise (free space on the
    left of every boundary segment)."""
    polys = [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon" and not g.is_empty]
    return shapely.MultiPolygon([orient(g, 1.0) for g in polys])
