"""Wall places against the point-wise definition."""

import math

import numpy as np
import pytest
from shapely.geometry import Point, box

from vgnav.floorplan import FloorPlan, load_floor_plan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.places.wall_frame import WallPlaceParams, camera_near_distance
from vgnav.places.wall_place import in_wall_place, wall_band, wall_place_region


def test_near_distance_of_the_default_camera(robot):
    # 0.5 m high, 20 deg tilt, half the vertical field of view 23.4 deg below the axis: 0.5 / tan(43.4 deg)
    assert camera_near_distance(robot) == pytest.approx(0.5 / math.tan(math.radians(20) + math.atan(240 / 554.256)), rel=1e-6)


def test_room_wall_place():
    plan = FloorPlan(box(0, 0, 6, 4), ())
    params = WallPlaceParams(range_m=3.0)
    band = wall_band(plan, (0.0, 0.0), (6.0, 0.0), params)
    assert band.covers(Point(3.0, 1.5)) and band.covers(Point(0.5, 2.5))
    assert band.covers(Point(3.0, 0.3))  # close by, it looks along the wall, beyond the camera's nearest floor
    assert not band.covers(Point(5.5, 3.8))  # the robot's disc would touch the walls
    assert band.intersection(box(0, 0, 6, 0.2)).area == 0


def test_the_band_ends_where_the_wall_is_a_sliver():
    """A 1.2 m wall down a long narrow room: seen under 2 atan(0.6 / y) from (0.6, y), under the 12.4 deg
    of the shortest usable image line beyond y = 5.5 m; nor closer than the camera's nearest floor."""
    plan = FloorPlan(box(0, 0, 1.2, 8), ())
    params = WallPlaceParams()
    band = wall_band(plan, (0.0, 0.0), (1.2, 0.0), params)
    limit = 0.6 / math.tan(params.min_angle_rad / 2)
    assert limit == pytest.approx(5.52, abs=0.02)
    assert band.covers(Point(0.6, 2.0)) and band.covers(Point(0.6, limit - 0.1))
    assert not band.covers(Point(0.6, limit + 0.1)) and not band.covers(Point(0.6, 0.3))
    for y in (0.3, 2.0, limit - 0.1, limit + 0.1):
        assert band.covers(Point(0.6, y)) == in_wall_place(plan, (0.0, 0.0), (1.2, 0.0), params, (0.6, y))


def test_each_travel_direction_has_room_to_run():
    """A 6 m wall followed towards its end (right) stops at s = 5, 1.5 m off it: from the line it is taken up
    at most min_run (1 m) before that, from 3 m off 1.5 cot(50 deg) = 1.26 m earlier still; the other way
    (left) mirrored about the wall's middle."""
    plan = FloorPlan(box(0, 0, 6, 4), ())
    params = WallPlaceParams()
    right = wall_place_region(plan, (0.0, 0.0), (6.0, 0.0), params, side="right")
    left = wall_place_region(plan, (0.0, 0.0), (6.0, 0.0), params, side="left")
    assert right.covers(Point(3.9, 1.5)) and not right.covers(Point(4.1, 1.5))
    assert right.covers(Point(2.65, 3.0)) and not right.covers(Point(2.85, 3.0))
    assert left.covers(Point(2.1, 1.5)) and not left.covers(Point(1.9, 1.5)) and left.covers(Point(4.5, 1.5))
    for q in [(3.9, 1.5), (4.1, 1.5), (2.65, 3.0), (2.85, 3.0)]:
        assert right.covers(Point(q)) == in_wall_place(plan, (0.0, 0.0), (6.0, 0.0), params, q, side="right")


def test_a_pillar_between_the_robot_and_the_line_leaves_the_place():
    """A 10 m wall, a 0.4 m square pillar 2.5 m off it at s = 5 (kept clear by the clearance + approach
    margin, 0.35 m: s 4.45-5.55, t 1.95-3.05). The way in from 4 m off heads for the line (1.5 m off) at
    50 deg, reaching 1.6 m off (the line + margin) 2.0 m further on: from s = 3 it passes the pillar at t =
    1.95, s = 4.72, and so from right above it: the place loses them. From s = 1 (it passes in front,
    joining by s = 3.0), near the line and beyond the pillar the place holds; the other travel direction,
    mirrored, loses a pose beyond the pillar instead."""
    pillar = box(4.8, 2.3, 5.2, 2.7)
    plan = FloorPlan(box(0, 0, 10, 6).difference(pillar), ())
    params = WallPlaceParams()
    right = wall_place_region(plan, (0.0, 0.0), (10.0, 0.0), params, side="right")
    left = wall_place_region(plan, (0.0, 0.0), (10.0, 0.0), params, side="left")
    blocked, held = [(3.0, 4.0), (4.6, 3.3)], [(1.0, 4.0), (0.5, 2.0), (2.0, 1.0), (6.0, 2.0)]
    for q in blocked:
        assert not right.covers(Point(q))
    for q in held:
        assert right.covers(Point(q))
    assert not left.covers(Point(7.0, 4.0)) and left.covers(Point(8.0, 1.0))
    for q in blocked + held:
        assert right.covers(Point(q)) == in_wall_place(plan, (0.0, 0.0), (10.0, 0.0), params, q, side="right")


def test_a_wall_seen_end_on_from_far_back_is_a_sliver():
    """A 6 m wall (x = 10 to 16) down a 4 m wide hall: from 3 m before it begins, 1.5 m off its line, the whole
    wall is seen under 16.8 deg (a usable line), from 8 m before it under 4.4 deg (a sliver)."""
    plan = FloorPlan(box(0, 0, 16, 4), ())
    params = WallPlaceParams()
    band = wall_band(plan, (10.0, 0.0), (16.0, 0.0), params)
    assert band.covers(Point(7.0, 1.5)) and not band.covers(Point(2.0, 1.5))
    for q in [(7.0, 1.5), (2.0, 1.5)]:
        assert band.covers(Point(q)) == in_wall_place(plan, (10.0, 0.0), (16.0, 0.0), params, q)


@pytest.fixture(scope="module")
def office():
    plan = load_floor_plan("default")
    return plan, extract_landmarks(plan)


@pytest.mark.parametrize("index, side", [(0, "right"), (5, "left"), (5, "right")])
def test_wall_place_agrees_with_the_pointwise_definition(office, index, side):
    plan, lm = office
    wall = lm.walls[index]
    params = WallPlaceParams()
    region = wall_place_region(plan, wall.start, wall.end, params, side=side)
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
        bad += region.covers(Point(q)) != in_wall_place(plan, wall.start, wall.end, params, q, side=side)
    assert bad / n * (x1 - x0) * (y1 - y0) <= 0.01 * region.area


@pytest.mark.parametrize("length_m", [2.221, 3.849])
def test_the_pointwise_definition_takes_walls_of_any_length(length_m):
    """Walls whose length is no multiple of the sampling step: the last piece, rounded to the point-wise test's
    finer resolution, reaches past the wall's end; the test answers (as the band does) instead of failing."""
    plan = FloorPlan(box(0, 0, length_m, 4), ())
    params = WallPlaceParams()
    band = wall_band(plan, (0.0, 0.0), (length_m, 0.0), params)
    for q in [(length_m / 2, 1.5), (length_m / 2, 3.0)]:
        assert band.covers(Point(q)) == in_wall_place(plan, (0.0, 0.0), (length_m, 0.0), params, q)
