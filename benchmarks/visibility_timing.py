"""Time visibility_polygon on the shared HouseExpo maps (when ../shared/maps is there) and check it on samples.

Run: python benchmarks/visibility_timing.py [QUERIES_PER_MAP]
Prints per map: vertices, ms per query, and disagreements with brute-force segment tests
(:mod:`vgnav.bench.visibility_check`).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from vgnav.bench.visibility_check import map_line, time_and_check
from vgnav.floorplan.loaders import load_floor_plan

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
        free = load_floor_plan(f).free_space
        print(map_line(f.stem, free, *time_and_check(free, q, rng)))


if __name__ == "__main__":
    main()
