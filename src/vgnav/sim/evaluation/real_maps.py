"""Navigation between seeded start/goal pairs on real maps (issue 11): one trial a pair, and one map's trials.

:func:`run_map_trial` runs pair ``k`` of ``(map, seed)`` (:func:`~vgnav.sim.evaluation.pairs.draw_pairs`; 1 px
of pixel noise where ``k`` is odd, the sensor's generator seeded from ``seed``, the name and ``k``) to the pose
goal ``X,Y`` and returns a plain record; a trial is a pure function of the map, the seed and ``k``, so trials
can run in any order and in any process. :func:`evaluate_map` runs the first ``n`` of a map, a map or a trial
that raises giving :func:`error_record`\\ s. :func:`failure_kind` names what a failed trial's failure was; the
records' summary: :mod:`vgnav.sim.evaluation.real_map_summary`. Used by ``tests/test_real_maps.py`` and
``benchmarks/real_maps.py``.
"""

from __future__ import annotations

import math
import time
import zlib
from dataclasses import dataclass

import numpy as np

from vgnav.errors import VgnavError
from vgnav.floorplan import load_floor_plan
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model
from vgnav.sim.evaluation.pairs import PairSpace, draw_pairs, map_name, pair_space
from vgnav.sim.navigation import navigate
from vgnav.robot import NO_ERRORS, ErrorModel
from vgnav.sim.run_errors import draw_run_errors, error_seed
from vgnav.sim.setup import run_world_and_camera

__all__ = ["PAIR_NOISE_PX", "SUCCESS_M", "LAST_STRETCH", "MapSetup", "map_setup", "step_lengths", "run_map_trial",
           "error_record", "failure_kind", "evaluate_map"]

PAIR_NOISE_PX = 1.0  # the pixel noise of the odd-numbered pairs (the even ones run without)
SUCCESS_M = 0.10     # a trial succeeds when the robot's true final position is this near the goal's X,Y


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


def run_map_trial(setup: MapSetup, seed: int, index: int, errors: ErrorModel = NO_ERRORS) -> dict:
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
    (the goal unreachable, no place holds the start or the goal) is a failed trial with that reason. With
    ``errors`` the run's are drawn from the sensor's seed (:func:`~vgnav.sim.run_errors.error_seed`); the record adds
    ``outcome``, the robot's ``verdict`` and the ``truth``."""
    robot, model, name = setup.robot, setup.model, setup.name
    start, goal = draw_pairs(setup.space, name, seed, index + 1)[index]
    noise = PAIR_NOISE_PX if index % 2 else 0.0
    shortest = float(setup.roadmap.lengths_to(np.array(goal), np.array([start[:2]]))[0])
    record = dict(map=name, seed=int(seed), index=int(index), noise=noise, start=start, goal=goal,
                  shortest=shortest if math.isfinite(shortest) else None)
    # (the trailing 1: numpy's SeedSequence reads [a, b] and [a, b, 0] alike, and the pairs use [seed, crc32])
    run_seed = [int(seed), zlib.crc32(name.encode()), int(index), 1]
    drawn = draw_run_errors(errors, error_seed(run_seed))
    t = time.perf_counter()
    try:
        world, sensor = run_world_and_camera(setup.plan, model.landmarks, robot, drawn, noise, run_seed,
                                             keep_free=[start[:2], goal[:2]])
        r = navigate(model.graph, world, robot, (start[0], start[1], math.radians(start[2])),
                     f"{goal[0]:.4f},{goal[1]:.4f}", sensor, errors=drawn)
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
    record.update(success=error <= SUCCESS_M, final=final, error=error, status=str(r.judged_status.value),
                  reason=r.judged_reason, outcome=r.outcome, failed_steps=[[s["text"], s["reason"]] for s in steps if s["status"] != "succeeded"],
                  steps=steps, contacts=int(r.collisions), replans=int(r.replans), path=path,
                  ratio=path / shortest if math.isfinite(shortest) and shortest > 0 else None, odometry_m=odometry,
                  odometry_share=odometry / path if path > 0 else 0.0,
                  last_stretch_m=float(sum(s["m"] for s in steps if s["strategy"] == LAST_STRETCH)),
                  plan=list(r.plan), sim=float(r.time_s), wall=wall, verdict=[str(r.status.value), r.reason],
                  truth=r.truth)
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



def evaluate_map(source, seed: int, n: int, robot=None) -> tuple[str, float | None, list[dict]]:
    """The first ``n`` trials of the map at ``source`` for ``seed`` (:func:`map_setup` for ``robot``, then
    :func:`run_map_trial`): ``(name, seconds to build the place model or None, records)``; a map whose model
    does not build gives ``n`` :func:`error_record`\\ s, and so does each trial that raises."""
    name = map_name(source)
    try:
        setup = map_setup(source, robot)
    except Exception as err:  # the map's failure is the evaluation's result, not its end
        return name, None, [error_record(name, seed, k, err) for k in range(n)]
    records = []
    for k in range(n):
        try:
            records.append(run_map_trial(setup, seed, k))
        except Exception as err:
            records.append(error_record(name, seed, k, err))
    return name, setup.build_s, records
