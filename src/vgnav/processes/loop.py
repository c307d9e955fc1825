"""A task-language process tree run in closed loop on the robot's body: sense, perceive, tick, act.

Each frame the body senses (:meth:`~vgnav.interfaces.ports.Body.sense`: the camera's output, the robot's
proprioception, the safety layer's proximity readings), the robot's localization takes the new odometry, its
perception names the landmarks in what the camera gave (a labelling camera's features come named), the tree is
ticked with the measurement and the proprioception on its :class:`~vgnav.language.runtime.Context`, and the commands
written for the ``base`` (``(v, w)``, m/s and rad/s) and the ``pan`` (rate, rad/s) are applied (an actuator nobody
commanded this tick gets zero). The body's safety layer may stop the robot (the run fails ``too_close``, the tree
stopped); a tree still running after ``max_time_s`` is stopped (``timeout``).
"""

from __future__ import annotations

from dataclasses import dataclass

from vgnav.interfaces import Body, Command, Localization, Perception, Reason, Status
from vgnav.language.runtime import Context, tick_process
from vgnav.processes.looking import STEP_INFO

__all__ = ["ProcessRun", "run_process"]


@dataclass
class ProcessRun:
    """How a run ended: ``status``, ``reason`` (None on success), its ``ctx``, and its start and end times (s)."""

    status: Status
    reason: str | None
    ctx: Context
    t0_s: float
    t1_s: float

    @property
    def time_s(self) -> float:
        return self.t1_s - self.t0_s


def run_process(body: Body, root, safety_margin_m: float, perception: Perception | None = None,
                localization: Localization | None = None, max_time_s: float = 120.0, ctx: Context | None = None,
                on_tick=None) -> ProcessRun:
    """Start ``root`` and tick it each frame until it ends, the body's safety layer stops it (at
    ``safety_margin_m``), or ``max_time_s`` runs out; ``on_tick(ctx)`` after each tick. ``ctx.values["attend"]``:
    the landmarks the task looks at (its region of interest)."""
    dt = body.frame_period_s
    ctx = ctx or Context()
    ctx.values["dt_s"] = dt
    status, reason = Status.FAILED, Reason.TIMEOUT
    started = False
    t0 = body.proprioception().t_s
    body.begin(safety_margin_m)
    for _ in range(int(round(max_time_s / dt)) + 1):
        attend = ctx.values.get("attend")
        sensing = body.sense(attend)
        if sensing.stop is not None:  # the safety layer stopped the robot
            if started:
                root.stop(ctx)
            body.halt()
            status, reason = Status.FAILED, sensing.stop
            break
        ctx.t_s = sensing.t_s
        ctx.values.update(sensing.proximity)
        if localization is not None:
            localization.predict(sensing.proprio)
        ctx.measurement = sensing.measurement if perception is None else perception.perceive(sensing, attend)
        ctx.proprio = sensing.proprio
        ctx.commands = {}
        ctx.values.pop(STEP_INFO, None)  # what the processes say of this tick (note_step)
        if not started:
            root.start(ctx)
            started = True
        result = tick_process(root, ctx)
        if on_tick is not None:
            on_tick(ctx)
        if result is not Status.RUNNING:
            status, reason = result, root.reason if result is Status.FAILED else None
            break
        v, w = ctx.commands.get("base", (0.0, 0.0))
        refused = body.act(Command(float(v), float(w), float(ctx.commands.get("pan", 0.0))))
        if refused is not None:  # held against a wall too long
            root.stop(ctx)
            body.halt()
            status, reason = Status.FAILED, refused
            break
    else:
        root.stop(ctx)
    body.end()
    return ProcessRun(status, reason, ctx, t0, body.proprioception().t_s)
