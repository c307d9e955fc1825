"""One run's errors, drawn: what the real robot and world of this run are, against the robot's model of them.

An :class:`~vgnav.robot.errors.ErrorModel` gives standard deviations; :func:`draw_run_errors` draws one run's values
from a seed (``numpy.random.SeedSequence``: the same seed, the same run), each of random sign (a normal draw), but
the slip, which only ever loses travel (its magnitude). :class:`RunErrors` holds them and the seeds of the run's
random processes (each wheel's travel noise, the sill kicks, the true floor plan, the sonars), and makes what the
simulator needs: the wheels' :data:`~vgnav.sim.wheels.MOTION` record, the true camera (intrinsics, height, tilt and
pan offsets), the start the robot is told. With the model ``none`` every value is zero and each of those is the
robot's own, to the bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from vgnav.robot import NO_ERRORS, ErrorModel
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["RunErrors", "draw_run_errors", "NO_RUN_ERRORS", "ERRORS_STREAM", "error_seed", "run_errors_for"]

_STREAMS = ("values", "wheel_right", "wheel_left", "sills", "world", "sonar")


@dataclass(frozen=True)
class RunErrors:
    """One run's drawn errors (SI): the wheels' (``scale``, ``drift_rad_m``, ``turn_scale``, ``k_m`` and ``slip``
    as drawn; ``sill_kick_rad`` the kicks' standard deviation), the start's offset ``start_offset`` ``(dx_m, dy_m,
    dtheta_rad)`` in the map frame, the camera's (``focal`` fraction, principal point offsets ``cx_px, cy_px``,
    ``tilt_rad``, ``height_m``, ``pan_rad``: true minus calibrated), the map's (``walls_m``, ``posts_m``,
    ``obstacles_per_100m2``, as the model gives them: the true plan draws its own), ``proximity``, and
    ``seeds``: a ``SeedSequence`` per random process (``wheel_right``, ``wheel_left``, ``sills``, ``world``,
    ``sonar``)."""

    model: ErrorModel
    scale: float = 0.0
    drift_rad_m: float = 0.0
    turn_scale: float = 0.0
    k_m: float = 0.0
    slip: float = 0.0
    sill_kick_rad: float = 0.0
    start_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    focal: float = 0.0
    cx_px: float = 0.0
    cy_px: float = 0.0
    tilt_rad: float = 0.0
    height_m: float = 0.0
    pan_rad: float = 0.0
    seeds: dict | None = None

    @property
    def is_none(self) -> bool:
        return self.model.is_none

    def generator(self, stream: str) -> np.random.Generator:
        """A fresh generator of the run's random process ``stream`` (the same one each time it is asked for)."""
        seed = self.seeds[stream] if self.seeds is not None else np.random.SeedSequence(0)
        return np.random.default_rng(seed)

    def motion_record(self, base):
        """The wheels' :data:`~vgnav.sim.wheels.MOTION` record for ``base`` (its half track width)."""
        from vgnav.sim.wheels import MOTION

        r = np.zeros(1, MOTION).view(np.recarray)[0]
        r.scale, r.drift_rad_m, r.turn_scale, r.k_m, r.slip = (self.scale, self.drift_rad_m, self.turn_scale,
                                                               self.k_m, self.slip)
        r.sill_kick_rad, r.half_track_m = self.sill_kick_rad, base.half_track_m
        r.ideal = all(v == 0.0 for v in (self.scale, self.drift_rad_m, self.turn_scale, self.k_m, self.slip,
                                         self.sill_kick_rad))
        return r

    def true_intrinsics(self, K: CameraIntrinsics) -> CameraIntrinsics:
        """The true camera's intrinsics, the calibrated ones ``K`` erring by ``focal`` and the principal point's
        offsets (``K`` itself when they are zero)."""
        if self.focal == 0.0 and self.cx_px == 0.0 and self.cy_px == 0.0:
            return K
        f = 1.0 + self.focal
        return CameraIntrinsics(K.width_px, K.height_px, K.fx_px * f, K.fy_px * f, K.cx_px + self.cx_px,
                                K.cy_px + self.cy_px)

    def true_robot(self, robot):
        """``robot`` with the true camera (its intrinsics; its optical centre ``height_m`` higher): what the
        simulated camera images through, never what the robot thinks with."""
        if self.true_intrinsics(robot.camera.intrinsics) is robot.camera.intrinsics and self.height_m == 0.0:
            return robot
        ox, oy, oz = robot.camera.offset_m
        camera = replace(robot.camera, intrinsics=self.true_intrinsics(robot.camera.intrinsics),
                         offset_m=(ox, oy, oz + self.height_m))
        return replace(robot, camera=camera)

    def told_start(self, start) -> tuple[float, float, float]:
        """The start pose the robot is told when it stands at ``start = (x, y, theta)``."""
        dx, dy, dth = self.start_offset
        return float(start[0]) + dx, float(start[1]) + dy, float(start[2]) + dth

    def to_dict(self) -> dict:
        """The drawn values, for a run's record (angles in degrees)."""
        deg = math.degrees
        return {"wheel_scale": self.scale, "wheel_drift_deg_m": deg(self.drift_rad_m), "turn_scale": self.turn_scale,
                "wheel_noise_k_m": self.k_m, "slip": self.slip, "sill_kick_deg": deg(self.sill_kick_rad),
                "start_offset": [self.start_offset[0], self.start_offset[1], deg(self.start_offset[2])],
                "focal": self.focal, "principal_point_px": [self.cx_px, self.cy_px], "tilt_deg": deg(self.tilt_rad),
                "camera_height_m": self.height_m, "pan_offset_deg": deg(self.pan_rad),
                "walls_m": self.model.walls_m, "posts_m": self.model.posts_m,
                "obstacles_per_100m2": self.model.obstacles_per_100m2, "proximity": self.model.proximity}


