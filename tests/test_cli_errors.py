"""``--errors``: the presets and files, refused cleanly when wrong, and the run's verdict beside its truth."""

from __future__ import annotations

import json

import pytest

from vgnav.cli import main


def run_cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("text, says", [
    ("errors:\n  walls_m: 0.5\n", "errors.walls_m: must be between 0 and 0.2 m"),
    ("errors:\n  wheel_scale: 0.01\n", "errors.wheel_scale: unknown key"),
    ("errors:\n  proximity: lidar\n", "errors.proximity: must be one of exact, sonar"),
    ("errors:\n  tilt_deg: 1\n  tilt_rad: 0.01\n", "in another unit"),
    ("errors: perfect\n", "errors: must be one of none, realistic, rough"),
    ("errors:\n  focal_fraction: .nan\n", "must be a finite number"),
])
def test_a_bad_errors_file_is_one_line_and_exit_2(capsys, tmp_path, text, says):
    f = tmp_path / "e.yaml"
    f.write_text(text)
    code, out, err = run_cli(capsys, "servo", "door", "--errors", str(f))
    assert code == 2 and out == "" and says in err and str(f) in err and len(err.strip().splitlines()) == 1


def test_a_missing_errors_file_is_refused(capsys, tmp_path):
    code, _, err = run_cli(capsys, "servo", "door", "--errors", str(tmp_path / "nope.yaml"))
    assert code == 2 and "nope.yaml" in err


def test_servo_door_reports_the_truth_and_the_drawn_errors_move_it(capsys, tmp_path):
    f = tmp_path / "e.yaml"
    f.write_text("preset: rough\nproximity: exact\n")
    code, out, _ = run_cli(capsys, "servo", "door", "--start=-3,0.4,10", "--errors", str(f), "--seed", "2",
                           "--json")
    rough = json.loads(out)
    assert rough["outcome"] in ("success", "failure", "silent_failure", "false_failure")
    assert code == (0 if rough["outcome"] == "success" else 1)
    assert rough["truth"]["reached"] == (rough["outcome"] in ("success", "false_failure"))
    code, out, _ = run_cli(capsys, "servo", "door", "--start=-3,0.4,10", "--errors", "none", "--seed", "2", "--json")
    ideal = json.loads(out)
    assert ideal["outcome"] == "success" and code == 0
    assert ideal["truth"]["x_m"] != rough["truth"]["x_m"]


def test_run_json_holds_the_verdict_the_outcome_the_truth_and_the_errors(capsys):
    code, out, _ = run_cli(capsys, "run", "default", "--start", "2,2,90", "--goal", "door:D1", "--errors",
                           "realistic", "--seed", "4", "--json", "-q")
    r = json.loads(out)
    assert {"status", "reason", "outcome", "truth", "errors"} <= set(r)
    assert r["errors"]["proximity"] == "sonar" and r["errors"]["start_offset"] != [0.0, 0.0, 0.0]
    assert (r["status"] == "succeeded") == (r["outcome"] in ("success", "silent_failure"))
    assert code == (0 if r["outcome"] == "success" else 1)
    code, out, _ = run_cli(capsys, "run", "default", "--start", "2,2,90", "--goal", "door:D1", "--json", "-q")
    ideal = json.loads(out)
    assert ideal["outcome"] == "success" and "errors" not in ideal and ideal["truth"]["reached"]
