"""What the robot commands and what it knows of its own motion: commands, proprioception, the base's limit law."""

from __future__ import annotations

from dataclasses import astuple, dataclass, fields

import numpy as np

__all__ = ["Command", "STOP", "Proprioception", "PROPRIOCEPTION", "limited_rates", "applied_base_rates"]


@dataclass(frozen=True)
class Command:
    """Forward speed (m/s), turn rate (rad/s) and pan rate (rad/s)."""

    v_m_s: float = 0.0
    w_rad_s: float = 0.0
    pan_rate_rad_s: float = 0.0


STOP = Command()


@dataclass(frozen=True)
class Proprioception:
    """What the robot knows of itself: odometry pose (relative to where it started), pan, applied speeds."""

    t_s: float
    odom_x_m: float
    odom_y_m: float
    odom_theta_rad: float
    pan_rad: float
    v_m_s: float
    w_rad_s: float
    travel_m: float

    def record(self):
        """This proprioception as a :data:`PROPRIOCEPTION` record (the compiled ticks' form: fields by name)."""
        r = np.zeros(1, PROPRIOCEPTION).view(np.recarray)[0]
        r.t_s, r.odom_x_m, r.odom_y_m, r.odom_theta_rad, r.pan_rad, r.v_m_s, r.w_rad_s, r.travel_m = astuple(self)
        return r


PROPRIOCEPTION = np.dtype([(f.name, "f8") for f in fields(Proprioception)])
""":class:`Proprioception` as a record's fields, the same names in the same order."""


def limited_rates(v_now, w_now, v_cmd, w_cmd, max_v, max_w, max_accel, max_turn_accel, dt_s):
    """The base's limit law (the simulated robot's and every strategy's; compiled for the kernels by
    :mod:`vgnav.platform.kernels`): the commands clipped to ``+-max_v``, ``+-max_w``, then the rates moved from the
    present ``v_now, w_now`` by at most the accelerations times ``dt_s``. Returns the ``(v, w)`` applied over the
    period."""
    v = min(max(v_cmd, -max_v), max_v)
    w = min(max(w_cmd, -max_w), max_w)
    step_v, step_w = max_accel * dt_s, max_turn_accel * dt_s
    return v_now + min(max(v - v_now, -step_v), step_v), w_now + min(max(w - w_now, -step_w), step_w)


def applied_base_rates(v_cmd: float, w_cmd: float, proprio: Proprioception, base, dt_s: float) -> tuple[float, float]:
    """The ``(v, w)`` the base will actually apply next period: commands clipped to the limits, rates
    moved from the present ones by at most the acceleration limits (what a pan law must feed forward;
    :func:`limited_rates`, ``base`` the robot's :class:`~vgnav.robot.BaseConfig`)."""
    return limited_rates(float(proprio.v_m_s), float(proprio.w_rad_s), float(v_cmd), float(w_cmd),
                         float(base.max_speed_m_s), float(base.max_turn_rate_rad_s), float(base.max_accel_m_s2),
                         float(base.max_turn_accel_rad_s2), float(dt_s))
