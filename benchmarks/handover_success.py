"""Hand-over success of the place graph's strategy edges (issue 11, item 3): each door and wall edge run from
sampled hand-over poses in its source place.

For each map (default: the shared homes 0a1b29db, a13f74d4 and 49a664d9, from ``../shared/maps/houseexpo``
or, where that is absent, their copies in ``tests/data/maps``) the place model is built once
(:func:`vgnav.sim.evaluation.handover.handover_setup`), and every run set of its door and wall edges (one per
``(place, task text)``, :func:`~vgnav.sim.evaluation.handover.edge_run_sets`) runs from ``--poses`` hand-over
poses: positions uniform in the source place, heading uniform, seeded ``[crc32(map name), edge index]``,
1 px of pixel noise on the odd-numbered poses (:func:`~vgnav.sim.evaluation.handover.run_edge`). A run succeeds
when the strategy succeeds without contact. ``--max-edges K`` runs a seeded subset of K run sets per map
(``default_rng(crc32(map name))``; the same edges, and the same poses, as in the full run); ``--strategies``
keeps only the edges of those strategies (of that subset).

The run sets go to a process pool (``--workers``, default 2; the workers inherit the models by fork).
Prints a line per run set as it finishes, then per map and overall: success rate by strategy and noise,
failures by strategy and reason, the ``--worst`` edges with their reasons, and success by kind of
hand-over pose (facing away from the landmark, near the place's edge, little clearance, far from the
landmark). ``--save FILE`` writes each map's place graph (:func:`vgnav.io.place_graph_file.save_place_graph`)
with each measured edge's ``p_success`` and ``p_success_runs`` (with several maps, ``{map}`` in FILE is the
map's name, else the name's first 8 characters go before the suffix); ``--json FILE`` keeps every run's record.

Run: python benchmarks/handover_success.py [--maps 0a1b29db ...] [--poses 20] [--max-edges K]
[--strategies door wall] [--workers 2] [--save FILE] [--json FILE] [--worst 10]
(``--maps``: a file, or the first characters of a shared home's name.)
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from vgnav.sim.evaluation.handover import MEASURED_STRATEGIES

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared" / "maps" / "houseexpo"
COPIES = ROOT / "tests" / "data" / "maps"
DEFAULT_MAPS = ("0a1b29db", "a13f74d4", "49a664d9")

_SETUPS: dict = {}  # map name -> (HandoverSetup, run sets): built in the parent, inherited by the forked workers


def map_dir() -> Path:
    """Where the homes are read from: the shared maps, else the test data's copies."""
    return SHARED if SHARED.is_dir() else COPIES


def resolve(names) -> list[Path]:
    """``--maps`` as files: a file as given, else the one home in :func:`map_dir` whose name starts so."""
    out = []
    for name in names:
        if Path(name).is_file():
            out.append(Path(name))
            continue
        hits = sorted(p for p in map_dir().glob(f"{name}*.json") if p.name != "INDEX.json")
        if len(hits) != 1:
            sys.exit(f"--maps {name}: {'no' if not hits else len(hits)} homes in {map_dir()} match")
        out.append(hits[0])
    return out


def run_job(job) -> list[dict]:
    """One run set in a worker: ``(map name, edge index, poses)`` -> its records."""
    from vgnav.sim.evaluation.handover import run_edge_set

    name, index, n = job
    setup, sets = _SETUPS[name]
    return run_edge_set(setup, sets[index], n)


def save_path(template: str, name: str, several: bool) -> Path:
    """Where map ``name``'s graph goes: ``{map}`` in the template formatted, else with several maps the
    name's first 8 characters before the suffix."""
    if "{map}" in template:
        return Path(template.format(map=name))
    p = Path(template)
    return p.with_name(f"{p.stem}-{name[:8]}{p.suffix}") if several else p


