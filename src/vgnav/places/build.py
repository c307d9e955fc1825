"""Everything the relational model derives from a floor plan and a robot, in one call."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from vgnav.errors import ArgumentError, ConfigError, MapError
from vgnav.floorplan.landmarks import ExtractionParams, Landmarks, extract_landmarks
from vgnav.floorplan.model import FloorPlan
from vgnav.floorplan.rooms import room_of, rooms
from vgnav.places.cover import Gateway, Place, find_gateways, split_place, uncovered
from vgnav.places.door_place import DoorPlaceParams, door_places
from vgnav.places.graph import GraphParams, build_place_graph
from vgnav.places.wall_frame import WALL_SIDES, WallPlaceParams
from vgnav.places.wall_setpoints import following_distance
from vgnav.places.wall_place import wall_band, wall_place_region
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["PlaceModel", "build_place_model", "place_params", "place_robot", "with_overrides"]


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
    clearance_m: float | None = None  # radius + safety margin: places and the uncovered area keep this off walls


def place_params(robot) -> tuple[DoorPlaceParams, WallPlaceParams]:
    """The door and wall place parameters for a robot: its radius and range, the visual angles of its
    strategy configuration (the largest capped by what fits the image at the door-servoing tilt,
    :func:`~vgnav.places.horopter.door_visual_angles`), the camera's nearest floor distance."""
    return DoorPlaceParams.for_robot(robot), WallPlaceParams.for_robot(robot)


def with_overrides(robot, hfov_rad: float | None = None, min_visual_angle_rad: float | None = None,
                   max_visual_angle_rad: float | None = None, range_m: float | None = None):
    """``robot`` with some values replaced (those not None), so that one configuration serves a command
    throughout: the camera's horizontal field of view ``hfov_rad`` (its focal lengths scaled, pixel aspect
    and principal point kept), its ``max_range_m``, and the strategy configuration's visual angles of the
    door places. Raises :class:`~vgnav.errors.ConfigError` where the visual angles no longer hold
    ``0 < min < max < 180 deg`` with room for the door setpoint's margin below the largest."""
    camera, strategies = robot.camera, robot.strategies
    if hfov_rad is not None:
        camera = replace(camera, intrinsics=_with_hfov(camera.intrinsics, hfov_rad))
    if range_m is not None:
        if not range_m > 0:
            raise ConfigError(f"camera.max_range_m: must be positive, got {range_m!r}", robot.source)
        camera = replace(camera, max_range_m=float(range_m))
    angles = {k: float(v) for k, v in (("min_visual_angle_rad", min_visual_angle_rad),
                                       ("max_visual_angle_rad", max_visual_angle_rad)) if v is not None}
    if angles:
        strategies = replace(strategies, **angles)
        lo, hi = strategies.min_visual_angle_rad, strategies.max_visual_angle_rad
        if not 0 < lo < hi < math.pi:
            raise ConfigError("strategies: need 0 < min_visual_angle < max_visual_angle < 180 deg", robot.source)
        if not strategies.door_setpoint_margin_rad < hi - lo:
            raise ConfigError(f"strategies.door_setpoint_margin ({math.degrees(strategies.door_setpoint_margin_rad):g} deg)"
                              " must be less than max_visual_angle - min_visual_angle", robot.source)
    return replace(robot, camera=camera, strategies=strategies)


PLACE_FLAG_BOUNDS = {"fov_deg": (1.0, 179.0), "min_visual_angle_deg": (0.5, 170.0),
                     "max_visual_angle_deg": (1.0, 179.0), "range_m": (0.5, 100.0)}
"""The bounds of :func:`place_robot`'s values (degrees, metres)."""


def place_robot(robot, fov_deg: float | None = None, min_visual_angle_deg: float | None = None,
                max_visual_angle_deg: float | None = None, range_m: float | None = None):
    """``robot`` with the places' values a study varies (those not None): the camera's horizontal field of
    view ``fov_deg`` and range ``range_m``, the door places' visual angles (:func:`with_overrides`). Each is
    checked against ``PLACE_FLAG_BOUNDS``, and the angles against each other and the door setpoint's
    margin; an :class:`~vgnav.errors.ArgumentError` names the parameter at fault."""
    given = {"fov_deg": fov_deg, "min_visual_angle_deg": min_visual_angle_deg,
             "max_visual_angle_deg": max_visual_angle_deg, "range_m": range_m}
    for name, value in given.items():
        lo, hi = PLACE_FLAG_BOUNDS[name]
        if value is not None and not (isinstance(value, (int, float)) and lo <= value <= hi):
            raise ArgumentError(f"must be between {lo:g} and {hi:g}, got {value!r}", name)
    st = robot.strategies
    lo = min_visual_angle_deg if min_visual_angle_deg is not None else math.degrees(st.min_visual_angle_rad)
    hi = max_visual_angle_deg if max_visual_angle_deg is not None else math.degrees(st.max_visual_angle_rad)
    if lo >= hi:
        if min_visual_angle_deg is not None:
            raise ArgumentError(f"must be below the largest visual angle ({hi:g} deg)", "min_visual_angle_deg")
        raise ArgumentError(f"must be above the robot's min_visual_angle ({lo:g} deg)", "max_visual_angle_deg")
    margin = math.degrees(st.door_setpoint_margin_rad)
    if hi - lo <= margin:
        raise ArgumentError(f"the visual angles {lo:g} to {hi:g} deg leave no room for the door setpoint's "
                            f"{margin:g} deg margin (strategies.door_setpoint_margin)",
                            "max_visual_angle_deg" if max_visual_angle_deg is not None else "min_visual_angle_deg")
    rad = lambda v: None if v is None else math.radians(v)  # noqa: E731
    return with_overrides(robot, hfov_rad=rad(fov_deg), min_visual_angle_rad=rad(min_visual_angle_deg),
                          max_visual_angle_rad=rad(max_visual_angle_deg), range_m=range_m)


