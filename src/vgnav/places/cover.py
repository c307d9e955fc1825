"""Places as a cover of free space: the places themselves, their overlaps (gateways), what no place covers,
and a reduced landmark set that still covers as much (MODEL.md 6).

A :class:`Place` is one connected region of robot positions with the
landmark it belongs to. Gateways are the overlaps of two places of
different landmarks, found with a spatial index (shapely's STRtree) rather
than an all-pairs loop. The reduced landmark set is the greedy set cover:
repeatedly take the landmark whose places add the most still-uncovered
area, until nothing more is gained.
"""

from __future__ import annotations

from dataclasses import dataclass

import shapely
from shapely.geometry import Polygon
from shapely.strtree import STRtree

__all__ = ["Place", "Gateway", "MIN_AREA_M2", "split_place", "find_gateways", "uncovered", "greedy_landmark_cover"]

MIN_AREA_M2 = 0.01  # a place part or a gateway smaller than this (10 cm square) is none: the robot's position
# is not known that well (a sliver of a place, 3 cm by 15 cm, was offered as a hand-over and never held)


@dataclass(frozen=True)
class Place:
    """``id`` like ``door:D1:front``; ``kind`` door | wall | corner; ``landmark`` like ``door:D1``."""

    id: str
    kind: str
    landmark: str
    polygon: Polygon


@dataclass(frozen=True)
class Gateway:
    """The overlap of two places, ``id`` ``gw:<place>|<place>``."""

    id: str
    places: tuple[str, str]
    polygon: Polygon


def split_place(base_id: str, kind: str, landmark: str, region, min_area_m2: float = MIN_AREA_M2) -> list[Place]:
    """One :class:`Place` per connected part of ``region`` of at least ``min_area_m2`` (the largest keeps
    ``base_id``, others get ``#2``...)."""
    parts = [g for g in getattr(region, "geoms", [region]) if g.geom_type == "Polygon" and g.area >= min_area_m2]
    parts.sort(key=lambda g: g.area, reverse=True)
    return [Place(base_id if k == 0 else f"{base_id}#{k + 1}", kind, landmark, g) for k, g in enumerate(parts)]


def find_gateways(places: list[Place], min_area_m2: float = MIN_AREA_M2) -> list[Gateway]:
    """Overlaps of at least ``min_area_m2`` between places of different landmarks (STRtree candidates)."""
    if not places:
        return []
    tree = STRtree([p.polygon for p in places])
    left, right = tree.query([p.polygon for p in places], predicate="intersects")
    out = []
    for i, j in zip(left.tolist(), right.tolist()):
        if i >= j or places[i].landmark == places[j].landmark:
            continue
        overlap = places[i].polygon.intersection(places[j].polygon)
        if overlap.area >= min_area_m2:
            a, b = places[i].id, places[j].id
            out.append(Gateway(f"gw:{a}|{b}", (a, b), overlap))
    return out


def uncovered(shrunk_free_space, places: list[Place]):
    """The part of free space shrunk by the robot radius that no place covers."""
    if not places:
        return shrunk_free_space
    return shrunk_free_space.difference(shapely.union_all([p.polygon for p in places]))


def greedy_landmark_cover(shrunk_free_space, places: list[Place], min_gain_m2: float = 0.01) -> list[str]:
    """Landmarks chosen greedily by the uncovered area their places add (stops when the gain is below ``min_gain_m2``)."""
    by_landmark: dict[str, object] = {}
    for p in places:
        by_landmark.setdefault(p.landmark, []).append(p.polygon)
    regions = {lm: shapely.union_all(polys).intersection(shrunk_free_space) for lm, polys in by_landmark.items()}
    covered = Polygon()
    chosen: list[str] = []
    while regions:
        gains = {lm: r.difference(covered).area for lm, r in regions.items()}
        best = max(sorted(gains), key=lambda lm: gains[lm])
        if gains[best] < min_gain_m2:
            break
        chosen.append(best)
        covered = covered.union(regions.pop(best))
    return chosen
