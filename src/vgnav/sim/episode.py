"""Run one strategy in closed loop: camera -> perception -> strategy -> robot, at the camera's frame rate.

The experiments' harness (:mod:`vgnav.sim.experiments`): the strategy ticked directly, without the task language or
the safety monitor. The robot's belief is its dead reckoning from the start pose it is told
(:class:`~vgnav.navigation.localization.OdometryLocalization`), which a recognising camera predicts from.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vgnav.interfaces import Measurement, Reason, Status
from vgnav.navigation.localization import OdometryLocalization
from vgnav.sim.contacts import ContactLog
from vgnav.sim.robot import SimulatedRobot
from vgnav.sim.sensors import SimulatedCamera
from vgnav.sim.world import World

__all__ = ["Episode", "run_episode"]


def _attended(strategy):
    """The landmarks the strategy works on now (its region of interest; wall following moves on to the next wall
    past a doorway's gap), or None for all."""
    ids = frozenset(x for x in (getattr(strategy, "wall_id", None), getattr(strategy, "door_id", None)) if x)
    return ids or None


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

    @property
    def steps(self) -> int:
        return len(self.commands)

    @property
    def time_s(self) -> float:
        return float(self.trajectory[-1, 0] - self.trajectory[0, 0]) if len(self.trajectory) else 0.0


def run_episode(world: World, robot: SimulatedRobot, sensor, strategy, max_time_s: float = 120.0) -> Episode:
    """Tick until the strategy succeeds or fails, or ``max_time_s`` runs out (``timeout``). ``sensor``: a
    :class:`~vgnav.sim.sensors.SimulatedCamera` (or a camera model whose features come named)."""
    camera = sensor if isinstance(sensor, SimulatedCamera) else SimulatedCamera(sensor)
    dt = robot.config.camera.frame_period_s
    robot.tilt_rad = strategy.tilt_rad
    radius = robot.config.base.radius_m
    rows, commands, infos, measurements = [], [], [], []
    status, reason = Status.FAILED, Reason.TIMEOUT
    log = ContactLog()
    belief = OdometryLocalization(robot.start_pose)
    perception = camera.perception
    if perception is not None:
        offset = robot.config.camera.offset_m
        perception.follow(belief, lambda: belief.camera_pose(robot.tilt_rad, offset))
    n_max = int(round(max_time_s / dt))
    for _ in range(n_max + 1):
        s = robot.state
        rows.append([s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad])
        log.record(world.clearance_m(s.x_m, s.y_m, radius))
        attend = _attended(strategy)
        seen = camera.model.observe(s.t_s, robot.camera_pose(), attend)
        if perception is None or seen is None or isinstance(seen, Measurement):
            m = seen
        else:
            belief.predict(robot.proprioception())
            m = perception.recognise(s.t_s, seen, attend)
        measurements.append(m)
        step = strategy.update(m, robot.proprioception())
        infos.append(step.info)
        if step.status is not Status.RUNNING:
            status, reason = step.status, step.reason
            break
        commands.append([step.command.v_m_s, step.command.w_rad_s, step.command.pan_rate_rad_s])
        robot.apply(step.command, dt)
    else:  # timed out: record where the last command left the robot
        s = robot.state
        rows.append([s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad])
    return Episode(
        status=status,
        reason=reason,
        dt_s=dt,
        trajectory=np.array(rows),
        commands=np.array(commands).reshape(-1, 3),
        infos=infos,
        measurements=measurements,
        min_clearance_m=log.min_clearance_m,
        contacts=log.contacts,
        travel_m=robot.travel_m,
    )
