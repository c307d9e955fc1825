"""Room-to-room navigation trials: seeded random starts and goals in the rooms of a floor plan.

The rooms are the free space cut at every doorway
(:func:`~vgnav.floorplan.rooms.rooms`), ordered by their centroids (y,
then x) so that room indices are stable. Trial ``(s, g)`` from room ``i``
to room ``j`` starts at start ``s`` and ends at goal ``g`` of that pair:
start ``s`` is the first pose drawn from a generator seeded ``(i, j, s)``
(in room ``i``), goal ``g`` the second pose drawn from one seeded
``(i, j, g)`` (in room ``j``), both at least ``clearance_m`` from every
obstacle; so a sweep over an ``n x n`` grid of starts and goals holds the
``n`` trials ``(k, k)`` of smaller sweeps, and the same trial is the same
run everywhere. It runs
:func:`~vgnav.sim.navigation.navigate` with the simulated world and
sensor (``noise_px`` of pixel noise, its own seed) and returns a plain
record. Used by the suite's every-pair test and by
``benchmarks/navigation_sweep.py``.

Over real maps (issue 11): :func:`draw_pairs` gives seeded start/goal
pairs over the whole free space of a map, not only inside places or rooms:
start and goal uniform in the free space shrunk by ``clearance_m`` (0.5 m),
at least ``min_distance_m`` (3 m) apart, both in one connected part of the
free space shrunk by the robot's radius (a pair that is not is drawn
again), the start's heading uniform. The generator is seeded
``[seed, crc32(name)]`` (the map's name: its file stem, ``default`` for
the embedded office) and pair ``k`` is its ``k``-th accepted pair, so the
first ``n`` pairs of a longer run are the pairs of a shorter one.
:func:`run_map_trial` runs pair ``k`` of ``(map, seed)`` (1 px of pixel
noise where ``k`` is odd, the sensor's generator seeded from ``seed``,
the name and ``k``) to the pose goal ``X,Y`` and returns a plain record; a
trial is a pure function of the map, the seed and ``k``, so trials can run
in any order and in any process. :func:`summarize` and :func:`per_map`
reduce records; :func:`summary_lines` and :func:`table_lines` write them as
text. Used by ``tests/test_real_maps.py`` and ``benchmarks/real_maps.py``.
"""

from __future__ import annotations

import math
import time
import zlib
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Point

from vgnav.errors import VgnavError
from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.rooms import rooms
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model
from vgnav.sim.navigation import navigate
from vgnav.sim.sensors import make_sensor
from vgnav.sim.world import World

__all__ = ["TrialSetup", "trial_setup", "draw_pose", "trial_poses", "run_trial",
           "LAST_STRETCH", "map_name", "PairSpace", "pair_space", "draw_pairs", "MapSetup", "map_setup", "step_lengths",
           "run_map_trial", "error_record", "failure_kind", "summarize", "per_map", "summary_lines", "table_lines"]


@dataclass
class TrialSetup:
    robot: object       # RobotConfig
    plan: object        # FloorPlan
    model: object       # PlaceModel
    rooms: list         # shapely Polygons, in the stable order


def trial_setup(map_name: str = "default", robot=None) -> TrialSetup:
    """Load the map, build its places for ``robot`` (default: the packaged robot; its ``sensor`` is the run's
    camera, :func:`~vgnav.perception.camera_models.robot_for_sensor`), cut its rooms."""
    robot = robot or default_robot_config()
    plan = load_floor_plan(map_name)
    model = build_place_model(plan, robot)
    cut = sorted(rooms(plan.free_space, model.landmarks.doorways), key=lambda r: (r.centroid.y, r.centroid.x))
    return TrialSetup(robot, plan, model, cut)


def draw_pose(rng, room, free_space, clearance_m: float = 0.5) -> tuple[float, float, float]:
    """``(x, y, theta_deg)``: a point of ``room`` at least ``clearance_m`` from ``free_space``'s boundary, heading uniform."""
    x0, y0, x1, y1 = room.bounds
    boundary = free_space.boundary
    while True:
        p = rng.uniform([x0, y0], [x1, y1])
        if room.covers(Point(p)) and boundary.distance(Point(p)) >= clearance_m:
            return float(p[0]), float(p[1]), float(rng.uniform(-180, 180))


