"""Run a task-language process tree in closed loop: sensor -> processes -> robot, with a safety monitor.

Each frame: the sensor measures, the tree is ticked with the measurement
and the robot's proprioception on its :class:`~vgnav.language.runtime.Context`,
and the commands written for the ``base`` (``(v, w)``, m/s and rad/s) and
the ``pan`` (rate, rad/s) are applied (an actuator nobody commanded this
tick gets zero). The safety monitor checks the robot's disc against the
walls (and panels) before each tick: closer than ``safety_margin_m``, the
robot stops and the run fails with ``too_close``. Contacts (the disc
overlapping a wall) are counted; with the monitor on there should be none.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vgnav.language.runtime import Context, tick_process
from vgnav.sim.contacts import ContactLog
from vgnav.strategies.base import Command, Reason, Status

__all__ = ["ProcessRun", "run_process"]


@dataclass
class ProcessRun:
    status: Status
    reason: str | None
    trajectory: np.ndarray  # rows [t, x, y, theta, pan]
    ctx: Context
    min_clearance_m: float = float("inf")
    contacts: int = 0
    infos: list = field(default_factory=list)

    @property
    def time_s(self) -> float:
        return float(self.trajectory[-1, 0] - self.trajectory[0, 0]) if len(self.trajectory) > 1 else 0.0


def run_process(world, robot, sensor, root, max_time_s: float = 120.0, safety_margin_m: float | None = None,
                ctx: Context | None = None, on_tick=None) -> ProcessRun:
    """Start ``root`` and tick it each frame until it ends, the monitor stops it, or ``max_time_s`` runs out.
    ``safety_margin_m``: the monitor's margin (default the robot's ``base.safety_margin_m``)."""
    dt = robot.config.camera.frame_period_s
    radius = robot.config.base.radius_m
    if safety_margin_m is None:
        safety_margin_m = robot.config.base.safety_margin_m
    ctx = ctx or Context()
    ctx.values["dt_s"] = dt
    rows = []
    log = ContactLog()
    status, reason = Status.FAILED, Reason.TIMEOUT
    started = False
    for _ in range(int(round(max_time_s / dt)) + 1):
        s = robot.state
        rows.append([s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad])
        clear = log.record(world.clearance_m(s.x_m, s.y_m, radius))
        if clear < safety_margin_m:  # the safety monitor: an emergency stop
            if started:
                root.stop(ctx)
            s.v_m_s = s.w_rad_s = s.pan_rate_rad_s = 0.0
            status, reason = Status.FAILED, Reason.TOO_CLOSE
            break
        ctx.t_s = s.t_s
        ctx.values["clearance_m"] = clear  # the safety monitor's proximity reading, for recovery behaviours
        ctx.values["clearance_ahead_m"] = world.clearance_m(s.x_m + 0.05 * np.cos(s.theta_rad),
                                                            s.y_m + 0.05 * np.sin(s.theta_rad), radius)
        attend = ctx.values.get("attend")  # the landmarks the task looks at (its region of interest)
        ctx.measurement = sensor.measure(s.t_s, robot.camera_pose(), attend) if attend is not None else \
            sensor.measure(s.t_s, robot.camera_pose())
        ctx.proprio = robot.proprioception()
        ctx.commands = {}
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
        robot.apply(Command(float(v), float(w), float(ctx.commands.get("pan", 0.0))), dt)
    else:
        root.stop(ctx)
        s = robot.state
        rows.append([s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad])
    return ProcessRun(status, reason, np.array(rows), ctx, log.min_clearance_m, log.contacts)
