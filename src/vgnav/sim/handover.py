"""Hand-over success: how often a strategy edge works from the poses it is offered from (issue 11, item 3).

The planner offers a strategy edge from every position of its source
place (where the previous strategy ended, or the start), with any
heading. This module measures that promise in the simulator. For a map
and each of its door and wall strategy edges, one *run set* per
``(place, task text)`` (the edges of one strategy to the gateways it may
end in are one run set: they run the same task from the same place):

* ``n`` hand-over poses are drawn from a generator seeded
  ``[crc32(map name), edge index]`` (:func:`sample_poses`): positions
  uniform in the source place (rejection from its bounds), heading
  uniform in [-pi, pi). The edge index is the run set's position in
  :func:`edge_run_sets` (sorted by place, then text), so a subset of edges
  runs exactly the poses the full run does.
* from each pose the edge's task runs as the executor runs a plan step
  (:class:`~vgnav.navigation.runs.Runs` and
  :class:`~vgnav.navigation.runs.EdgeRunner` on a fresh simulated
  body, :class:`~vgnav.sim.geometric_sensor.GeometricSensor` on the
  :class:`~vgnav.sim.world.World` of the model's landmarks, the robot's map of the same,
  :class:`~vgnav.navigation.params.NavigationParams` defaults: 240 s of
  simulated time per strategy, 0.05 m safety margin), with ``RUN_NOISE_PX``
  of pixel noise on the odd-numbered poses and none on the even ones, the
  sensor seeded ``[crc32(map name), edge index, pose index, 1]``.
* a run *succeeds* when the strategy ends in success and the robot's disc
  never touched a wall. Its record (:func:`run_edge`) keeps the failure
  reason (the strategy's: ``features_lost``, ``too_close``,
  ``not_converging``, ``timeout``, ...; ``contact`` for a success that touched),
  how far the true final position is from the edge's ``end`` and whether
  it lies in a place the edge hands over to, and what the pose was like:
  its distance to the landmark, the landmark's bearing from the heading
  (``facing away`` beyond 90 degrees), its distance to the place's edge
  and its clearance (disc to wall).

:func:`measured_p_success` reduces the records to each run set's success
fraction and :func:`annotate_graph` writes it on the edges as
``p_success`` (with ``p_success_runs``, the runs it was measured on),
which :func:`vgnav.places.planning.strategy_cost` reads.
:func:`summarize_runs`, :func:`pose_kind_lines` and :func:`summary_lines`
reduce records to text. Used by ``benchmarks/handover_success.py`` and
``tests/test_handover_success.py``.
"""

from __future__ import annotations

import math
import time
import zlib
from collections import Counter
from dataclasses import dataclass

import networkx as nx
import numpy as np
import shapely
from shapely.geometry import Point

from vgnav.floorplan import load_floor_plan
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.io import default_robot_config
from vgnav.navigation.params import NavigationParams
from vgnav.navigation.planner import Planner
from vgnav.navigation.runs import EdgeRunner, Runs
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.places.build import build_place_model
from vgnav.places.planning import PlanStep
from vgnav.sim.body import SimulatedBody
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.world import World

__all__ = ["MEASURED_STRATEGIES", "RUN_NOISE_PX", "EdgeRunSet", "HandoverSetup", "handover_setup", "edge_run_sets",
           "sample_poses", "pose_features", "run_edge", "run_edge_set", "measured_p_success", "annotate_graph",
           "summarize_runs", "summary_lines", "pose_kind_lines"]

MEASURED_STRATEGIES = ("door", "wall")  # the servoing strategies measured (odometry moves are not)
RUN_NOISE_PX = 1.0  # pixel noise of the odd-numbered poses (the even ones run without)
MAX_DRAWS = 100_000  # rejection draws of one position before a place is declared empty
FIX_TOLERANCE_M = 0.25  # an edge that ends at a fix (in no place) arrived when this near its end


@dataclass(frozen=True)
class EdgeRunSet:
    """One strategy of one place: ``index`` (its position in :func:`edge_run_sets`), the source ``place``, the
    task ``text``, its ``strategy`` and ``landmark``, the ``step`` the executor runs (a
    :class:`~vgnav.places.planning.PlanStep`), ``targets`` (the places of the gateways it may end in)."""

    index: int
    place: str
    text: str
    strategy: str
    landmark: str
    step: PlanStep
    targets: tuple[str, ...]


