"""The simulated world: the floor plan extruded to 3-D, with its landmarks.

The floor is z = 0; every boundary of free space is a wall taller than the
camera, so a line of sight is blocked exactly when its projection on the
floor crosses the boundary (occlusion is 2-D). Landmarks carry stable ids:

- ``door:NAME``: a doorway's two posts, points at ``post_height_m`` (a
  height the camera sees, by default the camera's own);
- ``wall:W<i>``: a boundary edge's wall/floor line, oriented so that free
  space lies on its left.

Panels placed across door openings at run time (``blocks``) occlude and
obstruct like walls; the plan does not know of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

import numpy as np
import shapely
from shapely.geometry import LineString

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.floorplan.model import POST_HEIGHT_M
from vgnav.sim.occlusion import distance_and_inside, segments_blocked, triangle_blocked

__all__ = ["DOOR_POST_ABOVE_CAMERA_M", "DoorLandmark", "WallLandmark", "World"]

DOOR_POST_ABOVE_CAMERA_M = 0.25
"""A doorway's fiducials (its posts, seen as points) sit this far above the robot's optical centre, so that
their elevation in the image gives their depth (:mod:`vgnav.platform.perception`)."""


@dataclass(frozen=True)
class DoorLandmark:
    """A doorway as two 3-D points (posts A and B, world frame, m).

    A doorway through a thick wall has a face on each side: ``faces`` (F, 2, 3), each oriented like the
    doorway; the camera sees the posts of the face on its own side (:meth:`posts_facing`).
    """

    id: str
    doorway: Doorway
    posts: np.ndarray  # (2, 3)
    faces: np.ndarray | None = None
    sight: np.ndarray | None = None  # (2, 2, 2): per side (front, back) the points sight lines to the posts end at

    def __post_init__(self):
        # the doorway's frame and, for a thick wall, the face on each side, found once (asked every camera frame)
        mid, n = self.doorway.midpoint, self.doorway.normal
        object.__setattr__(self, "_frame", (float(mid[0]), float(mid[1]), float(n[0]), float(n[1])))
        if self.faces is not None and len(self.faces) >= 2:
            along = (self.faces[:, :, :2].mean(axis=1) - mid) @ n
            sides = (self.faces[int(np.argmax(along))], self.faces[int(np.argmax(-along))])  # front, back
            object.__setattr__(self, "_face_sides", sides)
        else:
            object.__setattr__(self, "_face_sides", None)

    def _in_front(self, eye_xy) -> bool:
        """Whether ``eye_xy`` lies on the doorway's front side (its normal's)."""
        mx, my, nx, ny = self._frame
        return (float(eye_xy[0]) - mx) * nx + (float(eye_xy[1]) - my) * ny >= 0

    def sight_points(self, eye_xy) -> np.ndarray:
        """Where a sight line from ``eye_xy`` to each post of its face ends (2, 2): the post moved
        ``post_inset_m`` into free space on the eye's side, as the door places test it
        (:func:`~vgnav.places.door_place.post_eye`), so that a post on a traced jamb is seen from the
        place it is promised from; the posts themselves without ``sight``."""
        if self.sight is None:
            return self.posts_facing(eye_xy)[:, :2]
        return self.sight[0 if self._in_front(eye_xy) else 1]

    def posts_facing(self, eye_xy) -> np.ndarray:
        """The posts of the face on the side of ``eye_xy`` (the only face of a thin wall)."""
        if self._face_sides is None:
            return self.posts
        return self._face_sides[0 if self._in_front(eye_xy) else 1]

    @property
    def thickness_m(self) -> float:
        """The distance between the outermost faces along the doorway's normal (0 for one face)."""
        if self.faces is None or len(self.faces) < 2:
            return 0.0
        along = (self.faces[:, :, :2].mean(axis=1) - self.doorway.midpoint) @ self.doorway.normal
        return float(along.max() - along.min())


@dataclass(frozen=True)
class WallLandmark:
    """A wall/floor line from ``start`` to ``end`` ((x, y), m); free space on its left."""

    id: str
    start: np.ndarray
    end: np.ndarray
    length_m: float = field(init=False)
    direction: np.ndarray = field(init=False)  # unit vector start -> end
    normal: np.ndarray = field(init=False)  # unit normal into free space (direction turned +90 deg)

    def __post_init__(self):
        d = np.asarray(self.end, float) - np.asarray(self.start, float)
        n = float(np.linalg.norm(d))
        object.__setattr__(self, "length_m", n)
        object.__setattr__(self, "direction", d / n)
        object.__setattr__(self, "normal", np.array([-d[1], d[0]]) / n)


@dataclass(frozen=True)
class DoorSides:
    """A world's doors as arrays for a frame's projection: ``ids`` (D,), the doorways' ``midpoints`` and
    ``normals`` (D, 2); per door and side (0: the front, where ``(eye - midpoint) . normal >= 0``; 1: the back)
    the ``posts`` the camera sees (D, 2, 2, 3; :meth:`DoorLandmark.posts_facing`) and the ``sight`` points
    (D, 2, 2, 2; :meth:`DoorLandmark.sight_points`)."""

    ids: tuple
    midpoints: np.ndarray
    normals: np.ndarray
    posts: np.ndarray
    sight: np.ndarray


