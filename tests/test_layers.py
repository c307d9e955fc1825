"""The house's layers (issue 30), held by import-linter's contracts in ``pyproject.toml``: each layer imports only
from those below it, the robot's layers none of the simulator, the plots, the command line or the benchmarks; numba
only in kernel modules; ``import vgnav.vision`` light."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "pyproject.toml"


def _installed_package() -> Path:
    import vgnav

    return Path(vgnav.__file__).parent


def _lint(pythonpath=None) -> subprocess.CompletedProcess:
    code = ("import sys; from importlinter.cli import lint_imports; "
            f"sys.exit(lint_imports(config_filename={str(CONFIG)!r}, no_cache=True, no_logo=True))")
    env = None
    if pythonpath is not None:
        import os

        env = {**os.environ, "PYTHONPATH": str(pythonpath)}
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)


def test_the_layers_hold():
    run = _lint()
    assert run.returncode == 0, run.stdout + run.stderr
    assert "2 kept, 0 broken" in run.stdout


def test_a_strategy_that_imports_the_simulator_breaks_the_contracts(tmp_path):
    """The contracts can fail: a copy of the package whose wall following imports ``vgnav.sim`` breaks both."""
    copy = tmp_path / "vgnav"
    shutil.copytree(_installed_package(), copy, ignore=shutil.ignore_patterns("__pycache__", "*.nb[ic]"))
    strategy = copy / "strategies" / "wall_following.py"
    strategy.write_text(strategy.read_text().replace("from __future__ import annotations\n",
                                                     "from __future__ import annotations\n\nimport vgnav.sim\n", 1))
    run = _lint(pythonpath=tmp_path)
    assert run.returncode != 0
    assert "0 kept, 2 broken" in run.stdout and "vgnav.strategies.wall_following -> vgnav.sim" in run.stdout


def test_numba_is_imported_by_kernel_modules_only():
    plain = [p.relative_to(_installed_package()).as_posix() for p in sorted(_installed_package().rglob("*.py"))
             if not re.search(r"_?kernels?\.py$", p.name)
             and re.search(r"^\s*(import numba|from numba\b)", p.read_text(encoding="utf-8"), re.M)]
    assert plain == []


@pytest.mark.parametrize("module", ["vgnav", "vgnav.vision", "vgnav.interfaces", "vgnav.geometry"])
def test_importing_the_math_loads_no_simulator_navigation_plots_or_numba(module):
    code = (f"import sys, {module}; "
            "print(sorted({m.split('.')[0] if not m.startswith('vgnav.') else '.'.join(m.split('.')[:2]) "
            "for m in sys.modules}))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    for heavy in ("vgnav.sim", "vgnav.navigation", "vgnav.viz", "matplotlib", "numba", "cv2"):
        assert f"'{heavy}'" not in loaded, (module, heavy)
