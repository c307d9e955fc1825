"""The planner of a navigation: plans on the place graph to one goal, and what the failed strategies taught it.

Also what a plan is made against, from the robot's map: the last stretch's roadmap (:func:`stretch_roadmap`) and the
fixes the map offers it (:func:`fix_sight`).
"""

from __future__ import annotations

import networkx as nx

from vgnav.errors import VgnavError
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.language import parse_expression
from vgnav.navigation.params import NavigationParams
from vgnav.perception.fixes import FIX_FAR_M
from vgnav.places.fix_sight import FixSight
from vgnav.places.graph import Goal, goal_edges, parse_goal
from vgnav.places.planning import PlanStep, plan_route
from vgnav.processes.registry import check_task

__all__ = ["Planner", "fix_sight", "stretch_roadmap"]


class Planner:
    """Plans to one goal on a working copy of the place graph, and what the failures taught.

    A failed edge is dearer by ``failed_penalty_m`` per failure, and taken out of the graph after
    ``tries_per_edge`` failures (:meth:`mark_failed`); each failure is a replan (:meth:`replan`), at most
    ``max_replans``. ``plans`` and ``plan_starts``: every plan made and where from, the first one first;
    ``blocked``: where the safety monitor stopped the robot (plans keep clear of them, :func:`plan_route`).
    With ``landmarks`` every plan's steps are checked against them when the plan is made
    (:func:`~vgnav.processes.registry.check_task`: a ``Stop(corner:C)`` whose corner is not on the wall's line).
    ``fix_sight`` (:func:`fix_sight`): where the map offers the last stretch fixes (:func:`plan_route`);
    ``strategies``: the robot's (what a hand-made wall edge does not carry).
    """

    def __init__(self, G: nx.DiGraph, roadmap, goal: str | Goal, params: NavigationParams, landmarks=None,
                 fix_sight=None, strategies=None):
        self.landmarks, self.fix_sight, self.strategies = landmarks, fix_sight, strategies
        self.graph = G.copy()
        self.roadmap, self.params = roadmap, params
        self.goal = parse_goal(goal)
        self.failures: dict[tuple[str, str], int] = {}  # (place, strategy text) -> how often it failed
        self.replans = 0
        self.plans: list[list[str]] = []
        self.plan_starts: list[tuple[float, float]] = []
        self.blocked: list[tuple[float, float]] = []  # where the safety monitor stopped the robot

    def plan(self, xy) -> list[PlanStep]:
        """The steps of a shortest plan from ``xy``; a :class:`~vgnav.errors.VgnavError` when there is none."""
        _, steps = plan_route(self.graph, xy, self.goal, self.roadmap, self.params.max_odometry_m,
                              strategies=self.strategies, blocked=self.blocked, fix_sight=self.fix_sight,
                              max_along_m=self.params.max_odometry_along_m)
        if self.landmarks is not None:
            for s in steps:
                check_task(parse_expression(s.text), self.landmarks)
        self.plans.append([s.text for s in steps])
        self.plan_starts.append((float(xy[0]), float(xy[1])))
        return steps

    def mark_failed(self, step: PlanStep) -> None:
        """``step``'s edge failed: dearer after its first failure, gone after its last try; one replan more."""
        key = (step.source, step.text)
        self.failures[key] = self.failures.get(key, 0) + 1
        marked = [(u, v) for u, v, d in self.graph.edges(data=True) if u == step.source and d.get("text") == step.text]
        if self.failures[key] >= self.params.tries_per_edge:
            self.graph.remove_edges_from(marked)
        else:
            for u, v in marked:
                self.graph.edges[u, v]["penalty_m"] = self.params.failed_penalty_m * self.failures[key]
        self.replans += 1

    def replan(self, xy, failure: str) -> tuple[list[PlanStep], str | None]:
        """After ``failure`` (its edge marked): the new plan's steps from ``xy`` and None, or no steps and why
        navigation ends (too many replans, or ``no_plan``)."""
        if self.replans > self.params.max_replans:
            return [], f"too many replans; last: {failure}"
        node = self.goal.node
        if node is not None and node not in self.graph.nodes and not goal_edges(self.graph, node):
            return [], f"no_plan: {failure}; no strategy left that completes {node}"
        try:
            return self.plan(xy), None
        except VgnavError as err:
            return [], f"no_plan: {failure}; {err}"


def fix_sight(landmark_map, robot_cfg) -> FixSight:
    """The fixes the robot's map (``landmark_map``) offers the last stretch (:class:`~vgnav.places.fix_sight.FixSight`): its walls
    within the camera's range, its doorways within ``FIX_FAR_M``."""
    return FixSight(landmark_map.plan.free_space, list(landmark_map.walls), [d.doorway.midpoint for d in landmark_map.doors],
                    range_m=robot_cfg.camera.max_range_m, door_range_m=FIX_FAR_M)


def stretch_roadmap(landmark_map, robot_cfg) -> VisibilityRoadmap:
    """The roadmap of the region the last stretch drives in: free space shrunk by the robot's radius, the
    safety margin and 0.1 m; built once per map and margin (the map's preprocessing: its vertices' visibility
    graph), then reused by every plan on that map."""
    margin_m = float(robot_cfg.base.clearance_m) + 0.1
    if margin_m not in landmark_map.roadmaps:
        landmark_map.roadmaps[margin_m] = VisibilityRoadmap(landmark_map.plan.free_space.buffer(-margin_m))
    return landmark_map.roadmaps[margin_m]