def _rings(poly) -> list[np.ndarray]:
    """Exterior counter-clockwise and holes clockwise, so free space is left of every edge."""
    poly = shapely.geometry.polygon.orient(poly, sign=1.0)
    return [np.asarray(poly.exterior.coords)] + [np.asarray(r.coords) for r in poly.interiors]


@dataclass
class World:
    """A floor plan with walls of ``wall_height_m`` and its landmarks.

    Without ``landmarks`` the walls are the boundary's edges of at least ``min_wall_length_m`` and the doors
    the plan's doorways. With ``landmarks`` (:func:`vgnav.floorplan.landmarks.extract_landmarks`, the ones the
    place graph was built on) the sensor reports those walls and doorways under the same ids (``wall:W12``,
    ``door:D1``), so a plan's landmarks are recognised by identity; occlusion still uses the raw boundary.
    """

    plan: FloorPlan
    wall_height_m: float = 2.5
    post_height_m: float = POST_HEIGHT_M  # door fiducials: above the default camera, so their elevation gives depth
    min_wall_length_m: float = 0.3
    blocks: tuple[LineString, ...] = ()
    landmarks: object = None
    doors: tuple[DoorLandmark, ...] = field(init=False)
    walls: tuple[WallLandmark, ...] = field(init=False)
    _door_sides: "DoorSides | None" = field(default=None, init=False, repr=False, compare=False)
    roadmaps: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    """Roadmaps of the plan's free space shrunk by a margin (m -> :class:`~vgnav.geometry.roadmap.VisibilityRoadmap`),
    built once per world and reused by every plan on it (:func:`vgnav.navigation.executor.stretch_roadmap`)."""

    def __post_init__(self):
        h = self.post_height_m

        def oriented(d, f):
            a, b = np.asarray(f[0], float), np.asarray(f[1], float)
            if (b - a) @ d.direction < 0:
                a, b = b, a
            return np.array([[*a, h], [*b, h]])
        if self.landmarks is not None:
            doors = [(x.id, x.doorway, np.array([oriented(x.doorway, f) for f in x.faces]) if len(x.faces) > 1 else None,
                      x) for x in self.landmarks.doorways]
        else:
            doors = [(f"door:{d.name}", d, None, d) for d in self.plan.doorways]
        self.doors = tuple(
            DoorLandmark(id=lid, doorway=d, posts=np.array([[*d.post_a, h], [*d.post_b, h]], dtype=float), faces=faces,
                         sight=_sight_points(self.plan, item))
            for lid, d, faces, item in doors
        )
        walls = []
        if self.landmarks is not None:
            walls = [WallLandmark(id=w.id, start=np.asarray(w.start, float), end=np.asarray(w.end, float))
                     for w in self.landmarks.walls]
        else:
            for ring in _rings(self.plan.free_space):
                for a, b in zip(ring[:-1], ring[1:]):
                    if np.linalg.norm(b - a) >= self.min_wall_length_m:
                        walls.append(WallLandmark(id=f"wall:W{len(walls) + 1}", start=a.copy(), end=b.copy()))
        self.walls = tuple(walls)
        # wall/floor lines as arrays (3-D, z = 0) for per-frame culling and projection
        self.wall_starts = np.array([[*w.start, 0.0] for w in walls]).reshape(-1, 3)
        self.wall_ends = np.array([[*w.end, 0.0] for w in walls]).reshape(-1, 3)
        self.wall_lengths = np.array([w.length_m for w in walls], float)
        self._obstacles = self._build_obstacles()
        self.obstacle_edges = _edges_of(self._obstacles)
        self.boundary_edges = _edges_of(self.plan.free_space.boundary)  # the free space's rings (the inside test)

    @classmethod
    def for_robot(cls, plan: FloorPlan, robot, landmarks=None, blocked_doors: Iterable[str] = ()) -> "World":
        """The world a robot navigates: ``plan`` with the door posts where ``robot``'s sensor sees them
        (:func:`~vgnav.sim.rendered_sensor.door_post_height_m`: fiducials ``DOOR_POST_ABOVE_CAMERA_M`` above
        its camera, or the posts' floor contacts for a rendered camera), the ``landmarks`` the place graph was built on (their ids are the plan's), and a
        panel across each doorway in ``blocked_doors`` (``door:D1``; the plan does not know of them).
        An unknown door id is an :class:`~vgnav.errors.ArgumentError` naming ``blocked_doors``."""
        from vgnav.errors import ArgumentError

        from vgnav.sim.rendered_sensor import door_post_height_m

        world = cls(plan, post_height_m=door_post_height_m(robot), landmarks=landmarks)
        known = {d.id for d in world.doors}
        for door in blocked_doors:
            if door not in known:
                raise ArgumentError(f"no doorway {door!r} in the map (it has {', '.join(sorted(known)) or 'none'})",
                                    "blocked_doors")
            world = world.block_door(door)
        return world

    def _build_obstacles(self):
        geoms = [self.plan.free_space.boundary, *self.blocks]
        merged = shapely.union_all(geoms)
        shapely.prepare(merged)
        return merged

    def door_sides(self) -> "DoorSides":
        """The doors as arrays, per side (:class:`DoorSides`), made on first use."""
        if self._door_sides is None:
            doors = self.doors
            mids = np.array([d.doorway.midpoint for d in doors], float).reshape(-1, 2)
            normals = np.array([d.doorway.normal for d in doors], float).reshape(-1, 2)
            posts = np.array([[d.posts_facing(m + s * n) for s in (1.0, -1.0)]
                              for d, m, n in zip(doors, mids, normals)], float).reshape(-1, 2, 2, 3)
            sight = np.array([[d.sight_points(m + s * n) for s in (1.0, -1.0)]
                              for d, m, n in zip(doors, mids, normals)], float).reshape(-1, 2, 2, 2)
            self._door_sides = DoorSides(tuple(d.id for d in doors), mids, normals, posts, sight)
        return self._door_sides

    def with_blocks(self, blocks: Iterable[LineString]) -> "World":
        """The same world with panels across openings (e.g. a blocked door)."""
        return World(self.plan, self.wall_height_m, self.post_height_m, self.min_wall_length_m, tuple(blocks),
                     self.landmarks)

    def block_door(self, door_id: str) -> "World":
        """The same world with a panel across the opening of ``door_id`` (each face of a thick wall)."""
        lm = self.landmarks
        door = self.landmark(door_id)
        faces = next((d.faces for d in lm.doorways if d.id == door_id), ()) if lm is not None else ()
        faces = faces or ((door.doorway.post_a, door.doorway.post_b),)
        return self.with_blocks([*self.blocks, *(LineString(f) for f in faces)])

    def landmark(self, landmark_id: str):
        for lm in (*self.doors, *self.walls):
            if lm.id == landmark_id:
                return lm
        raise KeyError(landmark_id)

    def wall_along(self, a_xy, b_xy, tol_m: float = 1e-6) -> WallLandmark:
        """The wall whose segment runs from ``a_xy`` to ``b_xy`` (either way round)."""
        a, b = np.asarray(a_xy, float), np.asarray(b_xy, float)
        for w in self.walls:
            if (np.allclose(w.start, a, atol=tol_m) and np.allclose(w.end, b, atol=tol_m)) or (
                np.allclose(w.start, b, atol=tol_m) and np.allclose(w.end, a, atol=tol_m)
            ):
                return w
        raise KeyError(f"no wall from {a_xy} to {b_xy}")

    def line_of_sight(self, eye_xy, targets_xy, nudge_m: float = 1e-3) -> np.ndarray:
        """Mask (N,): whether each target point is seen from ``eye_xy`` without crossing a wall.

        Targets on a wall are pulled ``nudge_m`` towards the eye first, so
        touching their own wall does not count as occlusion.
        """
        t = np.ascontiguousarray(np.atleast_2d(np.asarray(targets_xy, float)))
        return ~segments_blocked(float(eye_xy[0]), float(eye_xy[1]), t, self.obstacle_edges, float(nudge_m))

    def sees_whole_segment(self, eye_xy, a_xy, b_xy) -> bool:
        """Whether the triangle from the eye to the segment a-b (just off its wall) is free of walls."""
        return not triangle_blocked(float(eye_xy[0]), float(eye_xy[1]), float(a_xy[0]), float(a_xy[1]),
                                    float(b_xy[0]), float(b_xy[1]), self.obstacle_edges)

    def clearance_m(self, x_m: float, y_m: float, radius_m: float = 0.0) -> float:
        """Distance from the robot's disc (centre (x, y), radius) to the nearest wall or panel; negative inside one."""
        d, inside = distance_and_inside(float(x_m), float(y_m), self.obstacle_edges, self.boundary_edges)
        return (d if inside or d == 0.0 else -d) - radius_m  # on the boundary: covered


def _edges_of(lines) -> np.ndarray:
    """The straight pieces ``(x0, y0, x1, y1)`` (M, 4) of a (multi-)line geometry."""
    pieces = []
    for part in shapely.get_parts(lines):
        c = shapely.get_coordinates(part)
        if len(c) >= 2:
            pieces.append(np.hstack([c[:-1], c[1:]]))
    return np.ascontiguousarray(np.vstack(pieces) if pieces else np.zeros((0, 4)))


def _sight_points(plan: FloorPlan, item) -> np.ndarray:
    """(2, 2, 2): for the front and the back, the posts of that side's face moved into free space on that side
    (:func:`~vgnav.places.door_place.post_eye`, its default inset: what the door places see)."""
    from vgnav.places.door_place import face_for_side, post_eye

    out = np.empty((2, 2, 2))
    for k, side in enumerate((1.0, -1.0)):
        face = face_for_side(item, side)
        for which in (0, 1):
            out[k, which] = post_eye(plan, face, side, which)
    return out
