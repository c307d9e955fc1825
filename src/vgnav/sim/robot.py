"""The simulated robot: a differential-drive base and pan head under the configured limits, with its run's errors.

Each control period the commanded ``(v, w, pan rate)`` is limited (speed and turn rate, their accelerations, the
pan's rate and angle) and held for ``dt`` (:func:`~vgnav.sim.robot_kernel.base_step`): the encoders count the applied
rates on the exact arc, the base truly moves as its real wheels take it (:mod:`vgnav.sim.wheels`: scale, drift, track
width, travel noise, slip, sill kicks, from the run's :class:`~vgnav.sim.run_errors.RunErrors`). What the robot knows
of itself is its :class:`~vgnav.interfaces.motion.Proprioception`, from its encoders only: odometry, the distance
driven and the speeds they measure, and the pan encoder. The camera truly sits where the run's calibration errors put
it (its pan encoder's zero, its tilt and height off the calibrated ones).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.interfaces import Command, Proprioception
from vgnav.platform.frames import camera_pose
from vgnav.robot import RobotConfig
from vgnav.sim.robot_kernel import base_step, odometry
from vgnav.sim.run_errors import NO_RUN_ERRORS, RunErrors
from vgnav.sim.wheels import ENC_THETA, ENC_X, ENC_Y, encoders_at

NO_SILLS = np.zeros((0, 4))
"""No doorway sills (the rows ``(ax, ay, bx, by)`` :func:`base_step` kicks the heading at)."""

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
    """A differential-drive base with a pan/tilt camera at the true ``state``; ``tilt_rad`` is the running strategy's
    tilt (as commanded); ``errors`` the run's (default none); ``sills`` the doorways' sills the base's heading is
    kicked at (rows ``(ax, ay, bx, by)``)."""

    def __init__(self, config: RobotConfig, state: RobotState, tilt_rad: float = 0.0,
                 errors: RunErrors = NO_RUN_ERRORS, sills=NO_SILLS):
        self.config = config
        self.state = state
        self.tilt_rad = tilt_rad
        self.errors = errors
        self._start = (state.x_m, state.y_m, state.theta_rad)
        self.travel_m = 0.0
        self._limits = limits_of(config)
        self._motion = errors.motion_record(config.base)
        self._sills = np.asarray(sills, float).reshape(-1, 4)
        self._rngs = tuple(errors.generator(s) for s in ("wheel_right", "wheel_left", "sills"))
        self.encoders = encoders_at(self._start)  # the encoders' pose (from the start, in the world frame) and noise

    @property
    def start_pose(self) -> tuple[float, float, float]:
        """The pose ``(x, y, theta)`` the robot truly started from (the origin of its odometry)."""
        return self._start

    @property
    def told_start_pose(self) -> tuple[float, float, float]:
        """The start pose the robot is told (its true start with the run's start error)."""
        return self.errors.told_start(self._start)

    def camera_pose(self) -> np.ndarray:
        """``wTc`` of the true camera now: the pan encoder's angle off by the run's pan offset, the tilt and the
        optical centre's height off their calibration by its tilt and height errors."""
        s, e = self.state, self.errors
        ox, oy, oz = (float(v) for v in self.config.camera.offset_m)
        return camera_pose(s.x_m, s.y_m, s.theta_rad, s.pan_rad + e.pan_rad, float(self.tilt_rad) + e.tilt_rad, ox,
                           oy, oz + e.height_m)

    def proprioception(self) -> Proprioception:
        """What the encoders say: odometry (the encoders' pose relative to the start), the pan encoder, the speeds
        they measure, the distance they have driven."""
        s, enc = self.state, self.encoders
        odom_x, odom_y = odometry(*self._start, enc[ENC_X], enc[ENC_Y])  # the heading is not wrapped
        return Proprioception(
            t_s=s.t_s,
            odom_x_m=float(odom_x),
            odom_y_m=float(odom_y),
            odom_theta_rad=float(enc[ENC_THETA]) - self._start[2],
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
            float(command.pan_rate_rad_s), self._limits, float(dt_s), self._motion, self.encoders, self._sills,
            *self._rngs)
        s.t_s += dt_s
        self.travel_m += abs(s.v_m_s) * dt_s
