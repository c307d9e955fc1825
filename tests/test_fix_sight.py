"""Where the map offers landmark fixes (vgnav.places.fix_sight), and the planner's use of it."""


import numpy as np
import pytest
from shapely.geometry import box

from vgnav import FloorPlan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.places.fix_sight import ACROSS, FULL, NONE, FixSight, path_points, wall_marks


def _sight(plan, **kw):
    from vgnav.sim.world import World

    world = World(plan, landmarks=extract_landmarks(plan))
    return FixSight(plan.free_space, list(world.walls), [d.doorway.midpoint for d in world.doors], **kw)


def test_a_corridor_fixes_near_its_ends_and_across_in_between():
    """3 m x 40 m: within the camera's range of an end wall, two walls at right angles (a full fix); in the
    middle only the parallel side walls (across); with a 1 m range, nothing in the middle of the width."""
    plan = FloorPlan(box(0, 0, 3, 40))
    sight = _sight(plan, range_m=10.0)
    kinds = sight.kinds([(1.5, 2.0), (1.5, 9.0), (1.5, 20.0), (1.5, 38.0), (0.5, 25.0)])
    assert kinds.tolist() == [FULL, FULL, ACROSS, FULL, ACROSS]
    short = _sight(plan, range_m=1.0)
    assert short.kinds([(1.5, 20.0)]).tolist() == [NONE]
    assert short.kinds([(0.5, 20.0)]).tolist() == [ACROSS]  # the near side wall only


def test_a_hall_has_no_fix_in_its_middle_and_a_wall_hides_what_is_behind_it():
    hall = FloorPlan(box(0, 0, 25, 32))
    sight = _sight(hall, range_m=10.0)
    assert sight.kinds([(12.5, 16.0), (2.0, 16.0), (2.0, 2.0)]).tolist() == [NONE, ACROSS, FULL]
    # two rooms joined by a 3 m long passage 1 m wide: from a corner of one, the far room's walls are out of sight
    from vgnav.sim.world import World

    rooms = FloorPlan(box(0, 0, 4, 4).union(box(4, 1.5, 7, 2.5)).union(box(7, 0, 11, 4)))
    world = World(rooms, landmarks=extract_landmarks(rooms))
    right_walls = [w for w in world.walls if min(w.start[0], w.end[0]) >= 7.0 - 1e-9]
    only_right = FixSight(rooms.free_space, right_walls, np.zeros((0, 2)), range_m=10.0)
    assert only_right.kinds([(2.0, 3.5)]).tolist() == [NONE]
    assert only_right.kinds([(9.0, 2.0)]).tolist() == [FULL]


def test_the_budget_spent_along_a_path():
    """Down the corridor from an end: free of charge while the end's corner is in range, then 1/8 per metre
    along the side walls (max_along_m 8); in the hall's middle 1/2 per metre (max_m 2)."""
    corridor = _sight(FloorPlan(box(0, 0, 3, 40)), range_m=10.0)
    spent = corridor.spent([(1.5, 1.0), (1.5, 20.0)], 2.0, 8.0)
    assert 0.9 < spent < 1.5  # about 10 m beyond the full fixes, at 1/8 per metre
    assert corridor.spent([(1.5, 1.0), (1.5, 8.0)], 2.0, 8.0) == 0.0
    hall = _sight(FloorPlan(box(0, 0, 25, 32)), range_m=10.0)
    assert hall.spent([(12.5, 13.0), (12.5, 16.0)], 2.0, 8.0) == pytest.approx(1.5, abs=0.01)
    assert len(path_points([(0, 0), (1, 0), (1, 1.2)], 0.5)) == 6


def test_wall_marks_are_at_most_a_metre_apart_in_front_of_the_wall():
    from vgnav.sim.world import World

    plan = FloorPlan(box(0, 0, 3, 40))
    for w in World(plan, landmarks=extract_landmarks(plan)).walls:
        m = wall_marks(w)
        assert len(m) >= 3 and np.all(np.linalg.norm(np.diff(m, axis=0), axis=1) <= 1.0 + 1e-9)
        assert np.allclose((m - w.start) @ w.normal, 0.02)


def test_the_planner_offers_a_long_last_stretch_only_where_fixes_lead():
    """A goal in no place, beyond the odometry limit of every place, is reachable (the start being a fix) when
    the map's fixes carry the last stretch there, refused without fix_sight as before; one whose way runs
    out of fixes costs UNFIXED_M more."""
    import networkx as nx

    from vgnav.errors import ArgumentError
    from vgnav.places.planning import UNFIXED_M, plan_route

    plan = FloorPlan(box(0, 0, 12, 1.2))
    G = nx.DiGraph(drive_region=plan.free_space.buffer(-0.25))
    G.add_node("p", kind="place", polygon=box(0.3, 0.3, 1.0, 0.9))
    start, goal = (0.6, 0.6), "4.6,0.6"  # 3.6 m beyond the place
    with pytest.raises(ArgumentError, match="no place holds the goal"):
        plan_route(G, start, goal)
    cost, steps = plan_route(G, start, goal, fix_sight=_sight(plan, range_m=10.0), max_along_m=8.0)
    assert steps == [] and cost == pytest.approx(2.0 + 10.0 * 2.0)  # the last stretch from the start: 4 m
    blind, _ = plan_route(G, start, "1.8,0.6", fix_sight=_sight(plan, range_m=0.3), max_along_m=8.0)
    assert blind == pytest.approx(1.2)  # within the odometry limit: no fix needed
    with pytest.raises(Exception, match="unreachable"):
        plan_route(G, start, goal, fix_sight=_sight(plan, range_m=0.3), max_along_m=8.0)
    assert UNFIXED_M > 0