def write_records(path: str, args, records: list[dict]) -> None:
    """Every run's record as JSON (``{poses, max_edges, records}``), written whole each time."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(path).with_suffix(".tmp")
    tmp.write_text(json.dumps({"poses": args.poses, "max_edges": args.max_edges, "records": records}))
    tmp.replace(path)


def _arguments():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", nargs="+", default=list(DEFAULT_MAPS), help="homes (default: the three shared ones)")
    ap.add_argument("--poses", type=int, default=20, help="hand-over poses per edge (default 20)")
    ap.add_argument("--max-edges", type=int, help="a seeded subset of this many edges per map")
    ap.add_argument("--strategies", nargs="+", choices=MEASURED_STRATEGIES, default=list(MEASURED_STRATEGIES),
                    help="run only the edges of these strategies (default: door wall)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--save", metavar="FILE", help="write each map's place graph with the measured p_success")
    ap.add_argument("--json", metavar="FILE", help="write every run's record")
    ap.add_argument("--worst", type=int, default=10, help="how many of the worst edges to list (default 10)")
    return ap.parse_args()


def _jobs(args) -> list[tuple]:
    """Each map's set-up built (into ``_SETUPS``) and its run sets chosen: the jobs, the maps interleaved."""
    from vgnav.sim.evaluation.handover import chosen_edges, edge_run_sets, handover_setup

    jobs = []
    for source in resolve(args.maps):
        setup = handover_setup(source)
        sets = edge_run_sets(setup.model.graph)
        _SETUPS[setup.name] = (setup, sets)
        picked = chosen_edges(setup.name, sets, args.max_edges, args.strategies)
        print(f"{setup.name}: {len(sets)} door/wall edges (place, text), running {len(picked)} x {args.poses} poses "
              f"(model {setup.build_s:.1f} s)", flush=True)
        jobs += [(rank, setup.name, i) for rank, i in enumerate(picked)]
    return [(name, i, args.poses) for _, name, i in sorted(jobs)]  # the maps interleaved: a partial run has each


def _report(args, done: dict, everything: list[dict]) -> None:
    """Per map and overall, the worst edges, success by kind of pose."""
    from vgnav.sim.evaluation.handover_poses import pose_kind_lines
    from vgnav.sim.evaluation.handover_summary import edge_line, summary_lines, worst_edges

    for name, sets in done.items():
        print(f"\n{name}:")
        print("\n".join(summary_lines([r for rs in sets for r in rs])))
    if len(done) > 1:
        print("\nall maps:")
        print("\n".join(summary_lines(everything)))
    worst = worst_edges([rs for name in done for rs in done[name]], args.worst)
    if worst:
        print(f"\nthe worst {len(worst)} edges:")
        for rs in worst:
            print("  " + edge_line(rs))
    print("\nsuccess by kind of hand-over pose:")
    print("\n".join(pose_kind_lines(everything)))


def _save(args, done: dict) -> None:
    """Each map's place graph with the measured p_success, to ``--save``."""
    from vgnav.io.place_graph_file import save_place_graph
    from vgnav.sim.evaluation.handover_summary import annotate_graph

    for name, (setup, _) in _SETUPS.items():
        G = setup.model.graph.copy()
        n = annotate_graph(G, [r for rs in done[name] for r in rs])
        path = save_path(args.save, name, len(_SETUPS) > 1)
        path.parent.mkdir(parents=True, exist_ok=True)
        save_place_graph(G, path, "--save")
        print(f"wrote {path} ({n} edges with p_success)")


def main():
    args = _arguments()
    from vgnav.sim.evaluation.handover_summary import edge_line

    t0 = time.perf_counter()
    jobs = _jobs(args)
    done: dict[str, list[list[dict]]] = {name: [] for name in _SETUPS}
    with ProcessPoolExecutor(max_workers=args.workers, mp_context=multiprocessing.get_context("fork")) as pool:
        futures = [pool.submit(run_job, job) for job in jobs]
        for f in as_completed(futures):
            records = f.result()
            done[records[0]["map"]].append(records)
            print(f"[{time.perf_counter() - t0:6.0f} s] {edge_line(records)}", flush=True)
            if args.json:  # kept current as run sets finish, so that a stopped run keeps what it measured
                write_records(args.json, args, [r for name in done for rs in done[name] for r in rs])
    everything = [r for name in done for rs in done[name] for r in rs]
    print()
    print(f"{len(done)} maps, {args.poses} poses per edge; {time.perf_counter() - t0:.0f} s wall clock with "
          f"{args.workers} workers")
    _report(args, done, everything)
    if args.save:
        _save(args, done)
    if args.json:
        write_records(args.json, args, everything)


if __name__ == "__main__":
    main()
