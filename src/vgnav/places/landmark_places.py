"""One landmark's places and what bounds them (paper Figs. 6 and 7; MODEL.md 6).

The place model (:func:`~vgnav.places.build.build_place_model`) holds every
place of every landmark; a reader of the paper wants one at a time:

- a doorway (Fig. 6): :func:`door_view`, each side's places with the two
  horopters that bound them (``alpha_min`` far, ``alpha_max`` near: where the
  posts fill the field of view), the range and near limits round the posts,
  the region where both posts are in sight, and door servoing's setpoint;
- a wall: :func:`wall_view`, its band (where some piece of its wall/floor
  line is seen well enough to lock on, :func:`~vgnav.places.wall_place.wall_band`),
  its two places (one per travel direction) and the lines wall following
  runs along to its stop points;
- a corner (Fig. 7): :func:`corner_view`, the places of the two walls that
  lead to it, each followed towards it.

Ids are those ``vgnav places MAP --json`` reports (``door:D1``, ``wall:W12``,
``corner:C3``); :func:`resolve_landmark` also takes the bare name (``D1``).
Lengths in metres, angles in radians, points in the map's frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon

from vgnav.errors import ArgumentError

__all__ = ["landmark_ids", "resolve_landmark", "Horopter", "horopter_arc", "DoorSide", "DoorView", "door_view",
           "WallRun", "WallView", "wall_view", "CornerView", "corner_view", "landmark_places"]


def landmark_ids(landmarks) -> list[str]:
    """Every landmark's id: the doorways', the walls', the corners' (in that order, as ``places --json``)."""
    return [d.id for d in landmarks.doorways] + [w.id for w in landmarks.walls] + [c.id for c in landmarks.corners]


def resolve_landmark(landmarks, text: str, map_name: str, source: str = "landmark") -> str:
    """The landmark id ``text`` names: an id (``door:D1``) or a bare name (``D1``, any case). Anything else is
    an :class:`~vgnav.errors.ArgumentError` of ``source`` naming ``text`` and the map and listing a few valid ids."""
    ids = landmark_ids(landmarks)
    if text in ids:
        return text
    key = text.strip().lower()
    exact = [i for i in ids if i.lower() == key]
    bare = [i for i in ids if i.split(":", 1)[1].lower() == key]
    found = exact or bare
    if len(found) == 1:
        return found[0]
    if len(found) > 1:
        raise ArgumentError(f"{text!r} is ambiguous on the map {map_name!r}: {' or '.join(found)}", source)
    groups = [(landmarks.doorways, "doorway"), (landmarks.walls, "wall"), (landmarks.corners, "corner")]
    listed = [f"{', '.join(x.id for x in items[:2])}{', ...' if len(items) > 2 else ''} ({len(items)} {kind}s)"
              for items, kind in groups if items]
    valid = "; ".join(listed) if listed else "none: it has no landmarks"
    raise ArgumentError(f"no landmark {text!r} on the map {map_name!r}; its ids: {valid}", source)


@dataclass(frozen=True)
class Horopter:
    """The locus from which a doorway's posts are seen under ``angle_rad``: the circle ``centre``, ``radius_m``
    (inscribed angle theorem) and ``arc``, its points on the side of the doorway the place lies on (N, 2),
    from post A to post B."""

    angle_rad: float
    centre: np.ndarray
    radius_m: float
    arc: np.ndarray

    @property
    def apex(self) -> np.ndarray:
        """The arc's point on the doorway's axis (the farthest from the doorway)."""
        return self.arc[len(self.arc) // 2]


def horopter_arc(a, b, angle_rad: float, side_normal, n: int = 181) -> Horopter:
    """The :class:`Horopter` of posts ``a``, ``b`` for ``angle_rad`` on the side of unit normal ``side_normal``:
    ``n`` points of the arc through A and B on that side, symmetric about the axis."""
    from vgnav.places.horopter import horopter

    a, b = np.asarray(a, float), np.asarray(b, float)
    normal = np.asarray(side_normal, float) / np.linalg.norm(side_normal)
    centre, r = horopter(a, b, angle_rad, normal)
    ta, tb = (math.atan2(*(p - centre)[::-1]) for p in (a, b))
    tn = math.atan2(normal[1], normal[0])  # the arc's apex, centre + r n, is on the side
    sweep = (tb - ta) % (2 * math.pi)
    if (tn - ta) % (2 * math.pi) > sweep:  # the apex lies the other way round
        sweep -= 2 * math.pi
    t = ta + sweep * np.linspace(0.0, 1.0, n)
    return Horopter(float(angle_rad), centre, float(r), centre + r * np.column_stack([np.cos(t), np.sin(t)]))


@dataclass(frozen=True)
class DoorSide:
    """One side of a doorway (``side`` ``front`` along its normal, ``back`` against it): its ``places``, the
    posts ``post_a``, ``post_b`` of the wall's face on that side, the unit ``normal`` towards the side, the far
    (``alpha_min``) and near (``alpha_max``) :class:`Horopter`, ``seen`` (where both posts are in sight on
    that side) and door servoing's ``setpoint`` (None where the way through leaves no room for one)."""

    side: str
    places: tuple
    post_a: np.ndarray
    post_b: np.ndarray
    normal: np.ndarray
    far: Horopter
    near: Horopter
    seen: Polygon
    setpoint: np.ndarray | None


