"""min_post_distance (places.horopter): the distance under which a doorway's post leaves the image, against
the camera model; the same distance in door servoing and the door places."""

import dataclasses

import numpy as np
import pytest
from shapely.geometry import box

from vgnav.floorplan import FloorPlan
from vgnav.floorplan.model import POST_HEIGHT_M
from vgnav.geometry.se3 import se3_inverse, transform_points
from vgnav.places.door_place import DoorPlaceParams
from vgnav.places.horopter import min_post_distance
from vgnav.platform import world_T_camera
from vgnav.sim.world import World
from vgnav.strategies.door_servoing import DoorServoing
from vgnav.vision.camera import project_points


def _leaves_image_below(robot, post_height_m: float) -> float:
    """Independently of min_post_distance: the horizontal distance under which a post straight ahead of the
    camera (pan 0, the door-servoing tilt) is no longer in the image, found by projecting it through the
    camera model (frames + pinhole) and bisecting on ``in_image``."""
    off = np.asarray(robot.camera.offset_m, float)
    wTc = world_T_camera(0.0, 0.0, 0.0, 0.0, robot.tilt_rad("door_servoing"), off)
    cTw = se3_inverse(wTc)
    K = robot.camera.intrinsics

    def seen(d):
        P = transform_points(cTw, np.array([[off[0] + d, off[1], post_height_m]]))
        return bool(project_points(P, K).in_image[0])

    lo, hi = 1e-3, 50.0
    assert not seen(lo) and seen(hi)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if seen(mid) else (mid, hi)
    return 0.5 * (lo + hi)


def _variant(robot, tilt=None, cy=None):
    out = robot
    if tilt is not None:
        out = dataclasses.replace(out, tilt=dataclasses.replace(out.tilt, door_servoing_rad=tilt))
    if cy is not None:
        K = dataclasses.replace(out.camera.intrinsics, cy_px=cy)
        out = dataclasses.replace(out, camera=dataclasses.replace(out.camera, intrinsics=K))
    return out


@pytest.mark.parametrize("tilt, cy, height", [
    (None, None, POST_HEIGHT_M),    # the default robot and the world's posts
    (0.1, None, POST_HEIGHT_M),     # pitched down: the top edge comes lower, the post leaves it farther off
    (-0.1, None, POST_HEIGHT_M),    # pitched up
    (None, 180.0, POST_HEIGHT_M),   # principal point above the centre: less image above the axis
    (None, None, 0.3),              # a post below the camera leaves the bottom edge
    (0.1, 300.0, 0.3),
])
def test_min_post_distance_is_where_the_post_leaves_the_image(robot, tilt, cy, height):
    r = _variant(robot, tilt, cy)
    assert min_post_distance(r, height) == pytest.approx(_leaves_image_below(r, height), abs=1e-6)


def test_the_default_robots_near_distance_is_shared_by_door_servoing_and_the_door_places(robot):
    world = World(FloorPlan(box(0, 0, 4, 4)))
    h = world.post_height_m
    assert h == POST_HEIGHT_M
    # default camera: 0.5 m high, vertical half-FOV atan(240 / 554.26) = 23.4 deg, tilt 0: 0.25 / tan(23.4 deg)
    K = robot.camera.intrinsics
    by_hand = (h - robot.camera.offset_m[2]) / (K.cy_px / K.fy_px)
    assert by_hand == pytest.approx(0.5774, abs=1e-3)
    assert min_post_distance(robot, h) == pytest.approx(by_hand, rel=1e-9)
    assert min_post_distance(robot, h) == pytest.approx(_leaves_image_below(robot, h), abs=1e-6)
    servo = DoorServoing("door:D1", 0.9, h, robot)
    assert servo.min_post_distance_m == pytest.approx(min_post_distance(robot, h), rel=1e-12)
    # the door places keep farther off than where the post leaves the image
    assert DoorPlaceParams.for_robot(robot).near_m > min_post_distance(robot, h)