def edge_run_sets(G: nx.DiGraph, strategies=MEASURED_STRATEGIES) -> list[EdgeRunSet]:
    """The run sets of ``G``'s strategy edges of kind ``strategies``: one per ``(place, text)``, sorted by place
    then text; an edge to several gateways is one run set whose ``targets`` are all their places."""
    groups: dict[tuple[str, str], list] = {}
    for u, v, d in G.edges(data=True):
        if d.get("strategy") in strategies:
            groups.setdefault((u, d["text"]), []).append((v, d))
    out = []
    for i, (place, text) in enumerate(sorted(groups)):
        edges = groups[(place, text)]
        v, d = edges[0]
        targets = set()
        for w, _ in edges:
            targets |= set(G.nodes[w].get("places", ())) if G.nodes[w].get("kind") == "gateway" else {w}
        step = PlanStep(d["strategy"], d["landmark"], place, v, text, float(d.get("cost", 0.0)), float(d.get("cost", 0.0)),
                        tuple(float(x) for x in d["end"]))
        out.append(EdgeRunSet(i, place, text, d["strategy"], d["landmark"], step, tuple(sorted(targets))))
    return out


def sample_poses(polygon, name: str, index: int, n: int) -> np.ndarray:
    """``n`` hand-over poses ``[x, y, theta_rad]`` in ``polygon``, from ``default_rng([crc32(name), index])``:
    each position uniform in the polygon (rejection from its bounds), then its heading uniform in
    [-pi, pi). The first ``k`` poses of ``n`` are the poses of ``k``."""
    if polygon.is_empty or polygon.area <= 0:
        raise ValueError(f"map {name}, edge {index}: the place is empty")
    rng = np.random.default_rng([zlib.crc32(name.encode()), int(index)])
    x0, y0, x1, y1 = polygon.bounds
    out = np.empty((n, 3))
    for k in range(n):
        for _ in range(MAX_DRAWS):
            p = rng.uniform([x0, y0], [x1, y1])
            if shapely.contains_xy(polygon, p[0], p[1]):
                break
        else:
            raise ValueError(f"map {name}, edge {index}: no point of the place drawn in {MAX_DRAWS} tries")
        out[k] = p[0], p[1], rng.uniform(-math.pi, math.pi)
    return out


@dataclass
class HandoverSetup:
    """What every run on one map shares, built once (:func:`handover_setup`)."""

    name: str
    robot: object      # RobotConfig
    plan: object       # FloorPlan
    model: object      # PlaceModel
    world: object      # World with the model's landmarks
    robot_map: object  # the robot's LandmarkMap of the same plan and landmarks
    roadmap: object    # VisibilityRoadmap of the executor's drive region (for an EdgeRunner's odometry moves)
    params: object     # NavigationParams
    build_s: float     # seconds to build the place model


def handover_setup(source, robot=None, model=None, name: str | None = None) -> HandoverSetup:
    """Load the map at ``source``, build its place model for ``robot`` (default: the packaged robot; or take
    ``model``), and the world and drive region the executor's ``navigate`` would build. ``name``: what the
    poses are seeded and reported by (default the file's stem)."""
    from pathlib import Path

    robot = robot or default_robot_config()
    plan = load_floor_plan(source)
    t = time.perf_counter()
    model = model or build_place_model(plan, robot)
    build_s = time.perf_counter() - t
    params = NavigationParams()
    world = World.for_robot(plan, robot, model.landmarks)
    robot_map = LandmarkMap.for_robot(plan, robot, model.landmarks)
    roadmap = VisibilityRoadmap(plan.free_space.buffer(-(robot.base.clearance_m + 0.1)))
    return HandoverSetup(name or Path(str(source)).stem, robot, plan, model, world, robot_map, roadmap, params,
                         build_s)


def _landmark_point(setup: HandoverSetup, edge: EdgeRunSet, xy) -> np.ndarray:
    """The landmark's point the robot relates to from ``xy``: a doorway's midpoint, a wall's nearest point."""
    lm = setup.world.landmark(edge.landmark)
    if edge.strategy == "door":
        return np.asarray(lm.doorway.midpoint, float)
    t = float(np.clip((np.asarray(xy) - lm.start) @ lm.direction, 0.0, lm.length_m))
    return lm.start + t * lm.direction