@dataclass(frozen=True)
class DoorView:
    """A doorway's :class:`DoorSide` pair with the limits common to both: ``range_m`` (both posts within it),
    ``near_m`` (neither post nearer), the camera's ``hfov_rad`` and the setpoint's ``setpoint_angle_rad``."""

    id: str
    sides: tuple[DoorSide, ...]
    range_m: float
    near_m: float
    hfov_rad: float
    setpoint_angle_rad: float | None


def _half_plane(mid, direction, normal, reach: float) -> Polygon:
    return Polygon([mid - reach * direction, mid + reach * direction, mid + reach * direction + reach * normal,
                    mid - reach * direction + reach * normal])


def _drive_region(model):
    region = model.graph.graph.get("drive_region") if model.graph is not None else None
    return region if region is not None else model.plan.free_space.buffer(-model.clearance_m)


def door_view(model, door_id: str, hfov_rad: float | None = None) -> DoorView:
    """The :class:`DoorView` of doorway ``door_id`` in ``model`` (a :class:`~vgnav.places.build.PlaceModel`);
    ``hfov_rad``: the camera's horizontal field of view, for the picture (default: the largest visual angle)."""
    from vgnav.places.door_place import door_pass, face_for_side, post_eye
    from vgnav.places.visibility import visibility_polygon

    item = next(d for d in model.landmarks.doorways if d.id == door_id)
    dp, plan = model.door_params, model.plan
    x0, y0, x1, y1 = plan.free_space.bounds
    reach = 2 * math.hypot(x1 - x0, y1 - y0)
    drive = _drive_region(model)
    sides = []
    for sign, label in ((1.0, "front"), (-1.0, "back")):
        door = face_for_side(item, sign)
        normal = sign * door.normal
        a, b = np.asarray(door.post_a, float), np.asarray(door.post_b, float)
        eyes = [post_eye(plan, door, sign, k, dp.post_inset_m) for k in (0, 1)]
        seen = shapely.intersection_all([visibility_polygon(plan.free_space, e) for e in eyes]).intersection(
            _half_plane(door.midpoint, door.direction, normal, reach))
        setpoint = None
        if dp.setpoint_angle_rad is not None:
            way = door_pass(item, sign, dp.setpoint_angle_rad, dp.pass_m, drive)
            setpoint = None if way is None else way.setpoint
        places = tuple(p for p in model.places if p.landmark == door_id and p.id.split("#")[0].endswith(":" + label))
        sides.append(DoorSide(label, places, a, b, normal, horopter_arc(a, b, dp.alpha_min_rad, normal),
                              horopter_arc(a, b, dp.alpha_max_rad, normal), seen, setpoint))
    return DoorView(door_id, tuple(sides), dp.range_m, dp.near_m, dp.alpha_max_rad if hfov_rad is None else hfov_rad,
                    dp.setpoint_angle_rad)


@dataclass(frozen=True)
class WallRun:
    """Following a wall one way (``side`` ``right``: from its start to its end, the wall on the robot's right;
    ``left``: back): its ``places``, the unit travel direction ``along``, the line it runs along
    ``distance_m`` off the wall from where it may join it to the ``stop`` point (None where no stop point is
    clear: the wall is not followed that way), and the ways ``approach`` it heads for the line from beyond
    it and from between it and the wall (unit vectors, ``approach_rad`` off the travel direction)."""

    wall: str
    side: str
    places: tuple
    along: np.ndarray
    distance_m: float
    line: np.ndarray | None
    stop: np.ndarray | None
    approach: tuple[np.ndarray, np.ndarray]
    approach_rad: float


