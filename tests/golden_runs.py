"""Golden runs: what vgnav did before the ports-and-adapters redesign (issue 30), to be done again bit for bit.

Recorded once from main at commit ``BASE_COMMIT`` (``python tests/golden_runs.py record``) into
``tests/data/golden/``; those files are never recorded again. ``python tests/golden_runs.py check`` runs the
same cases on the code as it is and compares every record exactly (floats by their bits: a trajectory by the
SHA-256 of its float64 rows); ``tests/test_golden.py`` checks a sample in the suite.

The cases:

- ``rooms``: the suite's 60 room-to-room runs on the default office (every ordered pair of its six rooms,
  trial (0, 0) without noise and (1, 1) with 1 px);
- ``fig4``: the four wall-following runs of the paper's Fig. 4;
- ``door``: the door sweep of ``benchmarks/strategies_sweep.py`` (widths 0.7, 0.9 and 1.2 m, 0 and 1 px of
  noise, 20 starts each: 120 runs);
- ``real``: ten real-map pairs (the first two pairs of seed 0 on the five smallest homes of
  ``tests/data/maps``) with each sensor (geometric, and rendered at 320 x 240);
- ``places``: the place models' JSON (``vgnav places MAP --json``) and the saved place graph (``--save``) of
  the default office and those five homes, for each sensor;
- ``failures``: what the cases above never do (every one of them succeeds without a replan), through
  ``navigation_setup`` as ``vgnav run`` runs it: blocked doorways on the test map of two doors (the safety
  monitor's ``too_close``, the back-off, replans, no plan left), the goals of each kind, and the demo's route
  (R1 to R3) with each camera, and with D1 or D3 blocked.

Each record holds a run's status, reason, steps (texts, statuses, reasons, durations), plans and figures as
the run gave them, its trajectory's digest, row count and every ``SAMPLE_EVERY``-th row (to see where two runs
part), and for a strategy's episode its commands' digest and metrics.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import math
import multiprocessing
import sys
import tempfile
from pathlib import Path

import numpy as np

BASE_COMMIT = "1e34c4e"  # main before issue 30: "README: the rendered run's shares of cost, measured on the final code"
HERE = Path(__file__).parent
GOLDEN = HERE / "data" / "golden"
MAPS = HERE / "data" / "maps"
FIVE = ["616b8b90", "9ce9ab50", "1ee1491a", "604846b5", "51891573"]  # the five smallest homes (tests/test_real_maps.py)
SAMPLE_EVERY = 250
CASES = ("rooms", "fig4", "door", "real", "places", "failures")


# --- records ------------------------------------------------------------------------------------------------


def digest(array) -> str:
    """SHA-256 of ``array`` as C-ordered float64 (its exact bits)."""
    return hashlib.sha256(np.ascontiguousarray(np.asarray(array, dtype=np.float64)).tobytes()).hexdigest()


def plain(value):
    """``value`` as JSON data: enums and numpy scalars as Python ones, arrays and tuples as lists."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, str):
        return str(value)  # a StrEnum as its value
    return value


def trajectory_record(trajectory) -> dict:
    rows = np.asarray(trajectory, dtype=np.float64)
    sample = rows[::SAMPLE_EVERY].tolist() + ([rows[-1].tolist()] if len(rows) else [])
    return {"trajectory_sha256": digest(rows), "trajectory_rows": int(len(rows)), "trajectory_sample": sample}


PRE_OUTCOME_KEYS = ("outcome", "truth", "errors")  # what a run's JSON holds since the errors issue (32)


def navigation_record(result) -> dict:
    """A :class:`NavigationResult` as ``vgnav run --json`` gave it when the goldens were recorded, its trajectory as
    :func:`trajectory_record`: its status then was the truth's (the robot's, but a success the truth denied for a pose
    or place goal: today's ``judged_status`` and ``judged_reason``), and it had no outcome, truth or errors."""
    out = {k: v for k, v in result.to_dict().items() if k != "trajectory" and k not in PRE_OUTCOME_KEYS}
    out["status"], out["reason"] = result.judged_status, result.judged_reason
    return plain({**out, **trajectory_record(result.trajectory)})


