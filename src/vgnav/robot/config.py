"""The robot configuration's parts: base, camera, pan head, per-strategy tilt, strategies and perception.

One immutable :class:`RobotConfig`, read by places, strategies and the simulator alike (nothing hard-codes a camera).
Values are SI inside (metres, radians, seconds).
"""

from __future__ import annotations

from dataclasses import dataclass

from vgnav.errors import ConfigError, brief
from vgnav.robot.errors import NO_ERRORS, ErrorModel
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["STRATEGIES", "BaseConfig", "CameraConfig", "PanConfig", "TiltConfig", "StrategyConfig", "SENSORS",
           "PerceptionConfig", "perception_config", "RobotConfig"]

STRATEGIES = ("wall_following", "door_servoing")


@dataclass(frozen=True)
class BaseConfig:
    """The unicycle base: disc radius, limits on ``v``, ``w`` and their rates, the safety margin (the
    safety monitor stops the robot when its disc comes closer than ``safety_margin_m`` to a wall), and the drive
    wheels' track width ``b`` (a differential drive: the base's ``(v, w)`` are its wheels' mean speed and their
    difference over ``b``)."""

    radius_m: float
    max_speed_m_s: float
    max_accel_m_s2: float
    max_turn_rate_rad_s: float
    max_turn_accel_rad_s2: float
    safety_margin_m: float = 0.05
    track_width_m: float = 0.3

    @property
    def half_track_m(self) -> float:
        """Half the distance between the drive wheels' contact points (m): a wheel's speed is ``v +- w b / 2``."""
        return 0.5 * self.track_width_m

    @property
    def clearance_m(self) -> float:
        """The nearest a wall may be to the robot's centre while it drives: radius plus safety margin."""
        return self.radius_m + self.safety_margin_m


@dataclass(frozen=True)
class CameraConfig:
    """Intrinsics, frame rate, optical-centre offset ``(dx, dy, dz)`` in the base frame, range."""

    intrinsics: CameraIntrinsics
    frame_rate_hz: float
    offset_m: tuple[float, float, float]
    max_range_m: float

    @property
    def frame_period_s(self) -> float:
        return 1.0 / self.frame_rate_hz

    @property
    def height_m(self) -> float:
        """Height of the optical centre above the floor."""
        return self.offset_m[2]


@dataclass(frozen=True)
class PanConfig:
    """Pan limits ``min_rad <= psi <= max_rad`` and rate limit ``|w_c| <= max_rate_rad_s``."""

    min_rad: float
    max_rad: float
    max_rate_rad_s: float

    def clip(self, pan_rad: float) -> float:
        return min(max(pan_rad, self.min_rad), self.max_rad)


@dataclass(frozen=True)
class TiltConfig:
    """The downward pitch ``phi`` of the camera held during each strategy."""

    wall_following_rad: float
    door_servoing_rad: float


@dataclass(frozen=True)
class StrategyConfig:
    """What the strategies do, read alike by the places, the planner, the strategies and the processes.

    One source of truth (the robot file's ``strategies:`` section): a place
    promises what its strategy can do only when both read the same numbers.

    Wall following (paper 2.2): the robot keeps ``wall_distance_m`` from the
    wall at ``wall_speed_m_s``; far off its line it heads for it at most
    ``approach_rad`` steeply; it converges at ``convergence_rate_per_m``
    (the spatial rate a of the critically damped response
    ``y_e ~ (1 + a s) e^(-a s)``); a visible line shorter than
    ``end_length_m`` on the floor means the end is near, and it stops
    ``stop_before_m`` before it. A wall's places (its bands, Fig. 7) are
    where the strategy takes it up and still runs ``min_run_m`` after
    joining its line before the stop point. A line shorter in the image than
    ``min_line_fraction`` of the image width is too short to find or steer on
    (so a wall's place is where some piece of it is seen under at least that angle).

    Odometry moves: where no strategy bridges a gap, the place graph offers a
    straight move on odometry of at most ``odometry_move_m`` from a
    strategy's end (a landmark fix) into another place.

    Door servoing (paper 2.3): the setpoint lies where the visual angle of
    the posts is ``door_setpoint_margin_rad`` below the largest usable one
    (``max_visual_angle_rad``, capped by what fits the image); door places
    span ``min_visual_angle_rad`` to that largest angle; the pass ends
    ``pass_m`` beyond the far face.

    The pan (ServoC, paper 2.3 eq. 7) centres a landmark's features with the
    task-function gain ``centring_gain_per_s``, in ``vgnav servo door`` and
    under ``vgnav run`` alike.
    """

    wall_distance_m: float
    wall_speed_m_s: float
    stop_before_m: float
    approach_rad: float
    convergence_rate_per_m: float
    end_length_m: float
    min_run_m: float
    min_line_fraction: float
    odometry_move_m: float
    door_setpoint_margin_rad: float
    min_visual_angle_rad: float
    max_visual_angle_rad: float
    pass_m: float
    centring_gain_per_s: float

    def min_line_px(self, intrinsics: CameraIntrinsics) -> float:
        """The shortest usable image line, in pixels of ``intrinsics``' width."""
        return self.min_line_fraction * intrinsics.width_px


