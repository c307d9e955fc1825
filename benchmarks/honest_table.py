"""Today's robot measured honestly (issue 32): success, silent and false failures under the errors a real robot has.

The office's 60 room-to-room trials (every ordered pair of its six rooms, trial (0, 0) without pixel noise and
(1, 1) with 1 px: :func:`vgnav.sim.evaluation.rooms.run_trial`) and the shared HouseExpo homes (the first
``--pairs`` seeded pairs of each, 1 px on the odd ones: :func:`vgnav.sim.evaluation.real_maps.run_map_trial`), each
run under every condition: ``none``, each error of the ``realistic`` preset alone at its realistic size (the start's
position and heading together), ``realistic`` and ``rough``; with each ``--sensor``. A run's errors are drawn from
its own seed, the same draw in every condition (an error alone is the value it has in ``realistic``), so conditions
compare run for run. Every run's record goes to ``--jsonl`` as it finishes (``--resume``: the runs already there are
not run again); at the end a table per sensor: runs, success, silent failures, false failures, contacts and the
commonest failure reasons. Needs ``../shared/maps`` for the homes (only the office without it).

The records of the runs made so far are kept in ``benchmarks/results/honest_table_{geometric,rendered}.jsonl.gz``
(gunzip one to the ``--jsonl`` file and ``--resume`` to add the rest).

Run: python benchmarks/honest_table.py [--sensor geometric rendered] [--conditions none realistic ...]
     [--pairs 5] [--workers 2] [--jsonl FILE] [--resume] [--image-size 320x240] [--maps N]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"
ALONE = {  # each error of the realistic preset alone, by the fields it sets
    "wheel_scale": ("wheel_scale",), "wheel_drift": ("wheel_drift_rad_m",), "turn_scale": ("turn_scale",),
    "wheel_noise": ("wheel_noise_k_m",), "slip": ("slip",), "sill_kick": ("sill_kick_rad",),
    "start": ("start_xy_m", "start_heading_rad"), "focal": ("focal",), "principal_point": ("principal_point_px",),
    "tilt": ("tilt_rad",), "camera_height": ("camera_height_m",), "pan_offset": ("pan_offset_rad",),
    "walls": ("walls_m",), "posts": ("posts_m",), "obstacles": ("obstacles_per_100m2",), "sonar": ("proximity",),
}
CONDITIONS = ("none", "realistic", "rough", *ALONE)


def error_model(condition: str):
    from vgnav.robot import ERROR_PRESETS

    if condition in ERROR_PRESETS:
        return ERROR_PRESETS[condition]
    return ERROR_PRESETS["realistic"].only(*ALONE[condition])


def robot_for(sensor: str, image_size):
    from vgnav.io import default_robot_config
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor

    robot = robot_for_sensor(default_robot_config(), sensor)
    return rendered_camera(robot, *image_size) if sensor == "rendered" and image_size else robot


_SETUPS: dict = {}  # a worker's last place models (a map's jobs come one after another)


def _setup(sensor: str, where: str, image_size):
    key = (sensor, where)
    if key not in _SETUPS:
        while len(_SETUPS) >= 2:
            _SETUPS.pop(next(iter(_SETUPS)))
        robot = robot_for(sensor, image_size)
        if where == "office":
            from vgnav.sim.evaluation import trial_setup

            _SETUPS[key] = trial_setup("default", robot)
        else:
            from vgnav.sim.evaluation.real_maps import map_setup

            _SETUPS[key] = map_setup(where, robot)
    return _SETUPS[key]


def run_job(job) -> list[dict]:
    """The runs of one map and sensor (its place model built once a worker) under one condition, as records."""
    sensor, where, runs, conditions, image_size = job
    out = []
    try:
        setup = _setup(sensor, where, image_size)
    except Exception as err:  # a map whose model does not build: each of its runs an error
        return [dict(sensor=sensor, map=where, run=r, condition=c, outcome="error", reason=repr(err))
                for r in runs for c in conditions]
    for condition in conditions:
        for run in runs:
            out.append(_one(setup, sensor, where, run, condition))
    return out


def _one(setup, sensor: str, where: str, run, condition: str) -> dict:
    from vgnav.sim.evaluation.real_maps import run_map_trial
    from vgnav.sim.evaluation.rooms import run_trial

    t = time.perf_counter()
    rec = dict(sensor=sensor, map=Path(where).stem if where != "office" else "office", run=run, condition=condition)
    try:
        if where == "office":
            i, j, k = run
            r = run_trial(setup, i, j, k, k, 1.0 if k else 0.0, errors=error_model(condition))
        else:
            r = run_map_trial(setup, 0, run, errors=error_model(condition))
    except Exception as err:
        rec.update(outcome="error", reason=f"{type(err).__name__}: {err}", wall=time.perf_counter() - t)
        return rec
    verdict = r.get("verdict") or [r.get("status"), r.get("reason")]
    rec.update(outcome=r.get("outcome") or ("error" if r.get("status") == "error" else "failure"),
               verdict=verdict, reason=_reason(r), error_m=(r.get("truth") or {}).get("error_m"),
               contacts=int(r.get("contacts") or 0), replans=int(r.get("replans") or 0), wall=time.perf_counter() - t)
    return rec


def _reason(r: dict) -> str | None:
    """A failure's reason in a few words: the robot's own (its last failed strategy's), or the truth's."""
    if r.get("outcome") == "success":
        return None
    if r.get("outcome") == "silent_failure":
        return "silent: " + str((r.get("truth") or {}).get("reason"))
    failed = [s for s in (r.get("failed_steps") or []) if s[0] != "BackOff"]
    reason = str(r.get("reason") or "")
    head = reason.split(":")[0].split(" (")[0]
    if failed:
        return f"{head}: {failed[-1][1]}" if head and head != failed[-1][1] else str(failed[-1][1])
    return head or "failed"


def jobs_for(sensors, conditions, pairs: int, n_maps: int | None, image_size, done: set) -> list[tuple]:
    office = [(i, j, k) for i in range(6) for j in range(6) if i != j for k in (0, 1)]
    homes = sorted(p for p in (SHARED / "houseexpo").glob("*.json") if p.name != "INDEX.json")[:n_maps]
    out = []
    for sensor in sensors:
        for where, runs in [("office", office)] + [(str(h), list(range(pairs))) for h in homes]:
            name = "office" if where == "office" else Path(where).stem
            for c in conditions:
                todo = [list(r) if isinstance(r, tuple) else r for r in runs
                        if (sensor, name, json.dumps(list(r) if isinstance(r, tuple) else r), c) not in done]
                if todo:
                    out.append((sensor, where, todo, [c], image_size))
    return out


def table(records: list[dict], sensor: str, conditions) -> list[str]:
    lines = [f"### {sensor} camera", "", "| condition | runs | success | silent failures | false failures | contacts | "
             "failures by reason |", "|---|---|---|---|---|---|---|"]
    for c in conditions:
        rs = [r for r in records if r["sensor"] == sensor and r["condition"] == c]
        if not rs:
            continue
        n = len(rs)
        by = Counter(r["outcome"] for r in rs)
        why = Counter(r.get("reason") for r in rs if r["outcome"] != "success")
        top = "; ".join(f"{k} {v}" for k, v in why.most_common(4))
        lines.append(f"| {c} | {n} | {100 * by['success'] / n:.1f} % | {by['silent_failure']} | "
                     f"{by['false_failure']} | {sum(r.get('contacts', 0) for r in rs)} | {top} |")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sensor", nargs="+", default=["geometric"], choices=["geometric", "rendered"])
    ap.add_argument("--conditions", nargs="+", default=list(CONDITIONS), choices=CONDITIONS)
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--maps", type=int, default=None, help="only the first N homes")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--jsonl", default="honest_table.jsonl")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--image-size", default="320x240")
    args = ap.parse_args(argv)
    size = tuple(int(v) for v in args.image_size.split("x"))
    path = Path(args.jsonl)
    old = [json.loads(line) for line in path.read_text().splitlines() if line.strip()] if args.resume and \
        path.is_file() else []
    done = {(r["sensor"], r["map"], json.dumps(r["run"]), r["condition"]) for r in old}
    if not SHARED.is_dir():
        print("(no ../shared/maps: the office only)", file=sys.stderr)
    jobs = jobs_for(args.sensor, args.conditions, args.pairs, args.maps, size, done)
    records = list(old)
    t0 = time.perf_counter()
    with open(path, "a" if args.resume else "w") as out, ProcessPoolExecutor(args.workers) as pool:
        for fut in as_completed([pool.submit(run_job, j) for j in jobs]):
            for rec in fut.result():
                key = (rec["sensor"], rec["map"], json.dumps(rec["run"]), rec["condition"])
                if key in done:
                    continue
                records.append(rec)
                out.write(json.dumps(rec) + "\n")
            out.flush()
            print(f"{len(records)} runs, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    for sensor in args.sensor:
        print("\n".join(table(records, sensor, args.conditions)) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
