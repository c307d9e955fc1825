"""What ``vgnav bench`` runs, and its report (the figures printed as tables, and the JSON)."""

from __future__ import annotations

import json
import os
import platform
from pathlib import Path

import numpy as np

from vgnav.bench.peers import PEERS, peers_dir

__all__ = ["BENCHMARKS", "run_benchmarks", "machine"]

BENCHMARKS = ("visibility", "servo", "full-loop", "batch", "builds")
SHARED_HOUSEEXPO = Path("..") / "shared" / "maps" / "houseexpo"


def machine() -> dict:
    """The machine the figures come from."""
    return {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
            "cpus": os.cpu_count(), "python": platform.python_version()}


def _home_files(maps_dir: str | None) -> list[tuple[str, str]]:
    """(name, file) of the HouseExpo homes in ``maps_dir`` (default ``../shared/maps/houseexpo`` when there), by
    vertex count."""
    from vgnav.floorplan import load_floor_plan

    root = Path(maps_dir) if maps_dir else SHARED_HOUSEEXPO
    files = sorted(f for f in root.glob("*.json") if f.name != "INDEX.json") if root.is_dir() else []
    sized = []
    for f in files:
        fs = load_floor_plan(str(f)).free_space
        sized.append((len(fs.exterior.coords) + sum(len(h.coords) for h in fs.interiors), f.stem[:8], str(f)))
    return [(name, path) for _, name, path in sorted(sized)]


def _maps(maps_dir: str | None) -> list:
    """(name, free space) of the homes (:func:`_home_files`), by vertex count; the embedded office when there
    are none."""
    from vgnav.floorplan import load_floor_plan

    homes = _home_files(maps_dir)
    return [(name, load_floor_plan(path).free_space) for name, path in homes] or \
        [("default", load_floor_plan("default").free_space)]


def _ms(t: dict) -> str:
    return f"{1000 * t['median_s']:.2f} [{1000 * t['q1_s']:.2f}-{1000 * t['q3_s']:.2f}]"


def _visibility_lines(result: dict) -> list[str]:
    s = result["summary"]
    out = [f"1. visibility polygons: vgnav against {s['peer']} ({s['peer_status']})", "",
           "| map | vertices | vgnav ms (median [quartiles]) | VisiLibity1 ms | its environment ms | ratio | agree |",
           "|---|---|---|---|---|---|---|"]
    for r in result["rows"]:
        peer = r.get("visilibity")
        out.append(f"| {r['map']} | {r['vertices']} | {_ms(r['vgnav'])} | "
                   + (f"{_ms(peer)} | {1000 * peer['environment_s']:.2f} | {r['ratio']:.2f} | "
                      f"{r['agree']}/{r['observers']} (max {r['max_difference_m2']:.1e} m2) |" if peer
                      else "- | - | - | - |"))
    if "geometric_mean_ratio" in s:
        big = s["min_ratio_200_vertices"]
        out += ["", f"geometric mean ratio {s['geometric_mean_ratio']:.2f} (target >= 1), smallest on maps of 200 "
                f"vertices or more {big:.2f} (target >= 1)" if big is not None else
                f"geometric mean ratio {s['geometric_mean_ratio']:.2f} (target >= 1)",
                f"agreement: {100 * s['agree_share']:.1f} % of observers within 1e-6 of the area (target 99 %), "
                f"largest difference {s['max_difference_m2']:.1e} m2 (target 1e-4)",
                f"targets: speed {'met' if s['speed_met'] else 'missed'}, agreement "
                f"{'met' if s['agreement_met'] else 'missed'}"]
        for r in result["rows"]:
            for d in r.get("disagreements", ()):
                out.append(f"  {r['map']}: observer ({d['observer'][0]:.3f}, {d['observer'][1]:.3f}) differs by "
                           f"{d['difference_m2']:.3g} m2; of {d['samples']} points the segment test classifies "
                           f"{d['vgnav_wrong']} otherwise than vgnav, {d['peer_wrong']} than the peer")
    return out


