"""Room-to-room navigation trials: seeded random starts and goals in the rooms of a floor plan, and the sweep over
every ordered pair of rooms.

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
record. The sweep (:func:`sweep_cells`, :func:`sweep_jobs`) runs the trials
of a grid or of its diagonal for every ordered pair; :func:`sweep_lines`
writes its results as text. Used by the suite's every-pair test and by
``benchmarks/navigation_sweep.py``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point

from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.rooms import rooms
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model
from vgnav.sim.evaluation.records import success_by
from vgnav.sim.navigation import navigate
from vgnav.robot import NO_ERRORS, ErrorModel
from vgnav.sim.run_errors import draw_run_errors, error_seed
from vgnav.sim.setup import run_world_and_camera

__all__ = ["TrialSetup", "trial_setup", "draw_pose", "trial_poses", "run_trial", "trial_or_error", "sweep_cells",
           "sweep_jobs", "sweep_head", "sweep_lines"]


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


def run_trial(setup: TrialSetup, i: int, j: int, s: int, g: int, noise_px: float, clearance_m: float = 0.5,
              errors: ErrorModel = NO_ERRORS) -> dict:
    """Trial ``(s, g)`` from room ``i`` to room ``j`` with ``noise_px`` of pixel noise (the sensor's generator
    seeded ``(i, j, s, g, 1)``): ``{pair, start_index, goal_index, noise, start, goal, status, reason,
    contacts, replans, error, path, sim, steps, wall, failed_steps}`` (``error`` the final position error,
    m; ``sim`` simulated and ``wall`` wall-clock seconds; ``failed_steps`` each failed strategy's text and
    reason). With ``errors`` the run's are drawn from the same seed (:func:`~vgnav.sim.run_errors.error_seed`), the
    record adds ``outcome``, the robot's ``verdict`` and the ``truth``."""
    robot, plan, model = setup.robot, setup.plan, setup.model
    start, goal = trial_poses(setup, i, j, s, g, clearance_m)
    seed = [i, j, s, g, 1]
    drawn = draw_run_errors(errors, error_seed(seed))
    world, sensor = run_world_and_camera(plan, model.landmarks, robot, drawn, noise_px, seed,
                                         keep_free=[start[:2], goal[:2]])
    t = time.perf_counter()
    r = navigate(model.graph, world, robot, (start[0], start[1], math.radians(start[2])),
                 f"{goal[0]:.3f},{goal[1]:.3f},{goal[2]:.1f}", sensor, errors=drawn)
    return dict(pair=(i, j), start_index=s, goal_index=g, noise=noise_px, start=start, goal=goal, status=r.judged_status,
                reason=r.judged_reason, outcome=r.outcome, contacts=r.collisions, replans=r.replans, error=r.final_position_error_m,
                path=r.path_length_m, sim=r.time_s, steps=len(r.executed), wall=time.perf_counter() - t,
                failed_steps=[[e["text"], e["reason"]] for e in r.executed if e["status"] != "succeeded"],
                verdict=[str(r.status.value), r.reason], truth=r.truth)



# ---------------------------------------------------------------------------------------------------------------
# The sweep: the trials of every ordered pair of rooms.

NOISY_PX = 1.0  # the pixel noise of the sweep's odd cells (the even ones run without)


def trial_or_error(setup: TrialSetup, job) -> dict:
    """:func:`run_trial` of ``job`` ``(i, j, s, g, noise_px)``; a trial that raises (a planning error) is a failed
    record ``{pair, start_index, goal_index, noise, status: "error", reason}``: a failure of the sweep too."""
    i, j, s, g, noise = job
    try:
        return run_trial(setup, i, j, s, g, noise)
    except Exception as err:  # a planning error is a failure of the sweep too
        return dict(pair=(i, j), start_index=s, goal_index=g, noise=noise, status="error",
                    reason=f"{type(err).__name__}: {err}")


