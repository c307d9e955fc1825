"""The evaluation over real maps (issue 11, item 5): its start/goal pairs, its records, and the fast subset.

The fast subset: the first two pairs (seed 0; the second with 1 px of pixel noise) on the five smallest
homes of tests/data/maps by vertex count (copies of shared homes); each must reach its goal (true final
position within 0.10 m) without contact. The full run, 10 pairs on every shared map, is
``benchmarks/real_maps.py``.
"""

import multiprocessing
import os
import sys
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, box

from vgnav.floorplan import load_floor_plan
from vgnav.sim.evaluation import (LAST_STRETCH, draw_pairs, error_record, failure_kind, map_name, map_setup, pair_space, run_map_trial, step_lengths, summarize, summary_lines, table_lines)
from vgnav.sim.evaluation.real_maps import _step_strategies

MAPS = Path(__file__).parent / "data" / "maps"
FIVE = ["616b8b90", "9ce9ab50", "1ee1491a", "604846b5", "51891573"]  # 40, 51, 53, 76, 91 vertices


def home(prefix: str) -> Path:
    return next(MAPS.glob(f"{prefix}*.json"))


@pytest.fixture(scope="module")
def two_rooms():
    """Two 5 m x 5 m rooms joined by a 0.3 m wide passage: one part of free space, two once shrunk by 0.2 m."""
    return box(0, 0, 5, 5).union(box(5, 2.35, 6, 2.65)).union(box(6, 0, 11, 5))


def test_the_five_homes_are_the_smallest_by_vertices():
    sizes = sorted((len(load_floor_plan(p).free_space.exterior.coords), load_floor_plan(p).free_space.area, p.stem[:8])
                   for p in MAPS.glob("*.json") if not p.name.startswith("invalid"))
    assert [s[2] for s in sizes[:5]] == FIVE  # (91 vertices: 51891573 has the smaller area of the two)


def test_map_name_is_the_file_stem():
    assert map_name("default") == "default"
    assert map_name(home("616b8b90")) == "616b8b905c793034ca57032351589df0"
    assert map_name("maps/map_server/tb3_sandbox.yaml") == "tb3_sandbox"


@pytest.mark.parametrize("prefix", FIVE)
def test_pairs_keep_clear_of_obstacles_and_apart(prefix, robot):
    F = load_floor_plan(home(prefix)).free_space
    pairs = draw_pairs(pair_space(F, robot.base.radius_m), map_name(home(prefix)), 0, 10)
    assert len(pairs) == 10
    for start, goal in pairs:
        assert len(start) == 3 and len(goal) == 2 and -180 <= start[2] < 180
        for p in (start[:2], goal):
            assert F.covers(Point(p)) and F.boundary.distance(Point(p)) >= 0.5
        assert np.hypot(start[0] - goal[0], start[1] - goal[1]) >= 3.0


def test_pairs_lie_in_one_connected_part_of_the_free_space_shrunk_by_the_radius(two_rooms):
    space = pair_space(two_rooms, 0.2)
    assert two_rooms.geom_type == "Polygon" and len(space.parts) == 2  # the passage is narrower than the robot
    pairs = draw_pairs(space, "two_rooms", 0, 40)
    sides = [(s[0] > 5.5, g[0] > 5.5) for s, g in pairs]
    assert all(a == b for a, b in sides)
    assert {a for a, _ in sides} == {False, True}  # both rooms are drawn from
    wide = pair_space(two_rooms.union(box(5, 1.5, 6, 3.5)), 0.2)  # a 2 m wide passage: one part
    assert len(wide.parts) == 1
    assert any((s[0] > 5.5) != (g[0] > 5.5) for s, g in draw_pairs(wide, "two_rooms", 0, 40))


def test_same_seed_same_pairs_and_a_prefix_of_more_pairs(robot):
    space = pair_space(load_floor_plan(home("604846b5")).free_space, robot.base.radius_m)
    ten = draw_pairs(space, "604846b5", 0, 10)
    assert draw_pairs(space, "604846b5", 0, 10) == ten
    assert draw_pairs(space, "604846b5", 0, 2) == ten[:2]
    assert draw_pairs(space, "604846b5", 0, 7) == ten[:7]
    assert draw_pairs(space, "604846b5", 1, 2) != ten[:2]          # the seed
    assert draw_pairs(space, "9ce9ab50", 0, 2) != ten[:2]          # the map's name


def test_a_map_without_such_pairs_is_an_error():
    with pytest.raises(ValueError, match="3 m apart"):
        draw_pairs(pair_space(box(0, 0, 3, 3), 0.2), "small", 0, 1)
    with pytest.raises(ValueError, match="no free space"):
        draw_pairs(pair_space(box(0, 0, 0.8, 8), 0.2), "narrow", 0, 1)


class _Result:
    def __init__(self, trajectory, executed):
        self.trajectory, self.executed = np.asarray(trajectory, float), executed


def test_step_lengths_split_the_trajectory_at_each_steps_end():
    # rows [t, x, y, theta, pan]: 1 m in the first second, 2 m in the next two, 0.5 m in the last
    rows = [[0, 0, 0, 0, 0], [0.5, 0.5, 0, 0, 0], [1.0, 1, 0, 0, 0], [2.0, 1, 1, 0, 0], [3.0, 1, 2, 0, 0],
            [3.5, 1.5, 2, 0, 0]]
    executed = [{"duration_s": 1.0}, {"duration_s": 2.0}, {"duration_s": 0.5}]
    np.testing.assert_allclose(step_lengths(_Result(rows, executed)), [1.0, 2.0, 0.5])
    assert step_lengths(_Result(rows[:1], [])) == []