def trial_poses(setup: TrialSetup, i: int, j: int, s: int, g: int, clearance_m: float = 0.5):
    """``(start, goal)`` of trial ``(s, g)`` from room ``i`` to room ``j`` (poses ``(x, y, theta_deg)``)."""
    free = setup.plan.free_space
    start = draw_pose(np.random.default_rng([i, j, s]), setup.rooms[i], free, clearance_m)
    rng = np.random.default_rng([i, j, g])
    draw_pose(rng, setup.rooms[i], free, clearance_m)  # (that generator's first pose is start g)
    goal = draw_pose(rng, setup.rooms[j], free, clearance_m)
    return start, goal


def run_trial(setup: TrialSetup, i: int, j: int, s: int, g: int, noise_px: float, clearance_m: float = 0.5) -> dict:
    """Trial ``(s, g)`` from room ``i`` to room ``j`` with ``noise_px`` of pixel noise (the sensor's generator
    seeded ``(i, j, s, g, 1)``): ``{pair, start_index, goal_index, noise, start, goal, status, reason,
    contacts, replans, error, path, sim, steps, wall, failed_steps}`` (``error`` the final position error,
    m; ``sim`` simulated and ``wall`` wall-clock seconds; ``failed_steps`` each failed strategy's text and
    reason)."""
    robot, plan, model = setup.robot, setup.plan, setup.model
    start, goal = trial_poses(setup, i, j, s, g, clearance_m)
    world = World.for_robot(plan, robot, model.landmarks)
    sensor = make_sensor(world, robot, noise_px, [i, j, s, g, 1])
    t = time.perf_counter()
    r = navigate(model.graph, world, robot, (start[0], start[1], math.radians(start[2])),
                 f"{goal[0]:.3f},{goal[1]:.3f},{goal[2]:.1f}", sensor)
    return dict(pair=(i, j), start_index=s, goal_index=g, noise=noise_px, start=start, goal=goal, status=r.status,
                reason=r.reason, contacts=r.collisions, replans=r.replans, error=r.final_position_error_m,
                path=r.path_length_m, sim=r.time_s, steps=len(r.executed), wall=time.perf_counter() - t,
                failed_steps=[[e["text"], e["reason"]] for e in r.executed if e["status"] != "succeeded"])


# ---------------------------------------------------------------------------------------------------------------
# One evaluation over real maps (issue 11): seeded start/goal pairs over the whole free space of a map.

PAIR_NOISE_PX = 1.0  # the pixel noise of the odd-numbered pairs (the even ones run without)
SUCCESS_M = 0.10     # a trial succeeds when the robot's true final position is this near the goal's X,Y
MAX_DRAWS = 10_000  # draws of a point, and of a pair, before the map is declared to have none


def map_name(source) -> str:
    """The name a map is seeded and reported by: its file's stem, ``default`` for the embedded office."""
    return "default" if str(source) == "default" else Path(source).stem


@dataclass(frozen=True)
class PairSpace:
    """Where the pairs of a map are drawn: ``region`` (the free space shrunk by ``clearance_m``) and ``parts``
    (the connected parts of the free space shrunk by the robot's radius, ``radius_m``)."""

    region: object        # shapely (Multi)Polygon
    parts: tuple          # shapely Polygons
    clearance_m: float
    radius_m: float

    def part_of(self, xy) -> int | None:
        """The index of the part that holds ``xy``, None when none does."""
        for k, part in enumerate(self.parts):
            if part.covers(Point(xy)):
                return k
        return None


def pair_space(free_space, radius_m: float, clearance_m: float = 0.5) -> PairSpace:
    """The :class:`PairSpace` of a floor plan's ``free_space`` for a robot of radius ``radius_m``."""
    region = free_space.buffer(-clearance_m)
    shrunk = free_space.buffer(-radius_m)
    parts = tuple(getattr(shrunk, "geoms", [shrunk])) if not shrunk.is_empty else ()
    shapely.prepare(region)
    for part in parts:
        shapely.prepare(part)
    return PairSpace(region, parts, float(clearance_m), float(radius_m))