def episode_record(episode, metrics, **extra) -> dict:
    """A strategy's :class:`Episode` (status, reason, trajectory, commands) and its metrics."""
    return plain({"status": episode.status, "reason": episode.reason, "steps": episode.steps,
                  "time_s": episode.time_s, "min_clearance_m": episode.min_clearance_m,
                  "contacts": episode.contacts, "travel_m": episode.travel_m,
                  "commands_sha256": digest(episode.commands), **trajectory_record(episode.trajectory),
                  "metrics": metrics, **extra})


# --- the cases ----------------------------------------------------------------------------------------------

_ROOMS = None


def _rooms_setup():
    global _ROOMS
    if _ROOMS is None:
        from vgnav.sim.evaluation import trial_setup

        _ROOMS = trial_setup("default")
    return _ROOMS


def room_jobs() -> list[tuple]:
    n = 6  # five offices and the corridor
    return [(i, j, k, 1.0 if k else 0.0) for i in range(n) for j in range(n) if i != j for k in (0, 1)]


def room_run(job) -> tuple[str, dict]:
    """Trial ``(k, k)`` from room ``i`` to room ``j``, as :func:`vgnav.sim.evaluation.run_trial` runs it."""
    from vgnav import navigate
    from vgnav.sim.evaluation import trial_poses
    from vgnav.sim.sensors import make_sensor
    from vgnav.sim.world import World

    i, j, k, noise = job
    setup = _rooms_setup()
    start, goal = trial_poses(setup, i, j, k, k)
    world = World.for_robot(setup.plan, setup.robot, setup.model.landmarks)
    sensor = make_sensor(world, setup.robot, noise, [i, j, k, k, 1])
    r = navigate(setup.model.graph, world, setup.robot, (start[0], start[1], math.radians(start[2])),
                 f"{goal[0]:.3f},{goal[1]:.3f},{goal[2]:.1f}", sensor)
    return f"room {i}->{j} trial {k} noise {noise:g}", {"start": start, "goal": goal, **navigation_record(r)}


def fig4_jobs() -> list[tuple]:
    from vgnav.figures import FIGURE4_STARTS

    return list(FIGURE4_STARTS)


def fig4_run(job) -> tuple[str, dict]:
    """One of the four Fig. 4 runs, as ``vgnav figure fig4`` and ``vgnav servo wall --figure4`` run them."""
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import wall_following_run
    from vgnav.sim.scenarios import wall_scenario

    h, o = job
    cfg = default_robot_config()
    scenario = wall_scenario(distance_m=cfg.strategies.wall_distance_m, post_height_m=cfg.camera.height_m)
    with np.errstate(all="ignore"):
        run = wall_following_run(cfg, h, o, scenario=scenario)
    return f"fig4 heading {h:g} offset {o:g}", episode_record(run.episode, run.metrics,
                                                                 wall_end_detected=run.wall_end_detected)


def door_jobs() -> list[tuple]:
    """The door sweep's cases (``benchmarks/strategies_sweep.py``): ``(width, noise, start, seed)``."""
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import door_world
    from vgnav.sim.scenarios import sample_door_starts

    robot = default_robot_config()
    jobs = []
    for width in (0.7, 0.9, 1.2):
        sc = door_world(robot, width)
        for noise in (0.0, 1.0):
            starts = sample_door_starts(sc, robot, np.random.default_rng(int(width * 100) + int(noise)), 20)
            jobs += [(width, noise, tuple(float(v) for v in s), k) for k, s in enumerate(starts)]
    return jobs


def door_run(job) -> tuple[str, dict]:
    from vgnav.io import default_robot_config
    from vgnav.sim.experiments import door_servoing_run

    width, noise, start, seed = job
    r = door_servoing_run(default_robot_config(), start, width, noise_px=noise, seed=seed, max_time_s=120.0)
    return (f"door {width:g} m noise {noise:g} start {seed}",
            episode_record(r.episode, r.metrics, start=start, setpoint=r.setpoint))


