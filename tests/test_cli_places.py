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
    (["places", "default", "--min-visual-angle-deg", "70"], "must be below --max-visual-angle-deg"),
    (["plan", "default", "--start", "3.5,2.5,0", "--goal", "door:D3", "--graph", "missing.json"], "missing.json: no such file"),
])
def test_errors(capsys, argv, message):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err
