"""Run a task-language process tree in closed loop: sensor -> processes -> robot, with a safety monitor.

Each frame: the sensor measures, the tree is ticked with the measurement
and the robot's proprioception on its :class:`~vgnav.language.runtime.Context`,
and the commands written for the ``base`` (``(v, w)``, m/s and rad/s) and
the ``pan`` (rate, rad/s) are applied (an actuator nobody commanded this
tick gets zero). The safety monitor checks the robot's disc against the
walls (and panels) before each tick: closer than ``safety_margin_m``, the
robot stops and the run fails with ``too_close``. Before that, it holds
the base: a forward (or backward) speed command that would bring the disc
within the margin before the robot could brake (:func:`held_speed`: the
disc one frame and a full braking distance ahead, on the commanded turn)
is set to zero, the turn rate left as commanded, so that a strategy that
turns as it drives (towards its line, its door) turns in place near a
wall rather than run into the stop; held for ``HOLD_MAX_S`` on end
(commanded on into the wall), the run fails ``too_close`` as well.
Contacts (the disc overlapping a wall) are counted; with the monitor on
there should be none.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vgnav.language.runtime import Context, tick_process
from vgnav.sim.contacts import ContactLog
from vgnav.strategies.base import Command, Reason, Status

__all__ = ["ProcessRun", "run_process", "held_speed", "HOLD_MAX_S"]

HOLD_MAX_S = 3.0  # the base held this long on end: the task drives into the wall, the run fails too_close
HOLD_SLACK_M = 0.01  # the disc is predicted this much beyond its braking distance


def held_speed(world, state, config, v_cmd: float, w_cmd: float, dt_s: float, clearance_m: float,
               margin_m: float) -> float:
    """The forward speed command the safety monitor lets through (m/s): ``v_cmd``, or 0 when the disc,
    carried one frame at the speed it will have and then its braking distance ``v^2 / (2 a_max)`` (plus
    ``HOLD_SLACK_M``) along the commanded turn, would be nearer a wall than ``margin_m`` and nearer than it
    is now (``clearance_m``): where the monitor would stop it before it could brake."""
    b = config.base
    if v_cmd == 0.0:
        return 0.0
    v = min(max(v_cmd, -b.max_speed_m_s), b.max_speed_m_s)
    v = min(max(v, state.v_m_s - b.max_accel_m_s2 * dt_s), state.v_m_s + b.max_accel_m_s2 * dt_s)
    reach = abs(v) * dt_s + v * v / (2.0 * b.max_accel_m_s2) + HOLD_SLACK_M
    if clearance_m - reach >= margin_m:  # no wall within reach: nothing to check
        return v_cmd
    heading = state.theta_rad + 0.5 * w_cmd * reach / max(abs(v), 1e-3) + (0.0 if v >= 0 else np.pi)
    ahead = world.clearance_m(state.x_m + reach * np.cos(heading), state.y_m + reach * np.sin(heading), b.radius_m)
    return 0.0 if ahead < margin_m and ahead < clearance_m else v_cmd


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
    held_s = 0.0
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
        v_held = held_speed(world, s, robot.config, float(v), float(w), dt, clear, safety_margin_m)
        held_s = held_s + dt if v_held != v else 0.0
        if held_s > HOLD_MAX_S:
            root.stop(ctx)
            s.v_m_s = s.w_rad_s = s.pan_rate_rad_s = 0.0
            status, reason = Status.FAILED, Reason.TOO_CLOSE
            break
        robot.apply(Command(v_held, float(w), float(ctx.commands.get("pan", 0.0))), dt)
    else:
        root.stop(ctx)
        s = robot.state
        rows.append([s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad])
    return ProcessRun(status, reason, np.array(rows), ctx, log.min_clearance_m, log.contacts)