def _servo_lines(r: dict) -> list[str]:
    out = [f"2. a servo iteration (project 4 points, interaction matrices, control law, pose update): vgnav's "
           f"ServoTask as `vgnav servo ibvs` runs it ({r['interaction']} L, lambda {r['lambda_per_s']:g}/s, dt {r['dt_s']:g} s, "
           f"run_free_camera_ibvs) against the {r['peer']}'s IBVS on its book's scene, {r['starts']} starts "
           f"({r['peer_status']})", "",
           "| | us / iteration (median [quartiles]) | iterations from the book's start | ratio | converged pose "
           "against the toolbox's |", "|---|---|---|---|---|"]
    for name in ("vgnav", "mvtb"):
        if name not in r:
            continue
        t = r[name]
        label = {"vgnav": "vgnav ServoTask", "mvtb": r["peer"]}[name]
        diff = t.get("pose_difference")
        out.append(f"| {label} | {1e6 * t['median_s']:.1f} [{1e6 * t['q1_s']:.1f}-{1e6 * t['q3_s']:.1f}] | "
                   f"{t['steps_book']} | " + (f"{t['ratio']:.1f} | " if "ratio" in t else "- | ")
                   + (f"{1000 * diff['translation_m']:.2f} mm, {np.degrees(diff['rotation_rad']):.3f} deg |" if diff
                      else "- |"))
    if "mvtb" in r:
        out += ["", "target: ServoTask at least 10x the toolbox's iteration: "
                + ("met" if r["vgnav"]["ratio"] >= 10 else "missed")]
    return out


def _full_loop_lines(r: dict) -> list[str]:
    out = [f"3. a full-loop step (geometric frame, strategy, kinematics) against {r['peer']} (one diff-drive robot, "
           f"200-beam lidar, display off) ({r['peer_status']})", "",
           "| scene | vgnav ms / step (median [quartiles]) | ir-sim ms / step | ratio (target >= 3) |", "|---|---|---|---|"]
    for name, row in r["scenes"].items():
        v, p = row["vgnav"], row.get("ir-sim")
        out.append(f"| {name} | {1000 * v['median_s']:.3f} [{1000 * v['q1_s']:.3f}-{1000 * v['q3_s']:.3f}] | "
                   + (f"{1000 * p['median_s']:.3f} [{1000 * p['q1_s']:.3f}-{1000 * p['q3_s']:.3f}] | "
                      f"{row['ratio']:.2f} |" if p else "- | - |"))
    nav = r.get("navigate")
    if nav:
        out += ["", f"navigate() on the office's prebuilt model, geometric sensor, {nav['runs']} room pairs: median "
                f"{nav['median_s']:.2f} s of wall clock [{nav['q1_s']:.2f}-{nav['q3_s']:.2f}], slowest {nav['max_s']:.2f} s "
                f"(target < 1 s); {nav['succeeded']}/{nav['runs']} arrived, median {nav['sim_median_s']:.0f} s simulated"]
    return out


def _run_visibility(quick, root, maps_dir):
    from vgnav.bench.visibility import visibility_benchmark

    return visibility_benchmark(_maps(maps_dir), 5 if quick else 20, root)


def _run_servo(quick, root, maps_dir):
    from vgnav.bench.servo import servo_benchmark

    return servo_benchmark(3 if quick else 10, root)


def _run_full_loop(quick, root, maps_dir):
    from vgnav.bench.full_loop import HOME, full_loop_benchmark

    home = next((path for name, path in _home_files(maps_dir) if name == HOME), None)
    return full_loop_benchmark(2 if quick else 6, root, 4 if quick else 30, home)


def _run_batch(quick, root, maps_dir):
    from vgnav.bench.batch import batch_benchmark
    from vgnav.bench.full_loop import HOME

    home = next((path for name, path in _home_files(maps_dir) if name == HOME), None)
    return batch_benchmark(500, 5, 10, home) if quick else batch_benchmark(10_000, 10, 100, home)


def _batch_lines(r: dict) -> list[str]:
    s, one = r["steps_per_s"], r["single_path"]
    out = [f"4. a batch of {r['episodes']} wall-following episodes on the Fig. 4 wall ({r['noise_px']:g} px noise), "
           f"one core, in {r['chunks']} chunks", "",
           "| scene | robot-steps / s (median [quartiles] over chunks) | episodes | succeeded | single-episode path "
           "steps / s | batch x single | same as single runs |", "|---|---|---|---|---|---|---|"]
    for name, x in (("Fig. 4 wall", r), (f"home {r['home']['map']}, {r['home']['wall']} ({r['home']['edges']} edges)"
                                          if "home" in r else None, r.get("home"))):
        if x is None:
            continue
        q, o = x["steps_per_s"], x["single_path"]
        out.append(f"| {name} | {q['median']:,.0f} [{q['q1']:,.0f}-{q['q3']:,.0f}] | {x['episodes']} | "
                   f"{x['succeeded']} | {o['steps_per_s']:,.0f} | {x['ratio_to_single_path']:.0f} | "
                   f"{o['same_outcome']}/{o['episodes']}, within {o['max_trajectory_difference']:.1e} |")
    out += ["", f"Fig. 4: {r['robot_steps']:,} robot-steps in {r['seconds']:.1f} s (CPU time / wall clock "
            f"{r.get('cpu_per_wall', float('nan')):.2f}: one core): {r['overall_steps_per_s']:,.0f} / s "
            f"(median {s['median']:,.0f}; target >= 1,000,000 / s); the first {one['episodes']} episodes equal their "
            f"single runs to {one['max_trajectory_difference']:.1e} (target 1e-9); target "
            + ("met" if r["target_met"] else "missed")]
    return out


