"""Benchmark 5: building the place model as maps grow (issue 15).

The HouseExpo homes by vertex count, and floors of 1 to 64 copies of the default office tiled into one
(:func:`~vgnav.floorplan.tiling.tiled_floor`): each built once in a fresh Python process (``build_place_model``
on the default robot), its wall time and peak memory (the process's resident set's high-water mark during the
build, reset when it starts where Linux allows, less the resident set before it) read there. The growth exponent is the slope of log(time) on log(size) (vertices
for the homes, copies for the tiled floors), least squares.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from vgnav.bench.timing import Timing

__all__ = ["build_benchmark", "growth_exponent", "planning_queries"]

CHILD = r"""
import json, resource, sys, time
from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.tiling import tiled_floor
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model
kind, arg = sys.argv[1], sys.argv[2]
plan = tiled_floor(load_floor_plan("default"), int(arg)) if kind == "tiled" else load_floor_plan(arg)
robot = default_robot_config()
def status_kb(key):
    try:
        for row in open("/proc/self/status"):
            if row.startswith(key + ":"):
                return int(row.split()[1])
    except OSError:
        return None
try:  # the high-water mark reset (Linux), so that the imports' own peak does not hide the build's
    open("/proc/self/clear_refs", "w").write("5")
    before = status_kb("VmRSS")
except OSError:
    before = None
if before is None:
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t = time.perf_counter()
model = build_place_model(plan, robot)
seconds = time.perf_counter() - t
peak = status_kb("VmHWM") if status_kb("VmRSS") is not None else None
peak = peak if peak is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
fs = plan.free_space
vertices = len(fs.exterior.coords) - 1 + sum(len(h.coords) - 1 for h in fs.interiors)
out = {"seconds": seconds, "peak_mb": (peak - before) / 1024, "vertices": vertices,
       "places": len(model.places), "nodes": model.graph.number_of_nodes()}
queries = int(sys.argv[3])
if queries:  # planning on the model: the roadmap (the map's preprocessing) once, then seeded queries
    from vgnav.navigation.planner import stretch_roadmap
    from vgnav.sim.setup import navigation_setup
    nav = navigation_setup(plan, robot, graph=model.graph)
    t = time.perf_counter()
    stretch_roadmap(nav.robot_map, nav.robot)
    out["roadmap_s"] = time.perf_counter() - t
    from vgnav.bench.builds import planning_queries
    times, planned = [], 0
    for s, g in planning_queries(model.graph, queries):
        t = time.perf_counter()
        try:
            nav.plan_route(s, f"{g[0]:.3f},{g[1]:.3f}")
            planned += 1
        except Exception:
            pass
        times.append(time.perf_counter() - t)
    out.update(plan_s=times, planned=planned)
print(json.dumps(out))
"""


def planning_queries(graph, n: int, seed: int = 0) -> list[tuple[np.ndarray, np.ndarray]]:
    """``n`` seeded planning queries on a place graph: each a start and a goal point (2,) drawn uniform in two
    places picked at random (the start's place first)."""
    from vgnav.geometry.sampling import uniform_point_in

    places = [d["polygon"] for _, d in graph.nodes(data=True) if d["kind"] == "place"]
    rng = np.random.default_rng(seed)

    def inside() -> np.ndarray:  # a place picked at random, then a point of it
        return uniform_point_in(places[rng.integers(len(places))], rng)
    return [(inside(), inside()) for _ in range(n)]


def _build(kind: str, arg: str, timeout_s: float, queries: int = 0) -> dict:
    try:
        r = subprocess.run([sys.executable, "-c", CHILD, kind, arg, str(queries)], capture_output=True, text=True,
                           timeout=timeout_s, check=False)
    except subprocess.TimeoutExpired:
        return {"error": f"no answer within {timeout_s:.0f} s"}
    if r.returncode != 0:
        return {"error": " | ".join(r.stderr.strip().splitlines()[-2:])}
    return json.loads(r.stdout.strip().splitlines()[-1])


def growth_exponent(sizes, seconds) -> float | None:
    """The slope of log(seconds) on log(sizes), least squares (None for fewer than two sizes)."""
    x, y = np.log(np.asarray(sizes, float)), np.log(np.asarray(seconds, float))
    if len(x) < 2 or np.ptp(x) == 0:
        return None
    return float(np.polyfit(x, y, 1)[0])


def build_benchmark(homes: list[tuple[str, str]], copies: list[int], timeout_s: float = 1800.0,
                    queries: int = 5) -> dict:
    """Builds of ``homes`` ((name, file)) and of tiled offices of each of ``copies``, with the two exponents;
    on each tiled floor then ``queries`` seeded planning queries (benchmark 6: from a point of one place to a
    pose in another, drawn at random; the last stretch's roadmap built first and timed on its own)."""
    rows = [{"map": name, "kind": "home", **_build("home", path, timeout_s)} for name, path in homes]
    rows += [{"map": f"office x {n}", "kind": "tiled", "copies": n, **_build("tiled", str(n), timeout_s, queries)}
             for n in copies]
    for r in rows:
        if "plan_s" in r:
            r["plan"] = Timing.of(r.pop("plan_s")).to_dict()
    ok = [r for r in rows if "seconds" in r]
    home = [r for r in ok if r["kind"] == "home"]
    tiled = [r for r in ok if r["kind"] == "tiled"]
    return {"rows": rows,
            "homes_exponent": growth_exponent([r["vertices"] for r in home], [r["seconds"] for r in home]),
            "tiled_exponent": growth_exponent([r["copies"] for r in tiled], [r["seconds"] for r in tiled]),
            "largest_home_s": max((r["seconds"] for r in home if r["vertices"] == max(h["vertices"] for h in home)),
                                  default=None)}
