"""An ideal unicycle for the navigation processes' unit tests: one process ticked at a fixed frame period, its
``base`` command ``(v, w)`` and ``pan`` rate applied exactly (no limits, no lag), exact odometry from the start.

``values(x, y, theta) -> dict``: the named values a tick sees there (the proximity probe's ``clearance_m`` and
``clearance_ahead_m``, say).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vgnav.interfaces import Proprioception, Status
from vgnav.language.runtime import Context


@dataclass
class Drive:
    """The run's end: ``status``, the process's ``reason``, the true poses ``[x, y, theta]`` frame by frame (the
    start first), the ``(v, w)`` commanded each tick (the last tick's too) and the pan's angle each frame."""

    status: Status
    reason: str | None
    poses: np.ndarray
    commands: list = field(default_factory=list)
    pans: list = field(default_factory=list)

    @property
    def end(self) -> np.ndarray:
        return self.poses[-1]


def drive(process, start, values=lambda x, y, th: {}, dt_s: float = 0.05, max_ticks: int = 4000) -> Drive:
    """Start ``process`` with the robot at ``start`` (``x, y, theta``; the odometry's origin) and tick it until it
    ends or ``max_ticks`` pass (then ``status`` is RUNNING)."""
    x0, y0, th0 = (float(v) for v in start)
    ox = oy = oth = pan = v = w = travel = t = 0.0
    ctx = Context(writer=process)

    def sense():
        c, s = math.cos(th0), math.sin(th0)
        x, y = x0 + c * ox - s * oy, y0 + s * ox + c * oy
        ctx.t_s = t
        ctx.proprio = Proprioception(t, ox, oy, oth, pan, v, w, travel)
        ctx.values.update(values(x, y, th0 + oth))
        ctx.commands = {}
        return x, y, th0 + oth

    poses, commands, pans = [sense()], [], [0.0]
    process.start(ctx)
    status = Status.RUNNING
    for _ in range(max_ticks):
        status = process.tick(ctx)
        v, w = ctx.commands.get("base", (0.0, 0.0))
        commands.append((v, w))
        if status != Status.RUNNING:
            break
        pan += ctx.commands.get("pan", 0.0) * dt_s
        # exact motion on the arc over one frame (a straight line where w is 0)
        if abs(w) < 1e-12:
            ox, oy = ox + v * dt_s * math.cos(oth), oy + v * dt_s * math.sin(oth)
        else:
            ox += v / w * (math.sin(oth + w * dt_s) - math.sin(oth))
            oy -= v / w * (math.cos(oth + w * dt_s) - math.cos(oth))
        oth += w * dt_s
        travel += abs(v) * dt_s
        t += dt_s
        poses.append(sense())
        pans.append(pan)
    return Drive(status, process.reason, np.array(poses), commands, pans)
