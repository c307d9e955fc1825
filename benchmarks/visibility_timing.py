"""Time visibility_polygon on the shared HouseExpo maps (when ../shared/maps is there) and check it on samples.

Run: python benchmarks/visibility_timing.py [QUERIES_PER_MAP]
Prints per map: vertices, ms per query, and disagreements with brute-force segment tests.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from shapely.geometry import LineString, Point

from vgnav.floorplan.loaders import load_floor_plan
from vgnav.places import visibility_polygon

MAPS = Path(__file__).resolve().parents[2] / "shared" / "maps" / "houseexpo"


def main():
    q = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    if not MAPS.is_dir():
        print(f"no maps at {MAPS}: skipped")
        return
    rng = np.random.default_rng(0)
    for f in sorted(MAPS.glob("*.json")):
        if f.name == "INDEX.json":
            continue
        F = load_floor_plan(f).free_space
        x0, y0, x1, y1 = F.bounds
        pts = []
        while len(pts) < q + 200:
            p = rng.uniform([x0, y0], [x1, y1])
            if F.contains(Point(p)):
                pts.append(p)
        t = time.perf_counter()
        polys = [visibility_polygon(F, o) for o in pts[:q]]
        ms = 1000 * (time.perf_counter() - t) / q
        bad = sum(F.covers(LineString([pts[0], s])) != polys[0].covers(Point(s))
                  for s in pts[q:] if polys[0].boundary.distance(Point(s)) > 1e-3)
        print(f"{f.stem[:8]}  {len(F.exterior.coords):5d} vertices  {ms:7.1f} ms/query  disagreements {bad}")


if __name__ == "__main__":
    main()
