"""The peers, each in its own virtual environment, run through a subprocess.

A peer's environment is ``PEERS_DIR/NAME`` (``NAME`` as in :data:`PEERS`), ``PEERS_DIR`` given by
``--peers``, else the ``VGNAV_PEERS`` environment variable, else ``~/.cache/vgnav/peers``. vgnav never
installs one (the README says how to make them). A peer's worker is a script of :mod:`vgnav.bench.workers`
run by the peer environment's Python on a JSON job file, writing a JSON answer file: the peer's packages
never meet vgnav's (the Machine Vision Toolbox pins GUI builds of OpenCV that would replace vgnav's headless
one).
"""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Peer", "PEERS", "peers_dir", "PeerError", "run_worker"]

WORKERS = Path(__file__).with_name("workers")


@dataclass(frozen=True)
class Peer:
    """A peer: its environment's directory name, what it is, the distribution whose version is reported, and
    how to make its environment."""

    name: str
    title: str
    distribution: str
    install: str

    def python(self, root: Path) -> Path | None:
        """The environment's Python under ``root``, or None when it is not there."""
        for rel in ("bin/python", "Scripts/python.exe"):
            p = root / self.name / rel
            if p.exists():
                return p
        return None

    def version(self, python: Path) -> str | None:
        """The installed version of the peer's distribution in that environment (None: not installed)."""
        code = f"import importlib.metadata as m; print(m.version({self.distribution!r}))"
        try:
            r = subprocess.run([str(python), "-c", code], capture_output=True, text=True, timeout=60, check=False)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return r.stdout.strip() or None if r.returncode == 0 else None


PEERS = {
    "visilibity": Peer("visilibity", "VisiLibity1", "visilibity",
                       "python3 -m venv DIR/visilibity && . DIR/visilibity/bin/activate && "
                       "pip install swig setuptools wheel && pip install --no-build-isolation visilibity"),
    "mvtb": Peer("mvtb", "Machine Vision Toolbox for Python", "machinevision-toolbox-python",
                 "python3 -m venv DIR/mvtb && DIR/mvtb/bin/pip install machinevision-toolbox-python"),
    "ir-sim": Peer("ir-sim", "ir-sim", "ir-sim", "python3 -m venv DIR/ir-sim && DIR/ir-sim/bin/pip install ir-sim"),
}


def peers_dir(given: str | None = None) -> Path:
    """Where the peers' environments are: ``given``, else ``$VGNAV_PEERS``, else ``~/.cache/vgnav/peers``."""
    if given:
        return Path(given).expanduser()
    if os.environ.get("VGNAV_PEERS"):
        return Path(os.environ["VGNAV_PEERS"]).expanduser()
    return Path.home() / ".cache" / "vgnav" / "peers"


class PeerError(RuntimeError):
    """A peer's worker failed: the message ends with the tail of what it wrote on stderr."""


def run_worker(python: Path, worker: str, job: dict, timeout_s: float = 1800.0) -> dict:
    """Run ``workers/WORKER.py`` with ``python`` on ``job``; its JSON answer."""
    script = WORKERS / f"{worker}.py"
    with tempfile.TemporaryDirectory(prefix="vgnav-bench-") as tmp:
        job_file, out_file = Path(tmp) / "job.json", Path(tmp) / "answer.json"
        job_file.write_text(json.dumps(job))
        try:
            r = subprocess.run([str(python), str(script), str(job_file), str(out_file)], capture_output=True,
                               text=True, timeout=timeout_s, check=False)
        except subprocess.TimeoutExpired as err:
            raise PeerError(f"{worker}: no answer within {timeout_s:.0f} s") from err
        if r.returncode != 0 or not out_file.exists():
            tail = " | ".join(r.stderr.strip().splitlines()[-3:])
            raise PeerError(f"{worker} exited with status {r.returncode}: {tail}")
        return json.loads(out_file.read_text())
