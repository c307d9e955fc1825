"""A navigation run as files: the JSON record ``vgnav run --json`` prints, the demo's ``run.json``, and the
``trajectory.csv`` of ``vgnav run --trajectory`` and the demo.

The functions take the run's result duck-typed (anything with ``to_dict()`` and a ``trajectory`` array of
rows ``t (s), x (m), y (m), theta (rad), pan (rad)``, as :class:`~vgnav.sim.navigation.NavigationResult`)
and the floor plan it ran on (its ``name`` and ``digest``), so that files sit below the simulator.
NaN and infinities (a measure a run leaves undefined) become null: the JSON is strict.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from vgnav.io.outputs import atomic_output

__all__ = ["json_safe", "run_to_mapping", "trajectory_rows", "trajectory_csv", "write_run_json",
           "write_trajectory_csv"]

TRAJECTORY_HEADER = "t_s,x_m,y_m,theta_deg,pan_deg"


def json_safe(value):
    """``value`` with NaN and infinities as None (JSON null), in dicts, lists and tuples too."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def run_to_mapping(result, plan) -> dict:
    """The record of a run on the floor plan ``plan``: ``map``, ``map_sha256``, then ``result.to_dict()``."""
    return json_safe({"map": plan.name, "map_sha256": plan.digest, **result.to_dict()})


def write_run_json(result, path: str | Path, argument: str | None = None) -> None:
    """Write ``result.to_dict()`` to ``path`` as JSON (indent 1), whole or not at all
    (:func:`~vgnav.io.outputs.atomic_output`; ``argument`` names the path in an error)."""
    with atomic_output(path, argument) as tmp:
        tmp.write_text(json.dumps(json_safe(result.to_dict()), indent=1))


def trajectory_rows(trajectory) -> list[list[float]]:
    """``[t (s), x (m), y (m), theta (deg), pan (deg)]`` rows, rounded, of a trajectory in radians."""
    return [[round(t, 4), round(x, 5), round(y, 5), round(math.degrees(th), 4), round(math.degrees(pan), 4)]
            for t, x, y, th, pan in trajectory.tolist()]


def trajectory_csv(trajectory) -> str:
    """The CSV text of :func:`trajectory_rows`: a header line, then one line a frame."""
    rows = [TRAJECTORY_HEADER] + [",".join(f"{v:.6g}" for v in row) for row in trajectory_rows(trajectory)]
    return "\n".join(rows) + "\n"


def write_trajectory_csv(trajectory, path: str | Path, argument: str | None = None) -> None:
    """Write :func:`trajectory_csv` to ``path``, whole or not at all (``argument`` names the path in an error)."""
    with atomic_output(path, argument) as tmp:
        tmp.write_text(trajectory_csv(trajectory))