def _draw_point(rng, space: PairSpace) -> np.ndarray:
    """A point uniform in ``space.region`` (rejection from its bounds), rounded to 0.1 mm before it is
    tested, so that the goal written as text is the point tested."""
    x0, y0, x1, y1 = space.region.bounds
    for _ in range(MAX_DRAWS):
        p = np.round(rng.uniform([x0, y0], [x1, y1]), 4)
        if shapely.contains_xy(space.region, p[0], p[1]):
            return p
    raise ValueError("the free space shrunk by the clearance holds no point")


def draw_pairs(space: PairSpace, name: str, seed: int, n: int, min_distance_m: float = 3.0) -> list[tuple]:
    """The first ``n`` start/goal pairs of map ``name`` for ``seed``: ``[((x, y, theta_deg), (x, y)), ...]``.

    Start and goal uniform in ``space.region``, at least ``min_distance_m`` apart and in one part of
    ``space.parts`` (else both are drawn again), then the start's heading uniform in [-180, 180) degrees;
    all from one generator seeded ``[seed, crc32(name)]``, so ``draw_pairs(..., n)`` is a prefix of
    ``draw_pairs(..., m)`` for ``n <= m``. A map with no such pair is a ``ValueError``."""
    if space.region.is_empty:
        raise ValueError(f"map {name}: no free space {space.clearance_m:g} m from obstacles")
    rng = np.random.default_rng([int(seed), zlib.crc32(name.encode())])
    pairs = []
    while len(pairs) < n:
        for _ in range(MAX_DRAWS):
            a, b = _draw_point(rng, space), _draw_point(rng, space)
            if np.hypot(*(b - a)) >= min_distance_m:
                part = space.part_of(a)
                if part is not None and part == space.part_of(b):
                    break
        else:
            raise ValueError(f"map {name}: no two points {min_distance_m:g} m apart in one connected part")
        theta_deg = round(float(rng.uniform(-180.0, 180.0)), 3)
        pairs.append(((float(a[0]), float(a[1]), theta_deg), (float(b[0]), float(b[1]))))
    return pairs


@dataclass
class MapSetup:
    """What every trial of one map shares, built once (:func:`map_setup`)."""

    name: str
    source: str
    robot: object          # RobotConfig
    plan: object           # FloorPlan
    model: object          # PlaceModel
    space: PairSpace
    roadmap: object        # VisibilityRoadmap of the free space shrunk by the robot's radius (shortest paths)
    strategies: dict       # task text -> strategy, of the place graph's edges
    build_s: float         # seconds to build the place model


def map_setup(source, robot=None, clearance_m: float = 0.5) -> MapSetup:
    """Load the map at ``source`` (a path, or ``"default"``), build its place model for ``robot`` (default: the
    packaged robot) with :func:`vgnav.places.build.build_place_model`, and the roadmap the shortest paths are
    measured on."""
    robot = robot or default_robot_config()
    plan = load_floor_plan(source)
    t = time.perf_counter()
    model = build_place_model(plan, robot)
    build_s = time.perf_counter() - t
    radius = robot.base.radius_m
    space = pair_space(plan.free_space, radius, clearance_m)
    roadmap = VisibilityRoadmap(plan.free_space.buffer(-radius))
    strategies = {d["text"]: d["strategy"] for _, _, d in model.graph.edges(data=True) if d.get("strategy")}
    return MapSetup(map_name(source), str(source), robot, plan, model, space, roadmap, strategies, build_s)


def step_lengths(result) -> list[float]:
    """The path length (m) driven during each of ``result.executed`` (a :class:`NavigationResult`): the
    trajectory's segments split at the steps' ends (the steps run one after another from the trajectory's
    first time, each for its ``duration_s``)."""
    traj = np.asarray(result.trajectory, float)
    if len(traj) < 2 or not result.executed:
        return [0.0] * len(result.executed)
    ends = traj[0, 0] + np.cumsum([e["duration_s"] for e in result.executed])
    seg = np.hypot(np.diff(traj[:, 1]), np.diff(traj[:, 2]))
    k = np.minimum(np.searchsorted(ends + 1e-6, traj[1:, 0]), len(ends) - 1)  # the step each segment ends in
    return np.bincount(k, weights=seg, minlength=len(ends)).tolist()


LAST_STRETCH = "last_stretch"  # a step's strategy in a trial's record when it is the last stretch to the goal


