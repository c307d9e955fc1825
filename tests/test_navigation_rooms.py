"""Issue 5's acceptance on the default office: every ordered pair of rooms, two runs (one with 1 px noise).

Rooms are the free space cut at every doorway. Each run starts at a seeded random pose in the first room
and ends at a seeded random goal pose in the second, both at least 0.5 m from obstacles
(:mod:`vgnav.sim.evaluation`, trials (0, 0) without noise and (1, 1) with 1 px); each must
succeed (within 0.10 m and 5 deg of the goal) with no contact. The 60 runs share the two CI cores (forked
workers). The larger sweep, 5 x 5 per pair, is ``benchmarks/navigation_sweep.py --grid 5``.
"""

import multiprocessing
import os
import sys

import pytest

from vgnav.sim.evaluation import run_trial, trial_setup

_SETUP = None


def _trial(job):
    i, j, k, noise = job
    return run_trial(_SETUP, i, j, k, k, noise)


@pytest.fixture(scope="module")
def setup():
    return trial_setup("default")


def test_every_ordered_pair_of_rooms_two_runs_succeed_without_contact(setup):
    global _SETUP
    _SETUP = setup
    n = len(setup.rooms)
    assert n == 6  # five offices and the corridor
    jobs = [(i, j, k, 1.0 if k else 0.0) for i in range(n) for j in range(n) if i != j for k in (0, 1)]
    workers = min(2, os.cpu_count() or 1)
    if sys.platform.startswith("linux") and workers > 1:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            results = pool.map(_trial, jobs, chunksize=1)
    else:
        results = [_trial(job) for job in jobs]
    assert len(results) == 60
    failed = [f"room {r['pair'][0]} -> {r['pair'][1]} ({r['noise']:g} px) from {r['start']} to {r['goal']}: "
              f"{r['reason']}" for r in results if r["status"] != "succeeded"]
    assert not failed, "\n".join(failed)
    assert sum(r["contacts"] for r in results) == 0
    assert all(r["error"] is not None and r["error"] <= 0.10 for r in results)
    # the start and goal are where the trial says, at least 0.5 m from obstacles, in their rooms
    from shapely.geometry import Point

    for r in results:
        i, j = r["pair"]
        for pose, room in ((r["start"], setup.rooms[i]), (r["goal"], setup.rooms[j])):
            assert room.covers(Point(pose[:2])) and setup.plan.free_space.boundary.distance(Point(pose[:2])) >= 0.5
