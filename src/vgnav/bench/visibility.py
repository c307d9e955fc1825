"""Benchmark 1: visibility polygons on HouseExpo homes, vgnav against VisiLibity1 (issue 15).

The same free space (outer ring counter-clockwise, holes clockwise, as VisiLibity1 wants them) and the same
observers (``observers`` a map, uniform in free space from a seeded generator, one more for the warm-up), each
query timed once. Agreement is the area of the symmetric difference of the two polygons: within 1e-6 of the
polygon's area for at least 99 % of the observers and within 1e-4 m2 for all. The speed ratio is the peer's
median time over vgnav's (above 1: vgnav faster); VisiLibity1's environment, built once a map, is timed
apart.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Point, Polygon
from shapely.geometry.polygon import orient

from vgnav.bench.peers import PEERS, PeerError, run_worker
from vgnav.bench.timing import Timing, time_each
from vgnav.places.visibility import visibility_polygon

EPSILON = 1e-7  # VisiLibity1's robustness constant (m)
RELATIVE_TOL, ABSOLUTE_TOL_M2 = 1e-6, 1e-4
AGREE_SHARE = 0.99

__all__ = ["visibility_benchmark", "observers_in"]


def observers_in(free: Polygon, n: int, seed: int, clearance_m: float = 1e-3) -> np.ndarray:
    """``n`` points (n, 2) uniform in ``free`` at least ``clearance_m`` from its boundary, seeded."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = free.bounds
    inner = free.buffer(-clearance_m)
    out = []
    while len(out) < n:
        p = rng.uniform([x0, y0], [x1, y1], size=(max(8, 2 * n), 2))
        out += [q for q in p if inner.contains(Point(q))]
    return np.array(out[:n])


def _rings(free: Polygon) -> tuple[list, list]:
    f = orient(free, 1.0)
    return ([list(c) for c in np.asarray(f.exterior.coords)[:-1]],
            [[list(c) for c in np.asarray(h.coords)[:-1]] for h in f.interiors])


def _disagreement(mine: Polygon, theirs: list) -> tuple[float, float]:
    """The symmetric difference's area (m2) and vgnav's polygon's area."""
    other = Polygon(theirs)
    if not other.is_valid:
        other = shapely.make_valid(other)
    return float(mine.symmetric_difference(other).area), float(mine.area)


ARBITER_SAMPLES = 2000


def _arbitrate(free: Polygon, observer, mine: Polygon, theirs: list, difference_m2: float) -> dict:
    """Where the two polygons disagree beyond the tolerance, which is right: of ``ARBITER_SAMPLES`` points
    uniform in free space (seeded), more than 1 mm from either polygon's boundary, how many each polygon
    classifies otherwise than the segment test (seen when the segment from the observer stays in free space)."""
    from shapely.geometry import LineString

    other = Polygon(theirs)
    rng = np.random.default_rng(1)
    x0, y0, x1, y1 = free.bounds
    wrong, n = [0, 0], 0
    while n < ARBITER_SAMPLES:
        q = rng.uniform([x0, y0], [x1, y1])
        pt = Point(q)
        if not free.contains(pt) or min(mine.boundary.distance(pt), other.boundary.distance(pt)) < 1e-3:
            continue
        n += 1
        seen = free.covers(LineString([observer, q]))
        wrong[0] += mine.covers(pt) != seen
        wrong[1] += other.covers(pt) != seen
    return {"observer": [float(observer[0]), float(observer[1])], "difference_m2": difference_m2,
            "samples": n, "vgnav_wrong": wrong[0], "peer_wrong": wrong[1]}


def visibility_benchmark(maps: list[tuple[str, Polygon]], observers: int, root: Path, seed: int = 0) -> dict:
    """The benchmark on ``maps`` (name, free space), with VisiLibity1 from its environment under ``root`` when
    it is there: per map the vertices, vgnav's and the peer's :class:`~vgnav.bench.timing.Timing`, the ratio
    and the agreement; the summary's geometric-mean ratio and the targets."""
    rows, jobs, timed_of = [], [], {}
    for k, (name, free) in enumerate(maps):
        pts = observers_in(free, observers + 1, seed + k)
        warm, timed = pts[:1], pts[1:]
        polys, t = time_each(lambda p, f=free: visibility_polygon(f, p), list(timed), list(warm))
        outer, holes = _rings(free)
        vertices = len(outer) + sum(len(h) for h in holes)
        rows.append({"map": name, "vertices": vertices, "vgnav": t.to_dict(), "_polys": polys})
        timed_of[name] = timed
        jobs.append({"name": name, "outer": outer, "holes": holes, "warmup": warm.tolist(),
                     "observers": timed.tolist()})
    peer = PEERS["visilibity"]
    python = peer.python(root)
    status = "not installed" if python is None else None
    answers = {}
    if python is not None:
        try:
            answers = {a["name"]: a for a in run_worker(python, "visilibity_worker",
                                                       {"epsilon": EPSILON, "maps": jobs})["maps"]}
        except PeerError as err:
            status = f"failed: {err}"
    ratios = []
    for row in rows:
        polys = row.pop("_polys")
        a = answers.get(row["map"])
        if a is None:
            continue
        pt = Timing.of(a["seconds"])
        row["visilibity"] = {**pt.to_dict(), "environment_s": a["build_s"], "valid": a["valid"]}
        row["ratio"] = pt.median_s / row["vgnav"]["median_s"]
        ratios.append(row["ratio"])
        diffs = [_disagreement(p, q) for p, q in zip(polys, a["polygons"])]
        row["agree"] = sum(d <= RELATIVE_TOL * max(area, 1e-300) for d, area in diffs)
        row["observers"] = len(diffs)
        row["max_difference_m2"] = max(d for d, _ in diffs)
        free = dict(maps)[row["map"]]
        row["disagreements"] = [_arbitrate(free, timed_of[row["map"]][i], polys[i], a["polygons"][i], d)
                                for i, (d, _) in enumerate(diffs) if d > ABSOLUTE_TOL_M2]
    summary = {"peer": peer.title, "peer_status": status or "ran"}
    if ratios:
        big = [r["ratio"] for r in rows if "ratio" in r and r["vertices"] >= 200]
        done = [r for r in rows if "ratio" in r]
        share = sum(r["agree"] for r in done) / sum(r["observers"] for r in done)
        worst = max(r["max_difference_m2"] for r in done)
        summary.update(geometric_mean_ratio=float(math.exp(np.mean(np.log(ratios)))),
                       min_ratio_200_vertices=float(min(big)) if big else None, agree_share=share,
                       max_difference_m2=worst,
                       agreement_met=share >= AGREE_SHARE and worst <= ABSOLUTE_TOL_M2)
        summary["speed_met"] = summary["geometric_mean_ratio"] >= 1 and (not big or min(big) >= 1)
    return {"rows": rows, "summary": summary}
