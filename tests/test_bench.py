"""``vgnav bench``: runs from an install with no peer there (each named, skipped), checks its own agreement
arbiter, and follows the error contract. No timing is asserted."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, box

from vgnav.bench.visibility import _arbitrate, observers_in
from vgnav.cli import main
from vgnav.places.visibility import visibility_polygon

MAPS = Path(__file__).parent / "data" / "maps"


def test_bench_without_peers_times_vgnav_and_names_each_missing_peer(tmp_path, capsys):
    maps = tmp_path / "maps"
    maps.mkdir()
    shutil.copy(MAPS / "616b8b905c793034ca57032351589df0.json", maps)
    out = tmp_path / "bench.json"
    code = main(["bench", "--quick", "--peers", str(tmp_path / "no-peers"), "--maps", str(maps), "--json", str(out),
                 "--only", "visibility", "servo", "full-loop"])
    printed = capsys.readouterr().out
    assert code == 0
    for title in ("VisiLibity1", "Machine Vision Toolbox for Python", "ir-sim"):
        assert f"{title} is not installed (skipped)" in printed
    data = json.loads(out.read_text())
    assert set(data["peers"].values()) == {"not installed"} and data["machine"]["cpus"] >= 1
    (row,) = data["benchmarks"]["visibility"]["rows"]
    assert row["map"] == "616b8b90" and row["vertices"] == 40
    assert row["vgnav"]["n"] == 5 and 0 < row["vgnav"]["min_s"] <= row["vgnav"]["median_s"] <= row["vgnav"]["max_s"]
    assert "ratio" not in row and not list(tmp_path.glob("*.part"))
    servo = data["benchmarks"]["servo"]
    assert servo["starts"] == 3 and servo["peer_status"] == "not installed" and "mvtb" not in servo
    assert abs(servo["vgnav"]["pose_book"][2][3] - 2.0) < 1e-3 and servo["vgnav"]["steps_book"] > 10
    assert servo["vgnav"]["status_book"] == "succeeded" and servo["vgnav"]["n"] == 3
    loop = data["benchmarks"]["full-loop"]
    assert loop["peer_status"] == "not installed" and "ir-sim" not in loop["scenes"]["fig4"]
    assert loop["scenes"]["fig4"]["vgnav"]["n"] == 2 and min(loop["scenes"]["fig4"]["vgnav"]["steps"]) > 100


def test_the_arbiter_tells_the_right_polygon_from_a_wrong_one():
    """In an L-shaped room, the observer in one arm does not see round the corner: the whole room offered as its
    visibility polygon is wrong on the hidden arm's points, vgnav's is right."""
    room = box(0, 0, 4, 1).union(box(3, 0, 4, 4))
    p = np.array([0.5, 0.5])
    verdict = _arbitrate(room, p, visibility_polygon(room, p), list(room.exterior.coords), 1.0)
    assert verdict["samples"] == 2000 and verdict["vgnav_wrong"] == 0 and verdict["peer_wrong"] > 100


def test_observers_are_seeded_and_inside():
    room = box(0, 0, 4, 1).union(box(3, 0, 4, 4))
    a, b = observers_in(room, 20, 7), observers_in(room, 20, 7)
    assert np.array_equal(a, b) and not np.array_equal(a, observers_in(room, 20, 8))
    assert all(room.buffer(-1e-3).contains(Point(q)) for q in a)


def test_bench_on_a_folder_that_is_not_there_is_one_line_and_status_2(tmp_path, capsys):
    code = main(["bench", "--quick", "--maps", str(tmp_path / "nowhere")])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and "nowhere" in err


def test_a_build_is_timed_in_its_own_process_and_the_growth_fitted():
    from vgnav.bench.builds import _build, growth_exponent

    row = _build("home", str(MAPS / "616b8b905c793034ca57032351589df0.json"), 300)
    assert row["vertices"] == 40 and row["places"] > 0 and row["seconds"] > 0 and row["peak_mb"] >= 0
    assert growth_exponent([1, 2, 4, 8], [3.0, 6.0, 12.0, 24.0]) == pytest.approx(1.0)
    assert growth_exponent([10, 100], [1.0, 100.0]) == pytest.approx(2.0)
    assert growth_exponent([5], [1.0]) is None


def test_planning_queries_are_timed_after_the_build_with_the_roadmap_apart():
    from vgnav.bench.builds import _build

    row = _build("home", str(MAPS / "616b8b905c793034ca57032351589df0.json"), 300, queries=3)
    assert len(row["plan_s"]) == 3 and all(t > 0 for t in row["plan_s"]) and row["roadmap_s"] > 0
    assert 0 <= row["planned"] <= 3
    assert "plan_s" not in _build("home", str(MAPS / "616b8b905c793034ca57032351589df0.json"), 300)


def test_the_first_plan_builds_the_roadmap_and_the_next_reuses_it():
    from vgnav.floorplan import load_floor_plan
    from vgnav.io import default_robot_config
    from vgnav.navigation.planner import stretch_roadmap
    from vgnav.perception.landmark_map import LandmarkMap

    robot = default_robot_config()
    robot_map = LandmarkMap.for_robot(load_floor_plan("default"), robot)
    first = stretch_roadmap(robot_map, robot)
    assert stretch_roadmap(robot_map, robot) is first and len(first.vertices) > 0
    assert stretch_roadmap(LandmarkMap.for_robot(robot_map.plan, robot), robot) is not first  # per map


def test_the_batch_benchmark_counts_robot_steps_and_checks_itself_against_single_runs():
    from vgnav.bench.batch import batch_benchmark

    r = batch_benchmark(12, 3, 2)
    assert r["episodes"] == 12 and r["succeeded"] == 12 and r["robot_steps"] > 12 * 300
    assert r["single_path"]["same_outcome"] == 2 and r["single_path"]["max_trajectory_difference"] <= 1e-9
    s = r["steps_per_s"]
    assert 0 < s["q1"] <= s["median"] <= s["q3"] and r["overall_steps_per_s"] == pytest.approx(r["robot_steps"] / r["seconds"])
    assert 0 < r["cpu_per_wall"] < 1.5  # one thread (a shared machine may give it less than a whole core)
