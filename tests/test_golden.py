"""The golden runs (``tests/golden_runs.py``): a sample of each case run again and compared bit for bit.

The golden files were recorded once from main before the ports-and-adapters redesign (issue 30) and are never
recorded again; ``python tests/golden_runs.py check`` compares all 216 runs and 12 place models. The door sweep's
runs are the exception since ``vgnav servo door`` runs door servoing as ``vgnav run`` does (issue 31:
``RelPosition(door, s_d) : Pass(door)`` in the one closed loop, the safety monitor on): each keeps its status and
reason, and ends within a centimetre of where it ended (``golden_runs.py check --outcomes`` lists them).
"""

import pytest

import golden_runs as golden

SAMPLE = {
    "rooms": [(0, 1, 0, 0.0), (2, 5, 1, 1.0), (5, 0, 0, 0.0), (3, 4, 1, 1.0)],
    "fig4": [(-30.0, 1.0), (-90.0, 1.0)],
    "door": None,  # one start of each width and noise: chosen below from the sweep's cases (outcomes compared)
    "real": [("616b8b90", "geometric", 1), ("9ce9ab50", "rendered", 0)],
    "places": [("default", "geometric"), ("616b8b90", "rendered")],
}


def _jobs(case):
    if case == "door":
        jobs = golden.door_jobs()
        return [j for j in jobs if j[3] == 7]  # start 7 of each width and noise (six runs)
    return SAMPLE[case]


@pytest.mark.parametrize("case", [c for c in SAMPLE if c != "door"])
def test_a_sample_of_the_golden_runs_is_the_same_bit_for_bit(case):
    recorded = golden.load_golden(case)
    assert recorded["base_commit"] == golden.BASE_COMMIT
    now = golden.run_case(case, _jobs(case))
    assert now and set(now) <= set(recorded["runs"])
    diffs = golden.differences({k: recorded["runs"][k] for k in now}, now)
    assert not diffs, "\n".join(diffs[:20])


def test_the_door_sweep_keeps_its_outcomes():
    """A start of each width and noise: the same status and reason, the robot through the door within 1 cm of where
    it ended before."""
    import math

    recorded = golden.load_golden("door")["runs"]
    now = golden.run_case("door", _jobs("door"))
    assert len(now) == 6
    for name, record in now.items():
        was, got = golden.outcome(recorded[name]), golden.outcome(record)
        assert (got["status"], got["reason"]) == (was["status"], was["reason"]) == ("succeeded", None), name
        assert math.dist(got["final"][:2], was["final"][:2]) < 0.01, name


def test_the_comparison_finds_a_changed_bit():
    """A record one float apart, or one step's reason apart, is not the same."""
    import math

    record = {"final": [1.0, 2.0], "executed": [{"reason": None}], "nan": math.nan}
    assert golden.differences(record, {"final": [1.0, 2.0], "executed": [{"reason": None}], "nan": math.nan}) == []
    assert golden.differences(record, {"final": [1.0, math.nextafter(2.0, 3.0)], "executed": [{"reason": None}],
                                       "nan": math.nan})
    assert golden.differences(record, {"final": [1.0, 2.0], "executed": [{"reason": "too_close"}], "nan": math.nan})
    assert golden.digest([[0.0, 1.0]]) != golden.digest([[-0.0, 1.0]])
