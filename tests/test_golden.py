"""The golden runs (``tests/golden_runs.py``): a sample of each case run again and compared bit for bit.

The golden files were recorded once from main before the ports-and-adapters redesign (issue 30) and are never
recorded again; ``python tests/golden_runs.py check`` compares all 216 runs and 12 place models.
"""

import pytest

import golden_runs as golden

SAMPLE = {
    "rooms": [(0, 1, 0, 0.0), (2, 5, 1, 1.0), (5, 0, 0, 0.0), (3, 4, 1, 1.0)],
    "fig4": [(-30.0, 1.0), (-90.0, 1.0)],
    "door": None,  # one start of each width and noise: chosen below from the sweep's cases
    "real": [("616b8b90", "geometric", 1), ("9ce9ab50", "rendered", 0)],
    "places": [("default", "geometric"), ("616b8b90", "rendered")],
}


def _jobs(case):
    if case == "door":
        jobs = golden.door_jobs()
        return [j for j in jobs if j[3] == 7]  # start 7 of each width and noise (six runs)
    return SAMPLE[case]


@pytest.mark.parametrize("case", list(SAMPLE))
def test_a_sample_of_the_golden_runs_is_the_same_bit_for_bit(case):
    recorded = golden.load_golden(case)
    assert recorded["base_commit"] == golden.BASE_COMMIT
    now = golden.run_case(case, _jobs(case))
    assert now and set(now) <= set(recorded["runs"])
    diffs = golden.differences({k: recorded["runs"][k] for k in now}, now)
    assert not diffs, "\n".join(diffs[:20])


def test_the_comparison_finds_a_changed_bit():
    """A record one float apart, or one step's reason apart, is not the same."""
    import math

    record = {"final": [1.0, 2.0], "executed": [{"reason": None}], "nan": math.nan}
    assert golden.differences(record, {"final": [1.0, 2.0], "executed": [{"reason": None}], "nan": math.nan}) == []
    assert golden.differences(record, {"final": [1.0, math.nextafter(2.0, 3.0)], "executed": [{"reason": None}],
                                       "nan": math.nan})
    assert golden.differences(record, {"final": [1.0, 2.0], "executed": [{"reason": "too_close"}], "nan": math.nan})
    assert golden.digest([[0.0, 1.0]]) != golden.digest([[-0.0, 1.0]])
