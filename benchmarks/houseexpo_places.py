"""Places on HouseExpo homes: coverage, the largest uncovered parts and their cause, and every place checked
against its point-wise definition (issue 4's figures).

Run: python benchmarks/houseexpo_places.py [SAMPLES] [MAP_ID_PREFIX ...]
Reads the project's test maps and, when it is there, ../shared/maps/houseexpo/. Prints per map: build time,
doorways/walls/places/gateways, shrunk free area, uncovered area (and %), the three largest uncovered parts
with a diagnosis, and the worst place agreement (disagreeing area as % of the place's area).
"""

from __future__ import annotations

import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import LineString, Point

from vgnav.floorplan.loaders import load_floor_plan
from vgnav.floorplan.rooms import room_of
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model
from vgnav.places.check import disagreement, place_definitions
from vgnav.places.cover import uncovered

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


def diagnose(model, part) -> str:
    """Why no place covers ``part``: the likeliest of a few geometric causes, tested in order."""
    c = np.asarray(part.representative_point().coords[0])
    wp = model.wall_params
    for d in model.landmarks.doorways:
        faces = [pt for f in (d.faces or ((d.doorway.post_a, d.doorway.post_b),)) for pt in f]
        opening = shapely.MultiPoint(faces).convex_hull.buffer(0.05)
        if opening.covers(Point(c)):
            return f"inside {d.id}'s opening, between its faces (Pass crosses it; no side's place reaches in)"
        if np.linalg.norm(c - d.doorway.midpoint) < 1.0:
            return (f"beside {d.id}: too close to see both posts under the largest visual angle, "
                    "and the walls there are short or belong to the other room")
    walls = [w for w in model.landmarks.walls if w.length_m >= wp.min_length_m]
    near = [w for w in walls if LineString([w.start, w.end]).distance(Point(c)) <= wp.range_m]
    room = room_of(model.rooms, c) if model.rooms else None
    if not near:
        return "beyond range of every wall"
    in_room = [w for w in near if room is None or room_of(model.rooms, 0.5 * (np.add(w.start, w.end))) is room]
    if not in_room:
        return "its room has no wall of 1 m or more (outline too broken up)"
    close = min(LineString([w.start, w.end]).distance(Point(c)) for w in in_room)
    width = 2 * part.area / max(part.length, 1e-9)  # a strip's width
    if close < wp.near_m + 0.3:
        return f"hugs a wall ({close:.2f} m): the wall is under the camera's nearest floor ({wp.near_m:.2f} m)"
    if width < 0.15:
        return "a sliver along a place's edge (numerical)"
    return "no 1 m piece of any wall in its room seen whole (occluded nook)"


def evaluate(path: Path, samples: int) -> dict:
    plan = load_floor_plan(path)
    robot = default_robot_config()
    t = time.perf_counter()
    model = build_place_model(plan, robot)
    build_s = time.perf_counter() - t
    shrunk = plan.free_space.buffer(-model.clearance_m)
    gaps = uncovered(shrunk, model.places)
    parts = sorted(getattr(gaps, "geoms", [gaps]), key=lambda g: -g.area)
    parts = [g for g in parts if g.geom_type == "Polygon" and g.area > 1e-4][:3]
    t = time.perf_counter()
    checks = [disagreement(pid, region, test, window, samples, seed=k)
              for k, (pid, region, test, window) in enumerate(place_definitions(model))]
    check_s = time.perf_counter() - t
    checked = [a for a in checks if a.place_area_m2 > 0 or a.disagreements]
    worst = max(checked, key=lambda a: a.fraction_of_place)
    return {
        "map": path.stem[:8], "vertices": len(plan.free_space.exterior.coords) - 1, "build_s": build_s,
        "doorways": len(model.landmarks.doorways), "walls": len(model.landmarks.walls), "places": len(model.places),
        "gateways": len(model.gateways), "shrunk_m2": shrunk.area, "uncovered_m2": model.uncovered_area_m2,
        "parts": [(g.area, tuple(round(float(v), 2) for v in g.representative_point().coords[0]), diagnose(model, g))
                  for g in parts],
        "checked": len(checked), "worst": (worst.place, 100 * worst.fraction_of_place, worst.disagreements),
        "over_1pct": [a.place for a in checked if a.fraction_of_place > 0.01], "check_s": check_s,
        "samples": samples,
    }


def main():
    samples = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    prefixes = sys.argv[2:] or TEN
    paths = [p for p in map(find_map, prefixes) if p is not None]
    if not paths:
        print("no maps found: skipped")
        return
    with ProcessPoolExecutor(max_workers=2) as pool:
        for r in pool.map(evaluate, paths, [samples] * len(paths)):
            pct = 100 * r["uncovered_m2"] / r["shrunk_m2"]
            print(f"{r['map']}  {r['vertices']:4d} v  build {r['build_s']:5.1f} s  {r['doorways']} doors "
                  f"{r['walls']:3d} walls {r['places']:3d} places {r['gateways']:3d} gateways  shrunk {r['shrunk_m2']:6.1f} m2"
                  f"  uncovered {r['uncovered_m2']:.3f} m2 ({pct:.2f} %)")
            for area, at, why in r["parts"]:
                print(f"      uncovered part {area:.3f} m2 at {at}: {why}")
            place, frac, bad = r["worst"]
            print(f"      agreement: {r['checked']} places x {r['samples']} samples, worst {place} {frac:.3f} % "
                  f"of its area ({bad} samples), over 1 %: {r['over_1pct'] or 'none'}  ({r['check_s']:.0f} s)",
                  flush=True)


if __name__ == "__main__":
    main()