NO_RUN_ERRORS = RunErrors(NO_ERRORS)
"""The ideal run: nothing drawn."""


def draw_run_errors(model: ErrorModel, seed=0) -> RunErrors:
    """One run's errors under ``model`` from ``seed`` (an int, a sequence of ints or a ``SeedSequence``): each
    value ``sigma * z`` with ``z`` standard normal (the slip ``sigma * |z|``), in a fixed order, from the seed's
    first child; the run's random processes seeded by the others. The model ``none`` gives :data:`NO_RUN_ERRORS`."""
    if model.is_none:
        return NO_RUN_ERRORS
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    children = dict(zip(_STREAMS, root.spawn(len(_STREAMS))))
    z = np.random.default_rng(children.pop("values")).standard_normal(13)
    m = model
    return RunErrors(
        m, scale=m.wheel_scale * z[0], drift_rad_m=m.wheel_drift_rad_m * z[1], turn_scale=m.turn_scale * z[2],
        k_m=m.wheel_noise_k_m, slip=m.slip * abs(z[3]), sill_kick_rad=m.sill_kick_rad,
        start_offset=(m.start_xy_m * z[4], m.start_xy_m * z[5], m.start_heading_rad * z[6]),
        focal=m.focal * z[7], cx_px=m.principal_point_px * z[8], cy_px=m.principal_point_px * z[9],
        tilt_rad=m.tilt_rad * z[10], height_m=m.camera_height_m * z[11], pan_rad=m.pan_offset_rad * z[12],
        seeds=children)


ERRORS_STREAM = 32
"""A run's errors are seeded by the run's seed and this (the seed's sensor noise stays as it was)."""


def error_seed(seed) -> list[int]:
    """The entropy of a run's errors (:func:`draw_run_errors`) for the run seeded ``seed`` (an int or a sequence of
    ints, as the sensor's noise takes it)."""
    return [*(np.atleast_1d(np.asarray(seed, dtype=np.int64)).tolist()), ERRORS_STREAM]


def run_errors_for(robot, seed) -> RunErrors:
    """The errors of ``robot``'s run seeded ``seed``: its model (``robot.errors``) drawn from :func:`error_seed`."""
    return draw_run_errors(robot.errors, error_seed(seed))
