"""What the studies' run records share: one plain ``dict`` a run, with at least ``success`` (or a ``status``)
and ``noise`` (px); successes counted by a key, medians of what was measured, counts written as text."""

from __future__ import annotations

import numpy as np

__all__ = ["succeeded", "success_by", "median", "counts_text"]


def succeeded(record: dict) -> bool:
    """Whether a run succeeded: its ``success`` (a record without one has not)."""
    return bool(record.get("success"))


def success_by(records, key, ok=succeeded) -> dict:
    """``key(record) -> [succeeded, runs]`` (``ok``: whether a record succeeded), the keys in the order they first
    appear."""
    out = {}
    for r in records:
        got = out.setdefault(key(r), [0, 0])
        got[0] += ok(r)
        got[1] += 1
    return out


def median(values) -> float | None:
    """The median of ``values`` less their Nones (what was not measured); None when nothing is left."""
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def counts_text(counted) -> str:
    """``(what, count)`` pairs as ``what count, what count, ...``."""
    return ", ".join(f"{k} {v}" for k, v in counted)
