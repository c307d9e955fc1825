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
  and its clearance (disc to wall): :func:`~vgnav.sim.evaluation.handover_poses.pose_features`.

A run that raises instead of running is a failed record (:func:`run_error_record`), and ``--max-edges``'s
seeded subset of run sets is :func:`chosen_edges`. What a pose is like: :mod:`~vgnav.sim.evaluation.handover_poses`;
the records reduced (``p_success`` on the graph, the summary as text):
:mod:`~vgnav.sim.evaluation.handover_summary`. Used by ``benchmarks/handover_success.py`` and
``tests/test_handover_success.py``.
"""

from __future__ import annotations

import math
import time
import zlib
from dataclasses import dataclass
from pathlib import Path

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
from vgnav.sim.evaluation.handover_poses import pose_features
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.world import World

__all__ = ["MEASURED_STRATEGIES", "RUN_NOISE_PX", "EdgeRunSet", "HandoverSetup", "handover_setup", "edge_run_sets",
           "sample_poses", "chosen_edges", "run_edge", "run_error_record", "run_edge_set"]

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




def run_error_record(setup: HandoverSetup, edge: EdgeRunSet, k: int, pose, err: BaseException) -> dict:
    """The record of a run that raised ``err`` instead of running: a failure with reason ``error TYPE`` (``error``
    the message), its pose unmeasured (NaN)."""
    nan = float("nan")
    return dict(map=setup.name, index=edge.index, place=edge.place, text=edge.text, strategy=edge.strategy, k=k,
                noise=RUN_NOISE_PX if k % 2 else 0.0, pose=(float(pose[0]), float(pose[1]), math.degrees(pose[2])),
                success=False, status="error", reason=f"error {type(err).__name__}", error=str(err), contacts=0,
                sim_s=0.0, wall_s=0.0, end_error_m=nan, in_target=False, landmark_m=nan, bearing_deg=nan,
                place_edge_m=nan, clearance_m=nan)


def run_edge_set(setup: HandoverSetup, edge: EdgeRunSet, n: int) -> list[dict]:
    """``edge`` run from each of its ``n`` sampled hand-over poses (:func:`sample_poses`, :func:`run_edge`); a run
    that raises is its :func:`run_error_record` (a measured failure, not the measurement's end)."""
    poses = sample_poses(setup.model.graph.nodes[edge.place]["polygon"], setup.name, edge.index, n)
    out = []
    for k, pose in enumerate(poses):
        try:
            out.append(run_edge(setup, edge, pose, k))
        except Exception as err:  # one run's internal error is a measured failure, not the benchmark's end
            out.append(run_error_record(setup, edge, k, pose, err))
    return out


def chosen_edges(name: str, sets: list[EdgeRunSet], max_edges: int | None = None,
                 strategies=MEASURED_STRATEGIES) -> list[int]:
    """The indices of the run sets of map ``name`` to run, in order: all, or a seeded subset of ``max_edges``
    (``default_rng(crc32(name))`` choosing among all of ``sets``, so the same edges as in the full run), then those
    of ``strategies`` only."""
    n_sets = len(sets)
    if max_edges is None or max_edges >= n_sets:
        picked = list(range(n_sets))
    else:
        rng = np.random.default_rng(zlib.crc32(name.encode()))
        picked = sorted(int(i) for i in rng.choice(n_sets, size=max_edges, replace=False))
    return [i for i in picked if sets[i].strategy in strategies]
