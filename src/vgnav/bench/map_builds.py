"""Place model build times and connectivity on every shared map (issue 11, items 2 and 4;
``benchmarks/place_model_builds.py``).

Each map (:func:`shared_maps`: the HouseExpo homes, the TurtleBot3 sandbox and the 0.05 m grid of the largest
home) in a fresh process (:func:`map_rows`, :func:`map_row` there): the time to load it and to build its place
model (:func:`vgnav.places.build.build_place_model`, the packaged robot), and what it holds: vertices, free
area, places, gateways, doorways, walls, odometry moves, fix nodes, the weakly connected parts of the place
graph, the strongly connected parts its places fall into, the connected parts (1 m2 or more) of the free space
shrunk by the robot's radius, and the uncovered area. With ``pairs`` K it also draws K points (seeded by the
map's name) in the free space shrunk by the robot's clearance and plans between every ordered pair in one part
(:func:`_plans`, as ``vgnav run`` plans). :func:`table_lines` and :func:`growth_lines` write the table and how
the build time grows with the map's size (:func:`vgnav.bench.builds.growth_exponent` on vertices and on area).
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np

from vgnav.bench.builds import growth_exponent

__all__ = ["COLUMNS", "growth_lines", "map_row", "map_rows", "shared_maps", "table_lines"]

CHILD = ("import sys, time; t0 = time.perf_counter(); from vgnav.bench.map_builds import map_row; import json; "
         "print(json.dumps(map_row(sys.argv[1], int(sys.argv[2]), t0)))")
COLUMNS = ["vertices", "area_m2", "build_s", "places", "gateways", "doors", "walls", "odometry_edges", "fixes",
           "graph_parts", "place_sccs", "free_parts", "uncovered_m2", "plans", "pairs"]


def shared_maps(shared: Path) -> list[Path]:
    """The homes of ``shared``/houseexpo (by name) and the two grids of ``shared``/map_server that are there."""
    homes = sorted(p for p in (shared / "houseexpo").glob("*.json") if p.name != "INDEX.json")
    grids = [shared / "map_server" / n for n in ("tb3_sandbox.yaml", "houseexpo_1eb932a2.yaml")]
    return homes + [g for g in grids if g.is_file()]


def _plans(plan, model, robot, parts, k: int) -> dict:
    """``k`` seeded points in the free space shrunk by the clearance, planned between in every ordered pair in
    one free part: the pairs, the plans, and each pair without one with the planner's message."""
    import shapely

    from vgnav.geometry.roadmap import VisibilityRoadmap
    from vgnav.geometry.sampling import uniform_points_in
    from vgnav.navigation.params import NavigationParams
    from vgnav.navigation.planner import fix_sight
    from vgnav.places.planning import plan_route
    from vgnav.sim.world import World

    G = model.graph
    region = plan.free_space.buffer(-robot.base.clearance_m)
    rng = np.random.default_rng(zlib.crc32(plan.name.encode()))
    points = uniform_points_in(region, k, rng)
    part = [next((i for i, g in enumerate(parts) if g.covers(shapely.Point(p))), -1) for p in points]
    roadmap = VisibilityRoadmap(G.graph["drive_region"])
    sight = fix_sight(World(plan, landmarks=model.landmarks), robot)  # the fixes the last stretch has, as vgnav run plans
    ok, missing = 0, []
    for i, a in enumerate(points):
        for j, b in enumerate(points):
            if i == j or part[i] != part[j] or part[i] < 0:
                continue
            try:
                plan_route(G, a, f"{b[0]:.3f},{b[1]:.3f}", roadmap=roadmap,
                           max_odometry_m=robot.strategies.odometry_move_m, strategies=robot.strategies,
                           fix_sight=sight, max_along_m=NavigationParams.max_odometry_along_m)
                ok += 1
            except Exception as err:
                missing.append(f"({a[0]:.2f}, {a[1]:.2f}) -> ({b[0]:.2f}, {b[1]:.2f}): {err}")
    return dict(pairs=ok + len(missing), plans=ok, no_plan=missing)


