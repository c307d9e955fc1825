"""Wall places against the point-wise definition."""

import math

import numpy as np
import pytest
from shapely.geometry import Point, box

from vgnav.floorplan import FloorPlan, load_floor_plan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.places.wall_place import WallPlaceParams, camera_near_distance, in_wall_place, wall_place_region


def test_near_distance_of_the_default_camera(robot):
    # 0.5 m high, 20 deg tilt, half the vertical field of view 23.4 deg below the axis: 0.5 / tan(43.4 deg)
    assert camera_near_distance(robot) == pytest.approx(0.5 / math.tan(math.radians(20) + math.atan(240 / 554.256)), rel=1e-6)


def test_room_wall_place():
    plan = FloorPlan(box(0, 0, 6, 4), ())
    region = wall_place_region(plan, (0.0, 0.0), (6.0, 0.0), WallPlaceParams(range_m=3.0))
    assert region.covers(Point(3.0, 1.5)) and region.covers(Point(0.5, 2.5))
    assert region.covers(Point(3.0, 0.3))  # close by, it looks along the wall, beyond the camera's nearest floor
    assert not region.covers(Point(5.5, 3.8))  # the robot's disc would touch the walls
    assert region.intersection(box(0, 0, 6, 0.2)).area == 0
    # a short wall seen from close by: no 1 m piece lies beyond the nearest floor the camera sees
    narrow = FloorPlan(box(0, 0, 1.2, 4), ())
    short = wall_place_region(narrow, (0.0, 0.0), (1.2, 0.0), WallPlaceParams())
    assert not short.covers(Point(0.6, 0.3)) and short.covers(Point(0.6, 2.0))


@pytest.fixture(scope="module")
def office():
    plan = load_floor_plan("default")
    return plan, extract_landmarks(plan)


@pytest.mark.parametrize("index", [0, 5])
def test_wall_place_agrees_with_the_pointwise_definition(office, index):
    plan, lm = office
    wall = lm.walls[index]
    params = WallPlaceParams()
    region = wall_place_region(plan, wall.start, wall.end, params)
    assert region.area > 1.0
    window = region.union(Point(wall.start).buffer(params.range_m).intersection(plan.free_space))
    x0, y0, x1, y1 = window.bounds
    rng = np.random.default_rng(index)
    n = bad = 0
    while n < 2000:
        q = rng.uniform([x0, y0], [x1, y1])
        if region.boundary.distance(Point(q)) < 0.01:
            continue
        n += 1
        bad += region.covers(Point(q)) != in_wall_place(plan, wall.start, wall.end, params, q)
    assert bad / n * (x1 - x0) * (y1 - y0) <= 0.01 * region.area
