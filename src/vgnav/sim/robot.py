"""The simulated robot: unicycle base and pan head under the configured limits.

Each control period the commanded ``(v, w, pan rate)`` is limited (speed
and turn rate, their accelerations, the pan's rate and angle) and held
for ``dt``; the base moves on the exact arc (:func:`vgnav.platform.kernels.unicycle_step`).
What the robot knows of itself (odometry, pan encoder, the speeds it
applied) is its :class:`~vgnav.interfaces.motion.Proprioception`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.interfaces import Command, Proprioception
from vgnav.platform.frames import camera_pose
from vgnav.robot import RobotConfig
from vgnav.sim.robot_kernel import base_step, odometry

__all__ = ["RobotState", "SimulatedRobot", "LIMITS", "limits_of", "base_step", "odometry"]


LIMITS = np.dtype([("max_speed_m_s", "f8"), ("max_turn_rate_rad_s", "f8"), ("max_accel_m_s2", "f8"),
                   ("max_turn_accel_rad_s2", "f8"), ("pan_min_rad", "f8"), ("pan_max_rad", "f8"),
                   ("pan_max_rate_rad_s", "f8")])
"""The robot's limits as :func:`base_step` takes them (SI)."""


def limits_of(config: RobotConfig):
    """The robot's :data:`LIMITS` record: the base's speed, turn rate and their accelerations, the pan's range and
    rate."""
    b, p = config.base, config.pan
    r = np.zeros(1, LIMITS).view(np.recarray)[0]
    r.max_speed_m_s, r.max_turn_rate_rad_s, r.max_accel_m_s2, r.max_turn_accel_rad_s2 = (
        b.max_speed_m_s, b.max_turn_rate_rad_s, b.max_accel_m_s2, b.max_turn_accel_rad_s2)
    r.pan_min_rad, r.pan_max_rad, r.pan_max_rate_rad_s = p.min_rad, p.max_rad, p.max_rate_rad_s
    return r


@dataclass
class RobotState:
    """True state: pose ``(x, y, theta)`` (m, rad), applied ``v, w``, pan angle and rate, time."""

    x_m: float
    y_m: float
    theta_rad: float
    pan_rad: float = 0.0
    v_m_s: float = 0.0
    w_rad_s: float = 0.0
    pan_rate_rad_s: float = 0.0
    t_s: float = 0.0


class SimulatedRobot:
    """A unicycle with a pan/tilt camera; ``tilt_rad`` is the running strategy's tilt."""

    def __init__(self, config: RobotConfig, state: RobotState, tilt_rad: float = 0.0):
        self.config = config
        self.state = state
        self.tilt_rad = tilt_rad
        self._start = (state.x_m, state.y_m, state.theta_rad)
        self.travel_m = 0.0
        self._limits = limits_of(config)

    @property
    def start_pose(self) -> tuple[float, float, float]:
        """The pose ``(x, y, theta)`` the robot started from (the origin of its odometry)."""
        return self._start

    def camera_pose(self) -> np.ndarray:
        """``wTc`` of the camera now."""
        s = self.state
        ox, oy, oz = (float(v) for v in self.config.camera.offset_m)
        return camera_pose(s.x_m, s.y_m, s.theta_rad, s.pan_rad, float(self.tilt_rad), ox, oy, oz)

    def proprioception(self) -> Proprioception:
        """Odometry (pose relative to the start, exact for now), pan encoder, applied speeds."""
        s = self.state
        odom_x, odom_y = odometry(*self._start, s.x_m, s.y_m)  # the heading is not wrapped
        return Proprioception(
            t_s=s.t_s,
            odom_x_m=float(odom_x),
            odom_y_m=float(odom_y),
            odom_theta_rad=s.theta_rad - self._start[2],
            pan_rad=s.pan_rad,
            v_m_s=s.v_m_s,
            w_rad_s=s.w_rad_s,
            travel_m=self.travel_m,
        )

    def apply(self, command: Command, dt_s: float) -> None:
        """Limit ``command`` and move for ``dt_s``."""
        s = self.state
        s.x_m, s.y_m, s.theta_rad, s.pan_rad, s.pan_rate_rad_s, s.v_m_s, s.w_rad_s = base_step(
            s.x_m, s.y_m, s.theta_rad, s.pan_rad, s.v_m_s, s.w_rad_s, float(command.v_m_s), float(command.w_rad_s),
            float(command.pan_rate_rad_s), self._limits, float(dt_s))
        s.t_s += dt_s
        self.travel_m += abs(s.v_m_s) * dt_s
