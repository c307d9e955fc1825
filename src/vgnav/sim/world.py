"""The simulated world: the true floor plan extruded to 3-D, its landmarks, and the panels placed at run time.

The world is the simulator's truth, read only inside :mod:`vgnav.sim` and by the evaluation of a run; the robot
has its own map (:class:`~vgnav.perception.landmark_map.LandmarkMap`, built from the floor plan it was given).
Both are built from a :class:`~vgnav.floorplan.FloorPlan` (today the same one), so the truth can later differ from
the map. The world's scene is built as a map is (its walls' floor lines, its doorways' posts, the obstacles'
edges), from the true plan and the true landmark geometry:

- ``post_height_m``: where the doorways' posts are seen: the geometric camera's fiducials above the robot's optical
  centre (so their elevation gives their depth), or the rendered door frames' inner edges at the floor, as the
  cameras' factory sets it (:func:`vgnav.sim.sensors.true_post_height_m`);
- ``landmarks``: the extracted landmarks whose ids the geometric camera labels its features with;
- ``blocks``: panels across door openings, placed at run time; they occlude and obstruct like walls, and the
  robot's map does not know of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

import numpy as np
from shapely.geometry import LineString

from vgnav.floorplan import FloorPlan
from vgnav.geometry.occlusion_kernel import distance_and_inside
from vgnav.perception.landmark_map import LandmarkMap, edges_of
from vgnav.sim.sensors import FIDUCIAL_ABOVE_CAMERA_M, true_post_height_m

__all__ = ["World", "sills_of"]


def sills_of(world) -> np.ndarray:
    """The sills of ``world``'s doorways, rows ``(ax, ay, bx, by)``: the segment between each doorway's posts (where
    the real base's heading is kicked as it crosses, :func:`~vgnav.sim.robot_kernel.base_step`)."""
    rows = [(*d.doorway.post_a, *d.doorway.post_b) for d in world.doors]
    return np.array(rows, float).reshape(-1, 4)

@dataclass
class World:
    """The true floor plan ``plan`` with walls of ``wall_height_m``, its doorways' posts at ``post_height_m``, the
    ``landmarks`` the geometric camera names, and the run-time panels ``blocks`` (module docstring). Its ``scene``
    (a :class:`~vgnav.perception.landmark_map.LandmarkMap` of the truth) holds the doors, the walls and the
    obstacles' edges the sensors and the renderer read."""

    plan: FloorPlan
    wall_height_m: float = 2.5
    post_height_m: float = 0.5 + FIDUCIAL_ABOVE_CAMERA_M  # fiducials above the default camera
    min_wall_length_m: float = 0.3
    blocks: tuple[LineString, ...] = ()
    landmarks: object = None
    scene: LandmarkMap = field(init=False, repr=False)

    def __post_init__(self):
        self.scene = LandmarkMap(self.plan, self.post_height_m, self.landmarks, self.min_wall_length_m,
                                 tuple(self.blocks))
        self.boundary_edges = edges_of(self.plan.free_space.boundary)  # the free space's rings (the inside test)

    @classmethod
    def for_robot(cls, plan: FloorPlan, robot, landmarks=None, blocked_doors: Iterable[str] = (),
                  sensor: str | None = None) -> "World":
        """The world a robot navigates in: the true ``plan`` with the door posts where the simulated camera
        ``sensor`` (default the robot's) shows them (:func:`~vgnav.sim.sensors.true_post_height_m`), the
        ``landmarks`` the geometric camera names (the place graph's: their ids are the plan's), and a panel across
        each doorway in ``blocked_doors`` (``door:D1``; the robot's map does not know of them). An unknown door id
        is an :class:`~vgnav.errors.ArgumentError` naming ``blocked_doors``."""
        from vgnav.errors import ArgumentError

        world = cls(plan, post_height_m=true_post_height_m(robot, sensor), landmarks=landmarks)
        known = {d.id for d in world.doors}
        for door in blocked_doors:
            if door not in known:
                raise ArgumentError(f"no doorway {door!r} in the map (it has {', '.join(sorted(known)) or 'none'})",
                                    "blocked_doors")
            world = world.block_door(door)
        return world

    # --- the scene ---------------------------------------------------------------------------------------------

    @property
    def doors(self):
        return self.scene.doors

    @property
    def walls(self):
        return self.scene.walls

    @property
    def wall_starts(self) -> np.ndarray:
        return self.scene.wall_starts

    @property
    def wall_ends(self) -> np.ndarray:
        return self.scene.wall_ends

    @property
    def wall_lengths(self) -> np.ndarray:
        return self.scene.wall_lengths

    @property
    def obstacle_edges(self) -> np.ndarray:
        """The obstacles' straight pieces ``(x0, y0, x1, y1)``: the free space's boundary and the panels."""
        return self.scene.obstacle_edges

    def door_sides(self):
        return self.scene.door_sides()

    def landmark(self, landmark_id: str):
        return self.scene.landmark(landmark_id)

    def wall_along(self, a_xy, b_xy, tol_m: float = 1e-6):
        return self.scene.wall_along(a_xy, b_xy, tol_m)

    def line_of_sight(self, eye_xy, targets_xy, nudge_m: float = 1e-3) -> np.ndarray:
        return self.scene.line_of_sight(eye_xy, targets_xy, nudge_m)

    def sees_whole_segment(self, eye_xy, a_xy, b_xy) -> bool:
        return self.scene.sees_whole_segment(eye_xy, a_xy, b_xy)

    # --- the truth of a run ------------------------------------------------------------------------------------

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

    def clearance_m(self, x_m: float, y_m: float, radius_m: float = 0.0) -> float:
        """Distance from the robot's disc (centre (x, y), radius) to the nearest wall or panel; negative inside one."""
        d, inside = distance_and_inside(float(x_m), float(y_m), self.obstacle_edges, self.boundary_edges)
        return (d if inside or d == 0.0 else -d) - radius_m  # on the boundary: covered
