"""The errors a real robot has, as the simulator gives them (the robot file's ``errors:`` section).

A robot's software thinks with its nominal model (the robot file's base, camera and the map it was given); the real
robot differs from it. :class:`ErrorModel` says by how much: each value is the standard deviation (SI, or a fraction)
of a seeded per-run draw of random sign (:mod:`vgnav.sim.run_errors` draws them), never a fixed offset, except
``obstacles_per_100m2`` (a density) and ``proximity`` (which sensor the safety layer reads).

Motion (a differential drive's wheels, UMBmark's systematic errors and Chong and Kleeman's random one):

- ``wheel_scale``: the wheels' mean radius against the nominal one (a scale error on the distance driven);
- ``wheel_drift_rad_m``: their ratio (UMBmark's E_d), as the heading drift per metre driven straight it gives;
- ``turn_scale``: the track width against the nominal one (UMBmark's E_b): a scale error on every turn;
- ``wheel_noise_k_m``: each wheel's travel has a random error of variance ``k |ds|`` (m^2 for ``ds`` m);
- ``slip``: the share of travel lost under full acceleration, and of rotation in a turn on the spot;
- ``sill_kick_rad``: a heading kick as the base crosses a doorway's sill.

The start (``start_xy_m`` per axis, ``start_heading_rad``): the robot is told its start with these errors.
Calibration (the camera images through the true one; the robot thinks with its calibrated one): ``focal``
(fraction), ``principal_point_px`` (per axis), ``tilt_rad``, ``camera_height_m``, ``pan_offset_rad`` (the pan
encoder's zero). The map is not the world: ``walls_m`` (each vertex of the floor plan displaced, per axis),
``posts_m`` (each doorway post along its wall), ``obstacles_per_100m2`` (boxes and tables the map does not have).
``proximity``: ``exact`` (the true clearance: an oracle) or ``sonar`` (:mod:`vgnav.sim.sonar`'s ring).

:data:`ERROR_PRESETS` are fixed: ``none`` (the ideal robot), ``realistic`` (a robot calibrated as a lab calibrates
it: UMBmark, a checkerboard) and ``rough`` (an uncalibrated one). Later work reports against them; they do not change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

__all__ = ["ErrorModel", "ERROR_PRESETS", "PROXIMITY_SENSORS", "NO_ERRORS", "REALISTIC", "ROUGH"]

PROXIMITY_SENSORS = ("exact", "sonar")

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class ErrorModel:
    """How the real robot and world differ from the robot's model of them (module docstring; SI units)."""

    wheel_scale: float = 0.0
    wheel_drift_rad_m: float = 0.0
    turn_scale: float = 0.0
    wheel_noise_k_m: float = 0.0
    slip: float = 0.0
    sill_kick_rad: float = 0.0
    start_xy_m: float = 0.0
    start_heading_rad: float = 0.0
    focal: float = 0.0
    principal_point_px: float = 0.0
    tilt_rad: float = 0.0
    camera_height_m: float = 0.0
    pan_offset_rad: float = 0.0
    walls_m: float = 0.0
    posts_m: float = 0.0
    obstacles_per_100m2: float = 0.0
    proximity: str = "exact"

    @property
    def is_none(self) -> bool:
        """Whether this is the ideal robot in its own map (every value zero, the exact clearance)."""
        return self == NO_ERRORS

    @property
    def motion(self) -> bool:
        """Whether the wheels err (any of the motion errors is non-zero)."""
        return any(getattr(self, f) != 0.0 for f in MOTION_FIELDS)

    def only(self, *names: str) -> "ErrorModel":
        """This model with every error but ``names`` set to none (``proximity`` to ``exact``)."""
        kept = {n: getattr(self, n) for n in names}
        return replace(NO_ERRORS, **kept)

    @property
    def names(self) -> tuple[str, ...]:
        """The fields that are not none."""
        return tuple(f.name for f in fields(self) if getattr(self, f.name) != getattr(NO_ERRORS, f.name))


MOTION_FIELDS = ("wheel_scale", "wheel_drift_rad_m", "turn_scale", "wheel_noise_k_m", "slip", "sill_kick_rad")
"""The :class:`ErrorModel` fields of the wheels' motion."""

NO_ERRORS = ErrorModel()
"""``none``: the ideal robot in its own map, the safety layer reading the true clearance (today's simulator)."""

REALISTIC = ErrorModel(
    wheel_scale=0.005, wheel_drift_rad_m=0.2 * _DEG, turn_scale=0.01, wheel_noise_k_m=1e-5, slip=0.01,
    sill_kick_rad=0.5 * _DEG, start_xy_m=0.10, start_heading_rad=3 * _DEG, focal=0.005, principal_point_px=3.0,
    tilt_rad=0.5 * _DEG, camera_height_m=0.01, pan_offset_rad=0.5 * _DEG, walls_m=0.02, posts_m=0.01,
    obstacles_per_100m2=3.0, proximity="sonar")
"""``realistic``: a robot calibrated as a lab calibrates it (UMBmark for the wheels, a checkerboard for the camera).
The sill kick (0.5 deg) is this project's choice; the issue that fixed the presets names no value for it."""

ROUGH = replace(REALISTIC, wheel_scale=0.02, wheel_drift_rad_m=1.0 * _DEG, turn_scale=0.02, focal=0.02,
                tilt_rad=1.0 * _DEG, camera_height_m=0.03, walls_m=0.03)
"""``rough``: an uncalibrated robot (the values ``realistic`` does not name stay as there)."""

ERROR_PRESETS = {"none": NO_ERRORS, "realistic": REALISTIC, "rough": ROUGH}
"""The fixed presets of ``--errors``."""