def pose_features(setup: HandoverSetup, edge: EdgeRunSet, pose) -> dict:
    """What a hand-over pose is like, for reading failures: ``landmark_m`` (to the doorway's midpoint, or the
    wall's nearest point), ``bearing_deg`` (of that point from the heading, in [-180, 180)), ``place_edge_m``
    (to the place's boundary), ``clearance_m`` (robot disc to the nearest wall: below the safety margin the
    monitor stops the robot at once); for a door also ``post_m`` (to the nearer post of the face on the
    robot's side) and ``post_elevation_deg`` (that post's angle above the optical axis at door servoing's
    tilt: beyond ``half_vfov_deg``, half the vertical field of view, it is above the image) and
    ``posts_in_sight`` (how many of the two posts the simulator's occlusion lets it see), for a wall
    ``ahead_m`` (from the pose to the stop point along the travel direction), ``along_deg`` (the heading
    from the travel direction) and ``offset_m`` (the distance to the wall less the desired one)."""
    xy = np.asarray(pose[:2], float)
    q = _landmark_point(setup, edge, xy)
    bearing = math.degrees(math.remainder(math.atan2(q[1] - xy[1], q[0] - xy[0]) - float(pose[2]), math.tau))
    poly = setup.model.graph.nodes[edge.place]["polygon"]
    out = dict(landmark_m=float(np.linalg.norm(q - xy)), bearing_deg=bearing,
               place_edge_m=float(poly.boundary.distance(Point(xy))),
               clearance_m=float(setup.world.clearance_m(xy[0], xy[1], setup.robot.base.radius_m)))
    if edge.strategy == "door":  # the nearer post of the face on the robot's side, and how high it is in the image
        posts = setup.world.landmark(edge.landmark).posts_facing(xy)
        d = np.linalg.norm(posts[:, :2] - xy, axis=1)
        cam = setup.robot.camera
        above = float(posts[int(np.argmin(d)), 2]) - float(cam.offset_m[2])
        out["post_m"] = float(d.min())
        out["post_elevation_deg"] = math.degrees(math.atan2(above, float(d.min()))
                                                 + setup.robot.tilt_rad("door_servoing"))
        out["half_vfov_deg"] = math.degrees(math.atan2(0.5 * cam.intrinsics.height_px, cam.intrinsics.fy_px))
        out["posts_in_sight"] = int(np.sum(setup.world.line_of_sight(xy, posts[:, :2])))
    if edge.strategy == "wall":
        d = setup.model.graph.edges[edge.place, edge.step.to]
        if d.get("along") is not None:
            along = np.asarray(d["along"], float)
            out["ahead_m"] = float((np.asarray(edge.step.end) - xy) @ along)
            out["along_deg"] = math.degrees(math.remainder(float(pose[2]) - math.atan2(along[1], along[0]), math.tau))
        if d.get("distance_m") is not None:
            out["offset_m"] = out["landmark_m"] - float(d["distance_m"])
    return out


def run_edge(setup: HandoverSetup, edge: EdgeRunSet, pose, k: int) -> dict:
    """Run ``edge`` from hand-over ``pose`` (``[x, y, theta_rad]``, pose number ``k``) in the simulator, as the
    executor runs a plan step, and return its plain record: ``map, index, place, text, strategy, k, noise,
    pose`` (x, y, theta_deg), ``success, status, reason`` (None on success; ``contact`` when the strategy
    succeeded but the disc touched a wall), ``contacts, sim_s`` (simulated seconds), ``wall_s``, ``end_error_m``
    (true final position to the edge's ``end``), ``in_target`` (the final position in one of the edge's
    target places, within 1 cm), and :func:`pose_features`."""
    robot, world, params, G = setup.robot, setup.world, setup.params, setup.model.graph
    noise = RUN_NOISE_PX if k % 2 else 0.0
    seed = [zlib.crc32(setup.name.encode()), int(edge.index), int(k), 1]
    sensor = GeometricSensor.for_robot(world, robot, noise, seed)
    start = (float(pose[0]), float(pose[1]), float(pose[2]))
    body = SimulatedBody(world, SimulatedRobot(robot, RobotState(*start)), sensor)
    runs = Runs(body, robot, start, None, params, lambda message: None)
    planner = Planner(G, setup.roadmap, edge.place, params, strategies=robot.strategies)  # (its marks are thrown away)
    t = time.perf_counter()
    outcome = EdgeRunner(runs, planner, robot, setup.robot_map, params, setup.roadmap)(edge.step)
    wall_s = time.perf_counter() - t
    first = runs.executed[0]  # the edge's own run (a BackOff after too_close follows it)
    rows = body.trajectory  # [t, x, y, theta, pan]; the edge's own rows end at its duration
    final = rows[np.searchsorted(rows[:, 0], rows[0, 0] + first["duration_s"] + 1e-6) - 1, 1:3]
    status = str(getattr(first["status"], "value", first["status"]))
    succeeded = outcome.failure is None
    reason = first["reason"] if not succeeded else ("contact" if body.contacts else None)
    end = np.asarray(edge.step.end, float)
    # in a target place, or within FIX_TOLERANCE_M of a fix (a point)
    in_target = any(G.nodes[p]["polygon"].distance(Point(final)) <= (FIX_TOLERANCE_M if G.nodes[p]["kind"] == "fix"
                                                                     else 0.01) for p in edge.targets if p in G.nodes)
    return dict(map=setup.name, index=edge.index, place=edge.place, text=edge.text, strategy=edge.strategy, k=int(k),
                noise=noise, pose=(start[0], start[1], math.degrees(start[2])), success=succeeded and not body.contacts,
                status=status, reason=reason, contacts=int(body.contacts), sim_s=float(first["duration_s"]),
                wall_s=wall_s, end_error_m=float(np.linalg.norm(final - end)), in_target=bool(in_target),
                **pose_features(setup, edge, pose))