_REAL = {}


def _real_robot(sensor: str):
    from vgnav.io import default_robot_config
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor

    robot = default_robot_config()
    return robot if sensor == "geometric" else rendered_camera(robot_for_sensor(robot, "rendered"), 320, 240)


def _real_setup(prefix: str, sensor: str):
    if (prefix, sensor) not in _REAL:
        from vgnav.sim.evaluation import map_setup

        _REAL[prefix, sensor] = map_setup(next(MAPS.glob(f"{prefix}*.json")), _real_robot(sensor))
    return _REAL[prefix, sensor]


def real_jobs() -> list[tuple]:
    return [(prefix, sensor, k) for sensor in ("geometric", "rendered") for prefix in FIVE for k in (0, 1)]


def real_run(job) -> tuple[str, dict]:
    """Pair ``k`` of seed 0 on a home, as :func:`vgnav.sim.evaluation.run_map_trial` runs it."""
    import zlib

    from vgnav import navigate
    from vgnav.sim.evaluation import PAIR_NOISE_PX, draw_pairs
    from vgnav.sim.sensors import make_sensor
    from vgnav.sim.world import World

    prefix, sensor, k = job
    setup = _real_setup(prefix, sensor)
    start, goal = draw_pairs(setup.space, setup.name, 0, k + 1)[k]
    noise = PAIR_NOISE_PX if k % 2 else 0.0
    world = World.for_robot(setup.plan, setup.robot, setup.model.landmarks)
    s = make_sensor(world, setup.robot, noise, [0, zlib.crc32(setup.name.encode()), int(k), 1])
    r = navigate(setup.model.graph, world, setup.robot, (start[0], start[1], math.radians(start[2])),
                 f"{goal[0]:.4f},{goal[1]:.4f}", s)
    return f"real {prefix} {sensor} pair {k}", {"start": start, "goal": goal, **navigation_record(r)}


def places_jobs() -> list[tuple]:
    return [(m, sensor) for m in ("default", *FIVE) for sensor in ("geometric", "rendered")]


def places_run(job) -> tuple[str, dict]:
    """``vgnav places MAP --json --save FILE`` (for the rendered camera ``--robot`` a file with ``perception:
    {sensor: rendered}`` and door servoing's tilt of 18 deg: the robot ``vgnav run --sensor rendered`` builds
    its places for): the JSON printed (its digest, and the JSON with each polygon as the length of its
    coordinates' text), and the saved graph's digest, size and edge texts."""
    from vgnav.cli import main

    name, sensor = job
    source = "default" if name == "default" else str(next(MAPS.glob(f"{name}*.json")))
    with tempfile.TemporaryDirectory() as tmp:
        argv = ["places", source, "--json", "--save", str(Path(tmp) / "graph.json")]
        if sensor == "rendered":
            robot = Path(tmp) / "robot.yaml"
            robot.write_text("perception:\n  sensor: rendered\ntilt:\n  door_servoing_deg: 18\n")
            argv += ["--robot", str(robot)]
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            code = main(argv)
        saved = (Path(tmp) / "graph.json").read_bytes()
    graph = json.loads(saved)
    return f"places {name} {sensor}", {
        "exit": code, "json_sha256": hashlib.sha256(out.getvalue().encode()).hexdigest(),
        "json": _without_polygons(json.loads(out.getvalue())), "graph_sha256": hashlib.sha256(saved).hexdigest(),
        "graph_bytes": len(saved), "graph_nodes": len(graph["nodes"]), "graph_edges": len(graph["edges"]),
        "graph_texts": sorted(e.get("text", "") for e in graph["edges"])}


def _without_polygons(value):
    """The place model's JSON with each polygon's coordinates replaced by their count (the digest holds them)."""
    if isinstance(value, dict):
        return {k: (len(json.dumps(v)) if k == "polygon" else _without_polygons(v)) for k, v in value.items()}
    if isinstance(value, list):
        return [_without_polygons(v) for v in value]
    return value


