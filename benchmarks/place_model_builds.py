"""Place model build times and connectivity on every shared map (issue 11, items 2 and 4).

For each HouseExpo home of ``../shared/maps/houseexpo``, the TurtleBot3 sandbox and the 0.05 m grid of the
largest home (``../shared/maps/map_server``), when ``../shared/maps`` is there (skipped with a message
otherwise), in a fresh process each (``--timeout`` seconds, default 300): the time to load the map and to
build its place model (:func:`vgnav.places.build.build_place_model`, the packaged robot), and what it holds:
vertices, free area, places, gateways, doorways, walls, odometry moves, fix nodes, the weakly connected parts
of the place graph, the strongly connected parts its places fall into, the connected parts (1 m2 or more) of
the free space shrunk by the robot's radius, and the uncovered area. With ``--pairs K`` (default 8) it also
draws K points per map (seeded by the map's name) in the free space shrunk by the robot's clearance (radius +
safety margin; nearer a wall the safety monitor stops the robot at once) and plans between every ordered
pair in one part (:func:`vgnav.places.planning.plan_route`, with the fixes the map offers the last stretch, as
``vgnav run`` plans): ``plans`` counts those with a plan, and every pair without one is printed with the
planner's message.

At the end: the table, and how the build time grows with the map's size (least-squares slope of log time on
log vertices and on log area).

Run: python benchmarks/place_model_builds.py [--pairs 8] [--timeout 300] [--maps PREFIX ...] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"

CHILD = r'''
import json, sys, time, zlib
t0 = time.perf_counter()
import networkx as nx
import numpy as np
import shapely
from vgnav.floorplan import load_floor_plan
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model
from vgnav.places.planning import plan_route
from vgnav.navigation.params import NavigationParams
from vgnav.navigation.planner import fix_sight
from vgnav.sim.world import World
source, k = sys.argv[1], int(sys.argv[2])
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
    region = F.buffer(-robot.base.clearance_m)
    rng = np.random.default_rng(zlib.crc32(plan.name.encode()))
    x0, y0, x1, y1 = region.bounds
    points = []
    while len(points) < k:
        p = rng.uniform([x0, y0], [x1, y1])
        if shapely.contains_xy(region, *p):
            points.append(p)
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
    row.update(pairs=ok + len(missing), plans=ok, no_plan=missing)
print(json.dumps(row))
'''


def shared_maps() -> list[Path]:
    homes = sorted(p for p in (SHARED / "houseexpo").glob("*.json") if p.name != "INDEX.json")
    grids = [SHARED / "map_server" / n for n in ("tb3_sandbox.yaml", "houseexpo_1eb932a2.yaml")]
    return homes + [g for g in grids if g.is_file()]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=8, help="points per map planned between (0: none)")
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--maps", nargs="*", default=None, help="the first characters of shared maps' names")
    ap.add_argument("--json", default=None, help="write the rows here")
    args = ap.parse_args()
    if not SHARED.is_dir():
        print(f"skipped: no shared maps at {SHARED}")
        return 0
    maps = shared_maps()
    if args.maps:
        maps = [m for m in maps if any(m.name.startswith(p) for p in args.maps)]
    rows = []
    for m in maps:
        try:
            r = subprocess.run([sys.executable, "-c", CHILD, str(m), str(args.pairs)], capture_output=True,
                               text=True, timeout=args.timeout)
            row = json.loads(r.stdout.strip().splitlines()[-1]) if r.returncode == 0 else \
                {"map": m.stem, "error": (r.stderr.strip().splitlines() or ["?"])[-1]}
        except subprocess.TimeoutExpired:
            row = {"map": m.stem, "error": f"timed out after {args.timeout:g} s"}
        rows.append(row)
        print(json.dumps({k: v for k, v in row.items() if k != "no_plan"}), flush=True)
        for line in row.get("no_plan", []):
            print("   no plan:", line, flush=True)
    cols = ["vertices", "area_m2", "build_s", "places", "gateways", "doors", "walls", "odometry_edges", "fixes",
            "graph_parts", "place_sccs", "free_parts", "uncovered_m2", "plans", "pairs"]
    print("\n| map | " + " | ".join(cols) + " |")
    print("|" + "---|" * (len(cols) + 1))
    for r in rows:
        print(f"| {r['map'][:12]} | " + " | ".join(str(r.get(c, r.get("error", ""))) for c in cols) + " |")
    good = [r for r in rows if "build_s" in r]
    if len(good) >= 3:
        t = np.log([r["build_s"] for r in good])
        for key in ("vertices", "area_m2"):
            x = np.log([r[key] for r in good])
            slope = np.polyfit(x, t, 1)[0]
            print(f"build time ~ {key}^{slope:.2f} (least squares on logs, {len(good)} maps)")
        print(f"slowest: {max(good, key=lambda r: r['build_s'])['map'][:12]} "
              f"{max(r['build_s'] for r in good):.1f} s; total {sum(r['build_s'] for r in good):.1f} s")
    if any("pairs" in r for r in good):
        print(f"plans both ways: {sum(r['plans'] for r in good)} of {sum(r['pairs'] for r in good)} ordered pairs")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