def _task_text(executed_text: str) -> str:
    """The task text an executed step ran: the executor's label less what it adds to a GoTo's (`` fixed on
    walls``, `` on odometry``)."""
    return executed_text.split(" fixed on ")[0].removesuffix(" on odometry")


def _step_strategies(executed: list[dict], strategies: dict, goal_xy) -> list[str | None]:
    """Each executed step's strategy: its own ``strategy`` when the executor records one, else its task
    text's in the place graph (``strategies``: text -> strategy; ``odometry`` for a move on odometry);
    ``LAST_STRETCH`` for the last step when it is the GoTo to the goal (it runs only after every strategy
    succeeded); None for what is neither (``BackOff``)."""
    out = [e.get("strategy") or strategies.get(_task_text(e["text"])) for e in executed]
    if executed and _task_text(executed[-1]["text"]) == f"GoTo({goal_xy[0]:g}, {goal_xy[1]:g})":
        out[-1] = LAST_STRETCH
    return out


def run_map_trial(setup: MapSetup, seed: int, index: int) -> dict:
    """Pair ``index`` of :func:`draw_pairs` for ``(setup's map, seed)``, navigated to the pose goal ``X,Y``
    (:func:`~vgnav.sim.navigation.navigate`, as :func:`run_trial` does) with ``PAIR_NOISE_PX`` of pixel noise where
    ``index`` is odd, none where it is even; the sensor's generator seeded ``[seed, crc32(name), index, 1]``.

    Returns a plain record: ``map, seed, index, noise, start (x, y, theta_deg), goal (x, y), success`` (the
    robot's true final position, ``final``, within ``SUCCESS_M`` of the goal: ``error`` m), ``status, reason,
    failure`` (:func:`failure_kind`; None on success), ``failed_steps`` (each failed step's text and reason),
    ``steps`` (each executed step's text, strategy (:func:`_step_strategies`), status, reason and path length
    ``m``), ``contacts,
    replans, path`` (m driven), ``shortest`` (m, in the free space shrunk by the robot's radius), ``ratio``
    (path / shortest), ``odometry_m`` (driven on odometry-move steps: strategy ``odometry``),
    ``odometry_share`` (of ``path``), ``last_stretch_m`` (driven by the last stretch to the goal), ``plan``
    (the first plan's texts), ``sim`` (simulated s), ``wall`` (s). A plan that cannot be made at the start
    (the goal unreachable, no place holds the start or the goal) is a failed trial with that reason."""
    robot, model, name = setup.robot, setup.model, setup.name
    start, goal = draw_pairs(setup.space, name, seed, index + 1)[index]
    noise = PAIR_NOISE_PX if index % 2 else 0.0
    shortest = float(setup.roadmap.lengths_to(np.array(goal), np.array([start[:2]]))[0])
    record = dict(map=name, seed=int(seed), index=int(index), noise=noise, start=start, goal=goal,
                  shortest=shortest if math.isfinite(shortest) else None)
    world = World.for_robot(setup.plan, robot, model.landmarks)
    # (the trailing 1: numpy's SeedSequence reads [a, b] and [a, b, 0] alike, and the pairs use [seed, crc32])
    sensor = make_sensor(world, robot, noise, [int(seed), zlib.crc32(name.encode()), int(index), 1])
    t = time.perf_counter()
    try:
        r = navigate(model.graph, world, robot, (start[0], start[1], math.radians(start[2])),
                     f"{goal[0]:.4f},{goal[1]:.4f}", sensor)
    except VgnavError as err:  # no plan from the start: nothing ran
        error = float(np.hypot(start[0] - goal[0], start[1] - goal[1]))
        record.update(success=False, final=start[:2], error=error, status="failed", reason=str(err),
                      failed_steps=[], steps=[], contacts=0, replans=0, path=0.0, ratio=None, odometry_m=0.0,
                      odometry_share=0.0, last_stretch_m=0.0, plan=[], sim=0.0, wall=time.perf_counter() - t)
        record["failure"] = failure_kind(record)
        return record
    wall = time.perf_counter() - t
    final = (float(r.trajectory[-1, 1]), float(r.trajectory[-1, 2]))  # the true pose, not the robot's estimate
    error = float(np.hypot(final[0] - goal[0], final[1] - goal[1]))
    lengths = step_lengths(r)
    steps = [dict(text=e["text"], strategy=k, status=str(getattr(e["status"], "value", e["status"])), reason=e["reason"],
                  m=m) for e, k, m in zip(r.executed, _step_strategies(r.executed, setup.strategies, goal), lengths)]
    odometry = float(sum(s["m"] for s in steps if s["strategy"] == "odometry"))
    path = float(r.path_length_m)
    record.update(success=error <= SUCCESS_M, final=final, error=error, status=str(getattr(r.status, "value", r.status)),
                  reason=r.reason, failed_steps=[[s["text"], s["reason"]] for s in steps if s["status"] != "succeeded"],
                  steps=steps, contacts=int(r.collisions), replans=int(r.replans), path=path,
                  ratio=path / shortest if math.isfinite(shortest) and shortest > 0 else None, odometry_m=odometry,
                  odometry_share=odometry / path if path > 0 else 0.0,
                  last_stretch_m=float(sum(s["m"] for s in steps if s["strategy"] == LAST_STRETCH)),
                  plan=list(r.plan), sim=float(r.time_s), wall=wall)
    record["failure"] = failure_kind(record)
    return record


