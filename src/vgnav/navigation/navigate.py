"""Executing a plan: each edge's task expression run on the robot's body, with replanning (MODEL.md 6-7).

:func:`navigate` plans on the place graph from the start to the goal and runs the plan's strategies one after
another on the robot's body, handing over where each ends (the next strategy's Search finds its landmark; nobody
initialises anything). When a strategy fails (a blocked door, features lost for good, the safety monitor's
``too_close``) its edge is marked: dearer by ``failed_penalty_m`` after a first failure (a noisy glimpse, a bad
hand-over pose: another way is preferred, but it stays for when there is none), taken out of the graph after
``tries_per_edge`` failures; and the robot replans from where it believes it is (its localization: the place
graph's places are regions of the floor). It gives up only when no plan is left (reason ``no_plan``, with the last
failure).

Goals: a landmark id is met when its strategy completes (the plan's last step), a place id on arriving inside it, a
pose ``X,Y[,THETA_DEG]`` by the last stretch (:func:`last_stretch`), which runs on odometry from the last landmark
fix (the end of the last strategy) and the fixes the landmarks in view give, for at most ``max_odometry_m`` with no
fix; farther is a failure, reason ``no_fix``. What the robot reports is what it believes: whether the world agrees
(the robot within the tolerances of a pose goal, inside a goal place) is the simulator's evaluation's to judge
(:func:`vgnav.sim.navigation.navigate`).

The pieces: :class:`~vgnav.navigation.planner.Planner` (plans, and the marks failures leave on its copy of the
graph), :class:`~vgnav.navigation.runs.Runs` (processes run one after another on the body),
:class:`~vgnav.navigation.runs.EdgeRunner` (one plan step, marking a failure and backing off after ``too_close``; an
odometry move of the place graph runs as :func:`~vgnav.navigation.goto.go_to`), :func:`last_stretch` (GoTo to a pose
goal); :func:`navigate` composes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from vgnav.interfaces import Body, Perception, Status
from vgnav.navigation.goto import go_to
from vgnav.navigation.params import NavigationParams
from vgnav.navigation.planner import Planner, fix_sight, stretch_roadmap
from vgnav.navigation.runs import EdgeRunner, Runs
from vgnav.places.graph import Goal, parse_goal

__all__ = ["StretchOutcome", "last_stretch", "NavigationOutcome", "navigate"]


@dataclass(frozen=True)
class StretchOutcome:
    """How the last stretch to a pose ended, as the robot knows it: its GoTo's ``status`` and ``reason``, the
    longest run on odometry between full fixes (``odometry_m``) and how the pose was fixed (``approach``)."""

    status: Status
    reason: str | None
    odometry_m: float
    approach: str


def last_stretch(runs: Runs, landmark_map, robot_cfg, roadmap, goal_xy, goal_theta_rad,
                 params: NavigationParams) -> StretchOutcome:
    """The last stretch to a pose goal (:func:`~vgnav.navigation.goto.go_to`)."""
    r, go, fixed_on = go_to(runs, landmark_map, robot_cfg, roadmap, np.asarray(goal_xy, float), goal_theta_rad,
                            params)
    approach = (f"landmarks ({' and '.join(fixed_on)}), odometry {go.odometry_m:.2f} m between fixes" if go.fixes
                else "odometry")
    return StretchOutcome(r.status, r.reason, go.odometry_m, approach)


@dataclass
class NavigationOutcome:
    """What the robot did, as it knows it: ``status`` and ``reason`` (its strategies' and its last stretch's, by its
    own belief), the first ``plan`` and every plan made (``plans``, from ``plan_starts``), the ``executed`` steps
    (``text``, ``status``, ``reason``, ``duration_s``), the ``replans``, and for a pose goal the last stretch's
    ``odometry_m`` and ``approach``; ``goal`` as parsed."""

    status: Status
    reason: str | None
    goal: Goal
    plan: list[str]
    executed: list[dict]
    replans: int
    odometry_m: float = 0.0
    approach: str | None = None
    plans: list[list[str]] = field(default_factory=list)
    plan_starts: list[tuple[float, float]] = field(default_factory=list)


def navigate(G: nx.DiGraph, landmark_map, robot_cfg, start, goal: str | Goal, body: Body,
             perception: Perception | None = None, params: NavigationParams | None = None,
             progress=None) -> NavigationOutcome:
    """Plan from ``start = (x, y, theta_rad)`` (the robot's known start pose) to ``goal`` on the place graph ``G``
    and run it on ``body`` (its camera read by ``perception``; None: a labelling camera), by the robot's
    ``landmark_map`` (:class:`~vgnav.perception.landmark_map.LandmarkMap`).

    The plan's edges run one after another (:class:`~vgnav.navigation.runs.EdgeRunner`); a failed one is marked and
    the robot replans from where it believes it is (:class:`~vgnav.navigation.planner.Planner`); a pose goal ends
    with the last stretch (:func:`last_stretch`). An unreachable goal at the start is a
    :class:`~vgnav.errors.VgnavError` (before anything runs). ``progress(message)`` is called as strategies start
    and end.
    """
    params = params or NavigationParams()
    say = progress or (lambda message: None)
    goal = parse_goal(goal)
    roadmap = stretch_roadmap(landmark_map, robot_cfg)
    planner = Planner(G, roadmap, goal, params, landmarks=landmark_map.landmarks,
                      fix_sight=fix_sight(landmark_map, robot_cfg), strategies=robot_cfg.strategies)
    steps = planner.plan(start[:2])
    runs = Runs(body, robot_cfg, start, perception, params, say)
    run_edge = EdgeRunner(runs, planner, robot_cfg, landmark_map, params, roadmap)
    status, reason, approach, odometry_m = Status.SUCCEEDED, None, None, 0.0
    k = 0
    while k < len(steps):
        out = run_edge(steps[k])
        if out.failure is None:
            k += 1
            continue
        if out.stop is not None:
            status, reason = Status.FAILED, f"{out.failure}; {out.stop}"
            break
        steps, why = planner.replan(runs.here(), out.failure)
        if why is not None:
            status, reason = Status.FAILED, why
            break
        say(f"replan {planner.replans}: {len(steps)} strategies")
        k = 0
    if status == Status.SUCCEEDED and goal.kind == "pose":
        last = last_stretch(runs, landmark_map, robot_cfg, roadmap, goal.xy, goal.theta_rad, params)
        status, reason = (Status.SUCCEEDED, None) if last.status == Status.SUCCEEDED else (Status.FAILED, last.reason)
        odometry_m, approach = last.odometry_m, last.approach
    return NavigationOutcome(status, reason, goal, planner.plans[0], runs.executed, planner.replans, odometry_m,
                             approach, planner.plans, planner.plan_starts)
