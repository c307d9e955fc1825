"""Places on HouseExpo homes: coverage, the largest uncovered parts and their cause, and every place checked
against its point-wise definition (issue 4's figures).

Run: python benchmarks/houseexpo_places.py [SAMPLES] [MAP_ID_PREFIX ...]
Reads the project's test maps and, when it is there, ../shared/maps/houseexpo/. Prints per map: build time,
doorways/walls/places/gateways, shrunk free area, uncovered area (and %), the three largest uncovered parts
with a diagnosis, and the worst place agreement (disagreeing area as % of the place's area). The study is
:mod:`vgnav.sim.evaluation.places`.
"""

from __future__ import annotations

import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from vgnav.sim.evaluation.places import evaluate, map_lines

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [ROOT / "tests" / "data" / "maps", ROOT.parent / "shared" / "maps" / "houseexpo"]
# the ten homes of issue 4's figures: the small and medium ones (a13f74d4 and 0a1b29db are the two plotted)
TEN = ["0004d52d", "0786ca70", "0a1b29db", "1ee1491a", "49a664d9", "51891573", "604846b5", "616b8b90",
       "9ce9ab50", "a13f74d4"]


def find_map(prefix: str) -> Path | None:
    for folder in SOURCES:
        hits = sorted(folder.glob(f"{prefix}*.json")) if folder.is_dir() else []
        if hits:
            return hits[0]
    return None


def main():
    samples = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    prefixes = sys.argv[2:] or TEN
    paths = [p for p in map(find_map, prefixes) if p is not None]
    if not paths:
        print("no maps found: skipped")
        return
    with ProcessPoolExecutor(max_workers=2) as pool:
        for r in pool.map(evaluate, paths, [samples] * len(paths)):
            print("\n".join(map_lines(r)), flush=True)


if __name__ == "__main__":
    main()