def _with_hfov(K: CameraIntrinsics, hfov_rad: float) -> CameraIntrinsics:
    """``K`` with ``fx, fy`` scaled by one factor ``k`` so that ``atan(cx/(k fx)) + atan((w - cx)/(k fx))
    = hfov_rad`` (bisection on ``log k``; the field of view falls as ``k`` grows)."""
    if not 0.0 < hfov_rad < math.pi:
        raise ConfigError(f"camera.hfov: must be between 0 and 180 deg, got {math.degrees(hfov_rad):g} deg")
    lo, hi = -30.0, 30.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        k = math.exp(mid)
        wide = math.atan(K.cx_px / (k * K.fx_px)) + math.atan((K.width_px - K.cx_px) / (k * K.fx_px))
        lo, hi = (mid, hi) if wide > hfov_rad else (lo, mid)
    k = math.exp(0.5 * (lo + hi))
    return replace(K, fx_px=k * K.fx_px, fy_px=k * K.fy_px)


def build_place_model(plan: FloorPlan, robot, progress=None) -> PlaceModel:
    """Landmarks, door and wall places, gateways, the place graph and the uncovered area, for ``robot``
    (its radius, camera and strategy configuration: :func:`place_params`, :meth:`GraphParams.for_robot`;
    :func:`with_overrides` changes some of them for one command).

    ``progress(done, total, what)``, when given, is called as the work goes: after the landmarks, after
    each doorway's and each wall's places, after the graph (``total`` known once the landmarks are)."""
    report = progress or (lambda done, total, what: None)
    dp, wp = place_params(robot)
    clearance = dp.clearance_m
    lm = extract_landmarks(plan, ExtractionParams.for_robot(robot))
    total = 2 + len(lm.doorways) + len(lm.walls)
    report(1, total, "landmarks")
    places = []
    shrunk = plan.free_space.buffer(-clearance)
    if shrunk.is_empty:
        raise MapError(f"no room for the robot: its disc and safety margin ({clearance:g} m) fit nowhere in the free "
                       "space", plan.source or plan.name)
    for k, item in enumerate(lm.doorways, 1):
        places += door_places(plan, dp, [item], shrunk)
        report(1 + k, total, item.id)
    cut = rooms(plan.free_space, lm.doorways)
    for k, w in enumerate(lm.walls, 1):
        room = room_of(cut, 0.5 * (np.asarray(w.start) + np.asarray(w.end)))
        band = wall_band(plan, w.start, w.end, wp, lm.outline, shrunk)
        for side in WALL_SIDES:
            distance = following_distance(plan.free_space, w.start, w.end, wp.wall_distance_m,
                                          clearance_m=wp.clearance_m, stop_before_m=wp.stop_before_m, side=side)
            region = wall_place_region(plan, w.start, w.end, wp, room, side, distance, band, shrunk)
            places += split_place(f"{w.id}:{side}", "wall", w.id, region)
        report(1 + len(lm.doorways) + k, total, w.id)
    gateways = find_gateways(places)
    gp = GraphParams.for_robot(robot)
    graph = build_place_graph(places, gateways, lm.doorways, lm.walls, gp, lm.corners, plan.free_space,
                              shrunk if math.isclose(gp.clearance_m, clearance) else None)
    # what the graph was built from, saved with it (vgnav.io.place_graph_file)
    from vgnav._version import __version__
    from vgnav.robot import place_robot_mapping

    graph.graph.update(floor_plan=plan, robot=place_robot_mapping(robot), vgnav_version=__version__)
    report(total, total, "place graph")
    return PlaceModel(plan, lm, places, gateways, graph, float(plan.free_space.area),
                      float(uncovered(shrunk, places).area), robot.base.radius_m, dp, wp, cut, clearance)
