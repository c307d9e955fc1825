"""Places checked against their definitions, point by point (MODEL.md 6).

A place is built as polygons (:mod:`vgnav.places.door_place`,
:mod:`vgnav.places.wall_place`); its definition can also be tested at a
single point directly (line of sight by segment intersection, the visual
angle computed from the posts, the range, the side, the shrunk free
space). :func:`disagreement` samples a window around the place, leaves out
a thin band around the polygon's boundary (where a sampled test cannot
decide), and estimates the area where the two disagree.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator

import numpy as np
import shapely
from shapely.geometry import LineString, Point

from vgnav.places.door_place import door_place_region, face_for_side, in_door_place
from vgnav.places.wall_frame import WALL_SIDES
from vgnav.places.wall_setpoints import following_distance
from vgnav.places.wall_place import in_wall_place, wall_place_region

__all__ = ["Agreement", "disagreement", "door_definition", "wall_definition", "place_definitions"]


@dataclass(frozen=True)
class Agreement:
    place: str
    samples: int
    disagreements: int
    window_area_m2: float
    place_area_m2: float

    @property
    def disagreement_area_m2(self) -> float:
        """The estimated area where polygon and definition disagree: the disagreeing share of the window."""
        return self.disagreements / self.samples * self.window_area_m2

    @property
    def fraction_of_place(self) -> float:
        if self.disagreements == 0:
            return 0.0
        return self.disagreement_area_m2 / self.place_area_m2 if self.place_area_m2 > 0 else float("inf")


def disagreement(place: str, region, predicate: Callable[[np.ndarray], bool], window, samples: int = 2000,
                 band_m: float = 0.01, seed: int = 0) -> Agreement:
    """Draw ``samples`` points uniformly in ``window``'s bounding box, none within ``band_m`` of ``region``'s
    boundary, and count those where ``region.covers(q) != predicate(q)``."""
    x0, y0, x1, y1 = window.bounds
    rng = np.random.default_rng(seed)
    edge = region.boundary
    shapely.prepare(region)
    n = bad = 0
    while n < samples:
        q = rng.uniform([x0, y0], [x1, y1], size=(4 * samples, 2))
        if not edge.is_empty:  # an empty place has no boundary to keep away from
            q = q[shapely.distance(edge, shapely.points(q)) >= band_m]
        q = q[: samples - n]
        inside = shapely.covers(region, shapely.points(q))
        bad += sum(bool(i) != bool(predicate(p)) for i, p in zip(inside, q))
        n += len(q)
    return Agreement(place, n, bad, (x1 - x0) * (y1 - y0), float(region.area))


def door_definition(plan, item, side: float, params, region=None):
    """A doorway's place on ``side`` as built (unless ``region`` is given), its point-wise definition, and the
    check's window: ``(region, test, window)``; ``item`` an ExtractedDoorway (each side uses its own face) or a
    Doorway."""
    door = face_for_side(item, side)
    region = door_place_region(plan, door, side, params) if region is None else region
    window = region.union(Point(door.midpoint).buffer(params.range_m).intersection(plan.free_space))
    return region, (lambda q: in_door_place(plan, door, side, params, q)), window


def wall_definition(plan, wall, params, room=None, region=None, side: str = "right", distance_m=None):
    """A wall's place for travel on ``side`` as built (kept in ``room`` when given; unless ``region`` is given),
    its point-wise definition and the window; ``distance_m`` the following distance (default the params')."""
    if region is None:
        region = wall_place_region(plan, wall.start, wall.end, params, room, side, distance_m)
    window = region.union(LineString([wall.start, wall.end]).buffer(params.range_m).intersection(plan.free_space))

    def test(q):
        return (room is None or room.covers(Point(q))) and in_wall_place(plan, wall.start, wall.end, params, q,
                                                                          side, distance_m)
    return region, test, window


def place_definitions(model) -> Iterator[tuple[str, object, Callable, object]]:
    """For each landmark place of a :class:`~vgnav.places.build.PlaceModel`: ``(id, region, point-wise
    definition, window)``, the region being all the place's connected parts as the model reports them."""
    from vgnav.floorplan.rooms import room_of

    def reported(pid):
        parts = [p.polygon for p in model.places if p.id == pid or p.id.startswith(pid + "#")]
        return shapely.union_all(parts) if parts else shapely.geometry.Polygon()

    plan = model.plan
    for item in model.landmarks.doorways:
        for side, label in ((1.0, "front"), (-1.0, "back")):
            pid = f"{item.id}:{label}"
            yield pid, *door_definition(plan, item, side, model.door_params, reported(pid))
    for w in model.landmarks.walls:
        room = room_of(model.rooms, 0.5 * (np.asarray(w.start) + np.asarray(w.end))) if model.rooms else None
        for side in WALL_SIDES:
            distance = following_distance(plan.free_space, w.start, w.end, model.wall_params.wall_distance_m,
                                          clearance_m=model.wall_params.clearance_m,
                                          stop_before_m=model.wall_params.stop_before_m, side=side)
            pid = f"{w.id}:{side}"
            yield pid, *wall_definition(plan, w, model.wall_params, room, reported(pid), side, distance)
