"""The records of real-map trials (:func:`~vgnav.sim.evaluation.real_maps.run_map_trial`) reduced: the
summary (:func:`summarize`), per map (:func:`per_map`), and as text (:func:`table_lines`, :func:`summary_lines`)."""

from __future__ import annotations

from collections import Counter

from vgnav.sim.evaluation.real_maps import failure_kind
from vgnav.sim.evaluation.records import counts_text, median, success_by

__all__ = ["summarize", "per_map", "table_lines", "summary_lines"]


def summarize(records: list[dict]) -> dict:
    """Over trial records (:func:`~vgnav.sim.evaluation.real_maps.run_map_trial`; a record with ``status`` ``error`` counts as a failure):
    ``trials, succeeded, success_rate``, ``by_noise`` (noise -> [succeeded, trials]), ``failures`` (the
    :func:`~vgnav.sim.evaluation.real_maps.failure_kind` of each failed trial, counted, most frequent first), ``failed_strategies``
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
    by_noise = success_by(records, lambda r: r.get("noise"))
    return dict(trials=n, succeeded=len(ok), success_rate=len(ok) / n if n else 0.0, by_noise=by_noise,
                failures=dict(failures.most_common()),
                failed_strategies={f"{k[0]} {k[1]}": v for k, v in failed_strategies.most_common()},
                contacts=sum(r.get("contacts", 0) for r in records),
                odometry_share=sum(r.get("odometry_m", 0.0) for r in records) / path if path > 0 else 0.0,
                last_stretch_share=sum(r.get("last_stretch_m", 0.0) for r in records) / path if path > 0 else 0.0,
                median_ratio=median(r.get("ratio") for r in ok), path_m=path,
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
        last = median(r.get("last_stretch_m") for r in rs if r.get("success"))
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
        lines.append("failures: " + counts_text(s["failures"].items()))
    if s["failed_strategies"]:
        lines.append("failed strategies (replanned or not): " + counts_text(s["failed_strategies"].items()))
    for r in records:
        if not r.get("success"):
            where = f" from {r['start']} to {r['goal']}" if r.get("start") is not None else ""
            lines.append(f"  FAILED {r['map']} seed {r['seed']} pair {r['index']} ({r.get('noise', 0):g} px){where}: "
                         f"{r.get('failure')}: {r.get('reason')}"
                         + (f" (final position {r['error']:.2f} m from the goal)" if r.get("error") is not None else ""))
    return lines
