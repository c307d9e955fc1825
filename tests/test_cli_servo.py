"""vgnav servo wall / door from the command line."""

import json

import pytest

from vgnav.cli import main

WALL_KEYS = ("status", "reason", "steps", "time_s", "converged_after_m", "max_lateral_error_after_m",
             "max_heading_error_after_deg", "final_lateral_error_m", "final_heading_error_deg", "wall_end_detected",
             "stop_x_m", "min_clearance_m", "trajectory")
DOOR_KEYS = ("status", "reason", "steps", "time_s", "final_position_error_m", "passed", "min_clearance_m",
             "trajectory")


def run_cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_servo_wall_json_and_plot(capsys, tmp_path):
    plot = tmp_path / "wall.png"
    code, out, err = run_cli(capsys, "servo", "wall", "--heading", "-30", "--offset", "0.5", "--noise-px", "1",
                             "--seed", "3", "--json", "--plot", str(plot))
    assert code == 0, err
    data = json.loads(out)
    for key in WALL_KEYS:
        assert key in data
    assert data["status"] == "succeeded" and data["wall_end_detected"] is True
    assert abs(data["stop_x_m"] - 11.0) < 0.1
    assert data["max_lateral_error_after_m"] < 0.02 and data["max_heading_error_after_deg"] < 1.0
    t, x, y, th_deg, pan_deg = data["trajectory"][0]
    assert (t, x, y, th_deg) == (0.0, 2.0, 0.5, -30.0) and pan_deg == 0.0
    assert len(data["trajectory"]) == data["steps"] + 1
    assert plot.read_bytes()[:4] == b"\x89PNG"


def test_servo_wall_stop_before_and_distance(capsys):
    code, out, _ = run_cli(capsys, "servo", "wall", "--heading", "0", "--offset", "0", "--distance", "1.0",
                           "--stop-before", "2.0", "--json")
    data = json.loads(out)
    assert code == 0 and abs(data["stop_x_m"] - 10.0) < 0.1


def test_servo_door_json(capsys):
    code, out, err = run_cli(capsys, "servo", "door", "--start=-2.5,0.8,-20", "--width", "0.8", "--noise-px", "1",
                             "--json")
    assert code == 0, err
    data = json.loads(out)
    for key in DOOR_KEYS:
        assert key in data
    assert data["status"] == "succeeded" and data["passed"] and data["final_position_error_m"] < 0.05
    assert data["trajectory"][0][:4] == [0.0, -2.5, 0.8, -20.0]


def test_servo_door_seeded_start_is_reproducible(capsys):
    _, a, _ = run_cli(capsys, "servo", "door", "--seed", "4", "--json")
    _, b, _ = run_cli(capsys, "servo", "door", "--seed", "4", "--json")
    assert a == b and json.loads(a)["start_in_place"]


@pytest.mark.parametrize("argv, message", [
    (["servo", "wall", "--offset", "0"], "needs --heading DEG and --offset M"),
    (["servo", "wall", "--heading", "0", "--offset", "-1.4"], "--offset: puts the robot's disc into the wall"),
    (["servo", "wall", "--heading", "0", "--offset", "0", "--distance", "0.1"], "--distance: must be between"),
    (["servo", "wall", "--heading", "0", "--offset", "0", "--noise-px", "-1"], "--noise-px: must be a non-negative number of pixels up to 20"),
    (["servo", "wall", "--figure4"], "--figure4: needs --plot FILE"),
    (["servo", "door", "--start", "1,0,0"], "--start: the robot must start in front of the door"),
    (["servo", "door", "--start=-0.05,0.6,0"], "overlaps a wall"),
    (["servo", "door", "--width", "0.3"], "--width: must be between"),
    (["servo", "door", "--width", "0.5"], "too narrow for the robot"),
    (["servo", "door", "--start", "a,b,c"], "--start: expected 3 comma-separated numbers"),
])
def test_servo_errors(capsys, argv, message):
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err


def test_servo_json_gives_the_metres_driven_in_each_mode(capsys):
    """mode_distance_m: where the image law drove and where the pose or odometry had to; they add up to the path."""
    import json

    from vgnav.cli import main

    assert main(["servo", "wall", "--heading", "-90", "--offset", "1", "--json"]) == 0
    wall = json.loads(capsys.readouterr().out)
    modes = wall["mode_distance_m"]
    assert set(modes) >= {"image", "pose", "odometry"} and modes["image"] > 5.0 and modes["pose"] > 0.1
    assert sum(modes.values()) == pytest.approx(wall["travel_m"], rel=1e-6)
    assert main(["servo", "door", "--start=-3,0.8,10", "--json"]) == 0
    door = json.loads(capsys.readouterr().out)
    assert door["mode_distance_m"]["image"] > 1.0 and door["mode_distance_m"]["odometry"] > 0.5


def test_servo_wall_law_paper(capsys):
    """--law paper runs eq. 6 and says so; --kp needs it and a positive number."""
    code, out, err = run_cli(capsys, "servo", "wall", "--heading", "-120", "--offset", "0.5", "--law", "paper",
                             "--json")
    assert code == 0, err
    paper = json.loads(out)
    code, out, _ = run_cli(capsys, "servo", "wall", "--heading", "-120", "--offset", "0.5", "--json")
    designed = json.loads(out)
    assert paper["law"] == "paper" and designed["law"] == "designed"
    assert paper["converged_after_m"] > designed["converged_after_m"] + 2.0
    for argv in (["--kp", "0.3"], ["--law", "paper", "--kp", "-1"]):
        code, out, err = run_cli(capsys, "servo", "wall", "--heading", "0", "--offset", "0", *argv)
        assert code == 2 and out == "" and err.count("\n") == 1 and "--kp" in err
