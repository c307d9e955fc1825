"""The robot's landmark map: the floor plan it was given, as the 3-D landmarks it servoes on and sights against.

The floor is z = 0; every boundary of free space is a wall taller than the camera, so a line of sight is blocked
exactly when its projection on the floor crosses the boundary (occlusion is 2-D). Landmarks carry stable ids:

- ``door:NAME``: a doorway's two posts, points at ``post_height_m`` (where the robot's camera sees them: the robot
  file's perception section, :attr:`~vgnav.robot.PerceptionConfig.door_post_height_m`);
- ``wall:W<i>``: a wall/floor line, oriented so that free space lies on its left.

With ``landmarks`` (:func:`vgnav.floorplan.landmarks.extract_landmarks`, the ones the place graph was built on) the
map's walls and doorways are those, under their ids (``wall:W12``, ``door:D1``); without, the walls are the free
space's boundary edges of at least ``min_wall_length_m`` and the doors the plan's doorways. Occlusion uses the raw
boundary (and ``blocks``, panels across openings, which a robot's map has none of: the simulator builds its true
scene, :class:`vgnav.sim.world.World`, the same way from the true floor plan, its run-time panels included).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

import numpy as np
import shapely
from shapely.geometry import LineString

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.geometry.occlusion_kernel import segments_blocked, triangle_blocked
from vgnav.places.door_place import face_for_side, post_eye

__all__ = ["DoorLandmark", "WallLandmark", "DoorSides", "LandmarkMap", "edges_of"]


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
    """A map's doors as arrays for a frame's projection: ``ids`` (D,), the doorways' ``midpoints`` and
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
class LandmarkMap:
    """A floor plan's landmarks in 3-D, its doorways' posts at ``post_height_m`` (module docstring).

    ``roadmaps``: the planner's roadmaps of the plan's free space shrunk by a margin (m ->
    :class:`~vgnav.geometry.roadmap.VisibilityRoadmap`), built once per map and reused by every plan on it
    (:func:`vgnav.navigation.planner.stretch_roadmap`).
    """

    plan: FloorPlan
    post_height_m: float
    landmarks: object = None
    min_wall_length_m: float = 0.3
    blocks: tuple[LineString, ...] = ()
    doors: tuple[DoorLandmark, ...] = field(init=False)
    walls: tuple[WallLandmark, ...] = field(init=False)
    _door_sides: "DoorSides | None" = field(default=None, init=False, repr=False, compare=False)
    roadmaps: dict = field(default_factory=dict, init=False, repr=False, compare=False)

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
        obstacles = shapely.union_all([self.plan.free_space.boundary, *self.blocks])
        shapely.prepare(obstacles)
        self.obstacle_edges = edges_of(obstacles)

    @classmethod
    def for_robot(cls, plan: FloorPlan, robot, landmarks=None) -> "LandmarkMap":
        """The map ``robot`` navigates by: ``plan`` with the doorways' posts where its camera sees them (its
        perception section, :attr:`~vgnav.robot.PerceptionConfig.door_post_height_m`), the ``landmarks`` the place
        graph was built on (their ids are the plan's)."""
        return cls(plan, post_height_m=robot.door_post_height_m, landmarks=landmarks)

    @property
    def corners(self) -> tuple:
        """The corners of the extracted landmarks (none without them)."""
        return tuple(getattr(self.landmarks, "corners", ()))

    def door_sides(self) -> DoorSides:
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

    def with_blocks(self, blocks: Iterable[LineString]) -> "LandmarkMap":
        """The same map with panels across openings (e.g. a blocked door)."""
        return LandmarkMap(self.plan, self.post_height_m, self.landmarks, self.min_wall_length_m, tuple(blocks))


def edges_of(lines) -> np.ndarray:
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
    out = np.empty((2, 2, 2))
    for k, side in enumerate((1.0, -1.0)):
        face = face_for_side(item, side)
        for which in (0, 1):
            out[k, which] = post_eye(plan, face, side, which)
    return out
