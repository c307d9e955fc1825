"""Benchmark 3: a full-loop step, vgnav against ir-sim (issue 15).

One control period of vgnav: a geometric-sensor frame (visibility of the wall with occlusion against every edge
of the map), the wall-following strategy in its task's processes, the safety monitor and the kinematics: the
loop ``vgnav servo wall`` runs (:func:`~vgnav.sim.experiments.wall_following_episode`); of ir-sim: ``env.step()`` of one differential-drive robot with a 200-beam 2-D lidar over the
same map's boundary, display off. On the paper's Fig. 4 wall (a 12 m wall in a 28 x 18 m box), from the Fig. 4
starts, and on home 15ded3a1: a step's time is a run's wall clock over its steps (the fastest of ``REPEATS``
runs, on both sides), the median over the runs. The ratio is ir-sim's
step time over vgnav's (above 1: vgnav steps faster).
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from vgnav.bench.peers import PEERS, PeerError, run_worker
from vgnav.bench.timing import Timing

FIG4_STARTS = [(-30.0, 0.5), (-120.0, 0.5), (0.0, 0.5), (-90.0, 0.5), (-30.0, -0.5), (0.0, 1.0)]
LIDAR = {"number": 200, "range_max": 10.0, "angle_range": math.pi}
IRSIM_STEPS = 200

__all__ = ["full_loop_benchmark"]


def _vgnav_fig4(starts) -> tuple[list[float], list[int], dict]:
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import wall_following_episode
    from vgnav.sim.scenarios import wall_scenario
    from vgnav.sim.sensors import make_sensor
    from vgnav.strategies.wall_following import WallFollowingParams

    robot = default_robot_config()
    sc = wall_scenario(distance_m=robot.strategies.wall_distance_m, post_height_m=robot.camera.height_m)
    params = WallFollowingParams.for_robot(robot, distance_m=sc.distance_m, stop_before_m=robot.strategies.stop_before_m,
                                           side=sc.side)
    def run(heading, offset):
        x, y, th = sc.start_pose(offset, heading)
        sensor = make_sensor(sc.world, robot, 0.0, 0, None, None)
        return lambda: wall_following_episode(sc.world, robot, sc.wall_id, (x, y, th), params, sensor, 180.0)
    run(*starts[0])()  # warm-up
    per_step, steps = [], []
    for heading, offset in starts:
        seconds, n = _fastest(lambda: run(heading, offset)())
        per_step.append(seconds / n)
        steps.append(n)
    runs = [{"start": list(sc.start_pose(o, h)), "goal": [12.0, sc.start_pose(o, h)[1], 0.0]} for h, o in starts]
    return per_step, steps, _scene("fig4", sc.world.plan.free_space, robot, runs)


HOME = "15ded3a1"  # the home of 401 vertices the issue names
REPEATS = 3
"""Each run is timed this many times, vgnav's and ir-sim's alike, and its fastest kept (on a shared machine a
moment's load otherwise decides the ratio)."""


def _fastest(go) -> tuple[float, int]:
    """The fastest of ``REPEATS`` runs of ``go()`` (an episode): its wall seconds and its steps."""
    best, steps = math.inf, 1
    for _ in range(REPEATS):
        t = time.perf_counter()
        ep = go()
        best, steps = min(best, time.perf_counter() - t), max(len(ep.trajectory), 1)
    return best, steps


def _scene(name, free_space, robot, runs) -> dict:
    """ir-sim's job for one scene: the free space's boundary rings as obstacles, one robot per run."""
    return {"name": name, "rings": [np.asarray(r.coords).tolist() for r in [free_space.exterior, *free_space.interiors]],
            "bounds": list(free_space.bounds), "step_time": robot.camera.frame_period_s, "radius": robot.base.radius_m,
            "lidar": LIDAR, "steps": IRSIM_STEPS, "warmup": 10, "runs": runs}


def _vgnav_home(path: str, n_runs: int) -> tuple[list[float], list[int], dict]:
    """Wall following on a home: the ``n_runs`` longest wall-following edges of its place graph, each run from its
    place's anchor heading along the wall, the strategy as the executor makes it (the wall's own distance and
    stop), occlusion against every edge of the map; the place model is built first, untimed."""
    from vgnav.floorplan import load_floor_plan
    from vgnav.io import default_robot_config
    from vgnav.places.build import build_place_model
    from vgnav.processes.strategies import wall_following_factory
    from vgnav.perception.landmark_map import LandmarkMap
    from vgnav.sim.experiments import wall_following_episode
    from vgnav.sim.sensors import make_sensor
    from vgnav.sim.world import World

    plan, robot = load_floor_plan(path), default_robot_config()
    model = build_place_model(plan, robot)
    world = World.for_robot(plan, robot, model.landmarks)
    robot_map = LandmarkMap.for_robot(plan, robot, model.landmarks)
    make = wall_following_factory(robot, robot_map)
    G, edges, seen = model.graph, [], set()
    for u, _, e in G.edges(data=True):
        if e.get("strategy") == "wall" and e.get("along") is not None and G.nodes[u]["kind"] == "place" \
                and e["landmark"] not in seen:
            seen.add(e["landmark"])
            edges.append((u, e))
    edges = sorted(edges, key=lambda ue: -float(ue[1]["length_m"]))[:n_runs]
    def episode(u, e):
        x, y = G.nodes[u]["anchor"]
        th = math.atan2(e["along"][1], e["along"][0])
        side = u.split(":")[2].split("#")[0]
        params = make(e["landmark"], side).params  # the wall's own distance and stop, as the executor's
        return (x, y, th), lambda: wall_following_episode(world, robot, e["landmark"], (x, y, th), params,
                                                          make_sensor(world, robot, 0.0, 0, None, None), 180.0,
                                                          robot_map)
    episode(*edges[0])[1]()  # warm-up
    per_step, steps, runs = [], [], []
    for u, e in edges:
        (x, y, th), go = episode(u, e)
        seconds, n = _fastest(go)
        per_step.append(seconds / n)
        steps.append(n)
        runs.append({"start": [x, y, th], "goal": [*e["end"], th]})
    return per_step, steps, _scene(HOME, plan.free_space, robot, runs)


def navigate_benchmark(n_pairs: int) -> dict:
    """``navigate()`` on the default office's prebuilt place model (geometric sensor, no noise), one run per
    ordered pair of rooms (the first ``n_pairs`` of the 30; start and goal as the room-to-room suite draws its
    trial (0, 0)), after one untimed warm-up run: the wall clock of each run, imports and the build excluded."""
    from vgnav.sim.evaluation import run_trial, trial_setup

    setup = trial_setup()
    n = len(setup.rooms)
    pairs = [(i, j) for i in range(n) for j in range(n) if i != j][:n_pairs]
    run_trial(setup, *pairs[0], 0, 0, 0.0)
    runs = [run_trial(setup, i, j, 0, 0, 0.0) for i, j in pairs]
    status = [str(getattr(r["status"], "value", r["status"])) for r in runs]
    return {**Timing.of(r["wall"] for r in runs).to_dict(), "succeeded": status.count("succeeded"),
            "runs": len(runs), "sim_median_s": float(np.median([r["sim"] for r in runs]))}


def full_loop_benchmark(n_starts: int, root: Path, n_pairs: int = 30, home: str | None = None) -> dict:
    """The benchmark over the first ``n_starts`` Fig. 4 starts and as many wall-following runs on ``home`` (the
    file of home 15ded3a1; left out when None), with ir-sim from its environment under ``root``; and
    ``navigate()`` over ``n_pairs`` room pairs of the office (:func:`navigate_benchmark`)."""
    per_step, steps, scene = _vgnav_fig4(FIG4_STARTS[:n_starts])
    result = {"scenes": {"fig4": {"vgnav": {**Timing.of(per_step).to_dict(), "steps": steps}}}}
    scenes = [scene]
    if home is not None:
        per_step, steps, scene = _vgnav_home(home, n_starts)
        result["scenes"][HOME] = {"vgnav": {**Timing.of(per_step).to_dict(), "steps": steps}}
        scenes.append(scene)
    result["navigate"] = navigate_benchmark(n_pairs)
    peer = PEERS["ir-sim"]
    python = peer.python(root)
    status = "not installed" if python is None else "ran"
    if python is not None:
        try:
            a = run_worker(python, "irsim_worker", {"scenes": [{**sc, "runs": [r for r in sc["runs"] for _ in range(REPEATS)]}
                                                               for sc in scenes]})
            for s in a["scenes"]:
                row = result["scenes"][s["name"]]
                per = [r["seconds_per_step"] for r in s["runs"]]
                row["ir-sim"] = Timing.of(min(per[k:k + REPEATS]) for k in range(0, len(per), REPEATS)).to_dict()
                row["ratio"] = row["ir-sim"]["median_s"] / row["vgnav"]["median_s"]
        except PeerError as err:
            status = f"failed: {err}"
    result["peer"], result["peer_status"] = peer.title, status
    return result