def run_edge_set(setup: HandoverSetup, edge: EdgeRunSet, n: int) -> list[dict]:
    """``edge`` run from each of its ``n`` sampled hand-over poses (:func:`sample_poses`, :func:`run_edge`)."""
    poses = sample_poses(setup.model.graph.nodes[edge.place]["polygon"], setup.name, edge.index, n)
    return [run_edge(setup, edge, pose, k) for k, pose in enumerate(poses)]


def measured_p_success(records: list[dict]) -> dict[tuple[str, str], tuple[float, int]]:
    """Per ``(place, text)``: ``(p_success, runs)``, the fraction of its runs that succeeded. The records must
    be of one map (place ids repeat across maps): else a ``ValueError``."""
    maps = {r["map"] for r in records}
    if len(maps) > 1:
        raise ValueError(f"records of {len(maps)} maps: p_success is measured per map")
    got: dict[tuple[str, str], list[int]] = {}
    for r in records:
        c = got.setdefault((r["place"], r["text"]), [0, 0])
        c[0] += bool(r["success"])
        c[1] += 1
    return {key: (ok / n, n) for key, (ok, n) in got.items()}


def annotate_graph(G: nx.DiGraph, records: list[dict]) -> int:
    """Write the measured ``p_success`` and ``p_success_runs`` on every edge of ``G`` that ``records`` measured
    (all the edges of a run set's place and text); returns how many edges got them."""
    p = measured_p_success(records)
    n = 0
    for u, _, d in G.edges(data=True):
        got = p.get((u, d.get("text")))
        if got is not None and d.get("strategy"):
            d["p_success"], d["p_success_runs"] = float(got[0]), int(got[1])
            n += 1
    return n


def summarize_runs(records: list[dict]) -> dict:
    """``runs, succeeded, success_rate, edges`` (run sets), ``by_strategy`` (strategy -> [succeeded, runs]),
    ``by_noise`` (noise -> [succeeded, runs]), ``failures`` ((strategy, reason) counted, most frequent
    first), ``in_target`` (successes that ended in a target place), ``end_error_m`` (the successes' median
    and 95th percentile), ``sim_s`` and ``wall_s`` (totals)."""
    n = len(records)
    ok = [r for r in records if r["success"]]
    by_strategy, by_noise = {}, {}
    for r in records:
        for table, key in ((by_strategy, r["strategy"]), (by_noise, r["noise"])):
            c = table.setdefault(key, [0, 0])
            c[0] += bool(r["success"])
            c[1] += 1
    failures = Counter((r["strategy"], r["reason"]) for r in records if not r["success"])
    err = [r["end_error_m"] for r in ok]
    return dict(runs=n, succeeded=len(ok), success_rate=len(ok) / n if n else 0.0,
                edges=len({(r["map"], r["place"], r["text"]) for r in records}), by_strategy=by_strategy,
                by_noise=by_noise, failures=failures.most_common(), in_target=sum(r["in_target"] for r in ok),
                end_error_m=(float(np.median(err)), float(np.percentile(err, 95))) if err else None,
                sim_s=sum(r["sim_s"] for r in records), wall_s=sum(r["wall_s"] for r in records))