TWO_DOORS = MAPS / "two_doors.yaml"
DEMO = ("default", (3.5, 2.5, 0.0), "15,2.5,90")  # the demo's route: figures.DEMO_START to DEMO_GOAL


def failures_jobs() -> list[tuple]:
    """``(name, map, start (x, y, theta_deg), goal, blocked doors, camera)``."""
    two = str(TWO_DOORS)
    m, start, goal = DEMO
    return [("two doors open", two, (2.0, 2.0, 0.0), "8,2,0", (), "geometric"),
            ("two doors D1 blocked", two, (2.0, 2.0, 0.0), "8,2,0", ("door:D1",), "geometric"),
            ("two doors D2 blocked", two, (2.0, 2.0, 0.0), "8,2,0", ("door:D2",), "geometric"),
            ("two doors both blocked", two, (2.0, 2.0, 0.0), "8,2", ("door:D1", "door:D2"), "geometric"),
            ("two doors landmark goal", two, (2.0, 1.2, 0.0), "door:D1", (), "geometric"),
            ("two doors pose goal with heading", two, (2.0, 1.2, 0.0), "7.5,3,-90", (), "geometric"),
            ("two doors place goal", two, (2.0, 1.2, 0.0), "door:D2:back", (), "geometric"),
            ("demo", m, start, goal, (), "geometric"),
            ("demo rendered 320x240", m, start, goal, (), "rendered"),
            ("demo D1 blocked", m, start, goal, ("door:D1",), "geometric"),
            ("demo D3 blocked", m, start, goal, ("door:D3",), "geometric"),
            ("demo D3 blocked rendered 320x240", m, start, goal, ("door:D3",), "rendered")]


def failures_run(job) -> tuple[str, dict]:
    """One of :func:`failures_jobs` as ``vgnav run`` runs it (``navigation_setup``, then its ``navigate``), with 0.5 px
    of pixel noise seeded 1; a goal with no plan at the start is recorded as that error."""
    from vgnav import navigation_setup
    from vgnav.errors import VgnavError

    name, source, start, goal, blocked, camera = job
    robot = _real_robot(camera)
    nav = navigation_setup(source, robot, blocked_doors=blocked, noise_px=0.5, seed=1)
    try:
        r = nav.navigate((start[0], start[1], math.radians(start[2])), goal)
    except VgnavError as err:
        return name, {"error": str(err)}
    return name, navigation_record(r)


RUNNERS = {"rooms": (room_jobs, room_run), "fig4": (fig4_jobs, fig4_run), "door": (door_jobs, door_run),
           "real": (real_jobs, real_run), "places": (places_jobs, places_run),
           "failures": (failures_jobs, failures_run)}


# --- recording and checking ---------------------------------------------------------------------------------


def golden_path(case: str) -> Path:
    return GOLDEN / f"{case}.json"


def load_golden(case: str) -> dict:
    return json.loads(golden_path(case).read_text())


def run_case(case: str, jobs=None, workers: int = 1) -> dict:
    """``{name: record}`` of ``case``'s runs (``jobs``: a subset of its jobs), on ``workers`` forked processes."""
    make_jobs, run = RUNNERS[case]
    jobs = make_jobs() if jobs is None else jobs
    if workers > 1 and sys.platform.startswith("linux"):
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            done = pool.map(run, jobs, chunksize=1)
    else:
        done = [run(job) for job in jobs]
    return {name: plain(record) for name, record in done}


