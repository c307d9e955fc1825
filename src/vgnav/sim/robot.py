"""The simulated robot: unicycle base and pan head under the configured limits.

Each control period the commanded ``(v, w, pan rate)`` is limited (speed
and turn rate, their accelerations, the pan's rate and angle) and held
for ``dt``; the base moves on the exact arc (:func:`vgnav.platform.unicycle_step`).
What the robot knows of itself (odometry, pan encoder, the speeds it
applied) is its :class:`~vgnav.strategies.base.Proprioception`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.geometry.se2 import se2_apply_inverse
from vgnav.platform import unicycle_step, world_T_camera
from vgnav.robot import RobotConfig
from vgnav.strategies.base import Command, Proprioception

__all__ = ["RobotState", "SimulatedRobot"]


def _toward(current: float, target: float, max_step: float) -> float:
    return current + min(max(target - current, -max_step), max_step)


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

    @property
    def start_pose(self) -> tuple[float, float, float]:
        """The pose ``(x, y, theta)`` the robot started from (the origin of its odometry)."""
        return self._start

    def camera_pose(self) -> np.ndarray:
        """``wTc`` of the camera now."""
        s = self.state
        return world_T_camera(s.x_m, s.y_m, s.theta_rad, s.pan_rad, self.tilt_rad, self.config.camera.offset_m)

    def proprioception(self) -> Proprioception:
        """Odometry (pose relative to the start, exact for now), pan encoder, applied speeds."""
        s = self.state
        odom_x, odom_y = se2_apply_inverse(self._start, (s.x_m, s.y_m))  # the heading is not wrapped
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
        b, p, s = self.config.base, self.config.pan, self.state
        v_cmd = min(max(command.v_m_s, -b.max_speed_m_s), b.max_speed_m_s)
        w_cmd = min(max(command.w_rad_s, -b.max_turn_rate_rad_s), b.max_turn_rate_rad_s)
        v = _toward(s.v_m_s, v_cmd, b.max_accel_m_s2 * dt_s)
        w = _toward(s.w_rad_s, w_cmd, b.max_turn_accel_rad_s2 * dt_s)
        pan_rate = min(max(command.pan_rate_rad_s, -p.max_rate_rad_s), p.max_rate_rad_s)
        pan = p.clip(s.pan_rad + pan_rate * dt_s)
        s.x_m, s.y_m, s.theta_rad = unicycle_step(s.x_m, s.y_m, s.theta_rad, v, w, dt_s)
        s.pan_rate_rad_s = (pan - s.pan_rad) / dt_s
        s.pan_rad = pan
        s.v_m_s, s.w_rad_s = v, w
        s.t_s += dt_s
        self.travel_m += abs(v) * dt_s