SENSORS = ("geometric", "rendered")
"""The cameras a robot can have: ``geometric``, the simulator's fast oracle (each landmark's features projected from
the map and named by its id: a fiducial on every doorway), and ``rendered``, a camera's images (the landmarks
recognised in them without ids: a real camera's view, rendered in simulation)."""


@dataclass(frozen=True)
class PerceptionConfig:
    """What the robot's perception is and assumes of the landmarks (the robot file's ``perception:`` section).

    ``sensor``: its camera (:data:`SENSORS`). How it sees a doorway's posts follows from the camera
    (:func:`perception_config`, the one place a camera's name decides anything): the geometric camera sees
    fiducials ``fiducial_above_camera_m`` above its optical centre, so that their elevation gives their depth; a
    camera sees the door frame's inner edges, their depth from where they meet the floor, at
    ``post_foot_height_m``. ``door_post_height_m`` is the height in effect; ``posts_framed`` whether a post is its
    door frame's edge (a door place then needs the frame); ``images`` whether the camera gives images.
    """

    sensor: str
    door_post_height_m: float
    posts_framed: bool
    images: bool
    fiducial_above_camera_m: float = 0.25
    post_foot_height_m: float = 0.0


def perception_config(sensor: str, camera_height_m: float, fiducial_above_camera_m: float = 0.25,
                      post_foot_height_m: float = 0.0, source: str | None = None) -> PerceptionConfig:
    """The perception of a robot with camera ``sensor`` whose optical centre is ``camera_height_m`` above the
    floor (:class:`PerceptionConfig`); an unknown camera is a :class:`~vgnav.errors.ConfigError`."""
    if sensor == "geometric":
        height, framed, images = camera_height_m + fiducial_above_camera_m, False, False
    elif sensor == "rendered":
        height, framed, images = post_foot_height_m, True, True
    else:
        raise ConfigError(f"perception.sensor: must be one of {', '.join(SENSORS)}, got {brief(sensor)}", source)
    return PerceptionConfig(sensor, float(height), framed, images, float(fiducial_above_camera_m),
                            float(post_foot_height_m))


@dataclass(frozen=True)
class RobotConfig:
    """The whole robot. ``source`` names where it came from (a file, or ``"default"``); ``errors``: how the real
    robot differs from this model of it (:class:`~vgnav.robot.errors.ErrorModel`: the simulator's, never read by
    the robot's own software)."""

    base: BaseConfig
    camera: CameraConfig
    pan: PanConfig
    tilt: TiltConfig
    strategies: StrategyConfig
    perception: PerceptionConfig
    source: str = "default"
    errors: ErrorModel = NO_ERRORS

    @property
    def sensor(self) -> str:
        """The camera: ``geometric`` (features by projection) or ``rendered`` (images)."""
        return self.perception.sensor

    @property
    def door_post_height_m(self) -> float:
        """The height (m) at which the robot's camera sees a doorway's posts (:class:`PerceptionConfig`): the door
        places, the robot's landmark map and door servoing all take it from here."""
        return self.perception.door_post_height_m

    def tilt_rad(self, strategy: str) -> float:
        """The tilt used by ``strategy`` (``"wall_following"`` or ``"door_servoing"``)."""
        if strategy not in STRATEGIES:
            raise ConfigError(f"unknown strategy {strategy!r}; choose from {', '.join(STRATEGIES)}", self.source)
        return getattr(self.tilt, f"{strategy}_rad")
