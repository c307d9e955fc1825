"""Run one strategy in closed loop: sensor -> strategy -> robot, at the camera's frame rate."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vgnav.sim.robot import SimulatedRobot
from vgnav.sim.sensor import Sensor
from vgnav.sim.world import World
from vgnav.sim.contacts import ContactLog
from vgnav.strategies.base import Reason, Status

__all__ = ["Episode", "run_episode", "follow"]


def follow(sensor, robot: SimulatedRobot, start=None) -> None:
    """Give a recognising sensor (one with ``follow``) the robot's belief: its camera pose by dead reckoning
    from ``start`` (default the robot's own starting pose, which the run is told) and the odometry driven."""
    if not hasattr(sensor, "follow"):
        return
    from vgnav.sim.rendered_sensor import believed_camera_pose

    origin = robot.start_pose if start is None else start
    sensor.follow(lambda: (believed_camera_pose(origin, p := robot.proprioception(), robot.config, robot.tilt_rad),
                           p.travel_m))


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


def run_episode(world: World, robot: SimulatedRobot, sensor: Sensor, strategy, max_time_s: float = 120.0) -> Episode:
    """Tick until the strategy succeeds or fails, or ``max_time_s`` runs out (``timeout``)."""
    dt = robot.config.camera.frame_period_s
    robot.tilt_rad = strategy.tilt_rad
    radius = robot.config.base.radius_m
    rows, commands, infos, measurements = [], [], [], []
    status, reason = Status.FAILED, Reason.TIMEOUT
    log = ContactLog()
    follow(sensor, robot)
    n_max = int(round(max_time_s / dt))
    for _ in range(n_max + 1):
        s = robot.state
        rows.append([s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad])
        log.record(world.clearance_m(s.x_m, s.y_m, radius))
        m = sensor.measure(s.t_s, robot.camera_pose(), _attended(strategy))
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
