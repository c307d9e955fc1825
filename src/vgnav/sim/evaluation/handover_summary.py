"""The hand-over runs' records (:func:`~vgnav.sim.evaluation.handover.run_edge`) reduced: each run set's measured
``p_success`` (:func:`measured_p_success`) written on the place graph (:func:`annotate_graph`, read by
:func:`vgnav.places.planning.strategy_cost`), the summary (:func:`summarize_runs`) and as text
(:func:`summary_lines`, :func:`edge_line`, :func:`worst_edges`)."""

from __future__ import annotations

from collections import Counter

import networkx as nx
import numpy as np

from vgnav.sim.evaluation.records import counts_text, success_by

__all__ = ["measured_p_success", "annotate_graph", "summarize_runs", "summary_lines", "edge_line", "worst_edges"]


def measured_p_success(records: list[dict]) -> dict[tuple[str, str], tuple[float, int]]:
    """Per ``(place, text)``: ``(p_success, runs)``, the fraction of its runs that succeeded. The records must
    be of one map (place ids repeat across maps): else a ``ValueError``."""
    maps = {r["map"] for r in records}
    if len(maps) > 1:
        raise ValueError(f"records of {len(maps)} maps: p_success is measured per map")
    got = success_by(records, lambda r: (r["place"], r["text"]))
    return {key: (ok / n, n) for key, (ok, n) in got.items()}


def annotate_graph(G: nx.DiGraph, records: list[dict]) -> int:
    """Write the measured ``p_success`` and ``p_success_runs`` on every edge of ``G`` that ``records`` measured
    (all the edges of a run set's place and text); returns how many edges got them."""
    p = measured_p_success(records)
    n = 0
    for u, _, d in G.edges(data=True):
        got = p.get((u, d.get("text")))
        if got is not None and d.get("strategy"):
            d["p_success"], d["p_success_runs"] = float(got[0]), int(got[1])
            n += 1
    return n


def summarize_runs(records: list[dict]) -> dict:
    """``runs, succeeded, success_rate, edges`` (run sets), ``by_strategy`` (strategy -> [succeeded, runs]),
    ``by_noise`` (noise -> [succeeded, runs]), ``failures`` ((strategy, reason) counted, most frequent
    first), ``in_target`` (successes that ended in a target place), ``end_error_m`` (the successes' median
    and 95th percentile), ``sim_s`` and ``wall_s`` (totals)."""
    n = len(records)
    ok = [r for r in records if r["success"]]
    by_strategy = success_by(records, lambda r: r["strategy"])
    by_noise = success_by(records, lambda r: r["noise"])
    failures = Counter((r["strategy"], r["reason"]) for r in records if not r["success"])
    err = [r["end_error_m"] for r in ok]
    return dict(runs=n, succeeded=len(ok), success_rate=len(ok) / n if n else 0.0,
                edges=len({(r["map"], r["place"], r["text"]) for r in records}), by_strategy=by_strategy,
                by_noise=by_noise, failures=failures.most_common(), in_target=sum(r["in_target"] for r in ok),
                end_error_m=(float(np.median(err)), float(np.percentile(err, 95))) if err else None,
                sim_s=sum(r["sim_s"] for r in records), wall_s=sum(r["wall_s"] for r in records))


def summary_lines(records: list[dict]) -> list[str]:
    """:func:`summarize_runs` as text lines."""
    s = summarize_runs(records)
    lines = [f"{s['edges']} edges, {s['runs']} runs: {s['succeeded']} succeeded ({100 * s['success_rate']:.1f} %)"]
    for key, (a, b) in sorted(s["by_strategy"].items()):
        lines.append(f"  {key:<6} {a}/{b} ({100 * a / b:.1f} %)")
    for key, (a, b) in sorted(s["by_noise"].items()):
        lines.append(f"  noise {key:g} px: {a}/{b} ({100 * a / b:.1f} %)")
    if s["failures"]:
        lines.append("  failures: " + ", ".join(f"{k[0]} {k[1]} {v}" for k, v in s["failures"]))
    if s["end_error_m"] is not None:
        lines.append(f"  successes ending in a target place: {s['in_target']}/{s['succeeded']}; end error median "
                     f"{s['end_error_m'][0]:.3f} m, 95 % {s['end_error_m'][1]:.3f} m")
    lines.append(f"  simulated {s['sim_s']:.0f} s, wall clock {s['wall_s']:.0f} s (summed over runs)")
    return lines


def _short(text: str) -> str:
    return text if len(text) <= 58 else text[:55] + "..."


def edge_line(records: list[dict]) -> str:
    """One run set's records (of one map, place and text) as a line: map, edge index, place, text, successes of
    runs and the failures' reasons counted."""
    r0 = records[0]
    ok = sum(r["success"] for r in records)
    why = Counter(r["reason"] for r in records if not r["success"])
    return (f"{r0['map'][:8]} #{r0['index']:<3} {r0['place']:<18} {_short(r0['text']):<58} {ok:>2}/{len(records):<2}"
            + ("  " + counts_text(why.most_common()) if why else ""))


def worst_edges(run_sets: list[list[dict]], n: int) -> list[list[dict]]:
    """The ``n`` run sets (each a list of its records) with the lowest success fraction, of those with a failure
    (ties by map and edge index)."""
    worst = sorted(run_sets, key=lambda rs: (sum(r["success"] for r in rs) / len(rs), rs[0]["map"], rs[0]["index"]))
    return [rs for rs in worst if not all(r["success"] for r in rs)][:n]
