"""One strategy's task run on a simulated body, and its record: camera -> perception -> processes -> robot.

The experiments' harness (:mod:`vgnav.sim.experiments`): a task-language expression (``FollowWall(wall, side) :
Stop(end)``, ``RelPosition(door, s_d) : Pass(door)``) run by the one closed loop every run goes through
(:func:`~vgnav.processes.loop.run_process` on a :class:`~vgnav.sim.body.SimulatedBody`, the safety monitor on:
:func:`~vgnav.sim.body.run_simulated`), recorded tick by tick into an :class:`Episode`: the true trajectory, the
commands, each tick's step info and measurement. The robot's belief is its dead reckoning from the start pose it
is told, which a recognising camera predicts from.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vgnav.interfaces import Status
from vgnav.language import PAPER_DEFINITIONS, parse_definitions, parse_expression
from vgnav.language.runtime import Context, instantiate
from vgnav.processes.looking import STEP_INFO
from vgnav.sim.body import run_simulated
from vgnav.sim.robot import SimulatedRobot

__all__ = ["Episode", "EpisodeRecorder", "run_task"]


@dataclass
class Episode:
    """The record of a run: ``trajectory`` rows ``[t, x, y, theta, pan]``, per-tick infos and measurements."""

    status: Status
    reason: str | None
    dt_s: float
    trajectory: np.ndarray
    commands: np.ndarray  # (K, 3) commanded v, w, pan rate
    infos: list = field(default_factory=list)
    measurements: list = field(default_factory=list)
    min_clearance_m: float = float("inf")
    contacts: int = 0
    travel_m: float = 0.0
    sessions: dict = field(default_factory=dict)  # the strategies the processes shared, by ("door"|"wall", id)
    outcome: str | None = None  # the truth's judgement of the robot's verdict (vgnav.sim.verdict), when judged
    truth: dict | None = None  # the true final pose, its error, whether the landmark's goal was truly reached

    @property
    def steps(self) -> int:
        return len(self.commands)

    @property
    def time_s(self) -> float:
        return float(self.trajectory[-1, 0] - self.trajectory[0, 0]) if len(self.trajectory) else 0.0


class EpisodeRecorder:
    """``on_tick(ctx)`` of :func:`~vgnav.processes.loop.run_process`: each tick's measurement, the step info the
    processes left (``ctx.values[STEP_INFO]``), the commands of the ticks that went on, and the strategies the
    processes share (their last state)."""

    def __init__(self, root):
        self.root = root
        self.infos, self.measurements, self.commands, self.sessions = [], [], [], {}

    def __call__(self, ctx: Context) -> None:
        self.measurements.append(ctx.measurement)
        self.infos.append(dict(ctx.values.get(STEP_INFO) or {}))
        for key, value in ctx.values.items():
            if isinstance(key, tuple) and len(key) == 2 and key[0] in ("door", "wall"):
                self.sessions[key] = value
        if self.root.status is Status.RUNNING:
            v, w = ctx.commands.get("base", (0.0, 0.0))
            self.commands.append([v, w, ctx.commands.get("pan", 0.0)])


def run_task(world, robot: SimulatedRobot, sensor, text: str, registry: dict, tilt_rad: float, attend,
             max_time_s: float = 120.0) -> Episode:
    """Run the task ``text`` (the processes of ``registry``) on ``robot`` in ``world`` with ``sensor`` (a
    :class:`~vgnav.sim.sensors.SimulatedCamera`, or a camera model whose features come named) at camera tilt
    ``tilt_rad``, attending to the landmarks ``attend``, until it ends, the safety monitor stops it, or
    ``max_time_s`` runs out (``timeout``)."""
    root = instantiate(parse_expression(text), registry, parse_definitions(PAPER_DEFINITIONS))
    robot.tilt_rad = tilt_rad
    recorder = EpisodeRecorder(root)
    run = run_simulated(world, robot, sensor, root, max_time_s, ctx=Context(values={"attend": frozenset(attend)}),
                        on_tick=recorder)
    return Episode(status=run.status, reason=run.reason, dt_s=robot.config.camera.frame_period_s,
                   trajectory=run.trajectory, commands=np.array(recorder.commands).reshape(-1, 3),
                   infos=recorder.infos, measurements=recorder.measurements, min_clearance_m=run.min_clearance_m,
                   contacts=run.contacts, travel_m=robot.travel_m, sessions=recorder.sessions)
