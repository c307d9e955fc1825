"""The command line: subcommands, the error contract, outputs."""

import json
import os
import subprocess
import sys

import pytest

from vgnav.cli import main
from vgnav.io.robot_file import default_robot_config


def run_cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_help_lists_the_subcommands(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    listed = {line.split()[0] for line in out.split("positional arguments:")[1].split("options:")[0].splitlines()
              if line.startswith("    ")}
    assert {"robot", "servo"} <= listed


def test_module_entry_point():
    proc = subprocess.run([sys.executable, "-m", "vgnav.cli", "--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.startswith("vgnav ")


def test_robot_prints_the_configuration(capsys):
    code, out, err = run_cli(capsys, "robot", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["base"]["radius_m"] == 0.2 and data["camera"]["width_px"] == 640


def test_robot_prints_the_strategies_section(capsys, tmp_path):
    f = tmp_path / "r.yaml"
    f.write_text("strategies:\n  stop_before_m: 2.0\n  approach_deg: 40\n")
    code, out, _ = run_cli(capsys, "robot", "--robot", str(f), "--json")
    assert code == 0
    st = json.loads(out)["strategies"]
    assert st["stop_before_m"] == 2.0 and st["approach_deg"] == pytest.approx(40.0)
    default = default_robot_config().strategies  # the rest from the packaged default
    assert st["wall_distance_m"] == default.wall_distance_m and st["pass_m"] == default.pass_m
    assert {"min_run_m", "min_line_fraction", "door_setpoint_margin_deg", "min_visual_angle_deg",
            "max_visual_angle_deg"} <= set(st)
    code, out, _ = run_cli(capsys, "robot", "--robot", str(f))
    assert code == 0 and "\nstrategies:\n" in out and "  stop_before_m: 2.0\n" in out


@pytest.mark.parametrize(
    "argv, names",
    [
        (["robot", "--robot", "{bad}"], "{bad}: not valid YAML"),
        (["robot", "--robot", "{missing}"], "{missing}: no such file"),
        (["servo", "ibvs", "--robot", "{bad}"], "{bad}: not valid YAML"),
        (["servo", "ibvs", "--seed", "x"], "argument --seed: invalid int value"),
        (["servo", "ibvs", "--start", "1,2"], "--start: expected 6 comma-separated numbers"),
        (["servo", "ibvs", "--start", "0,0,0,0,0,0", "--gain", "-1"], "--gain: gain lambda must be positive"),
        (["servo", "ibvs", "--adaptive", "0.1,1,1"], "--adaptive: adaptive gain needs"),
        (["servo", "ibvs", "--interaction", "avg"], "argument --interaction: invalid choice"),
        (["servo", "ibvs", "--start", "2,0,0,0,0,0"], "--start: not every point is in the image"),
        (["servo", "ibvs", "--plot", "out.gif"], "--plot: picture must end in .png"),
        (["servo", "ibvs", "--plot", "{missing}/sub/out.png"], "--plot: folder"),
        (["servo", "ibvs", "--plot", "{dir}"], "is a folder"),
        (["servo", "ibvs", "--seed", "-1"], "--seed: must be a non-negative integer"),
        (["servo", "ibvs", "--gain", "100"], "--gain: lambda 100/s times the control period"),
        (["servo", "ibvs", "--gain", "1e308"], "--gain: lambda"),
        (["servo", "ibvs", "--adaptive", "1e308,0.5,1"], "--adaptive: lambda"),
        (["servo", "ibvs", "--gain", "1", "--adaptive", "2,1,1"], "not allowed with argument"),
        (["servo", "ibvs", "--side", "1e308"], "--side: must be between 0 and 100 m"),
        (["servo", "ibvs", "--depth", "inf"], "--depth: must be between 0 and 100 m"),
        (["robot", "--robot", ""], "--robot: the robot file name is empty"),
        (["servo"], "choose a servo task"),
        ([], "choose a command"),
        (["fly"], "argument COMMAND: invalid choice"),
    ],
)
def test_errors_are_one_line_with_status_2(capsys, tmp_path, argv, names):
    bad = tmp_path / "bad.yaml"
    bad.write_text("base: [radius_m\n")
    (tmp_path / "d.png").mkdir()
    fill = {"bad": str(bad), "missing": str(tmp_path / "missing"), "dir": str(tmp_path / "d.png")}
    argv = [a.format(**fill) for a in argv]
    code, out, err = run_cli(capsys, *argv)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("vgnav: error: ")
    assert names.format(**fill) in err
    assert "Traceback" not in err


def test_failure_leaves_no_output_file(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("camera:\n  hfov_deg: 500\n")
    plot = tmp_path / "run.png"
    code, out, _ = run_cli(capsys, "servo", "ibvs", "--robot", str(bad), "--plot", str(plot), "--json")
    assert code == 2 and out == "" and not plot.exists()
    assert list(tmp_path.iterdir()) == [bad]


def test_a_failing_write_leaves_nothing(capsys, tmp_path, monkeypatch):
    """The picture is half written when drawing fails: neither it nor its temporary survives."""
    import vgnav.viz

    def broken_plot(run, intrinsics, path, title=None):
        with open(path, "wb") as f:
            f.write(b"\x89PNG partial")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(vgnav.viz, "plot_free_camera_run", broken_plot)
    plot = tmp_path / "run.png"
    code, out, err = run_cli(capsys, "servo", "ibvs", "--plot", str(plot), "--json")
    assert code != 0 and out == "" and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_picture_gets_the_usual_file_mode(capsys, tmp_path):
    plot = tmp_path / "run.png"
    assert run_cli(capsys, "servo", "ibvs", "--plot", str(plot))[0] == 0
    umask = os.umask(0)
    os.umask(umask)
    assert plot.stat().st_mode & 0o777 == 0o666 & ~umask


def test_ibvs_json_and_plot(capsys, tmp_path):
    plot = tmp_path / "run.png"
    code, out, err = run_cli(capsys, "servo", "ibvs", "--seed", "4", "--json", "--plot", str(plot))
    assert code == 0, err
    data = json.loads(out)
    for key in ("status", "reason", "steps", "time_s", "initial_error", "final_error", "error_ratio_near_goal",
                "min_margin_px", "final_position_error_m", "start"):
        assert key in data
    assert data["status"] == "succeeded" and data["reason"] is None
    assert data["final_error"] <= 1e-6 * data["initial_error"]
    assert abs(data["error_ratio_near_goal"] - data["expected_ratio"]) < 1e-3
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["run.png"]  # no temporary left


def test_ibvs_same_seed_same_run(capsys):
    _, a, _ = run_cli(capsys, "servo", "ibvs", "--seed", "9", "--json")
    _, b, _ = run_cli(capsys, "servo", "ibvs", "--seed", "9", "--json")
    _, c, _ = run_cli(capsys, "servo", "ibvs", "--seed", "10", "--json")
    assert a == b and json.loads(a)["start"] != json.loads(c)["start"]


def test_ibvs_failed_task_exits_1(capsys):
    code, out, _ = run_cli(capsys, "servo", "ibvs", "--interaction", "desired", "--json",
                           "--start", "0.128,-0.167,0.236,3.866,-6.823,78.596")
    data = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-JSON constant {c}"))
    assert code == 1 and data["status"] == "failed" and data["reason"] == "features_lost"


def test_installed_command_runs(tmp_path):
    """The console script the package declares, as a user runs it."""
    exe = os.path.join(os.path.dirname(sys.executable), "vgnav")
    if not os.path.exists(exe):
        pytest.skip("console script not installed in this environment")
    proc = subprocess.run([exe, "servo", "ibvs", "--seed", "1"], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "succeeded" in proc.stdout


def test_negative_numbers_right_after_a_flag_are_values(capsys):
    """`--goal -1,-3` (and `--start -2,0.5,10`) is read as the flag's value, not as an unknown flag."""
    from vgnav.cli import negative_values_joined

    assert negative_values_joined(["servo", "door", "--start", "-2,0.5,10", "-q"]) == \
        ["servo", "door", "--start=-2,0.5,10", "-q"]
    assert negative_values_joined(["--offset", "-.5", "--heading", "10"]) == ["--offset=-.5", "--heading", "10"]
    assert negative_values_joined(["-q", "-1"]) == ["-q", "-1"]  # short flags are left alone
    code = main(["plan", "default", "--start", "3.5,2.5,0", "--goal", "-1,-3", "-q"])
    err = capsys.readouterr().err
    assert code == 2 and "expected one argument" not in err and "-1,-3" in err
