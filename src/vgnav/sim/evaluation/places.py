"""Places on real homes: coverage, the largest uncovered parts and their likeliest cause, and every place checked
against its point-wise definition (issue 4's figures).

:func:`evaluate`: one map's place model built (:func:`~vgnav.places.build.build_place_model`, the packaged robot),
the free space shrunk by the robot's clearance and what no place covers of it
(:func:`~vgnav.places.cover.uncovered`), its three largest parts each with a diagnosis (:func:`diagnose`), and
each place's agreement with its definition on seeded samples (:func:`~vgnav.places.check.disagreement`: the
disagreeing area as a share of the place's). :func:`map_lines` writes one map's record. Used by
``benchmarks/houseexpo_places.py``.
"""

from __future__ import annotations

import time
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

__all__ = ["diagnose", "evaluate", "map_lines"]


def _near_doorway(model, c) -> str | None:
    for d in model.landmarks.doorways:
        faces = [pt for f in (d.faces or ((d.doorway.post_a, d.doorway.post_b),)) for pt in f]
        opening = shapely.MultiPoint(faces).convex_hull.buffer(0.05)
        if opening.covers(Point(c)):
            return f"inside {d.id}'s opening, between its faces (Pass crosses it; no side's place reaches in)"
        if np.linalg.norm(c - d.doorway.midpoint) < 1.0:
            return (f"beside {d.id}: too close to see both posts under the largest visual angle, "
                    "and the walls there are short or belong to the other room")
    return None


def diagnose(model, part) -> str:
    """Why no place covers ``part``: the likeliest of a few geometric causes, tested in order (a doorway's opening
    or its side, no wall in range, no wall of the least length in its room, a wall nearer than the camera's
    nearest floor, a sliver, an occluded nook)."""
    c = np.asarray(part.representative_point().coords[0])
    wp = model.wall_params
    by_door = _near_doorway(model, c)
    if by_door is not None:
        return by_door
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


def _checks(model, samples: int):
    t = time.perf_counter()
    checks = [disagreement(pid, region, test, window, samples, seed=k)
              for k, (pid, region, test, window) in enumerate(place_definitions(model))]
    return [a for a in checks if a.place_area_m2 > 0 or a.disagreements], time.perf_counter() - t


def evaluate(path: Path, samples: int) -> dict:
    """One map's record: its size, build time (s), what the model holds, the shrunk free and uncovered areas
    (m2), the three largest uncovered parts (area, a point in it, the diagnosis), and the places' agreement with
    their definitions on ``samples`` samples each (the worst place, its disagreeing share in %, the places over
    1 %)."""
    plan = load_floor_plan(path)
    robot = default_robot_config()
    t = time.perf_counter()
    model = build_place_model(plan, robot)
    build_s = time.perf_counter() - t
    shrunk = plan.free_space.buffer(-model.clearance_m)
    gaps = uncovered(shrunk, model.places)
    parts = sorted(getattr(gaps, "geoms", [gaps]), key=lambda g: -g.area)
    parts = [g for g in parts if g.geom_type == "Polygon" and g.area > 1e-4][:3]
    checked, check_s = _checks(model, samples)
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


def map_lines(r: dict) -> list[str]:
    """One map's record as text: the model and coverage, the uncovered parts, the agreement."""
    pct = 100 * r["uncovered_m2"] / r["shrunk_m2"]
    lines = [(f"{r['map']}  {r['vertices']:4d} v  build {r['build_s']:5.1f} s  {r['doorways']} doors "
             f"{r['walls']:3d} walls {r['places']:3d} places {r['gateways']:3d} gateways  shrunk {r['shrunk_m2']:6.1f} m2"
             f"  uncovered {r['uncovered_m2']:.3f} m2 ({pct:.2f} %)")]
    lines += [f"      uncovered part {area:.3f} m2 at {at}: {why}" for area, at, why in r["parts"]]
    place, frac, bad = r["worst"]
    lines.append(f"      agreement: {r['checked']} places x {r['samples']} samples, worst {place} {frac:.3f} % "
                 f"of its area ({bad} samples), over 1 %: {r['over_1pct'] or 'none'}  ({r['check_s']:.0f} s)")
    return lines
