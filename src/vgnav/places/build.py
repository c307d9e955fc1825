"""Everything the relational model derives from a floor plan and a robot, in one call."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.floorplan.landmarks import Landmarks, extract_landmarks
from vgnav.floorplan.model import FloorPlan
from vgnav.floorplan.rooms import room_of, rooms
from vgnav.places.cover import Gateway, Place, find_gateways, split_place, uncovered
from vgnav.places.door_place import DoorPlaceParams, door_places
from vgnav.places.graph import GraphParams, build_place_graph
from vgnav.places.horopter import largest_visual_angle
from vgnav.places.wall_place import WallPlaceParams, camera_near_distance, wall_place_region

__all__ = ["PlaceModel", "build_place_model", "place_params"]


@dataclass
class PlaceModel:
    plan: FloorPlan
    landmarks: Landmarks
    places: list[Place]
    gateways: list[Gateway]
    graph: object
    free_area_m2: float
    uncovered_area_m2: float
    robot_radius_m: float
    door_params: DoorPlaceParams | None = None
    wall_params: WallPlaceParams | None = None
    rooms: list | None = None  # free space cut at the doorways (wall places stay in their wall's room)


def place_params(robot, fov_deg: float | None = None, min_visual_angle_deg: float = 10.0,
                 max_visual_angle_deg: float = 60.0, range_m: float = 10.0) -> tuple[DoorPlaceParams, WallPlaceParams]:
    """The door and wall place parameters for a robot: its radius, the visual angles (the largest capped by
    what fits the image at the door-servoing tilt), the range, the camera's nearest floor distance."""
    hfov = math.radians(fov_deg) if fov_deg is not None else robot.camera.intrinsics.hfov_rad
    fits = largest_visual_angle(hfov, robot.tilt_rad("door_servoing"))
    radius = robot.base.radius_m
    dp = DoorPlaceParams(robot_radius_m=radius, alpha_min_rad=math.radians(min_visual_angle_deg),
                         alpha_max_rad=min(math.radians(max_visual_angle_deg), fits), range_m=range_m)
    wp = WallPlaceParams(robot_radius_m=radius, range_m=range_m, near_m=camera_near_distance(robot))
    return dp, wp


def build_place_model(plan: FloorPlan, robot, fov_deg: float | None = None, min_visual_angle_deg: float = 10.0,
                      max_visual_angle_deg: float = 60.0, range_m: float = 10.0) -> PlaceModel:
    """Landmarks, door and wall places, gateways, the place graph and the uncovered area."""
    dp, wp = place_params(robot, fov_deg, min_visual_angle_deg, max_visual_angle_deg, range_m)
    radius = dp.robot_radius_m
    lm = extract_landmarks(plan)
    places = door_places(plan, dp, lm.doorways)
    cut = rooms(plan.free_space, lm.doorways)
    for w in lm.walls:
        room = room_of(cut, 0.5 * (np.asarray(w.start) + np.asarray(w.end)))
        places += split_place(w.id, "wall", w.id, wall_place_region(plan, w.start, w.end, wp, room))
    gateways = find_gateways(places)
    gp = GraphParams(stop_before_m=1.0, door_setpoint_angle_rad=dp.alpha_max_rad - math.radians(10.0))
    graph = build_place_graph(places, gateways, lm.doorways, lm.walls, gp, lm.corners, plan.free_space)
    shrunk = plan.free_space.buffer(-radius)
    return PlaceModel(plan, lm, places, gateways, graph, float(plan.free_space.area),
                      float(uncovered(shrunk, places).area), radius, dp, wp, cut)
