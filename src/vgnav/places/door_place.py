"""The place of a doorway, one per side (MODEL.md 6, paper section 3).

The robot positions (disc centres, so free space shrunk by the robot's
clearance: its radius plus the safety monitor's margin) from which door servoing can start on doorway AB from the side of
unit normal n:

- both posts in line of sight: the intersection of the two posts'
  visibility polygons (each post seen from 1 cm inside free space on that
  side, so a post on a corner is not hidden by its own wall);
- the visual angle between ``alpha_min`` and ``alpha_max`` (the latter
  capped by what fits the image, ``2 atan(tan(hfov/2) cos(tilt))``): inside
  the ``alpha_min`` horopter circle and outside the ``alpha_max`` one, on
  that side (inscribed angle theorem);
- both posts within ``range_m``, and neither nearer than ``near_m``: the
  distance under which a post leaves the image's top edge
  (:func:`~vgnav.places.horopter.min_post_distance`) plus
  ``NEAR_MARGIN_M`` for the first frames' motion;
- on that side of the doorway's line;
- for a camera that sees the posts as their door frame's edges (the rendered sensor), each post framed on a
  wall piece facing that side (:func:`~vgnav.floorplan.door_frame.posts_framed`): a corridor's side wall
  meeting the opening square on carries no frame, and no place promises a post that is not there to see;
- the straight way to door servoing's setpoint (:func:`door_pass`) clear:
  the setpoint in sight within the free space shrunk by the clearance
  (door servoing heads straight for it; from round a jamb or another
  doorway's post it would run into the safety monitor), when the
  parameters give the setpoint's visual angle.

Each connected part is one place. :func:`in_door_place` is the same
definition tested at one point, directly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon, box

from vgnav.floorplan.door_frame import FRAME_WIDTH_M, posts_framed
from vgnav.floorplan.model import Doorway, FloorPlan
from vgnav.places.horopter import door_visual_angles, horopter, min_post_distance, setpoint_distance, visual_angle
from vgnav.places.visibility import visibility_polygon

POST_INSET_M = 0.01  # a post is seen from (and sight lines end at) this far into free space on the viewer's side
NEAR_MARGIN_M = 0.1  # door places keep this much farther from a post than where it leaves the image

__all__ = ["DoorPlaceParams", "post_eye", "door_place_region", "in_door_place", "face_for_side", "door_places",
           "side_of_place", "DoorPass", "door_pass"]


@dataclass(frozen=True)
class DoorPlaceParams:
    """Angles in radians, lengths in metres; :meth:`for_robot` takes them from a robot configuration."""

    clearance_m: float
    alpha_min_rad: float
    alpha_max_rad: float
    range_m: float
    post_inset_m: float = POST_INSET_M
    near_m: float = 0.0
    setpoint_angle_rad: float | None = None  # door servoing's setpoint (None: the way to it is not asked about)
    pass_m: float = 0.5  # ... and the end of its pass beyond the far face
    frame_width_m: float | None = None  # posts seen by their door frame: each must be framed facing the side

    @classmethod
    def for_robot(cls, robot, post_height_m: float | None = None) -> "DoorPlaceParams":
        """``robot``'s clearance (radius + safety margin) and range; the visual angles from its strategy configuration,
        ``strategies.min_visual_angle_rad`` to :func:`~vgnav.places.horopter.door_visual_angles`' largest
        (``strategies.max_visual_angle_rad`` capped by what fits the image at the door-servoing tilt). The
        rendered sensor sees a post as its door frame's edge: its places then need the frames
        (``frame_width_m``, :func:`~vgnav.floorplan.door_frame.posts_framed`); the geometric one's fiducials
        need nothing."""
        if post_height_m is None:  # where the robot's camera sees the posts (its perception section)
            post_height_m = robot.door_post_height_m
        largest, setpoint = door_visual_angles(robot)
        return cls(clearance_m=robot.base.clearance_m, alpha_min_rad=robot.strategies.min_visual_angle_rad,
                   alpha_max_rad=largest, range_m=robot.camera.max_range_m,
                   near_m=min_post_distance(robot, post_height_m) + NEAR_MARGIN_M, setpoint_angle_rad=setpoint,
                   pass_m=robot.strategies.pass_m,
                   frame_width_m=FRAME_WIDTH_M if robot.perception.posts_framed else None)


def post_eye(plan: FloorPlan, door: Doorway, side: float, which: int, inset_m: float = POST_INSET_M) -> np.ndarray:
    """Post A (0) or B (1) moved ``inset_m`` into free space on the ``side`` (+1: along the normal, -1: against)."""
    post = np.asarray(door.post_a if which == 0 else door.post_b, float)
    into = side * door.normal
    along = door.direction if which == 0 else -door.direction  # towards the opening's middle
    for step in (into, 0.5 * (into + along), along):
        q = post + inset_m * step / np.linalg.norm(step)
        if plan.free_space.covers(Point(q)):
            return q
    return post


def _disc(c, r, n=256) -> Polygon:
    t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    return Polygon(np.column_stack([c[0] + r * np.cos(t), c[1] + r * np.sin(t)]))


def _half_plane(door: Doorway, side: float, reach: float) -> Polygon:
    m, d, n = door.midpoint, door.direction, side * door.normal
    return Polygon([m - reach * d, m + reach * d, m + reach * d + reach * n, m - reach * d + reach * n])


def door_place_region(plan: FloorPlan, door: Doorway, side: float, params: DoorPlaceParams, setpoint=None,
                      shrunk=None):
    """The (possibly multi-part) region of the doorway's place on ``side`` (+1 front, -1 back); with
    ``setpoint`` (door servoing's, :func:`door_pass`), only where it is in sight in ``shrunk`` (free space
    shrunk by the clearance; computed when not given)."""
    a, b = np.asarray(door.post_a, float), np.asarray(door.post_b, float)
    if shrunk is None:
        shrunk = plan.free_space.buffer(-params.clearance_m)
    if shrunk.is_empty:
        return shrunk
    if params.frame_width_m is not None and not posts_framed(plan, door, side, params.frame_width_m):
        return Polygon()
    seen = _seen_within_range(plan, post_eye(plan, door, side, 0, params.post_inset_m), params.range_m).intersection(
        _seen_within_range(plan, post_eye(plan, door, side, 1, params.post_inset_m), params.range_m))
    n = side * door.normal
    c_min, r_min = horopter(a, b, params.alpha_min_rad, n)
    c_max, r_max = horopter(a, b, params.alpha_max_rad, n)
    x0, y0, x1, y1 = plan.free_space.bounds
    reach = 2 * math.hypot(x1 - x0, y1 - y0)
    angle = _disc(c_min, r_min, 512).difference(_disc(c_max, r_max, 512)).intersection(_half_plane(door, side, reach))
    ranged = _disc(a, params.range_m).intersection(_disc(b, params.range_m))
    if params.near_m > 0:
        ranged = ranged.difference(_disc(a, params.near_m, 128).union(_disc(b, params.near_m, 128)))
    region = shrunk.intersection(seen).intersection(angle).intersection(ranged)
    if setpoint is not None and not region.is_empty:
        region = region.intersection(setpoint_sight(shrunk, setpoint, params.range_m + params.range_m))
    return region


def _seen_within_range(plan: FloorPlan, eye, range_m: float) -> Polygon:
    """What ``eye`` sees of the free space within ``range_m``: the visibility polygon in the free space clipped to
    the square round the eye (a sight line shorter than the range stays inside it, so the two agree there;
    the place is cut to the range afterwards), the piece of it that holds the eye."""
    if not math.isfinite(range_m):
        return visibility_polygon(plan.free_space, eye)
    x, y, r = float(eye[0]), float(eye[1]), range_m + 0.1
    near = shapely.clip_by_rect(plan.free_space, x - r, y - r, x + r, y + r)
    here = Point(eye)
    part = next((g for g in getattr(near, "geoms", [near]) if g.geom_type == "Polygon" and g.covers(here)), None)
    return visibility_polygon(part if part is not None else plan.free_space, eye)


SIGHT_TOLERANCE_M = 0.005  # the shrunk free space is simplified this much for the setpoint's visibility polygon


def setpoint_sight(shrunk, setpoint, range_m: float = math.inf) -> Polygon:
    """Where the straight way to ``setpoint`` stays in ``shrunk`` (free space shrunk by the clearance), within
    ``range_m`` of it: its visibility polygon in the part of ``shrunk`` that holds it, clipped to the square
    of half-side ``range_m`` round it and simplified by ``SIGHT_TOLERANCE_M`` (empty when no part holds it)."""
    here = Point(setpoint)
    if math.isfinite(range_m):
        x, y = float(setpoint[0]), float(setpoint[1])
        shrunk = shrunk.intersection(box(x - range_m, y - range_m, x + range_m, y + range_m))
    parts = [g for g in getattr(shrunk, "geoms", [shrunk]) if g.geom_type == "Polygon" and g.covers(here)]
    if not parts:
        return Polygon()
    part = parts[0].simplify(SIGHT_TOLERANCE_M)
    if not part.covers(here) or part.geom_type != "Polygon":
        part = parts[0]
    return visibility_polygon(part, setpoint)


def in_door_place(plan: FloorPlan, door: Doorway, side: float, params: DoorPlaceParams, p, setpoint=None) -> bool:
    """The definition tested directly at ``p``: shrunk free space, side, visual angle, range and near
    distance, line of sight; with ``setpoint``, the straight way to it at least the clearance from every wall."""
    p = np.asarray(p, float)
    if plan.free_space.boundary.distance(Point(p)) < params.clearance_m or not plan.free_space.covers(Point(p)):
        return False
    a, b = np.asarray(door.post_a, float), np.asarray(door.post_b, float)
    if (p - door.midpoint) @ (side * door.normal) <= 0:
        return False
    if params.frame_width_m is not None and not posts_framed(plan, door, side, params.frame_width_m):
        return False
    if not params.alpha_min_rad <= visual_angle(p, a, b) <= params.alpha_max_rad:
        return False
    da, db = float(np.linalg.norm(p - a)), float(np.linalg.norm(p - b))
    if max(da, db) > params.range_m or min(da, db) < params.near_m:
        return False
    if not all(plan.free_space.covers(LineString([p, post_eye(plan, door, side, k, params.post_inset_m)]))
               for k in (0, 1)):
        return False
    if setpoint is not None:
        way = LineString([p, setpoint])
        return plan.free_space.covers(way) and plan.free_space.boundary.distance(way) >= params.clearance_m
    return True




def face_for_side(extracted, side: float) -> Doorway:
    """The doorway as seen from ``side``: the face of a thick wall on that side, oriented like the doorway.

    ``extracted`` is an :class:`~vgnav.floorplan.landmarks.ExtractedDoorway` (or a plain Doorway, returned as is).
    """
    door = getattr(extracted, "doorway", extracted)
    faces = getattr(extracted, "faces", ()) or ((door.post_a, door.post_b),)
    n = side * door.normal
    a, b = max(faces, key=lambda f: (0.5 * (np.asarray(f[0]) + np.asarray(f[1])) - door.midpoint) @ n)
    if (np.asarray(b) - np.asarray(a)) @ door.direction < 0:
        a, b = b, a
    return Doorway(door.name, tuple(map(float, a)), tuple(map(float, b)))


def side_of_place(place_id: str) -> float:
    """The side a door place of :func:`door_places` lies on, from its id: ``door:NAME:front`` (or a further part
    of it, ``...:front#2``) +1, ``door:NAME:back`` -1."""
    label = place_id.split("#", 1)[0].rsplit(":", 1)[-1]
    if label not in ("front", "back"):
        raise ValueError(f"{place_id!r} is not a door place id (door:NAME:front or door:NAME:back)")
    return 1.0 if label == "front" else -1.0


@dataclass(frozen=True)
class DoorPass:
    """Door servoing's way through a doorway from one side (MODEL.md 5): the ``setpoint`` on the axis in
    front of the near face, ``setpoint_distance_m`` before it, the ``end`` ``pass_m`` beyond the far face,
    ``near_mid`` (the near face's middle) and ``through`` (the unit axis, towards the far side). Points in
    metres, world frame."""

    setpoint: np.ndarray
    end: np.ndarray
    near_mid: np.ndarray
    through: np.ndarray
    setpoint_distance_m: float


SETPOINT_STEP_M = 0.05  # door_pass moves a setpoint the map leaves no room for nearer in steps of this
MIN_SETPOINT_M = 0.1    # ... down to this far before the near face


def door_pass(extracted, side: float, setpoint_angle_rad: float, pass_m: float, drive_region=None) -> DoorPass | None:
    """The :class:`DoorPass` of ``extracted`` (an ExtractedDoorway, or a Doorway) from ``side`` (+1 front):
    the setpoint ``(w/2) cot(alpha/2)`` before the near face (:func:`~vgnav.places.horopter.setpoint_distance`),
    the end ``pass_m`` beyond the far face (the faces of a thick wall: nearest and farthest along the axis).

    With ``drive_region`` (free space shrunk by the robot's clearance), a setpoint from which the way
    through (setpoint to end) is not in it, a doorway off a corridor narrower than the setpoint's distance
    plus the clearance, moves nearer in ``SETPOINT_STEP_M`` steps until it is (door servoing then ends its
    approach on its door estimate once the posts leave the view); None when none from ``MIN_SETPOINT_M``
    on is."""
    door = getattr(extracted, "doorway", extracted)
    faces = getattr(extracted, "faces", ()) or ((door.post_a, door.post_b),)
    through = -side * door.normal
    mids = [0.5 * (np.asarray(f[0], float) + np.asarray(f[1], float)) for f in faces]
    far_mid = max(mids, key=lambda m: (m - door.midpoint) @ through)
    near_mid = min(mids, key=lambda m: (m - door.midpoint) @ through)
    end = far_mid + pass_m * through
    d = setpoint_distance(door.width_m, setpoint_angle_rad)
    if drive_region is not None:
        while d >= MIN_SETPOINT_M - 1e-9 and not drive_region.covers(LineString([near_mid - d * through, end])):
            d -= SETPOINT_STEP_M
        if d < MIN_SETPOINT_M - 1e-9:
            return None
    return DoorPass(near_mid - d * through, end, near_mid, through, float(d))


def door_places(plan: FloorPlan, params: DoorPlaceParams, doorways=None, shrunk=None):
    """Every doorway's places, ``door:NAME:front`` (the side its normal points to) and ``door:NAME:back``.

    ``doorways`` may be :class:`~vgnav.floorplan.landmarks.ExtractedDoorway` items: each side's place then
    uses the posts of its own face of the wall. With the parameters' ``setpoint_angle_rad``, each place is
    where the way to its side's setpoint (:func:`door_pass` in the free space shrunk by the clearance) is
    clear; a side with no such setpoint keeps the place without that condition (it has no door edge).
    """
    from vgnav.places.cover import split_place

    out = []
    if shrunk is None:
        shrunk = plan.free_space.buffer(-params.clearance_m)
    for item in doorways if doorways is not None else plan.doorways:
        for side, label in ((1.0, "front"), (-1.0, "back")):
            door = face_for_side(item, side)
            setpoint = None
            if params.setpoint_angle_rad is not None:
                way = door_pass(item, side, params.setpoint_angle_rad, params.pass_m, shrunk)
                setpoint = way.setpoint if way is not None else None
            region = door_place_region(plan, door, side, params, setpoint, shrunk)
            out += split_place(f"door:{door.name}:{label}", "door", f"door:{door.name}", region)
    return out
