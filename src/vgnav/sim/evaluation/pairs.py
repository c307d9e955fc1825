"""Seeded start/goal pairs over the whole free space of a real map (issue 11), not only inside places or rooms.

Start and goal uniform in the free space shrunk by ``clearance_m`` (0.5 m),
at least ``min_distance_m`` (3 m) apart, both in one connected part of the
free space shrunk by the robot's radius (a pair that is not is drawn
again), the start's heading uniform. The generator is seeded
``[seed, crc32(name)]`` (the map's name: its file stem, ``default`` for
the embedded office) and pair ``k`` is its ``k``-th accepted pair, so the
first ``n`` pairs of a longer run are the pairs of a shorter one. The trials
that run them: :mod:`vgnav.sim.evaluation.real_maps`.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Point

__all__ = ["MAX_DRAWS", "map_name", "PairSpace", "pair_space", "draw_pairs"]

MAX_DRAWS = 10_000  # draws of a point, and of a pair, before the map is declared to have none


def map_name(source) -> str:
    """The name a map is seeded and reported by: its file's stem, ``default`` for the embedded office."""
    return "default" if str(source) == "default" else Path(source).stem


@dataclass(frozen=True)
class PairSpace:
    """Where the pairs of a map are drawn: ``region`` (the free space shrunk by ``clearance_m``) and ``parts``
    (the connected parts of the free space shrunk by the robot's radius, ``radius_m``)."""

    region: object        # shapely (Multi)Polygon
    parts: tuple          # shapely Polygons
    clearance_m: float
    radius_m: float

    def part_of(self, xy) -> int | None:
        """The index of the part that holds ``xy``, None when none does."""
        for k, part in enumerate(self.parts):
            if part.covers(Point(xy)):
                return k
        return None


def pair_space(free_space, radius_m: float, clearance_m: float = 0.5) -> PairSpace:
    """The :class:`PairSpace` of a floor plan's ``free_space`` for a robot of radius ``radius_m``."""
    region = free_space.buffer(-clearance_m)
    shrunk = free_space.buffer(-radius_m)
    parts = tuple(getattr(shrunk, "geoms", [shrunk])) if not shrunk.is_empty else ()
    shapely.prepare(region)
    for part in parts:
        shapely.prepare(part)
    return PairSpace(region, parts, float(clearance_m), float(radius_m))


def _draw_point(rng, space: PairSpace) -> np.ndarray:
    """A point uniform in ``space.region`` (rejection from its bounds), rounded to 0.1 mm before it is
    tested, so that the goal written as text is the point tested."""
    x0, y0, x1, y1 = space.region.bounds
    for _ in range(MAX_DRAWS):
        p = np.round(rng.uniform([x0, y0], [x1, y1]), 4)
        if shapely.contains_xy(space.region, p[0], p[1]):
            return p
    raise ValueError("the free space shrunk by the clearance holds no point")


def draw_pairs(space: PairSpace, name: str, seed: int, n: int, min_distance_m: float = 3.0) -> list[tuple]:
    """The first ``n`` start/goal pairs of map ``name`` for ``seed``: ``[((x, y, theta_deg), (x, y)), ...]``.

    Start and goal uniform in ``space.region``, at least ``min_distance_m`` apart and in one part of
    ``space.parts`` (else both are drawn again), then the start's heading uniform in [-180, 180) degrees;
    all from one generator seeded ``[seed, crc32(name)]``, so ``draw_pairs(..., n)`` is a prefix of
    ``draw_pairs(..., m)`` for ``n <= m``. A map with no such pair is a ``ValueError``."""
    if space.region.is_empty:
        raise ValueError(f"map {name}: no free space {space.clearance_m:g} m from obstacles")
    rng = np.random.default_rng([int(seed), zlib.crc32(name.encode())])
    pairs = []
    while len(pairs) < n:
        for _ in range(MAX_DRAWS):
            a, b = _draw_point(rng, space), _draw_point(rng, space)
            if np.hypot(*(b - a)) >= min_distance_m:
                part = space.part_of(a)
                if part is not None and part == space.part_of(b):
                    break
        else:
            raise ValueError(f"map {name}: no two points {min_distance_m:g} m apart in one connected part")
        theta_deg = round(float(rng.uniform(-180.0, 180.0)), 3)
        pairs.append(((float(a[0]), float(a[1]), theta_deg), (float(b[0]), float(b[1]))))
    return pairs

