"""BackOff (navigation.backoff): after the safety monitor's stop, away from the obstacle, by the probe ahead,
until the clearance is had; a way that does not open it given up for a turn away; stuck when nothing opens it."""

import math

import numpy as np
import pytest

from unicycle import drive
from vgnav.interfaces import Reason, Status
from vgnav.navigation.backoff import BackOff

RADIUS_M, PROBE_M, DT_S = 0.2, 0.05, 0.05


def wall_below(x, y, th):
    """A wall along y = 0 (free space above it): the disc's clearance and the clearance 5 cm ahead."""
    ahead = y + PROBE_M * math.sin(th)
    return {"clearance_m": y - RADIUS_M, "clearance_ahead_m": ahead - RADIUS_M}


def corridor(width_m):
    """Walls along y = 0 and y = ``width_m``."""
    def values(x, y, th):
        ahead = y + PROBE_M * math.sin(th)
        return {"clearance_m": min(y, width_m - y) - RADIUS_M,
                "clearance_ahead_m": min(ahead, width_m - ahead) - RADIUS_M}
    return values


@pytest.mark.parametrize("heading, direction", [(-math.pi / 2, -1.0), (-math.pi / 3, -1.0), (math.pi / 2, 1.0),
                                                (2.5, 1.0)])
def test_backs_away_from_the_wall_by_the_probe_ahead_until_the_clearance_is_had(heading, direction):
    """Facing the wall it reverses, facing away it goes forward: straight (no turn) until the clearance is
    ``clear_m``, and no farther than a frame's travel beyond it."""
    start = (1.0, RADIUS_M + 0.03, heading)
    run = drive(BackOff(clear_m=0.15, max_m=0.6, speed_m_s=0.1), start, wall_below, DT_S)
    assert run.status == Status.SUCCEEDED, run.reason
    v = np.array([c[0] for c in run.commands])
    assert np.all(v[v != 0.0] == direction * 0.1)
    assert all(c[1] == 0.0 for c in run.commands)  # no turn: straight away from what it ran up against
    x, y, th = run.end
    assert th == pytest.approx(heading, abs=1e-12)
    assert 0.15 <= y - RADIUS_M <= 0.15 + 0.1 * DT_S * abs(math.sin(heading)) + 1e-9
    travelled = math.hypot(x - start[0], y - start[1])
    assert travelled == pytest.approx((0.15 - 0.03) / abs(math.sin(heading)), abs=0.1 * DT_S + 1e-9)


def test_alongside_a_wall_it_turns_away_then_goes_forward():
    """Parallel to the wall neither way opens the clearance: given up after ``TRY_M``, a turn in place until
    the probe ahead opens it by ``OPENING_M`` (facing within about 45 deg of straight away), then forward."""
    start = (1.0, RADIUS_M + 0.03, 0.0)
    run = drive(BackOff(clear_m=0.15, max_m=0.6), start, wall_below, DT_S)
    assert run.status == Status.SUCCEEDED, run.reason
    x, y, th = run.end
    assert y - RADIUS_M >= 0.15
    assert PROBE_M * math.sin(th) >= BackOff.OPENING_M - 1e-9  # turned to face away from the wall
    assert math.sin(th) > math.cos(math.radians(46.0))
    assert abs(x - start[0]) <= BackOff.TRY_M + 0.1 * DT_S + 1e-9  # the way along the wall was given up


def test_in_a_corridor_too_narrow_for_the_clearance_it_stops_where_the_clearance_settles():
    """A corridor 0.56 m wide leaves the disc 0.08 m at most: short of ``clear_m`` (0.15 m) but over ``min_clear_m``
    (0.05 m); it stops near the middle once the clearance has not grown over ``settle_m``."""
    width = 2 * RADIUS_M + 0.16
    run = drive(BackOff(clear_m=0.15, max_m=0.6, min_clear_m=0.05), (1.0, RADIUS_M + 0.01, math.pi / 2),
                corridor(width), DT_S)
    assert run.status == Status.SUCCEEDED, run.reason
    y = run.end[1]
    assert min(y, width - y) - RADIUS_M >= 0.05
    assert abs(y - width / 2) < 0.05 + 0.1 * DT_S


@pytest.mark.parametrize("values", [
    lambda x, y, th: {"clearance_m": 0.02, "clearance_ahead_m": 0.02},  # nothing opens it, whichever way
    corridor(2 * RADIUS_M + 0.06),  # the most it offers is 0.03 m: under min_clear_m
])
def test_where_no_way_opens_the_clearance_it_fails_stuck(values):
    run = drive(BackOff(clear_m=0.15, max_m=0.6, min_clear_m=0.05), (1.0, RADIUS_M + 0.01, math.pi / 2), values, DT_S)
    assert run.status == Status.FAILED and run.reason == Reason.STUCK
    assert run.commands[-1] == (0.0, 0.0)  # it stops
    x, y, th = run.end
    assert math.hypot(x - 1.0, y - RADIUS_M - 0.01) < BackOff.TRY_M + 0.1 * DT_S + 1e-9
    assert th - math.pi / 2 >= math.tau - 1e-9  # it turned all the way round looking for a way out


def test_never_travels_more_than_max_m():
    """A clearance that keeps growing but too slowly to reach ``clear_m`` within ``max_m``: it fails stuck
    after ``max_m`` of travel."""
    def slope(x, y, th):
        c = 0.001 * (y - 1.0) + 0.01  # grows 1 mm per metre
        return {"clearance_m": c, "clearance_ahead_m": c + 0.001 * PROBE_M * math.sin(th)}
    run = drive(BackOff(clear_m=0.15, max_m=0.6, min_clear_m=0.05), (1.0, 1.0, math.pi / 2), slope, DT_S)
    assert run.status == Status.FAILED and run.reason == Reason.STUCK and run.commands[-1] == (0.0, 0.0)
    travelled = np.sum(np.linalg.norm(np.diff(run.poses[:, :2], axis=0), axis=1))
    assert 0.6 <= travelled <= 0.6 + 0.1 * DT_S + 1e-9
