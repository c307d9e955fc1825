"""Sweep of 4-point IBVS of a free-flying camera: success and convergence per interaction-matrix choice.

Run: python benchmarks/ibvs_sweep.py [N_STARTS] [SEED]
Prints, per choice, the successes, the failures with their reasons and the
smallest |rotation about the optical axis| that failed, the median number
of steps, and the worst deviation of the near-goal per-step error ratio
from 1 - lambda dt. Also the worst finite-difference relative errors of
the interaction matrices and the platform screw. The study is
:mod:`vgnav.sim.evaluation.ibvs`.
"""

from __future__ import annotations

import sys

import numpy as np

from vgnav.io import default_robot_config
from vgnav.sim.evaluation.ibvs import (
    CHOICES,
    IbvsSetup,
    choice_line,
    choice_sweep,
    fd_errors,
    fd_line,
)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    setup = IbvsSetup(default_robot_config(), n, seed)
    print(setup.head())
    for choice in CHOICES:
        print(choice_line(choice_sweep(setup, choice)))
    print(fd_line(fd_errors(np.random.default_rng(seed))))


if __name__ == "__main__":
    main()