@dataclass(frozen=True)
class WallView:
    """A wall ``start``-``end`` (free space on its left), its ``band`` (both travel directions), its
    :class:`WallRun` pair and ``min_length_m``, the least piece of its line the band is built from."""

    id: str
    start: np.ndarray
    end: np.ndarray
    band: object
    runs: tuple[WallRun, ...]
    min_length_m: float = 1.0


def _wall_run(model, wall, side: str) -> WallRun:
    from vgnav.places.wall_approach import approach_directions
    from vgnav.places.wall_setpoints import following_setpoints

    wp = model.wall_params
    a, b = np.asarray(wall.start, float), np.asarray(wall.end, float)
    length = float(np.linalg.norm(b - a))
    d = (b - a) / length
    n = np.array([-d[1], d[0]])  # into free space (walls have it on their left)
    distance, stop_before = following_setpoints(model.plan.free_space, a, b, side, wp.wall_distance_m,
                                                wp.stop_before_m, wp.clearance_m)
    along, tip, tail = (d, b, a) if side == "right" else (-d, a, b)
    line = stop = None
    if stop_before is not None:
        stop = tip - stop_before * along + distance * n
        line = np.array([tail + distance * n, stop])
    places = tuple(p for p in model.places if p.landmark == wall.id and p.id.split("#")[0].endswith(":" + side))
    return WallRun(wall.id, side, places, along, float(distance), line, stop,
                   approach_directions(a, b, n, side, wp.approach_rad), wp.approach_rad)


def _band(model, wall):
    from vgnav.places.wall_place import wall_band

    return wall_band(model.plan, wall.start, wall.end, model.wall_params, model.landmarks.outline,
                     _drive_region(model))


def wall_view(model, wall_id: str) -> WallView:
    """The :class:`WallView` of wall ``wall_id`` in ``model``: its band built again (it is not kept in the model),
    its places and both ways of following it."""
    from vgnav.places.wall_frame import WALL_SIDES

    wall = next(w for w in model.landmarks.walls if w.id == wall_id)
    return WallView(wall_id, np.asarray(wall.start, float), np.asarray(wall.end, float), _band(model, wall),
                    tuple(_wall_run(model, wall, side) for side in WALL_SIDES), model.wall_params.min_length_m)


@dataclass(frozen=True)
class CornerView:
    """A corner ``point`` and the two ways it is approached (paper Fig. 7): following its first wall towards
    the wall's end (``right``) and its second towards the wall's start (``left``), each a :class:`WallRun`, with
    the walls' ``bands`` and segments ``walls`` ((2, 2) arrays, start to end)."""

    id: str
    point: np.ndarray
    approaches: tuple[WallRun, WallRun]
    bands: tuple
    walls: tuple[np.ndarray, np.ndarray]


def corner_view(model, corner_id: str) -> CornerView:
    """The :class:`CornerView` of corner ``corner_id`` in ``model`` (its first wall runs into it at its end,
    the second leaves it at its start, as :func:`~vgnav.floorplan.landmarks.extract_landmarks` orders them)."""
    corner = next(c for c in model.landmarks.corners if c.id == corner_id)
    walls = {w.id: w for w in model.landmarks.walls}
    w_in, w_out = walls[corner.walls[0]], walls[corner.walls[1]]
    return CornerView(corner_id, np.asarray(corner.point, float),
                      (_wall_run(model, w_in, "right"), _wall_run(model, w_out, "left")),
                      (_band(model, w_in), _band(model, w_out)),
                      tuple(np.array([w.start, w.end], float) for w in (w_in, w_out)))


def landmark_places(model, landmark_id: str) -> list:
    """The places a landmark is servoed on from: a doorway's or a wall's own, a corner's the places of its
    walls that lead to it (``approachable_from`` in ``places --json`` lists both ways of both walls; these are
    the two that run towards it)."""
    if landmark_id.startswith("corner:"):
        corner = next(c for c in model.landmarks.corners if c.id == landmark_id)
        return [p for wall, side in zip(corner.walls, ("right", "left")) for p in model.places
                if p.landmark == wall and p.id.split("#")[0].endswith(":" + side)]
    return [p for p in model.places if p.landmark == landmark_id]
