"""The robot configured for its camera: which camera it has, how door servoing holds it, the image's size.

A robot file names its camera in its ``perception:`` section (:data:`~vgnav.robot.SENSORS`: ``geometric``, the
simulator's fast oracle with ids, or ``rendered``, a camera's images); :func:`robot_for_sensor` gives a robot the
other camera (``vgnav run --sensor``). A camera sees a doorway's posts where its frame meets the floor, so door
servoing looks down by :func:`floor_contact_tilt_rad` to keep them in view down to its setpoint; the door places,
the place graph and the door-servoing law all follow from that one robot configuration.
"""

from __future__ import annotations

import math
from dataclasses import replace

from vgnav.errors import ArgumentError
from vgnav.places.horopter import door_visual_angles, setpoint_distance
from vgnav.robot import SENSORS, perception_config
from vgnav.strategies.door_servoing import DoorServoingParams
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["NARROW_DOOR_M", "floor_contact_tilt_rad", "robot_for_sensor", "rendered_camera"]

NARROW_DOOR_M = 0.7  # the doorway the floor-contact tilt is derived for (the narrowest: the nearest setpoint)


def floor_contact_tilt_rad(robot, margin: float | None = None) -> float:
    """The door-servoing tilt (rad, down) at which a post's floor contact stays in the image down to door
    servoing's setpoint: the image's bottom edge must meet the floor no farther ahead than the setpoint of a
    narrow doorway (``NARROW_DOOR_M``, 0.7 m: the narrower the door, the nearer its setpoint) divided by ``margin``
    (default the post guard's, :attr:`DoorServoingParams.post_distance_margin
    <vgnav.strategies.door_servoing.DoorServoingParams>`), rounded up to a whole degree. At least the robot file's
    own tilt; 18 deg for the default camera (0.5 m high, 46.8 deg vertical field of view, setpoint 0.75 m). Derived
    for a 0.9 m door (11 deg), an approach to a 0.7 m door from beside it lost the near post's foot below the
    image 0.7 m from it and reached the setpoint on odometry 10 cm off."""
    if margin is None:
        margin = DoorServoingParams.__dataclass_fields__["post_distance_margin"].default
    K, h = robot.camera.intrinsics, float(robot.camera.offset_m[2])
    near = setpoint_distance(NARROW_DOOR_M, door_visual_angles(robot)[1]) / margin
    below = math.atan((K.height_px - K.cy_px) / K.fy_px)  # the bottom edge below the optical axis
    need = math.atan(h / near) - below
    step = math.radians(1.0)
    return max(robot.tilt_rad("door_servoing"), math.ceil(max(need, 0.0) / step) * step)


def robot_for_sensor(robot, sensor: str):
    """``robot`` with the camera ``sensor`` (``geometric``: as its file has it; ``rendered``: door servoing
    tilted down by :func:`floor_contact_tilt_rad`, for the posts' floor contacts). Places and graphs for a
    rendered run are built with this robot, so its door places leave room for that view, and a graph records
    which camera it was built for. An unknown camera, or a geometric one for a robot file's rendered camera, is an
    :class:`~vgnav.errors.ArgumentError` naming ``sensor``."""
    if sensor not in SENSORS:
        raise ArgumentError(f"must be one of {', '.join(SENSORS)}, got {sensor!r}", "sensor")
    if sensor == robot.sensor:
        return robot
    if sensor == "geometric":
        raise ArgumentError(f"the robot configuration {robot.source} is for a rendered camera (perception.sensor); "
                            "give a geometric one", "sensor")
    p = robot.perception
    perception = perception_config(sensor, robot.camera.height_m, p.fiducial_above_camera_m, p.post_foot_height_m,
                                   robot.source)
    return replace(robot, perception=perception,
                   tilt=replace(robot.tilt, door_servoing_rad=floor_contact_tilt_rad(robot)))


def rendered_camera(robot, width_px: int | None = None, height_px: int | None = None):
    """``robot`` with its camera's image scaled to ``width_px`` x ``height_px`` (the same field of view)."""
    K = robot.camera.intrinsics
    if width_px is None or (width_px == K.width_px and height_px == K.height_px):
        return robot
    s = width_px / K.width_px
    K2 = CameraIntrinsics(width_px, height_px, K.fx_px * s, K.fy_px * height_px / K.height_px, K.cx_px * s,
                          K.cy_px * height_px / K.height_px)
    return replace(robot, camera=replace(robot.camera, intrinsics=K2))