def differences(golden: dict, now: dict, path: str = "") -> list[str]:
    """Where ``now`` differs from ``golden`` (exactly: floats by value, ``NaN`` equal to itself)."""
    if isinstance(golden, dict) and isinstance(now, dict):
        out = [f"{path}/{k}: missing" for k in golden if k not in now]
        out += [f"{path}/{k}: not in the golden record" for k in now if k not in golden]
        for k in golden:
            if k in now:
                out += differences(golden[k], now[k], f"{path}/{k}")
        return out
    if isinstance(golden, list) and isinstance(now, list):
        if len(golden) != len(now):
            return [f"{path}: {len(now)} items, golden {len(golden)}"]
        return [d for k, (a, b) in enumerate(zip(golden, now)) for d in differences(a, b, f"{path}[{k}]")]
    if isinstance(golden, float) and isinstance(now, float) and math.isnan(golden) and math.isnan(now):
        return []
    if type(golden) is not type(now) or golden != now:
        return [f"{path}: {now!r}, golden {golden!r}"]
    return []


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("action", choices=["record", "check"])
    ap.add_argument("--only", nargs="+", choices=CASES, default=list(CASES))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--outcomes", action="store_true",
                    help="with check: compare outcomes (status, reason, steps, final pose within 1e-6 m), not bits")
    args = ap.parse_args(argv)
    failed = 0
    for case in args.only:
        records = run_case(case, workers=args.workers)
        if args.action == "record":
            if golden_path(case).exists():
                print(f"{golden_path(case)} exists: golden runs are recorded once, never again", file=sys.stderr)
                return 2
            GOLDEN.mkdir(parents=True, exist_ok=True)
            golden_path(case).write_text(json.dumps({"base_commit": BASE_COMMIT, "runs": records}, indent=0) + "\n")
            print(f"{case}: {len(records)} runs recorded")
            continue
        golden = load_golden(case)["runs"]
        if args.outcomes:
            failed += report_outcomes(case, golden, records)
            continue
        diffs = differences(golden, records)
        bad = sorted({d.split("/")[1] for d in diffs})
        print(f"{case}: {len(golden) - len(bad)}/{len(golden)} runs the same bit for bit")
        for d in diffs[:20]:
            print("   ", d)
        failed += len(bad)
    return 1 if failed else 0


OUTCOME_POSE_TOL_M = 1e-6


def outcome(record: dict) -> dict:
    """What a run came to, as issue 31 compares runs: its status and reason, its steps (an episode's count, a
    navigation's executed strategies: text, status, reason), and its final pose (the trajectory's last row)."""
    steps = record.get("steps")
    if isinstance(steps, list):
        steps = [(e.get("text"), e.get("status"), e.get("reason")) for e in steps]
    sample = record.get("trajectory_sample") or [[math.nan] * 5]
    return {"status": record.get("status"), "reason": record.get("reason"), "steps": steps,
            "error": record.get("error"), "final": sample[-1][1:4]}


def outcome_differences(golden: dict, now: dict) -> list[str]:
    """How ``now``'s outcome differs from ``golden``'s: status, reason, steps, or the final position farther than
    ``OUTCOME_POSE_TOL_M`` (the heading within 1e-6 rad)."""
    a, b = outcome(golden), outcome(now)
    out = [f"{k}: {b[k]!r}, golden {a[k]!r}" for k in ("status", "reason", "steps", "error") if a[k] != b[k]]
    if not out and a["error"] is None:
        d = math.hypot(b["final"][0] - a["final"][0], b["final"][1] - a["final"][1])
        if not d <= OUTCOME_POSE_TOL_M or not abs(b["final"][2] - a["final"][2]) <= 1e-6:
            out.append(f"final pose {b['final']}, golden {a['final']} ({d:.2e} m apart)")
    return out


def report_outcomes(case: str, golden: dict, now: dict) -> int:
    """Print, for ``case``, how many runs keep their outcome, and each one that does not; the count that do not."""
    bad = {name: outcome_differences(golden[name], now.get(name, {})) for name in golden}
    bad = {name: d for name, d in bad.items() if d}
    print(f"{case}: {len(golden) - len(bad)}/{len(golden)} runs keep their outcome "
          f"(status, reason, steps, final pose within {OUTCOME_POSE_TOL_M:g} m)")
    for name, d in bad.items():
        print(f"    {name}: {'; '.join(d)}")
    return len(bad)


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    sys.exit(main())
