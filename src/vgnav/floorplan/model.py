"""The floor plan: free space as a polygon with holes, and named doorways.

Free space is a shapely ``Polygon``: its exterior ring bounds the floor,
its interior rings are obstacles (pillars, tables). A :class:`Doorway` is
two posts ``A``, ``B`` on the boundary of free space (the door frame's
vertical edges, seen as points at a height the camera sees). Loaders and
landmark extraction build on this type; it validates itself.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from typing import Iterable

import numpy as np
import shapely
from shapely.geometry import Point, Polygon
from shapely.validation import explain_validity

from vgnav.errors import MapError

__all__ = ["Doorway", "FloorPlan", "POST_HEIGHT_M"]

POST_HEIGHT_M = 0.75  # a doorway's posts (its fiducials) are seen at this height: 0.25 m above the default camera


@dataclass(frozen=True)
class Doorway:
    """A doorway ``name`` between posts ``post_a`` and ``post_b`` ((x, y) in m, world frame)."""

    name: str
    post_a: tuple[float, float]
    post_b: tuple[float, float]

    @property
    def width_m(self) -> float:
        """``|B - A|``."""
        return math.dist(self.post_a, self.post_b)

    @property
    def midpoint(self) -> np.ndarray:
        """``M = (A + B) / 2``."""
        return 0.5 * (np.asarray(self.post_a, float) + np.asarray(self.post_b, float))

    @property
    def direction(self) -> np.ndarray:
        """Unit vector from A to B."""
        d = np.asarray(self.post_b, float) - np.asarray(self.post_a, float)
        return d / np.linalg.norm(d)

    @property
    def normal(self) -> np.ndarray:
        """Unit normal ``n``, the direction rotated +90 deg: it points to the doorway's *front* side."""
        dx, dy = self.direction
        return np.array([-dy, dx])


@dataclass(frozen=True)
class FloorPlan:
    """Free space and doorways, validated on construction.

    Raises :class:`~vgnav.errors.MapError` (naming ``source``) for an
    invalid, empty or zero-area polygon, non-finite coordinates, duplicate
    doorway names, a zero-width doorway, or posts farther than
    ``boundary_tol_m`` from the boundary of free space.
    """

    free_space: Polygon
    doorways: tuple[Doorway, ...] = ()
    name: str = "floor plan"
    source: str | None = None
    boundary_tol_m: float = field(default=0.01, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "doorways", tuple(self.doorways))
        src = self.source or self.name
        poly = self.free_space
        if not isinstance(poly, Polygon):
            raise MapError(f"free space must be a polygon, got {getattr(poly, 'geom_type', type(poly).__name__)}", src)
        if poly.is_empty:
            raise MapError("free space is empty", src)
        coords = shapely.get_coordinates(poly)
        if not np.all(np.isfinite(coords)):
            raise MapError("free space has NaN or infinite coordinates", src)
        if not poly.is_valid:
            raise MapError(f"free space is not a valid polygon: {explain_validity(poly)}", src)
        if not poly.area > 0:
            raise MapError("free space has zero area", src)
        shapely.prepare(poly)  # covers/contains queries against free space are the hot path of places and sensing
        seen: set[str] = set()
        boundary = poly.boundary
        for d in self.doorways:
            if d.name in seen:
                raise MapError(f"doorway name {d.name!r} is used twice", src)
            seen.add(d.name)
            pts = np.array([d.post_a, d.post_b], dtype=float)
            if not np.all(np.isfinite(pts)):
                raise MapError(f"doorway {d.name!r} has NaN or infinite post coordinates", src)
            if d.width_m <= 0:
                raise MapError(f"doorway {d.name!r} has both posts at the same point", src)
            for label, p in (("A", d.post_a), ("B", d.post_b)):
                gap = boundary.distance(Point(p))
                if gap > self.boundary_tol_m:
                    raise MapError(
                        f"doorway {d.name!r}: post {label} at ({p[0]:g}, {p[1]:g}) is {gap:.3g} m from the "
                        f"boundary of free space (tolerance {self.boundary_tol_m:g} m)",
                        src,
                    )

    @classmethod
    def from_rings(
        cls,
        exterior: Iterable[tuple[float, float]],
        holes: Iterable[Iterable[tuple[float, float]]] = (),
        doorways: Iterable[Doorway] = (),
        **kwargs,
    ) -> "FloorPlan":
        """Build from an exterior ring and obstacle rings (lists of (x, y) in m)."""
        return cls(Polygon(list(exterior), [list(h) for h in holes]), tuple(doorways), **kwargs)

    def to_mapping(self) -> dict:
        """The plan as a vgnav YAML mapping (``name``, ``free_space: {exterior, holes}``, ``doorways``), every
        coordinate as it is (rings without their closing point); :func:`~vgnav.floorplan.loaders.
        floor_plan_from_yaml_mapping` reads it back to an equal plan."""
        def ring(r):
            return [[float(x), float(y)] for x, y in list(r.coords)[:-1]]

        return {"name": self.name,
                "free_space": {"exterior": ring(self.free_space.exterior),
                               "holes": [ring(h) for h in self.free_space.interiors]},
                "doorways": [{"name": d.name, "posts": [[float(c) for c in d.post_a], [float(c) for c in d.post_b]]}
                             for d in self.doorways]}

    @property
    def digest(self) -> str:
        """SHA-256 (hex) of the plan's free space and doorways: :meth:`to_mapping` without the name, as
        canonical JSON. Two plans with the same digest have the same geometry; a file renamed keeps it."""
        data = {k: v for k, v in self.to_mapping().items() if k != "name"}
        return hashlib.sha256(json.dumps(data, sort_keys=True, separators=(",", ":")).encode()).hexdigest()

    def doorway(self, name: str) -> Doorway:
        """The doorway called ``name``."""
        for d in self.doorways:
            if d.name == name:
                return d
        raise MapError(f"no doorway named {name!r} (doorways: {', '.join(d.name for d in self.doorways) or 'none'})",
                       self.source or self.name)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(x_min, y_min, x_max, y_max)`` of free space."""
        return self.free_space.bounds

    def contains(self, x_m: float, y_m: float) -> bool:
        """Whether ``(x, y)`` lies in free space (boundary included)."""
        return bool(self.free_space.covers(Point(x_m, y_m)))