def summary_lines(records: list[dict]) -> list[str]:
    """:func:`summarize_runs` as text lines."""
    s = summarize_runs(records)
    lines = [f"{s['edges']} edges, {s['runs']} runs: {s['succeeded']} succeeded ({100 * s['success_rate']:.1f} %)"]
    for key, (a, b) in sorted(s["by_strategy"].items()):
        lines.append(f"  {key:<6} {a}/{b} ({100 * a / b:.1f} %)")
    for key, (a, b) in sorted(s["by_noise"].items()):
        lines.append(f"  noise {key:g} px: {a}/{b} ({100 * a / b:.1f} %)")
    if s["failures"]:
        lines.append("  failures: " + ", ".join(f"{k[0]} {k[1]} {v}" for k, v in s["failures"]))
    if s["end_error_m"] is not None:
        lines.append(f"  successes ending in a target place: {s['in_target']}/{s['succeeded']}; end error median "
                     f"{s['end_error_m'][0]:.3f} m, 95 % {s['end_error_m'][1]:.3f} m")
    lines.append(f"  simulated {s['sim_s']:.0f} s, wall clock {s['wall_s']:.0f} s (summed over runs)")
    return lines


POSE_KINDS = (  # (label, predicate on a record): the kinds of hand-over pose the failures are read by
    ("facing the landmark (|bearing| <= 90 deg)", lambda r: abs(r["bearing_deg"]) <= 90.0),
    ("facing away (|bearing| > 90 deg)", lambda r: abs(r["bearing_deg"]) > 90.0),
    ("clearance < 0.05 m (inside the safety margin)", lambda r: r["clearance_m"] < 0.05),
    ("clearance 0.05-0.15 m", lambda r: 0.05 <= r["clearance_m"] < 0.15),
    ("clearance >= 0.15 m", lambda r: r["clearance_m"] >= 0.15),
    ("within 0.1 m of the place's edge", lambda r: r["place_edge_m"] < 0.1),
    ("0.1 m or more inside the place", lambda r: r["place_edge_m"] >= 0.1),
    ("landmark < 1 m", lambda r: r["landmark_m"] < 1.0),
    ("landmark 1-3 m", lambda r: 1.0 <= r["landmark_m"] < 3.0),
    ("landmark >= 3 m", lambda r: r["landmark_m"] >= 3.0),
    ("door: nearer post above the image", lambda r: "post_m" in r and r["post_elevation_deg"] > r["half_vfov_deg"]),
    ("door: posts within the vertical FOV", lambda r: "post_m" in r and r["post_elevation_deg"] <= r["half_vfov_deg"]),
    ("door: a post occluded at the start", lambda r: r.get("posts_in_sight", 2) < 2),
    ("door: both posts in sight at the start", lambda r: r.get("posts_in_sight", 0) == 2),
    ("wall: heading within 90 deg of the travel direction", lambda r: abs(r.get("along_deg", 180.0)) <= 90.0),
    ("wall: heading against the travel direction", lambda r: abs(r.get("along_deg", 0.0)) > 90.0),
    ("wall: nearer than the desired distance", lambda r: r.get("offset_m", 0.0) < 0.0),
    ("wall: farther than the desired distance", lambda r: r.get("offset_m", 0.0) > 0.0),
    ("wall: stop point < 2 m ahead", lambda r: r.get("ahead_m") is not None and r["ahead_m"] < 2.0),
    ("wall: stop point >= 2 m ahead", lambda r: r.get("ahead_m") is not None and r["ahead_m"] >= 2.0),
)


def pose_kind_lines(records: list[dict]) -> list[str]:
    """Success by kind of hand-over pose (``POSE_KINDS``), per strategy: ``succeeded/runs`` and the failure
    reasons of each kind."""
    lines = []
    for strategy in sorted({r["strategy"] for r in records}):
        rs = [r for r in records if r["strategy"] == strategy]
        lines.append(f"{strategy}:")
        for label, pred in POSE_KINDS:
            got = [r for r in rs if pred(r)]
            if not got:
                continue
            ok = sum(r["success"] for r in got)
            why = Counter(r["reason"] for r in got if not r["success"])
            lines.append(f"  {label:<46} {ok:>5}/{len(got):<5} {100 * ok / len(got):5.1f} %"
                         + ("  " + ", ".join(f"{k} {v}" for k, v in why.most_common()) if why else ""))
    return lines
