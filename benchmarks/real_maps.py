"""Navigation between seeded start/goal pairs on real maps (issue 11, item 5).

Over every map of ``../shared/maps/houseexpo`` (the HouseExpo homes) and the TurtleBot3 sandbox
(``../shared/maps/map_server/tb3_sandbox.yaml``), when ``../shared/maps`` is there (skipped with a message
otherwise): the first ``--pairs`` start/goal pairs of :func:`vgnav.sim.evaluation.pairs.draw_pairs` for
``--seed`` (start and goal uniform in the free space shrunk by 0.5 m, at least 3 m apart, in one connected
part of the free space shrunk by the robot's radius; 1 px of pixel noise on the odd pairs), each navigated
to its goal ``X,Y`` (:func:`~vgnav.sim.evaluation.real_maps.run_map_trial`). The maps run in a process pool
(``--workers``, default 2), the largest first; each worker builds its map's place model once. Prints a
line per map as it finishes, then the per-map table and the summary (success rate, failure reasons,
contacts, the odometry-move share, path against the shortest path, wall time) with every failed trial
named. ``--json FILE`` keeps every trial's record and the build times.

Run: python benchmarks/real_maps.py [--pairs 10] [--seed 0] [--maps NAME_OR_PATH ...] [--workers 2] [--json FILE]
     [--sensor rendered --image-size 320x240]
(``--maps``: a file, ``default`` for the embedded office, or the first characters of a shared map's name.)
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"


def shared_maps() -> list[Path]:
    """The HouseExpo homes (not INDEX.json) and the TurtleBot3 sandbox, those that are there."""
    homes = sorted(p for p in (SHARED / "houseexpo").glob("*.json") if p.name != "INDEX.json")
    sandbox = SHARED / "map_server" / "tb3_sandbox.yaml"
    return homes + ([sandbox] if sandbox.is_file() else [])


def resolve(names: list[str], known: list[Path]) -> list[str]:
    """``--maps`` as sources: a file or ``default`` as given, else the shared map whose name starts so."""
    out = []
    for name in names:
        if name == "default" or Path(name).is_file():
            out.append(name)
            continue
        hits = [p for p in known if p.stem.startswith(name)]
        if len(hits) != 1:
            sys.exit(f"--maps {name}: {'no' if not hits else len(hits)} shared maps match")
        out.append(str(hits[0]))
    return out


ROBOT = None  # the robot with the run's sensor and image size, set in main (forked workers inherit it)


def evaluate_map(job) -> tuple[str, float | None, list[dict]]:
    """One map's trials in a worker (:func:`vgnav.sim.evaluation.real_maps.evaluate_map` with ``ROBOT``)."""
    from vgnav.sim.evaluation.real_maps import evaluate_map as evaluate

    source, seed, n = job
    return evaluate(source, seed, n, ROBOT)


def _size(source: str) -> int:
    return Path(source).stat().st_size if Path(source).is_file() else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=10, help="start/goal pairs per map (default 10)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--maps", nargs="+", help="maps to run (default: every shared map)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", help="write every trial's record here")
    ap.add_argument("--sensor", choices=["geometric", "rendered"], default="geometric")
    ap.add_argument("--image-size", metavar="WxH", help="the camera's image size (default 640x480)")
    args = ap.parse_args()
    global ROBOT
    from vgnav.io import default_robot_config
    from vgnav.sim.evaluation.real_map_summary import summary_lines, table_lines
    from vgnav.perception.camera_models import rendered_camera, robot_for_sensor

    ROBOT = robot_for_sensor(default_robot_config(), args.sensor)
    if args.image_size:
        ROBOT = rendered_camera(ROBOT, *(int(v) for v in args.image_size.lower().split("x")))
    known = shared_maps() if SHARED.is_dir() else []
    if args.maps:
        sources = resolve(args.maps, known)
    elif not known:
        print(f"no maps at {SHARED}: skipped")
        return
    else:
        sources = [str(p) for p in known]
    jobs = [(s, args.seed, args.pairs) for s in sorted(sources, key=_size, reverse=True)]  # the largest first
    t0 = time.perf_counter()
    done: dict[str, tuple[float | None, list[dict]]] = {}
    with ProcessPoolExecutor(max_workers=args.workers, mp_context=multiprocessing.get_context("fork")) as pool:
        futures = [pool.submit(evaluate_map, job) for job in jobs]
        for f in as_completed(futures):
            name, build_s, records = f.result()
            done[name] = (build_s, records)
            ok = sum(r["success"] for r in records)
            build = f"model {build_s:.0f} s" if build_s is not None else "model failed"
            print(f"[{time.perf_counter() - t0:6.0f} s] {name}: {ok}/{len(records)} ({build})", flush=True)
    names = sorted(done)
    records = [r for n in names for r in done[n][1]]
    build = {n: done[n][0] for n in names if done[n][0] is not None}
    print()
    K = ROBOT.camera.intrinsics
    print(f"{len(names)} maps, {args.pairs} pairs each, seed {args.seed}, {args.sensor} sensor {K.width_px}x{K.height_px}; "
          f"{time.perf_counter() - t0:.0f} s wall clock with {args.workers} workers")
    print("\n".join(table_lines(records, build)))
    print()
    print("\n".join(summary_lines(records)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"pairs": args.pairs, "seed": args.seed, "build_s": build, "records": records}, f, indent=1,
                      default=list)


if __name__ == "__main__":
    main()