def error_record(name: str, seed: int, index: int, err: BaseException) -> dict:
    """The record of a trial that raised ``err`` instead of running (a map that does not load or whose place
    model does not build, an internal error): status ``error``, counted as a failure by :func:`summarize`."""
    record = dict(map=name, seed=int(seed), index=int(index), noise=PAIR_NOISE_PX if index % 2 else 0.0,
                  success=False, status="error", reason=f"{type(err).__name__}: {err}", failed_steps=[], steps=[],
                  contacts=0, replans=0, path=0.0, ratio=None, odometry_m=0.0, odometry_share=0.0,
                  last_stretch_m=0.0, sim=0.0, wall=0.0)
    record["failure"] = failure_kind(record)
    return record


def failure_kind(record: dict) -> str | None:
    """What a failed trial's failure was, in a few words that count alike across trials (None on success):
    ``unreachable``, ``no place holds the start``/``goal`` (no plan at the start); ``no plan left after
    REASON`` or ``too many replans (last: REASON)`` (the strategies' failures used up the graph; REASON the
    last failed strategy's); ``last stretch REASON``; ``off the goal`` (everything succeeded, yet the true
    position is farther than ``SUCCESS_M``); an ``error`` record's reason's exception type."""
    if record.get("success"):
        return None
    reason = record.get("reason") or ""
    if record.get("status") == "error":
        return "error " + reason.split(":")[0]
    if not record.get("steps"):
        for kind in ("unreachable", "no place holds the start", "no place holds the goal"):
            if kind in reason:
                return kind
        return reason.split(":")[0] or "failed"
    if record.get("status") == "succeeded":
        return "off the goal"
    if record["steps"][-1].get("strategy") == LAST_STRETCH:
        return f"last stretch {reason}"
    last = next((s for s in reversed(record["steps"]) if s["status"] != "succeeded" and s["text"] != "BackOff"), None)
    why = last["reason"] if last is not None else reason
    if reason.startswith("too many replans"):
        return f"too many replans (last: {why})"
    if reason.startswith("no_plan"):
        return f"no plan left after {why}"
    if "could not back off" in reason:
        return f"could not back off after {why}"
    return reason.split(":")[0] or "failed"


