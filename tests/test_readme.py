"""The README's promises: two quickstart commands, the test one in .ci/run, the Python example runs."""

import ast
import re
import shlex
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def test_quickstart_is_two_commands_and_ci_runs_the_second():
    """The quickstart's promise: the first command installs vgnav and runs ``vgnav demo``, the second installs the
    test extras and runs the tests, the command CI (``.ci/run``) runs as written."""
    first, second = [line for line in blocks("sh")[0].splitlines() if line.strip()]
    install, demo = [shlex.split(part) for part in first.split("&&")][-2:]
    assert install[-2:] == ["install", "."] and Path(install[0]).name == "pip"
    assert Path(demo[0]).name == "vgnav" and demo[1:] == ["demo"]
    install, tests = [shlex.split(part) for part in second.split("&&")][-2:]
    assert install[-2:] == ["install", ".[test]"] and Path(install[0]).name == "pip"
    assert tests[-2:] == ["-m", "pytest"] and Path(tests[0]).name.startswith("python")
    ci = [line for line in (ROOT / ".ci" / "run").read_text().splitlines()
          if line.strip() and not line.startswith(("#", "set ", "cd "))]
    assert ci == [second]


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
    calls = [n.func.attr for n in ast.walk(ast.parse(code))
             if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)]
    assert calls.count("navigate") == 1  # "the navigation job in one call"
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