def map_row(source: str, k: int, t0: float) -> dict:
    """One map's row (what the process started at ``t0`` measured: its load time includes its imports)."""
    import networkx as nx

    from vgnav.floorplan import load_floor_plan
    from vgnav.io import default_robot_config
    from vgnav.places.build import build_place_model

    robot = default_robot_config()
    plan = load_floor_plan(source)
    t1 = time.perf_counter()
    model = build_place_model(plan, robot)
    t2 = time.perf_counter()
    F, G = plan.free_space, model.graph
    places = [n for n, d in G.nodes(data=True) if d["kind"] == "place"]
    mapping = nx.condensation(G).graph["mapping"]
    shrunk = F.buffer(-robot.base.radius_m)
    parts = [g for g in getattr(shrunk, "geoms", [shrunk]) if g.area >= 1.0]
    row = dict(map=plan.name, vertices=sum(len(r.coords) - 1 for r in [F.exterior, *F.interiors]),
               area_m2=round(F.area, 1), load_s=round(t1 - t0, 2), build_s=round(t2 - t1, 2), places=len(places),
               gateways=len(model.gateways), doors=len(model.landmarks.doorways), walls=len(model.landmarks.walls),
               odometry_edges=sum(1 for *_, e in G.edges(data=True) if e.get("strategy") == "odometry"),
               fixes=sum(1 for _, d in G.nodes(data=True) if d["kind"] == "fix"),
               graph_parts=nx.number_weakly_connected_components(G), place_sccs=len({mapping[n] for n in places}),
               free_parts=len(parts), uncovered_m2=round(model.uncovered_area_m2, 2))
    if k:
        row.update(_plans(plan, model, robot, parts, k))
    return row


def map_rows(maps, pairs: int, timeout_s: float):
    """Each of ``maps``' rows, from a fresh process each (``timeout_s``); a failed one is its error."""
    for m in maps:
        try:
            r = subprocess.run([sys.executable, "-c", CHILD, str(m), str(pairs)], capture_output=True,
                               text=True, timeout=timeout_s, check=False)
            row = json.loads(r.stdout.strip().splitlines()[-1]) if r.returncode == 0 else \
                {"map": m.stem, "error": (r.stderr.strip().splitlines() or ["?"])[-1]}
        except subprocess.TimeoutExpired:
            row = {"map": m.stem, "error": f"timed out after {timeout_s:g} s"}
        yield row


def table_lines(rows) -> list[str]:
    lines = ["\n| map | " + " | ".join(COLUMNS) + " |", "|" + "---|" * (len(COLUMNS) + 1)]
    return lines + [f"| {r['map'][:12]} | " + " | ".join(str(r.get(c, r.get("error", ""))) for c in COLUMNS) + " |"
                    for r in rows]


def growth_lines(rows) -> list[str]:
    """The build time's growth exponents (three maps or more), the slowest and total, the plans' count."""
    good = [r for r in rows if "build_s" in r]
    lines = []
    if len(good) >= 3:
        for key in ("vertices", "area_m2"):
            slope = growth_exponent([r[key] for r in good], [r["build_s"] for r in good])
            slope = float("nan") if slope is None else slope
            lines.append(f"build time ~ {key}^{slope:.2f} (least squares on logs, {len(good)} maps)")
        lines.append(f"slowest: {max(good, key=lambda r: r['build_s'])['map'][:12]} "
                     f"{max(r['build_s'] for r in good):.1f} s; total {sum(r['build_s'] for r in good):.1f} s")
    if any("pairs" in r for r in good):
        lines.append(f"plans both ways: {sum(r['plans'] for r in good)} of {sum(r['pairs'] for r in good)} "
                     "ordered pairs")
    return lines
