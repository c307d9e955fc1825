"""The one search (paper 3.1, ``Search(s)``): the plan of where to look, shared by the strategies and the process."""

import dataclasses
import math

import numpy as np
import pytest

from vgnav.processes import LookingParams
from vgnav.interfaces import Proprioception, Status
from vgnav.strategies.search import PanSearch, SearchParams, SearchPlan, pan_rate_towards


def simulate(search: PanSearch, pan_rad: float, robot, t_end_s: float, dt: float = 1 / 30):
    """An ideal pan (the commanded rate within the robot's limits) and a base that turns as commanded."""
    t, w, rows = 0.0, 0.0, []
    while t <= t_end_s:
        step = search.step(Proprioception(t, 0.0, 0.0, 0.0, pan_rad, 0.0, w, 0.0), {})
        rows.append((t, pan_rad, step.command.w_rad_s, step.command.pan_rate_rad_s, step.status))
        if step.status != Status.RUNNING:
            break
        w = step.command.w_rad_s
        pan_rad = robot.pan.clip(pan_rad + step.command.pan_rate_rad_s * dt)
        t += dt
    return rows


def test_the_processes_set_points_are_steps_of_0_8_hfov_to_one_limit_and_then_the_other(robot):
    p = LookingParams.for_robot(robot).search
    plan = SearchPlan(p)
    plan.start(0.0, 0.3)
    step = 0.8 * p.hfov_rad
    up = [float(v) for v in np.arange(0.3, p.pan_max_rad, step)[1:]] + [p.pan_max_rad]
    down = [float(v) for v in np.arange(p.pan_max_rad, p.pan_min_rad, -step)[1:]] + [p.pan_min_rad]
    assert plan.setpoints == pytest.approx(up + down, abs=1e-12)
    right = SearchPlan(p, direction=-1.0)
    right.start(0.0, 0.3)
    assert right.setpoints[len(right.setpoints) // 2 - 1] > p.pan_min_rad and p.pan_min_rad in right.setpoints
    assert right.setpoints[-1] == p.pan_max_rad and right.setpoints[0] < 0.3


def test_the_strategies_sweep_keeps_the_old_pan_search_timing(robot):
    """Limits only, at 1 rad/s, and the old give-up time: a sweep there and back plus 1 s."""
    p = SearchParams.sweep(robot, 1.0)
    span = robot.pan.max_rad - robot.pan.min_rad
    assert p.base_turn_rad == 0.0  # 340 deg of pan and 60 deg of view see all round
    assert p.timeout_s == pytest.approx(2.0 * span / 1.0 + 1.0)
    rows = simulate(PanSearch(p, direction=-1.0), 0.0, robot, 60.0)
    t, pan, w, rate, status = map(np.array, zip(*rows))
    assert status[-1] == Status.FAILED and t[-1] == pytest.approx(p.timeout_s, abs=0.05)
    assert np.all(w == 0.0) and np.max(np.abs(rate)) <= 1.0 + 1e-12
    # right first, to the limit, then all the way to the other
    k_min = int(np.argmin(pan))
    assert pan[k_min] == pytest.approx(robot.pan.min_rad, abs=1e-3) and np.all(np.diff(pan[:k_min + 1]) <= 0)
    assert pan[k_min:].max() == pytest.approx(robot.pan.max_rad, abs=1e-3)
    assert t[k_min] == pytest.approx(math.radians(170) / 1.0, abs=0.04)  # 170 deg at 1 rad/s, as the old sweep
    assert t[int(np.argmax(pan))] == pytest.approx(math.radians(170 + 340) / 1.0, abs=0.07)


def test_with_a_narrow_pan_the_base_turns_for_what_the_pan_cannot_see(robot):
    narrow = dataclasses.replace(robot, pan=dataclasses.replace(robot.pan, min_rad=math.radians(-30),
                                                                max_rad=math.radians(30)))
    p = SearchParams.sweep(narrow, 1.0)
    assert p.base_turn_rad == pytest.approx(math.radians(360 - 120))
    rows = simulate(PanSearch(p, direction=1.0), 0.0, narrow, 60.0)
    t, pan, w, rate, status = map(np.array, zip(*rows))
    turning = np.flatnonzero(w > 0)
    first = turning[: int(np.argmax(np.diff(turning) > 1)) + 1] if np.any(np.diff(turning) > 1) else turning
    assert status[-1] == Status.FAILED
    # once round by what the pan cannot see (the base ideal: it turns as commanded), then the pan sweeps back
    assert len(first) / 30 * p.base_turn_rate_rad_s == pytest.approx(p.base_turn_rad, abs=math.radians(2))
    assert np.ptp(pan[first[-1] + 1:]) > math.radians(55)
    assert np.all(w >= 0.0)  # the way it looked first


def test_reset_starts_afresh(robot):
    search = PanSearch(SearchParams.sweep(robot, 1.0))
    simulate(search, 0.0, robot, 5.0)
    search.reset()
    assert not search.plan.started
    step = search.step(Proprioception(100.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0), {})
    assert step.status == Status.RUNNING and step.command.pan_rate_rad_s > 0  # left first, from the new pan


def test_pan_rate_towards_holds_the_view_against_the_base_and_clips():
    assert pan_rate_towards(0.5, 0.4, 0.0, 2.0, 2.0) == pytest.approx(0.2)
    assert pan_rate_towards(0.5, 0.5, 0.3, 2.0, 2.0) == pytest.approx(-0.3)
    assert pan_rate_towards(3.0, 0.0, 0.0, 2.0, 1.0) == 1.0 and pan_rate_towards(-3.0, 0.0, 0.0, 2.0, 1.0) == -1.0