def sweep_cells(grid: int | None, diagonal: int, noise_px: float | None = None) -> tuple[list[tuple], str]:
    """The trials ``(s, g, noise_px)`` run for each pair of rooms, and their form in words: with ``grid`` N every
    ``s`` and ``g`` below N (``NOISY_PX`` where ``s + g`` is odd), else the ``diagonal`` trials ``(k, k)``
    (``NOISY_PX`` where ``k`` is odd); ``noise_px`` (not None): that noise on every trial."""
    if grid:
        cells = [(s, g, NOISY_PX if (s + g) % 2 else 0.0) for s in range(grid) for g in range(grid)]
        form = f"{grid} x {grid} starts and goals per pair, 1 px noise where s + g is odd"
    else:
        cells = [(k, k, NOISY_PX if k % 2 else 0.0) for k in range(diagonal)]
        form = f"{diagonal} trials per pair, odd ones with 1 px noise"
    if noise_px is not None:
        cells = [(s, g, noise_px) for s, g, _ in cells]
        form += f" (here all with {noise_px:g} px)"
    return cells, form


def sweep_jobs(n_rooms: int, cells: list[tuple]) -> list[tuple]:
    """Every ordered pair ``(i, j)`` of ``n_rooms`` rooms by every cell: jobs ``(i, j, s, g, noise_px)``."""
    return [(i, j, s, g, noise) for i in range(n_rooms) for j in range(n_rooms) if i != j for s, g, noise in cells]


def _ok(record: dict) -> bool:
    return record["status"] == "succeeded"


def sweep_head(results: list[dict], n_rooms: int, form: str) -> str:
    """``ok/runs runs succeeded (rooms, ordered pairs; form)``."""
    return (f"{sum(map(_ok, results))}/{len(results)} runs succeeded ({n_rooms} rooms, {n_rooms * (n_rooms - 1)} "
            f"ordered pairs; {form})")


def _figures_lines(done: list[dict], ok: list[dict]) -> list[str]:
    """Contacts, replans, the successes' final position errors, path lengths and times of the trials that ran."""
    err = np.array([r["error"] for r in ok if r.get("error") is not None])
    lines = [f"contacts: {sum(r['contacts'] for r in done)} in {len(done)} runs; replans: "
             f"{sum(r['replans'] for r in done)} (runs with any: {sum(r['replans'] > 0 for r in done)})"]
    if len(err):
        lines.append(f"final position error (succeeded): median {np.median(err):.3f} m, 95th percentile "
                     f"{np.percentile(err, 95):.3f} m, max {err.max():.3f} m")
    lines.append(f"path length median {np.median([r['path'] for r in done]):.1f} m (max "
                 f"{max(r['path'] for r in done):.1f}); simulated time median {np.median([r['sim'] for r in done]):.0f} "
                 f"s; wall clock per run median {np.median([r['wall'] for r in done]):.1f} s")
    return lines


def _strategy_kind(text: str) -> str:
    return "door servoing" if text.startswith("RelPosition") else "wall following" if text.startswith(
        "FollowWall") else text.split("(")[0]


def _causes_lines(done: list[dict]) -> list[str]:
    """The failed strategies (BackOff aside) by kind and reason, most frequent first."""
    causes = {}
    for r in done:
        for text, reason in r["failed_steps"]:
            if text == "BackOff":
                continue
            key = (_strategy_kind(text), reason)
            causes[key] = causes.get(key, 0) + 1
    if not causes:
        return []
    return ["failed strategies (then replanned): " + ", ".join(
        f"{kind} {reason} {n}" for (kind, reason), n in sorted(causes.items(), key=lambda kv: -kv[1]))]


def sweep_lines(results: list[dict]) -> list[str]:
    """The sweep's results (:func:`trial_or_error` records) as text lines after :func:`sweep_head`: successes by
    noise and by pair, the figures of the trials that ran, the failed strategies, every failed trial."""
    lines = [f"  {noise:g} px noise: {a}/{b}" for noise, (a, b) in
             sorted(success_by(results, lambda r: r["noise"], _ok).items())]
    pairs = success_by(results, lambda r: r["pair"], _ok)
    lines += [f"  room {i} -> room {j}: {pairs[(i, j)][0]}/{pairs[(i, j)][1]}" for (i, j) in sorted(pairs)]
    done = [r for r in results if "contacts" in r]
    if done:
        lines += _figures_lines(done, [r for r in results if _ok(r)]) + _causes_lines(done)
    lines += [f"  FAILED room {r['pair'][0]} -> {r['pair'][1]} trial ({r['start_index']}, {r['goal_index']}) "
              f"(noise {r['noise']:g} px): start {r.get('start')}, goal {r.get('goal')}: {r['reason']}"
              for r in results if not _ok(r)]
    return lines
