import math
import warnings

import pytest
from shapely.geometry import Point, Polygon

from vgnav import Doorway, FloorPlan, MapError

ROOM = [(0, 0), (6, 0), (6, 4), (0, 4)]

with warnings.catch_warnings():  # shapely warns while building a ring with NaN in it
    warnings.simplefilter("ignore", RuntimeWarning)
    NAN_POLYGON = Polygon([(0, 0), (math.nan, 0), (1, 1)])


def test_valid_plan_with_a_hole_and_a_door():
    plan = FloorPlan.from_rings(ROOM, holes=[[(2, 2), (3, 2), (3, 3), (2, 3)]],
                                doorways=[Doorway("D1", (6, 1), (6, 2))], name="test")
    assert plan.free_space.area == pytest.approx(23)
    d = plan.doorway("D1")
    assert d.width_m == pytest.approx(1.0)
    assert d.midpoint.tolist() == [6.0, 1.5]
    assert d.normal.tolist() == pytest.approx([-1.0, 0.0])  # direction (0, 1) turned +90 deg
    assert plan.contains(1, 1) and not plan.contains(2.5, 2.5)


def test_posts_on_a_hole_boundary_count():
    FloorPlan.from_rings(ROOM, holes=[[(2, 2), (3, 2), (3, 3), (2, 3)]], doorways=[Doorway("D", (2, 2), (3, 2))])


@pytest.mark.parametrize(
    "kwargs, expected",
    [
        (dict(free_space=Polygon([(0, 0), (2, 2), (2, 0), (0, 2)])), "not a valid polygon: Self-intersection"),
        (dict(free_space=Polygon()), "empty"),
        (dict(free_space=Polygon([(0, 0), (1, 0), (2, 0)])), "not a valid polygon"),
        (dict(free_space=NAN_POLYGON), "NaN or infinite"),
        (dict(free_space=Polygon(ROOM), doorways=[Doorway("D", (3, 0), (4, 1))]), "post B at (4, 1) is 1 m from"),
        (dict(free_space=Polygon(ROOM), doorways=[Doorway("D", (3, 0), (4, 0)), Doorway("D", (0, 1), (0, 2))]),
         "'D' is used twice"),
        (dict(free_space=Polygon(ROOM), doorways=[Doorway("D", (3, 0), (3, 0))]), "same point"),
        (dict(free_space="not a polygon"), "must be a polygon"),
    ],
)
def test_invalid_plans(kwargs, expected):
    with pytest.raises(MapError) as info:
        FloorPlan(name="plan.yaml", **kwargs)
    assert str(info.value).startswith("plan.yaml: ")
    assert expected in str(info.value)


def test_unknown_doorway_names_the_known_ones():
    plan = FloorPlan.from_rings(ROOM, doorways=[Doorway("D1", (6, 1), (6, 2))])
    with pytest.raises(MapError, match="doorways: D1"):
        plan.doorway("D9")


def test_tiled_copies_of_the_office_join_into_one_floor_through_doorways():
    """Four copies on a 2 x 2 grid: one polygon, each copy's own doorways renamed and moved, and one 0.9 m
    doorway through each of the four shared walls (0.9 x 0.2 m of free space more each)."""
    from vgnav.floorplan import load_floor_plan
    from vgnav.floorplan.tiling import tiled_floor

    office = load_floor_plan("default")
    floor = tiled_floor(office, 4)
    assert floor.free_space.geom_type == "Polygon"
    assert floor.free_space.area == pytest.approx(4 * office.free_space.area + 4 * 0.9 * 0.2, abs=1e-6)
    joins = [d for d in floor.doorways if d.name.startswith("J")]
    assert sorted(d.name for d in joins) == ["J0E", "J0N", "J1N", "J2E"]
    assert len(floor.doorways) == 4 * len(office.doorways) + 4
    moved = floor.doorway("C3.D1")
    assert moved.post_a == pytest.approx((office.doorway("D1").post_a[0] + 20.0, office.doorway("D1").post_a[1] + 12.0))
    for d in joins:
        assert d.width_m == pytest.approx(0.9)
        assert all(floor.free_space.boundary.distance(Point(p)) < 1e-6 for p in (d.post_a, d.post_b))
