"""A navigation's runs on the robot's body: processes one after another (:class:`Runs`), and one plan step run as its
edge's task expression (:class:`EdgeRunner`), a failure marked and, after the safety monitor's stop, backed off from.
"""

from __future__ import annotations

from dataclasses import dataclass

from vgnav.errors import VgnavError
from vgnav.interfaces import Body, Perception, Reason, Status
from vgnav.language import PAPER_DEFINITIONS, parse_definitions, parse_expression
from vgnav.language.runtime import Context, Process, TaskError, instantiate
from vgnav.navigation.backoff import BackOff
from vgnav.navigation.goto import go_to
from vgnav.navigation.localization import OdometryLocalization
from vgnav.navigation.params import NavigationParams
from vgnav.navigation.planner import Planner
from vgnav.places.planning import PlanStep
from vgnav.processes.loop import ProcessRun, run_process
from vgnav.processes.registry import standard_registry

__all__ = ["Runs", "EdgeOutcome", "EdgeRunner"]


class Runs:
    """Processes run one after another on the robot's ``body`` from its known ``start`` pose ``(x, y, theta)``, and
    the record of them: the ``executed`` entries (``text``, ``status``, ``reason``, ``duration_s``).

    The robot's ``localization`` starts at ``start`` (:class:`~vgnav.navigation.localization.OdometryLocalization`);
    its ``perception`` (None: a labelling camera's features come named) follows the believed camera pose from it.
    ``say(message)`` is told as each run starts and ends.
    """

    def __init__(self, body: Body, robot_cfg, start, perception: Perception | None, params: NavigationParams, say):
        self.body, self.robot_cfg, self.perception, self.params, self.say = body, robot_cfg, perception, params, say
        self.start = start
        self.tilt_rad = 0.0  # the camera's tilt (the running strategy's)
        self.localization = OdometryLocalization(start)
        offset = robot_cfg.camera.offset_m
        if perception is not None and hasattr(perception, "follow"):
            perception.follow(self.localization, lambda: self.localization.camera_pose(self.tilt_rad, offset))
        self.executed: list[dict] = []

    def here(self) -> tuple[float, float]:
        """Where the robot believes it is now: ``(x, y)``."""
        self.localization.predict(self.body.proprioception())
        return self.localization.pose[:2]

    def run(self, root: Process, text: str, tilt: float, margin: float | None = None, attend=None) -> ProcessRun:
        """Run ``root`` (labelled ``text``) at camera tilt ``tilt`` with the safety monitor's ``margin`` (default the
        robot's ``base.safety_margin_m``), the camera attending to ``attend``; record it and return its
        :class:`~vgnav.processes.loop.ProcessRun`."""
        self.tilt_rad = tilt
        self.body.point_camera(tilt)
        margin = self.robot_cfg.base.safety_margin_m if margin is None else margin
        t0 = self.body.proprioception().t_s
        self.say(f"t={t0:6.1f} s  {text}")
        r = run_process(self.body, root, margin, self.perception, self.localization, self.params.edge_time_s,
                        ctx=Context(values={"attend": attend} if attend is not None else {}))
        self.executed.append({"text": text, "status": r.status, "reason": r.reason, "duration_s": r.t1_s - t0})
        self.say(f"t={r.t1_s:6.1f} s    {r.status.value}{' (' + r.reason + ')' if r.reason else ''}")
        return r


@dataclass(frozen=True)
class EdgeOutcome:
    """How one edge's run ended: ``failure`` (``"TEXT failed (REASON)"``) None when its strategy succeeded;
    ``stop``: why navigation cannot go on from there (the back-off after ``too_close`` failed), else None."""

    failure: str | None = None
    stop: str | None = None


class EdgeRunner:
    """Runs one plan step (an edge's task expression) with its strategy's tilt, attending to its landmark.

    A failure marks the edge in ``planner``; after the safety monitor's ``too_close`` the robot first backs
    off (:class:`BackOff`, the monitor watching for contact only meanwhile).
    """

    def __init__(self, runs: Runs, planner: Planner, robot_cfg, landmark_map, params: NavigationParams, roadmap=None):
        self.runs, self.planner, self.robot_cfg, self.params = runs, planner, robot_cfg, params
        self.landmark_map, self.roadmap = landmark_map, roadmap
        self.registry = standard_registry(robot_cfg, landmark_map)
        self.definitions = parse_definitions(PAPER_DEFINITIONS)

    def __call__(self, step: PlanStep) -> EdgeOutcome:
        if step.strategy == "odometry":  # a move on odometry between landmark fixes (GoTo, as the last stretch)
            r, _, _ = go_to(self.runs, self.landmark_map, self.robot_cfg, self.roadmap, step.end, None, self.params,
                            label=step.text)
        else:
            try:
                root = instantiate(parse_expression(step.text), self.registry, self.definitions)
            except (TaskError, VgnavError) as err:
                raise VgnavError(f"edge {step.source} -> {step.to}: {err}") from None
            r = self.runs.run(root, step.text, self.robot_cfg.tilt_rad(step.tilt_strategy),
                              attend=frozenset({step.landmark}))
        if r.status == Status.SUCCEEDED:
            return EdgeOutcome()
        self.planner.mark_failed(step)
        failure = f"{step.text} failed ({r.reason})"
        if r.reason == Reason.TOO_CLOSE:  # something the map lacks is in the way: plan round it from now on,
            self.planner.blocked.append(tuple(self.runs.here()))  # and get clear first (the monitor off meanwhile)
            margin = self.robot_cfg.base.safety_margin_m
            back = self.runs.run(BackOff(clear_m=margin + 0.25, max_m=1.0, min_clear_m=2.0 * margin), "BackOff",
                                 self.runs.tilt_rad, margin=-1.0, attend=frozenset())
            if back.status != Status.SUCCEEDED:
                return EdgeOutcome(failure, f"could not back off ({back.reason})")
        return EdgeOutcome(failure)
