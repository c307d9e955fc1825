"""Timing by distinct inputs: warm up, then time each input once; the median and the spread over them."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Iterable

import numpy as np

__all__ = ["Timing", "time_each"]


@dataclass(frozen=True)
class Timing:
    """Seconds over ``n`` timed inputs: the median and the quartiles (the spread), and the fastest and slowest."""

    median_s: float
    q1_s: float
    q3_s: float
    min_s: float
    max_s: float
    n: int

    @classmethod
    def of(cls, seconds: Iterable[float]) -> "Timing":
        s = np.asarray(list(seconds), float)
        if not len(s):
            nan = float("nan")
            return cls(nan, nan, nan, nan, nan, 0)
        q1, med, q3 = np.percentile(s, [25, 50, 75])
        return cls(float(med), float(q1), float(q3), float(s.min()), float(s.max()), len(s))

    def to_dict(self) -> dict:
        return {"median_s": self.median_s, "q1_s": self.q1_s, "q3_s": self.q3_s, "min_s": self.min_s,
                "max_s": self.max_s, "n": self.n}


def time_each(fn: Callable, inputs: list, warmup: list = ()) -> tuple[list, Timing]:
    """``fn`` on each of ``warmup`` untimed, then on each of ``inputs`` timed once (``time.perf_counter``):
    the results and their :class:`Timing`."""
    for x in warmup:
        fn(x)
    out, seconds = [], []
    for x in inputs:
        t = time.perf_counter()
        out.append(fn(x))
        seconds.append(time.perf_counter() - t)
    return out, Timing.of(seconds)
