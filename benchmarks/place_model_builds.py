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
log vertices and on log area). The measurements are :mod:`vgnav.bench.map_builds`.

Run: python benchmarks/place_model_builds.py [--pairs 8] [--timeout 300] [--maps PREFIX ...] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from vgnav.bench.map_builds import growth_lines, map_rows, shared_maps, table_lines

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"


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
    maps = shared_maps(SHARED)
    if args.maps:
        maps = [m for m in maps if any(m.name.startswith(p) for p in args.maps)]
    rows = []
    for row in map_rows(maps, args.pairs, args.timeout):
        rows.append(row)
        print(json.dumps({k: v for k, v in row.items() if k != "no_plan"}), flush=True)
        for line in row.get("no_plan", []):
            print("   no plan:", line, flush=True)
    print("\n".join(table_lines(rows) + growth_lines(rows)))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
