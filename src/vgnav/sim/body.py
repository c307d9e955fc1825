"""The simulated robot's body: the :class:`~vgnav.interfaces.ports.Body` port's adapter, with the safety monitor.

Each frame :meth:`SimulatedBody.sense` records the robot's true state, checks its disc against the walls (and
panels) of the world, reads the camera from its true pose and the robot's proprioception; :meth:`act` applies a
command to the simulated robot for one frame period. The safety monitor: closer to a wall than the run's
``safety_margin_m``, the robot is stopped and the sensing says ``too_close``. Before that, it holds the base: a
forward (or backward) speed command that would bring the disc within the margin before the robot could brake
(:func:`held_speed`: the disc one frame and a full braking distance ahead, on the commanded turn) is set to zero,
the turn rate left as commanded, so that a strategy that turns as it drives (towards its line, its door) turns in
place near a wall rather than run into the stop; held for ``HOLD_MAX_S`` on end (commanded on into the wall), the
command is refused with ``too_close`` as well. The monitor reads the base's proximity sensor: the true clearance (an
oracle: the run's errors' ``proximity: exact``) or the ring of sonars (``sonar``, :class:`~vgnav.sim.sonar.SonarRing`:
its echoes, fired at 10 Hz, carried into the robot's frame now by the encoders' motion since). Contacts (the disc
overlapping a wall) are counted by the truth, whatever the sensor; with the monitor on there should be none. The body keeps the true trajectory (rows ``[t, x, y, theta, pan]``) of all its runs: what
the evaluation of a run judges it by.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.geometry.se2 import se2_apply
from vgnav.interfaces import Command, Measurement, Reason, Sensing, Status
from vgnav.sim.contacts import ContactLog
from vgnav.sim.geometric_sensor import CameraModel
from vgnav.sim.robot import SimulatedRobot
from vgnav.sim.safety import HOLD_MAX_S, HOLD_SLACK_M, braking_reach, held, probe_point
from vgnav.sim.sonar import SonarRing

__all__ = ["SimulatedBody", "SimulatedRun", "run_simulated", "held_speed", "HOLD_MAX_S", "HOLD_SLACK_M"]

def held_speed(clearance_at, state, config, v_cmd: float, w_cmd: float, dt_s: float, clearance_m: float,
               margin_m: float) -> float:
    """The forward speed command the safety monitor lets through (m/s): ``v_cmd``, or 0 when the disc,
    carried one frame at the speed it will have and then its braking distance ``v^2 / (2 a_max)`` (plus
    ``HOLD_SLACK_M``) along the commanded turn, would be nearer a wall than ``margin_m`` and nearer than it
    is now (``clearance_m``): where the monitor would stop it before it could brake (:mod:`vgnav.sim.safety`).
    ``clearance_at(v, w_cmd, reach_m)``: the disc's clearance (m) by the monitor's proximity sensor at the probe
    point (:func:`~vgnav.sim.safety.probe_point`) of the speed ``v`` it will have, the commanded turn and the reach
    (:meth:`SimulatedBody._probe_clearance`)."""
    b = config.base
    if v_cmd == 0.0:
        return 0.0
    v, reach = braking_reach(v_cmd, state.v_m_s, b.max_speed_m_s, b.max_accel_m_s2, dt_s)
    if clearance_m - reach >= margin_m:  # no wall within reach: nothing to check
        return v_cmd
    return held(v_cmd, clearance_at(v, w_cmd, reach), clearance_m, margin_m)


class SimulatedBody:
    """``robot`` (a :class:`~vgnav.sim.robot.SimulatedRobot`) in ``world`` with ``camera`` (module docstring).

    ``rows``: the true trajectory of every run on it, ``[t, x, y, theta, pan]``, from the robot's state when the
    body was made; ``contacts``: the contacts of all its runs. Of the run under way (or the last): ``run_rows``, its
    trajectory from the state it began in, ``run_contacts`` and ``run_min_clearance_m``.
    """

    def __init__(self, world, robot: SimulatedRobot, camera: CameraModel):
        self.world, self.robot, self.camera = world, robot, camera
        self.sonar = (SonarRing(robot.config.base.radius_m, robot.errors.generator("sonar"))
                      if robot.errors.model.proximity == "sonar" else None)
        self._fired_at = None  # the encoders' pose when the sonars last fired
        self.frame_period_s = robot.config.camera.frame_period_s
        self._radius = robot.config.base.radius_m
        s = robot.state
        self.rows = [[s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad]]
        self.contacts = 0
        self._log = ContactLog()
        self._run_start = 0
        self._margin = robot.config.base.safety_margin_m
        self._clear = np.inf
        self._held_s = 0.0

    # --- the port ---------------------------------------------------------------------------------------------

    def point_camera(self, tilt_rad: float) -> None:
        self.robot.tilt_rad = tilt_rad

    def begin(self, safety_margin_m: float) -> None:
        self._log, self._margin, self._held_s = ContactLog(), float(safety_margin_m), 0.0
        self._run_start = len(self.rows) - 1

    def sense(self, attend=None) -> Sensing:
        s = self.robot.state
        self._record()
        clear = self._log.record(self.world.clearance_m(s.x_m, s.y_m, self._radius))  # the truth: contacts
        if self.sonar is not None:
            self._fire_sonars()
            clear = self._sonar_clearance(0.0, 0.0)
        self._clear = clear
        if clear < self._margin:  # the safety monitor: an emergency stop
            return Sensing(s.t_s, stop=Reason.TOO_CLOSE)
        proximity = {"clearance_m": clear,  # the safety monitor's proximity readings, for recovery behaviours
                     "clearance_ahead_m": self._sonar_clearance(0.05, 0.0) if self.sonar is not None else
                     self.world.clearance_m(s.x_m + 0.05 * np.cos(s.theta_rad), s.y_m + 0.05 * np.sin(s.theta_rad),
                                            self._radius)}
        seen = self.camera.observe(s.t_s, self.robot.camera_pose(), attend)
        proprio = self.robot.proprioception()
        if seen is None or isinstance(seen, Measurement):
            return Sensing(s.t_s, proprio, measurement=seen, proximity=proximity)
        return Sensing(s.t_s, proprio, frame=seen, proximity=proximity)

    def act(self, command: Command) -> Reason | None:
        s, dt = self.robot.state, self.frame_period_s
        v, w = float(command.v_m_s), float(command.w_rad_s)
        v_held = held_speed(self._probe_clearance, s, self.robot.config, v, w, dt, self._clear, self._margin)
        self._held_s = self._held_s + dt if v_held != v else 0.0
        if self._held_s > HOLD_MAX_S:
            return Reason.TOO_CLOSE
        self.robot.apply(Command(v_held, w, float(command.pan_rate_rad_s)), dt)
        return None

    # --- the proximity sensor -------------------------------------------------------------------------------------

    def _fire_sonars(self) -> None:
        """The ring's reading now, from the base's true pose among the world's true walls (it fires at 10 Hz; between
        firings it holds its echoes), and the encoders' pose it fired at."""
        s = self.robot.state
        fired = self.sonar.fired_s
        self.sonar.read(s.t_s, s.x_m, s.y_m, s.theta_rad, self.world.obstacle_edges)
        if self.sonar.fired_s != fired:
            self._fired_at = tuple(float(v) for v in self.robot.encoders[:3])

    def _sonar_clearance(self, dx_m: float, dy_m: float) -> float:
        """The disc's clearance by the echoes with its centre at ``(dx, dy)`` of the base's frame now: the point
        carried into the frame the ring fired in by the encoders' motion since."""
        x0, y0, th0 = self._fired_at
        x1, y1, th1 = (float(v) for v in self.robot.encoders[:3])
        c, s = math.cos(th0), math.sin(th0)
        rel = (c * (x1 - x0) + s * (y1 - y0), -s * (x1 - x0) + c * (y1 - y0), th1 - th0)
        px, py = se2_apply(rel, (dx_m, dy_m))
        return self.sonar.clearance_m(float(px), float(py))

    def _probe_clearance(self, v: float, w_cmd: float, reach_m: float) -> float:
        """The disc's clearance at the safety monitor's probe point (:func:`~vgnav.sim.safety.probe_point`): by the
        true walls (the exact sensor) or by the sonars' echoes (in the base's frame)."""
        s = self.robot.state
        if self.sonar is None:
            x, y = probe_point(s.x_m, s.y_m, s.theta_rad, v, w_cmd, reach_m)
            return self.world.clearance_m(x, y, self._radius)
        return self._sonar_clearance(*probe_point(0.0, 0.0, 0.0, v, w_cmd, reach_m))

    def halt(self) -> None:
        s = self.robot.state
        s.v_m_s = s.w_rad_s = s.pan_rate_rad_s = 0.0

    def end(self) -> None:
        self._record()  # where the last command left the robot
        self.contacts += self._log.contacts

    def proprioception(self):
        return self.robot.proprioception()

    # --- the truth of the runs ----------------------------------------------------------------------------------

    def _record(self) -> None:
        """The robot's state as the next row, unless it is the last row's (no time has passed since)."""
        s = self.robot.state
        if s.t_s != self.rows[-1][0]:
            self.rows.append([s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad])

    @property
    def trajectory(self) -> np.ndarray:
        return np.array(self.rows)

    @property
    def run_rows(self) -> np.ndarray:
        return np.array(self.rows[self._run_start:])

    @property
    def run_contacts(self) -> int:
        return self._log.contacts

    @property
    def run_min_clearance_m(self) -> float:
        return self._log.min_clearance_m


