"""vgnav places / plan from the command line."""

import json

import pytest

from vgnav.cli import main


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    d = tmp_path_factory.mktemp("g")
    code = main(["places", "default", "--save", str(d / "g.json"), "--plot", str(d / "p.png")])
    assert code == 0
    return d


def test_places_json(capsys, saved):
    assert main(["places", "default", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("free_area_m2", "uncovered_area_m2", "robot_radius_m", "landmarks", "places", "gateways"):
        assert key in data
    kinds = {lm["kind"] for lm in data["landmarks"]}
    assert kinds == {"door", "wall", "corner"}
    door = next(lm for lm in data["landmarks"] if lm["kind"] == "door")
    assert len(door["posts"]) == 2
    assert data["uncovered_area_m2"] <= 0.01 * (data["free_area_m2"])
    assert (saved / "p.png").read_bytes()[:4] == b"\x89PNG"


def test_plan_with_a_saved_graph(capsys, saved):
    assert main(["plan", "default", "--start", "3.5,2.5,0", "--goal", "door:D3", "--graph", str(saved / "g.json"),
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    # a landmark goal is met by its strategy: the last step passes D3
    assert data["cost_m"] > 0 and data["steps"][-1]["landmark"] == "door:D3" and data["steps"][-1]["strategy"] == "door"
    for step in data["steps"]:
        assert set(step) >= {"strategy", "landmark", "from", "to", "text", "cost_m"}


@pytest.mark.parametrize("argv, message", [
    (["places", "nowhere.yaml"], "nowhere.yaml: no such file"),
    (["places", "default", "--min-visual-angle-deg", "70"], "must be below the largest visual angle (60 deg)"),
    (["plan", "default", "--start", "3.5,2.5,0", "--goal", "door:D3", "--graph", "missing.json"], "missing.json: no such file"),
])
def test_errors(capsys, argv, message):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err


def test_graph_command_draws_and_exports_graphml(capsys, saved):
    from vgnav.io.place_graph_file import load_place_graph

    code = main(["graph", "default", "--graph", str(saved / "g.json"), "--plot", str(saved / "g10.png"),
                 "--save", str(saved / "g.graphml")])
    assert code == 0
    out = capsys.readouterr().out
    assert "strategy edges" in out and (saved / "g10.png").read_bytes()[:4] == b"\x89PNG"
    text = (saved / "g.graphml").read_text()
    assert "<graphml" in text and "POLYGON" in text and "POINT" in text  # polygons and points as WKT
    a, b = load_place_graph(saved / "g.json"), load_place_graph(saved / "g.graphml")
    assert set(a.nodes) == set(b.nodes) and set(a.edges) == set(b.edges)
    for n in a.nodes:
        da, db = a.nodes[n], b.nodes[n]
        assert set(da) == set(db)
        assert da["polygon"].equals_exact(db["polygon"], 1e-9)
        for k in set(da) - {"polygon"}:
            assert da[k] == pytest.approx(db[k]) if k == "anchor" else da[k] == db[k], (n, k)
    for u, v in a.edges:
        ea, eb = a.edges[u, v], b.edges[u, v]
        assert set(ea) == set(eb)
        assert ea["cost"] == pytest.approx(eb["cost"]) and ea["text"] == eb["text"] and ea["strategy"] == eb["strategy"]
        if "end" in ea:
            assert ea["end"] == pytest.approx(eb["end"])
    # the plan from either file is the same
    plans = []
    for name in ("g.json", "g.graphml"):
        assert main(["plan", "default", "--start", "3.5,2.5,0", "--goal", "15,2.5", "--graph", str(saved / name),
                     "--json"]) == 0
        plans.append(json.loads(capsys.readouterr().out))
    first, second = plans
    assert first == second and len(first["steps"]) >= 3


@pytest.mark.parametrize("name", ["g.json", "g.graphml"])
def test_plan_from_a_graph_alone_uses_its_recorded_floor_plan(capsys, saved, name):
    """Without MAP the graph's own floor plan serves (printed), and the plan is the one made with MAP."""
    if not (saved / name).exists():
        assert main(["graph", "--graph", str(saved / "g.json"), "--save", str(saved / name)]) == 0
        capsys.readouterr()
    argv = ["--start", "3.5,2.5,0", "--goal", "15,2.5,90", "--graph", str(saved / name)]
    assert main(["plan", *argv]) == 0
    alone = capsys.readouterr().out.splitlines()
    assert alone[0].startswith("# floor plan 'default office' (sha256 ") and alone[0].endswith(str(saved / name))
    assert main(["plan", "default", *argv]) == 0
    assert capsys.readouterr().out.splitlines() == alone[1:]  # with MAP: the same plan, no note
    assert main(["plan", *argv, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    from vgnav.floorplan import load_floor_plan
    assert data["map"] == "default office" and data["map_sha256"] == load_floor_plan("default").digest


def test_a_map_other_than_the_graphs_is_refused(capsys, saved, tmp_path):
    other = tmp_path / "moved.yaml"  # the office with one hole's corner moved 1 cm: another floor plan
    import yaml
    from vgnav.floorplan import load_floor_plan
    data = load_floor_plan("default").to_mapping()
    data["free_space"]["exterior"][0][0] += 0.01
    other.write_text(yaml.safe_dump(data))
    for cmd in (["plan", str(other), "--start", "3.5,2.5,0", "--goal", "door:D3"], ["graph", str(other)]):
        assert main([*cmd, "--graph", str(saved / "g.json")]) == 2
        out, err = capsys.readouterr()
        assert out == "" and err.count("\n") == 1
        assert f"{other}: is not the floor plan the place graph {saved / 'g.json'} was built from" in err
    renamed = tmp_path / "renamed.yaml"  # the same geometry under another name is the same floor plan
    renamed.write_text(yaml.safe_dump({**load_floor_plan("default").to_mapping(), "name": "elsewhere"}))
    assert main(["plan", str(renamed), "--start", "3.5,2.5,0", "--goal", "door:D3", "--graph", str(saved / "g.json")]) == 0


def test_a_graph_without_its_floor_plan_needs_map_and_an_altered_one_is_refused(capsys, saved, tmp_path):
    data = json.loads((saved / "g.json").read_text())
    old = {**data, "graph": {k: v for k, v in data["graph"].items() if not k.startswith("floor_plan")}}
    (tmp_path / "old.json").write_text(json.dumps(old))
    argv = ["--start", "3.5,2.5,0", "--goal", "door:D3", "--graph", str(tmp_path / "old.json")]
    assert main(["plan", *argv]) == 2
    assert "does not record its floor plan (saved by an earlier vgnav): give the MAP" in capsys.readouterr().err
    assert main(["plan", "default", *argv]) == 0
    capsys.readouterr()
    data["graph"]["floor_plan"]["free_space"]["exterior"][0][1] += 0.001
    (tmp_path / "altered.json").write_text(json.dumps(data))
    assert main(["plan", "--start", "3.5,2.5,0", "--goal", "door:D3", "--graph", str(tmp_path / "altered.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "does not match its floor_plan_sha256" in err


def test_plan_needs_map_or_graph(capsys):
    assert main(["plan", "--start", "3.5,2.5,0", "--goal", "door:D3"]) == 2
    assert "MAP: give the floor plan (MAP), or a place graph with --graph FILE" in capsys.readouterr().err


def test_graph_json_lists_landmark_sets(capsys, saved):
    assert main(["graph", "default", "--graph", str(saved / "g.json"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    d1 = next(n for n in data["nodes"] if n["id"] == "door:D1:front")
    assert d1["visible"] == ["door:D1"] and "door:D1" in d1["approachable"]
    assert all(e["strategy"] in ("door", "wall", "odometry") and e["cost_m"] > 0 for e in data["edges"])
    assert any(e["strategy"] == "odometry" and e["text"].startswith("GoTo(") for e in data["edges"])
    assert any("Stop(corner:C" in e["text"] for e in data["edges"])


def test_a_file_that_is_not_a_place_graph(tmp_path, capsys):
    bad = tmp_path / "bad.graphml"
    bad.write_text("<graphml>nope")
    assert main(["plan", "default", "--start", "3.5,2.5,0", "--goal", "door:D3", "--graph", str(bad)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "bad.graphml: cannot read the place graph" in err


TWO_DOORS = str(__import__("pathlib").Path(__file__).parent / "data" / "maps" / "two_doors.yaml")


def _strategy_edges(path):
    from vgnav.io.place_graph_file import load_place_graph

    G = load_place_graph(path)
    return {(u, d["text"]): d for u, _, d in G.edges(data=True) if d.get("strategy")}


def test_place_flags_and_the_robot_files_strategies_set_the_graph(tmp_path, capsys):
    """One strategy configuration: the robot file's ``strategies`` section (and the place flags over it) is what
    the place graph's edges record and what the planner reads."""
    import numpy as np

    from vgnav.places.horopter import setpoint_distance

    robot = tmp_path / "r.yaml"
    robot.write_text("strategies:\n  stop_before_m: 2.0\n  wall_distance_m: 1.0\n")
    for name, extra in (("default", []), ("narrow", ["--max-visual-angle-deg", "40"]), ("file", ["--robot", str(robot)])):
        assert main(["places", TWO_DOORS, "--save", str(tmp_path / f"{name}.json"), *extra]) == 0
    capsys.readouterr()
    default, narrow, file = (_strategy_edges(tmp_path / f"{n}.json") for n in ("default", "narrow", "file"))
    # --max-visual-angle-deg 40: the door setpoint is where the posts are seen under 40 - 10 deg, not 60 - 10
    doors = [k for k, d in default.items() if d["strategy"] == "door"]
    assert doors and set(doors) <= set(narrow)
    further = setpoint_distance(0.9, np.radians(30.0)) - setpoint_distance(0.9, np.radians(50.0))
    for k in doors:
        assert np.linalg.norm(np.subtract(narrow[k]["setpoint"], default[k]["setpoint"])) == pytest.approx(further)
    # the robot file: wall following 1 m from the wall, stopping 2 m before its end
    walls = [k for k, d in default.items() if d["strategy"] == "wall" and k in file]
    assert walls
    for k in walls:
        a, b = default[k], file[k]
        assert (a["distance_m"], a["stop_before_m"], b["distance_m"], b["stop_before_m"]) == (1.5, 1.0, 1.0, 2.0)
        along, moved = np.asarray(a["along"]), np.subtract(b["end"], a["end"])
        assert moved @ along == pytest.approx(-1.0)  # 1 m further from the wall's end
        assert np.linalg.norm(moved - (moved @ along) * along) == pytest.approx(0.5)  # 0.5 m nearer the wall
    # and the planner reads them: the plans (on places built for each) complete the corner, and the file's
    # wall steps cost what following 1 m off and stopping 2 m before the end does
    plans = {}
    for name, extra in (("default", []), ("file", ["--robot", str(robot)])):
        assert main(["plan", TWO_DOORS, "--start", "1,1,0", "--goal", "corner:C8", "--json", *extra]) == 0
        plans[name] = json.loads(capsys.readouterr().out)
    for name, edges in (("default", default), ("file", file)):
        steps = plans[name]["steps"]
        assert steps and steps[-1]["text"].endswith("Stop(corner:C8)")
        walls = [edges[(s["from"], s["text"])] for s in steps if s["strategy"] == "wall"]
        assert walls and all(e["stop_before_m"] == (2.0 if name == "file" else 1.0) for e in walls)
        if steps[0]["strategy"] == "wall":  # from the start: at least the way along the wall to its stop point
            end, along = np.asarray(walls[0]["end"]), np.asarray(walls[0]["along"])
            assert steps[0]["cost_m"] >= float((end - np.array([1.0, 1.0])) @ along) - 1e-9


@pytest.mark.parametrize("argv, message", [
    (["--max-visual-angle-deg", "9"], "must be above the robot's min_visual_angle"),
    (["--min-visual-angle-deg", "45", "--max-visual-angle-deg", "50"], "no room for the door setpoint"),
    (["--fov-deg", "200"], "must be between 1 and 179"),
])
def test_place_flag_errors(capsys, argv, message):
    assert main(["places", TWO_DOORS, *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err


def test_places_json_door_faces_and_the_posts_of_each_place(capsys):
    """A doorway lists both faces of its wall (the default office's walls are 0.15 m thick) besides its
    ``posts``; each door place carries the posts of the face it is built on: the front place the face on the
    front side, the back place the other."""
    assert main(["places", "default", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    doors = {lm["id"]: lm for lm in data["landmarks"] if lm["kind"] == "door"}
    assert len(doors) == 5 and data["too_narrow_doors"] == 0 and data["too_narrow"] == []
    for d in doors.values():
        faces = [sorted(f) for f in d["faces"]]
        assert len(faces) == 2 and sorted(d["posts"]) in faces
        (ax, ay), (bx, by) = d["posts"]
        n = (ay - by, bx - ax)  # the doorway's normal (A to B turned +90 deg): towards its front side

        def along(posts):  # how far the face's midpoint lies along n
            (fx, fy), (gx, gy) = posts
            return (0.5 * (fx + gx - ax - bx)) * n[0] + (0.5 * (fy + gy - ay - by)) * n[1]

        on = {}
        for p in data["places"]:
            if p["kind"] == "door" and p["landmark"] == d["id"]:
                assert sorted(p["posts"]) in faces, p["id"]
                on.setdefault(p["id"].split("#")[0].rsplit(":", 1)[1], set()).add(along(p["posts"]))
        assert set(on) == {"front", "back"}, d["id"]
        (front,), (back,) = on["front"], on["back"]
        assert front > back  # two faces: the front place on the front one
    assert all("posts" not in p for p in data["places"] if p["kind"] != "door")


def test_places_json_counts_the_doors_too_narrow(tmp_path, capsys):
    """Three rooms in a row, a 0.9 m door between the first two, a 0.5 m one between the last two: with the
    default robot (0.4 m across, doorways from 0.6 m) one doorway, one door left out and counted."""
    ring = [(0, 0), (4, 0), (4, 1), (4.1, 1), (4.1, 0), (8, 0), (8, 1), (8.1, 1), (8.1, 0), (12, 0), (12, 3),
            (8.1, 3), (8.1, 1.5), (8, 1.5), (8, 3), (4.1, 3), (4.1, 1.9), (4, 1.9), (4, 3), (0, 3)]
    path = tmp_path / "three_rooms.yaml"
    path.write_text("free_space:\n  exterior: [" + ", ".join(f"[{x}, {y}]" for x, y in ring) + "]\n")
    assert main(["places", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    doors = [lm for lm in data["landmarks"] if lm["kind"] == "door"]
    assert len(doors) == 1 and doors[0]["posts"] in doors[0]["faces"]
    assert data["too_narrow_doors"] == 1
    (narrow,) = data["too_narrow"]
    assert narrow["width_m"] == pytest.approx(0.5)
    assert sorted(round(a[0], 6) for a, _ in narrow["faces"]) == [8.0, 8.1]
    assert not any(p["landmark"] == narrow["id"] for p in data["places"])


def test_the_build_reports_its_progress_and_the_cli_stays_quiet_off_a_terminal(capsys):
    """build_place_model calls progress(done, total, what) as it goes, up to done == total; on stderr that is
    not a terminal (here: captured) the CLI draws no bar."""
    from pathlib import Path

    from vgnav.floorplan import load_floor_plan
    from vgnav.io import default_robot_config
    from vgnav.places.build import build_place_model

    home = Path(__file__).parent / "data" / "maps" / "616b8b905c793034ca57032351589df0.json"
    calls = []
    model = build_place_model(load_floor_plan(home), default_robot_config(), lambda *a: calls.append(a))
    total = 2 + len(model.landmarks.doorways) + len(model.landmarks.walls)
    assert [c[0] for c in calls] == list(range(1, total + 1)) and {c[1] for c in calls} == {total}
    assert calls[0][2] == "landmarks" and calls[-1][2] == "place graph"
    assert main(["places", str(home)]) == 0
    out, err = capsys.readouterr()
    assert err == "" and "doorways" in out
