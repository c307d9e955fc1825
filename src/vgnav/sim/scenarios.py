"""The set-ups of the paper's experiments, made precise (issue: strategies in closed loop)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon, box

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.sim.world import World
from vgnav.places.horopter import door_visual_angles, visual_angle

__all__ = ["WallScenario", "wall_scenario", "DoorScenario", "door_scenario", "in_door_place", "sample_door_starts"]


@dataclass(frozen=True)
class WallScenario:
    """Fig. 4: a wall along ``y = -distance`` (``side = "right"``; ``+distance`` for ``"left"``) from x = 0 to
    ``length``, a 0.1 m thick box in open floor; the robot travels along +x and the desired line is y = 0."""

    world: World
    wall_id: str
    distance_m: float
    length_m: float
    start_x_m: float
    side: str = "right"

    def start_pose(self, offset_m: float, heading_deg: float) -> tuple[float, float, float]:
        """The robot ``offset_m`` from the desired line (positive away from the wall), heading CCW from +x."""
        return self.start_x_m, offset_m if self.side == "right" else -offset_m, math.radians(heading_deg)

    def lateral_error_m(self, y_m: float) -> float:
        """Signed distance from the desired line, positive away from the wall."""
        return y_m if self.side == "right" else -y_m

    def wall_end_x_m(self) -> float:
        return self.length_m


def wall_scenario(distance_m: float = 1.5, length_m: float = 12.0, thickness_m: float = 0.1,
                  start_x_m: float = 2.0, post_height_m: float = 0.5, side: str = "right") -> WallScenario:
    """Open floor with one free-standing wall; the face the robot follows runs along ``y = -+distance_m``."""
    sgn = -1.0 if side == "right" else 1.0
    floor = box(-8.0, -distance_m - 8.0, length_m + 8.0, distance_m + 8.0)
    near, far = sgn * distance_m, sgn * (distance_m + thickness_m)
    wall = box(0.0, min(near, far), length_m, max(near, far))
    plan = FloorPlan(Polygon(floor.exterior.coords, [wall.exterior.coords]), name="wall scenario")
    world = World(plan, post_height_m=post_height_m)
    face = world.wall_along((0.0, near), (length_m, near))
    return WallScenario(world, face.id, distance_m, length_m, start_x_m, side)


@dataclass(frozen=True)
class DoorScenario:
    """A doorway of ``width_m`` in a 0.1 m thick wall (0 <= x <= 0.1), centred on the origin, axis along x.

    The posts the robot servos on are the near face's corners, ``(0, -w/2)``
    and ``(0, +w/2)``; the robot starts at x < 0.
    """

    world: World
    door_id: str
    width_m: float
    thickness_m: float

    @property
    def posts_xy(self):
        return (0.0, -self.width_m / 2), (0.0, self.width_m / 2)


def door_scenario(width_m: float = 0.9, thickness_m: float = 0.1, post_height_m: float = 0.5,
                  room_m: float = 6.0) -> DoorScenario:
    """Two rooms joined by one doorway; the doorway ``D1`` is named by its near-face posts."""
    h = width_m / 2
    near = box(-room_m, -room_m, 0.0, room_m)
    far = box(thickness_m, -room_m, thickness_m + room_m, room_m)
    opening = box(0.0, -h, thickness_m, h)
    free = near.union(opening).union(far)
    free = Polygon(free.exterior.coords)  # one ring, no holes
    # posts listed so that the doorway's normal (direction A->B turned +90 deg) points to the near side (-x)
    door = Doorway("D1", (0.0, -h), (0.0, h))
    plan = FloorPlan(free, (door,), name="door scenario")
    world = World(plan, post_height_m=post_height_m)
    return DoorScenario(world, "door:D1", width_m, thickness_m)


def in_door_place(scenario: DoorScenario, x_m: float, y_m: float, min_angle_rad: float, max_angle_rad: float,
                  range_m: float = 10.0) -> bool:
    """The point-wise test of a doorway place (MODEL.md 6): on the front side, both posts in line of sight,
    visual angle between the two horopters' angles, within range."""
    a, b = scenario.posts_xy
    p = np.array([x_m, y_m])
    if x_m >= 0 or np.hypot(x_m, y_m) > range_m:
        return False
    if not min_angle_rad <= visual_angle(p, a, b) <= max_angle_rad:
        return False
    return bool(np.all(scenario.world.line_of_sight(p, np.array([a, b]), nudge_m=0.01)))


def sample_door_starts(scenario: DoorScenario, robot, rng, n: int, min_distance_m: float = 1.3,
                       min_angle_rad: float | None = None, max_angle_rad: float | None = None,
                       max_draws: int = 200000):
    """Start poses ``(x, y, theta)`` drawn by rejection in the doorway's place.

    Position uniform over the near room, kept when :func:`in_door_place`
    holds, it is ``min_distance_m`` or more from the door's centre and the
    robot's disc is clear of the walls; heading within 90 deg of the
    bearing to the door, pan 0. The visual angles default to the door place's (the robot's strategy
    configuration: :func:`~vgnav.places.horopter.door_visual_angles`).
    """
    if min_angle_rad is None:
        min_angle_rad = robot.strategies.min_visual_angle_rad
    if max_angle_rad is None:
        max_angle_rad = door_visual_angles(robot)[0]
    out = []
    for _ in range(max_draws):
        if len(out) == n:
            break
        x, y = rng.uniform(-6.0, 0.0), rng.uniform(-6.0, 6.0)
        if math.hypot(x, y) < min_distance_m or scenario.world.clearance_m(x, y, robot.base.radius_m) < 0.05:
            continue
        if not in_door_place(scenario, x, y, min_angle_rad, max_angle_rad, robot.camera.max_range_m):
            continue
        bearing = math.atan2(-y, -x)
        out.append((x, y, bearing + rng.uniform(-math.pi / 2, math.pi / 2)))
    return out