@dataclass
class SimulatedRun:
    """A process tree's run on a simulated body (:func:`run_simulated`): how it ended (``status``, ``reason``), its
    ``ctx``, and by the truth its ``trajectory`` (rows ``[t, x, y, theta, pan]`` from the state it began in), the
    disc's smallest clearance and its contacts."""

    status: Status
    reason: str | None
    ctx: object
    trajectory: np.ndarray
    min_clearance_m: float = float("inf")
    contacts: int = 0

    @property
    def time_s(self) -> float:
        return float(self.trajectory[-1, 0] - self.trajectory[0, 0]) if len(self.trajectory) > 1 else 0.0


def run_simulated(world, robot: SimulatedRobot, sensor, root, max_time_s: float = 120.0,
                  safety_margin_m: float | None = None, ctx=None, on_tick=None) -> SimulatedRun:
    """Run the process tree ``root`` on ``robot`` in ``world`` with ``sensor`` (a
    :class:`~vgnav.sim.sensors.SimulatedCamera`, or a camera model whose features come named) until it ends, the
    safety monitor (at ``safety_margin_m``, default the robot's ``base.safety_margin_m``) stops it, or
    ``max_time_s`` runs out (:func:`~vgnav.processes.loop.run_process`), the robot's belief its dead reckoning from
    its start; the run as the truth has it."""
    from vgnav.navigation.localization import OdometryLocalization
    from vgnav.processes.loop import run_process
    from vgnav.sim.sensors import SimulatedCamera

    camera = sensor if isinstance(sensor, SimulatedCamera) else SimulatedCamera(sensor)
    belief = OdometryLocalization(robot.told_start_pose)
    if camera.perception is not None:
        offset = robot.config.camera.offset_m
        camera.perception.follow(belief, lambda: belief.camera_pose(robot.tilt_rad, offset))
    body = SimulatedBody(world, robot, camera.model)
    margin = robot.config.base.safety_margin_m if safety_margin_m is None else safety_margin_m
    r = run_process(body, root, margin, camera.perception, belief, max_time_s, ctx, on_tick)
    return SimulatedRun(r.status, r.reason, r.ctx, body.run_rows, body.run_min_clearance_m, body.run_contacts)
