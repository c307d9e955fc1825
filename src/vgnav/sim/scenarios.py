"""The set-ups of the paper's experiments, made precise (issue: strategies in closed loop)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from shapely.geometry import Polygon, box

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.sim.world import World

__all__ = ["WallScenario", "wall_scenario"]


@dataclass(frozen=True)
class WallScenario:
    """Fig. 4: a wall along ``y = -distance`` from x = 0 to ``length``, a 0.1 m thick box in open floor."""

    world: World
    wall_id: str
    distance_m: float
    length_m: float
    start_x_m: float

    def start_pose(self, offset_m: float, heading_deg: float) -> tuple[float, float, float]:
        """The robot ``offset_m`` from the desired line (positive away from the wall), heading CCW from the wall."""
        return self.start_x_m, offset_m, math.radians(heading_deg)

    def lateral_error_m(self, y_m: float) -> float:
        return y_m  # the desired line is y = 0

    def wall_end_x_m(self) -> float:
        return self.length_m


def wall_scenario(distance_m: float = 1.5, length_m: float = 12.0, thickness_m: float = 0.1,
                  start_x_m: float = 2.0, post_height_m: float = 0.5) -> WallScenario:
    """Open floor with one free-standing wall; the face the robot follows runs along ``y = -distance_m``."""
    floor = box(-8.0, -distance_m - 8.0, length_m + 8.0, 8.0)
    wall = box(0.0, -distance_m - thickness_m, length_m, -distance_m)
    plan = FloorPlan(Polygon(floor.exterior.coords, [wall.exterior.coords]), name="wall scenario")
    world = World(plan, post_height_m=post_height_m)
    face = world.wall_along((0.0, -distance_m), (length_m, -distance_m))
    return WallScenario(world, face.id, distance_m, length_m, start_x_m)
