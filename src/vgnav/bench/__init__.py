"""``vgnav bench``: vgnav's hot paths timed side by side with the libraries a user would pick instead.

Each benchmark times vgnav and, on the identical input, a peer run in its own virtual environment through a
subprocess (:mod:`vgnav.bench.peers`: nothing is installed here, a peer that is not there is skipped and
named), and reports both figures and their ratio (:mod:`vgnav.bench.report`). Timings warm up first, then
time every input once, each a distinct seeded one (no answer reused across them), and give the median and
the spread (:mod:`vgnav.bench.timing`); preprocessing a peer may legitimately reuse, such as its environment
of the map, is timed and reported on its own. The figures are read off the machine, never compared with a
fixed number in a test.
"""

from vgnav.bench.runner import BENCHMARKS, run_benchmarks

__all__ = ["BENCHMARKS", "run_benchmarks"]