def test_steps_are_told_apart_by_strategy():
    strategies = {"FollowWall(wall:W1, left) : Stop(start)": "wall", "GoTo(1.50, 2.00)": "odometry"}
    executed = [{"text": "FollowWall(wall:W1, left) : Stop(start)"}, {"text": "BackOff"},
                {"text": "GoTo(1.50, 2.00) fixed on doorways and walls"}, {"text": "GoTo(1.5, 2.25) on odometry"}]
    assert _step_strategies(executed, strategies, (1.5, 2.25)) == ["wall", None, "odometry", LAST_STRETCH]
    assert _step_strategies(executed[:3], strategies, (1.5, 2.25)) == ["wall", None, "odometry"]
    assert _step_strategies([{"text": "GoTo(1, 2)", "strategy": "odometry"}], {}, (1, 2)) == [LAST_STRETCH]


def _record(**kw):
    r = dict(map="m", seed=0, index=0, noise=0.0, success=True, status="succeeded", reason=None, failed_steps=[],
             steps=[{"text": "FollowWall(wall:W1, left)", "status": "succeeded", "reason": None, "m": 3.0,
                     "strategy": "wall"}], contacts=0, path=4.0, ratio=1.2, odometry_m=0.0, last_stretch_m=1.0,
             sim=10.0, wall=1.0)
    r.update(kw)
    return r


def test_failures_are_named_and_counted():
    goto = {"text": "GoTo(1, 2) fixed on walls", "status": "failed", "reason": "no_fix", "m": 1.0,
            "strategy": LAST_STRETCH}
    wall = {"text": "FollowWall(wall:W1, left)", "status": "failed", "reason": "features_lost", "m": 1.0,
            "strategy": "wall"}
    odo = {"text": "GoTo(1.50, 2.00) on odometry", "status": "succeeded", "reason": None, "m": 1.0,
           "strategy": "odometry"}
    records = [
        _record(),
        _record(index=1, noise=1.0, success=False, status="failed", reason="no_fix", steps=[odo, goto],
                failed_steps=[[goto["text"], "no_fix"]], odometry_m=1.0),
        _record(index=2, success=False, status="failed", steps=[], path=0.0, ratio=None, last_stretch_m=0.0,
                reason="goal 1,2 is unreachable: the start reaches only wall:W1; the goal lies in wall:W2"),
        _record(index=3, success=False, status="failed", steps=[wall], failed_steps=[[wall["text"], "features_lost"]],
                reason="no_plan: FollowWall(wall:W1, left) failed (features_lost); goal 1,2 is unreachable: ..."),
        _record(index=4, success=False, status="succeeded", contacts=1),
        error_record("m", 0, 5, RuntimeError("TopologyException")),
    ]
    kinds = [failure_kind(r) for r in records]
    assert kinds == [None, "last stretch no_fix", "unreachable", "no plan left after features_lost", "off the goal",
                     "error RuntimeError"]
    s = summarize(records)
    assert (s["trials"], s["succeeded"], s["contacts"]) == (6, 1, 1)
    assert s["failures"] == {k: 1 for k in kinds[1:]}
    assert s["by_noise"] == {0.0: [1, 4], 1.0: [0, 2]}  # (the error record: pair 5, odd)
    assert s["odometry_share"] == pytest.approx(1.0 / 16.0)  # 1 m of odometry moves in 16 m driven
    assert s["median_ratio"] == pytest.approx(1.2)
    text = "\n".join(summary_lines(records) + table_lines(records, {"m": 3.0}))
    assert text.count("FAILED") == 5 and "unreachable" in text and "TopologyException" in text


def _five_trials(prefix):
    setup = map_setup(home(prefix))
    return [run_map_trial(setup, 0, k) for k in (0, 1)]


def test_fast_subset_two_pairs_on_five_homes_all_reach_the_goal_without_contact():
    workers = min(2, os.cpu_count() or 1)
    if sys.platform.startswith("linux") and workers > 1:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            results = [r for rs in pool.map(_five_trials, FIVE, chunksize=1) for r in rs]
    else:
        results = [r for prefix in FIVE for r in _five_trials(prefix)]
    assert len(results) == 10 and [r["noise"] for r in results[:2]] == [0.0, 1.0]
    failed = [line for line in summary_lines(results) if "FAILED" in line]
    assert not failed, "\n".join(failed)
    assert sum(r["contacts"] for r in results) == 0
    for r in results:
        assert r["error"] <= 0.10 and r["shortest"] is not None and r["ratio"] > 0.9
        assert sum(s["m"] for s in r["steps"]) == pytest.approx(r["path"], rel=1e-9)


def test_fast_subset_with_the_rendered_camera_all_reach_the_goal_without_contact():
    """The same ten trials with the rendered camera at 320 x 240 (issue 14): every landmark recognised in rendered
    images, none named by the map; each reaches its goal within 0.10 m without contact."""
    from vgnav.io import default_robot_config
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor

    robot = rendered_camera(robot_for_sensor(default_robot_config(), "rendered"), 320, 240)
    results = []
    for prefix in FIVE:
        setup = map_setup(home(prefix), robot)
        results += [run_map_trial(setup, 0, k) for k in (0, 1)]
    failed = [line for line in summary_lines(results) if "FAILED" in line]
    assert not failed, "\n".join(failed)
    assert sum(r["contacts"] for r in results) == 0
    assert all(r["error"] <= 0.10 for r in results)
