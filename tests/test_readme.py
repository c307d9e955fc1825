"""The README's promises: two quickstart commands, the test one in .ci/run, the Python example runs."""

import re
import shlex
from pathlib import Path



ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def test_quickstart_is_two_commands_and_ci_runs_the_second():
    commands = [line for line in blocks("sh")[0].splitlines() if line.strip()]
    assert len(commands) == 2
    assert "vgnav " in commands[0] and "pytest" in commands[1] and "[test]" in commands[1]
    assert commands[1] in (ROOT / ".ci" / "run").read_text()


def test_quickstart_vgnav_call_is_valid(capsys, tmp_path, monkeypatch):
    from vgnav.cli import main

    first = blocks("sh")[0].splitlines()[0]
    argv = shlex.split(first.split("vgnav ", 1)[1].split("&&")[0])
    monkeypatch.chdir(tmp_path)
    assert main(argv + ["--quiet"]) == 0
    assert "succeeded" in capsys.readouterr().out
    for name in ("run.png", "run.gif", "place_graph.png", "run.json", "trajectory.csv"):
        assert (tmp_path / "vgnav-demo" / name).stat().st_size > 0, name


def test_python_navigation_example_runs(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = blocks("python")[0]
    assert code.count("\n") <= 8  # "a handful of lines"
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert out.startswith("succeeded ['RelPosition(door:D1, back) : Pass(door:D1)']")
    assert (tmp_path / "run.png").read_bytes()[:4] == b"\x89PNG"


def test_python_step_by_step_example_runs(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = blocks("python")[1]
    assert "from vgnav." not in code and "+ 0.25" not in code  # everything it needs is a name of vgnav
    exec(compile(code, "README.md", "exec"), {})
    status, n_steps, cost, error = capsys.readouterr().out.split()
    assert status == "succeeded" and int(n_steps) >= 3 and float(cost) > 10 and float(error) <= 0.1
    assert (tmp_path / "run.png").read_bytes()[:4] == b"\x89PNG"


def test_python_servo_example_runs(capsys):
    code = blocks("python")[2]
    exec(compile(code, "README.md", "exec"), {})
    status, steps, ratio = capsys.readouterr().out.split()
    assert status == "succeeded" and float(ratio) <= 1e-6


def test_documented_default_matches_the_packaged_file():
    from importlib import resources

    import yaml

    documented = yaml.safe_load(blocks("yaml")[0])
    packaged = yaml.safe_load(resources.files("vgnav.data").joinpath("robot_default.yaml").read_text())
    assert documented == packaged