def _median(values) -> float | None:
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def summarize(records: list[dict]) -> dict:
    """Over trial records (:func:`run_map_trial`; a record with ``status`` ``error`` counts as a failure):
    ``trials, succeeded, success_rate``, ``by_noise`` (noise -> [succeeded, trials]), ``failures`` (the
    :func:`failure_kind` of each failed trial, counted, most frequent first), ``failed_strategies``
    (``(text's strategy, reason)`` of every failed step, counted), ``contacts`` (total), ``odometry_share``
    (odometry-move metres over all metres driven), ``last_stretch_share`` (likewise for the last
    stretches), ``median_ratio`` (path over shortest path, of the successful trials), ``path_m``, ``sim_s``,
    ``wall_s`` (totals)."""
    n = len(records)
    ok = [r for r in records if r.get("success")]
    path = sum(r.get("path", 0.0) for r in records)
    failures = Counter(r.get("failure") or failure_kind(r) for r in records if not r.get("success"))
    failed_strategies = Counter()
    for r in records:
        for text, reason in r.get("failed_steps", ()):
            failed_strategies[(text.split("(")[0], reason)] += 1
    by_noise = {}
    for r in records:
        got = by_noise.setdefault(r.get("noise"), [0, 0])
        got[0] += bool(r.get("success"))
        got[1] += 1
    return dict(trials=n, succeeded=len(ok), success_rate=len(ok) / n if n else 0.0, by_noise=by_noise,
                failures=dict(failures.most_common()),
                failed_strategies={f"{k[0]} {k[1]}": v for k, v in failed_strategies.most_common()},
                contacts=sum(r.get("contacts", 0) for r in records),
                odometry_share=sum(r.get("odometry_m", 0.0) for r in records) / path if path > 0 else 0.0,
                last_stretch_share=sum(r.get("last_stretch_m", 0.0) for r in records) / path if path > 0 else 0.0,
                median_ratio=_median(r.get("ratio") for r in ok), path_m=path,
                sim_s=sum(r.get("sim", 0.0) for r in records), wall_s=sum(r.get("wall", 0.0) for r in records))


def per_map(records: list[dict]) -> dict[str, dict]:
    """:func:`summarize` of each map's records, by map name (in the order the maps first appear)."""
    names = list(dict.fromkeys(r["map"] for r in records))
    return {m: summarize([r for r in records if r["map"] == m]) for m in names}


def table_lines(records: list[dict], build_s: dict | None = None) -> list[str]:
    """The per-map table as text lines: successes of trials, contacts, odometry share, the successes' median
    path ratio and median last stretch (m), the place model's build time (from ``build_s``: map name -> s)
    and the trials' wall time (s)."""
    build_s = build_s or {}
    lines = [f"{'map':<12} {'ok':>5} {'contacts':>8} {'odom %':>6} {'ratio':>5} {'last m':>6} {'build s':>7} {'wall s':>7}"]
    for name, s in per_map(records).items():
        rs = [r for r in records if r["map"] == name]
        ratio = f"{s['median_ratio']:.2f}" if s["median_ratio"] is not None else "-"
        last = _median(r.get("last_stretch_m") for r in rs if r.get("success"))
        build = f"{build_s[name]:.0f}" if name in build_s else "-"
        lines.append(f"{name[:12]:<12} {s['succeeded']:>2}/{s['trials']:<2} {s['contacts']:>8} "
                     f"{100 * s['odometry_share']:>6.1f} {ratio:>5} {'-' if last is None else f'{last:.2f}':>6} "
                     f"{build:>7} {s['wall_s']:>7.0f}")
    return lines


def summary_lines(records: list[dict]) -> list[str]:
    """The summary as text lines, every failed trial named with its reason."""
    s = summarize(records)
    noise = sorted((k, v) for k, v in s["by_noise"].items() if k is not None)
    lines = [f"{s['succeeded']}/{s['trials']} trials succeeded ({100 * s['success_rate']:.1f} %"
             + "".join(f"; {k:g} px noise {a}/{b}" for k, (a, b) in noise) + ")",
             f"contacts: {s['contacts']}",
             f"path driven {s['path_m']:.0f} m: odometry moves {100 * s['odometry_share']:.1f} %, last stretches "
             f"{100 * s['last_stretch_share']:.1f} %; median path / shortest path (successes) "
             + (f"{s['median_ratio']:.2f}" if s["median_ratio"] is not None else "-"),
             f"simulated {s['sim_s']:.0f} s, wall clock {s['wall_s']:.0f} s in the trials"]
    if s["failures"]:
        lines.append("failures: " + ", ".join(f"{k} {v}" for k, v in s["failures"].items()))
    if s["failed_strategies"]:
        lines.append("failed strategies (replanned or not): " + ", ".join(f"{k} {v}" for k, v in s["failed_strategies"].items()))
    for r in records:
        if not r.get("success"):
            where = f" from {r['start']} to {r['goal']}" if r.get("start") is not None else ""
            lines.append(f"  FAILED {r['map']} seed {r['seed']} pair {r['index']} ({r.get('noise', 0):g} px){where}: "
                         f"{r.get('failure')}: {r.get('reason')}"
                         + (f" (final position {r['error']:.2f} m from the goal)" if r.get("error") is not None else ""))
    return lines