def _run_builds(quick, root, maps_dir):
    from vgnav.bench.builds import build_benchmark

    homes = _home_files(maps_dir)
    if quick and homes:
        homes = [homes[0], homes[len(homes) // 2], homes[-1]]
    return build_benchmark(homes, [1, 2, 4] if quick else [1, 2, 4, 8, 16, 32, 64])


def _builds_lines(r: dict) -> list[str]:
    out = ["5. building the place model as maps grow (each in a fresh process)", "",
           "| map | vertices | places | build s | peak MB |", "|---|---|---|---|---|"]
    for row in r["rows"]:
        if "seconds" in row:
            out.append(f"| {row['map']} | {row['vertices']} | {row['places']} | {row['seconds']:.2f} | "
                       f"{row['peak_mb']:.0f} |")
        else:
            out.append(f"| {row['map']} | - | - | {row['error']} | - |")
    fmt = (lambda v: "-" if v is None else f"{v:.2f}")
    largest = r["largest_home_s"]
    out += ["", f"growth exponent: tiled offices {fmt(r['tiled_exponent'])} (target <= 1.3), homes by vertices "
            f"{fmt(r['homes_exponent'])}; the largest home {fmt(largest)} s (target < 10 s)"]
    planned = [row for row in r["rows"] if "plan" in row]
    if planned:
        out += ["", "6. planning on the tiled floors' place graphs (seeded queries: a point of one place to a pose in "
                "another; the last stretch's roadmap built once first)", "",
                "| map | graph nodes | roadmap s | query s (median [quartiles]) | slowest s | planned |",
                "|---|---|---|---|---|---|"]
        for row in planned:
            p = row["plan"]
            out.append(f"| {row['map']} | {row['nodes']} | {row['roadmap_s']:.2f} | {p['median_s']:.3f} "
                       f"[{p['q1_s']:.3f}-{p['q3_s']:.3f}] | {p['max_s']:.3f} | {row['planned']}/{p['n']} |")
    return out


_RUNS = {"visibility": _run_visibility, "servo": _run_servo, "full-loop": _run_full_loop, "batch": _run_batch,
         "builds": _run_builds}
_LINES = {"visibility": _visibility_lines, "servo": _servo_lines, "full-loop": _full_loop_lines,
          "batch": _batch_lines, "builds": _builds_lines}


def run_benchmarks(quick: bool = False, json_path: str | None = None, peers: str | None = None,
                   maps_dir: str | None = None, only=None, echo=print) -> dict:
    """Run the benchmarks (``only``: their names), print each table through ``echo``, and write everything to
    ``json_path`` (with the peers' versions and the machine) when given."""
    root = peers_dir(peers)
    versions = {}
    for name, peer in PEERS.items():
        py = peer.python(root)
        versions[name] = (peer.version(py) if py else None) or "not installed"
    echo(f"peers in {root}: " + ", ".join(f"{PEERS[n].title} {v}" for n, v in versions.items()))
    for name, v in versions.items():
        if v == "not installed":
            echo(f"  {PEERS[name].title} is not installed (skipped): {PEERS[name].install.replace('DIR', str(root))}")
    out = {"machine": machine(), "peers": versions, "quick": quick, "benchmarks": {}}
    for name in only or BENCHMARKS:
        res = _RUNS[name](quick, root, maps_dir)
        out["benchmarks"][name] = res
        echo("")
        for line in _LINES[name](res):
            echo(line)
    if json_path:
        tmp = Path(str(json_path) + ".part")
        tmp.write_text(json.dumps(out, indent=1))
        tmp.replace(json_path)
    return out
