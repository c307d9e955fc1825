"""The robot configuration: base, camera, pan head, per-strategy tilt, strategies and perception.

One immutable :class:`RobotConfig`, read by places, strategies and the
simulator alike (nothing hard-codes a camera). Values are SI inside
(metres, radians, seconds). :func:`robot_config_from_mapping` validates a
nested mapping (as read from YAML) whose keys carry their unit as a
suffix: ``radius_m``, ``max_speed_m_s``, ``hfov_deg`` or ``hfov_rad``,
``max_rate_rad_s`` or ``max_rate_deg_s``. The documented default is the
package's ``data/robot_default.yaml`` (see :mod:`vgnav.io.robot_file`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from vgnav.errors import ConfigError, brief
from vgnav.vision.camera import CameraIntrinsics

__all__ = [
    "BaseConfig",
    "CameraConfig",
    "PanConfig",
    "TiltConfig",
    "StrategyConfig",
    "PerceptionConfig",
    "perception_config",
    "RobotConfig",
    "SENSORS",
    "STRATEGIES",
    "robot_config_from_mapping",
    "robot_config_to_mapping",
]

STRATEGIES = ("wall_following", "door_servoing")


@dataclass(frozen=True)
class BaseConfig:
    """The unicycle base: disc radius, limits on ``v``, ``w`` and their rates, and the safety margin (the
    safety monitor stops the robot when its disc comes closer than ``safety_margin_m`` to a wall)."""

    radius_m: float
    max_speed_m_s: float
    max_accel_m_s2: float
    max_turn_rate_rad_s: float
    max_turn_accel_rad_s2: float
    safety_margin_m: float = 0.05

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
    """The whole robot. ``source`` names where it came from (a file, or ``"default"``)."""

    base: BaseConfig
    camera: CameraConfig
    pan: PanConfig
    tilt: TiltConfig
    strategies: StrategyConfig
    perception: PerceptionConfig
    source: str = "default"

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


# --- the schema: (stem, kind, check) per section -----------------------------------

_UNITS = {
    # kind: {suffix: factor to SI}
    "m": {"_m": 1.0},
    "m_s": {"_m_s": 1.0},
    "m_s2": {"_m_s2": 1.0},
    "angle": {"_rad": 1.0, "_deg": math.pi / 180.0},
    "rate": {"_rad_s": 1.0, "_deg_s": math.pi / 180.0},
    "ang_accel": {"_rad_s2": 1.0, "_deg_s2": math.pi / 180.0},
    "px": {"_px": 1.0},
    "hz": {"_hz": 1.0},
    "per_m": {"_per_m": 1.0},
    "per_s": {"_per_s": 1.0},
    "fraction": {"_fraction": 1.0},
    "vec3_m": {"_m": 1.0},
}
_SCHEMA: dict[str, list[tuple[str, str]]] = {
    "base": [
        ("radius", "m"),
        ("max_speed", "m_s"),
        ("max_accel", "m_s2"),
        ("max_turn_rate", "rate"),
        ("max_turn_accel", "ang_accel"),
        ("safety_margin", "m"),
    ],
    "camera": [
        ("width", "px"),
        ("height", "px"),
        ("hfov", "angle"),
        ("fx", "px"),
        ("fy", "px"),
        ("cx", "px"),
        ("cy", "px"),
        ("frame_rate", "hz"),
        ("offset", "vec3_m"),
        ("max_range", "m"),
    ],
    "pan": [("min", "angle"), ("max", "angle"), ("max_rate", "rate")],
    "tilt": [(f"{s}", "angle") for s in STRATEGIES],
    "strategies": [
        ("wall_distance", "m"),
        ("wall_speed", "m_s"),
        ("stop_before", "m"),
        ("approach", "angle"),
        ("convergence_rate", "per_m"),
        ("end_length", "m"),
        ("min_run", "m"),
        ("min_line", "fraction"),
        ("odometry_move", "m"),
        ("door_setpoint_margin", "angle"),
        ("min_visual_angle", "angle"),
        ("max_visual_angle", "angle"),
        ("pass", "m"),
        ("centring_gain", "per_s"),
    ],
}
# file stem -> StrategyConfig field (the file key is the stem plus its unit suffix; the field is SI)
_STRATEGY_FIELDS = {
    "wall_distance": "wall_distance_m", "wall_speed": "wall_speed_m_s", "stop_before": "stop_before_m",
    "approach": "approach_rad", "convergence_rate": "convergence_rate_per_m", "end_length": "end_length_m",
    "min_run": "min_run_m", "min_line": "min_line_fraction", "odometry_move": "odometry_move_m",
    "door_setpoint_margin": "door_setpoint_margin_rad", "min_visual_angle": "min_visual_angle_rad",
    "max_visual_angle": "max_visual_angle_rad", "pass": "pass_m", "centring_gain": "centring_gain_per_s",
}


_DEG = math.pi / 180.0
BOUNDS: dict[tuple[str, str], tuple[float, float]] = {
    ("base", "radius"): (0.05, 1.0), ("base", "max_speed"): (0.01, 5.0), ("base", "max_accel"): (0.01, 20.0),
    ("base", "max_turn_rate"): (0.01, 20.0), ("base", "max_turn_accel"): (0.01, 100.0),
    ("base", "safety_margin"): (0.0, 0.5),
    ("camera", "width"): (16, 8192), ("camera", "height"): (16, 8192), ("camera", "hfov"): (1 * _DEG, 179 * _DEG),
    ("camera", "fx"): (1.0, 1e5), ("camera", "fy"): (1.0, 1e5), ("camera", "cx"): (0.0, 8192.0),
    ("camera", "cy"): (0.0, 8192.0), ("camera", "frame_rate"): (1.0, 1000.0), ("camera", "offset"): (-2.0, 2.0),
    ("camera", "max_range"): (0.5, 100.0),
    ("pan", "min"): (-360 * _DEG, 360 * _DEG), ("pan", "max"): (-360 * _DEG, 360 * _DEG), ("pan", "max_rate"): (0.01, 20.0),
    ("tilt", "wall_following"): (-89 * _DEG, 89 * _DEG), ("tilt", "door_servoing"): (-89 * _DEG, 89 * _DEG),
    ("strategies", "wall_distance"): (0.1, 10.0), ("strategies", "wall_speed"): (0.01, 5.0),
    ("strategies", "stop_before"): (0.0, 20.0), ("strategies", "approach"): (1 * _DEG, 89 * _DEG),
    ("strategies", "convergence_rate"): (0.01, 100.0), ("strategies", "end_length"): (0.01, 10.0),
    ("strategies", "min_run"): (0.01, 50.0), ("strategies", "min_line"): (0.01, 1.0),
    ("strategies", "odometry_move"): (0.01, 50.0), ("strategies", "door_setpoint_margin"): (0.0, 90 * _DEG),
    ("strategies", "min_visual_angle"): (0.5 * _DEG, 179 * _DEG),
    ("strategies", "max_visual_angle"): (1 * _DEG, 179 * _DEG), ("strategies", "pass"): (0.01, 10.0),
    ("strategies", "centring_gain"): (0.01, 100.0),
}
"""Every robot-file value's range, in SI units (a 1e9 Hz camera, a 1e300 m range, a 5 m disc or a 1e-9 deg
field of view would make the simulation hang, overflow or fit nowhere; no real robot has them). The
message gives the bound in the key's own unit."""


def _number(value: Any, where: str, source: str | None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{where}: must be a number, got {brief(value)}", source)
    if not math.isfinite(value):
        raise ConfigError(f"{where}: must be finite, got {brief(value)}", source)
    return float(value)


def _in_bounds(name: str, stem: str, key: str, value_si: float, factor: float, source: str | None) -> None:
    lo, hi = BOUNDS[(name, stem)]
    if not lo <= value_si <= hi:
        unit = key[len(stem) + 1:].replace("_", "/", 1) if key != stem else ""
        raise ConfigError(f"{name}.{key}: must be between {lo / factor:.4g} and {hi / factor:.4g} {unit}, got "
                          f"{value_si / factor:.4g}".replace("  ", " "), source)


def _key_lookup(name: str) -> dict[str, tuple[str, str, float]]:
    """File key -> (stem, kind, factor to SI) for one section."""
    lookup = {}
    for stem, kind in _SCHEMA[name]:
        for suffix, factor in _UNITS[kind].items():
            lookup[stem + suffix] = (stem, kind, factor)
    return lookup


def _check_section(name: str, raw: Any, source: str | None) -> Mapping[str, Any]:
    """Refuse a section that is not a mapping, has unknown keys, or gives a value twice."""
    if not isinstance(raw, Mapping):
        raise ConfigError(f"{name}: must be a mapping of keys to values, got {type(raw).__name__}", source)
    lookup = _key_lookup(name)
    seen: dict[str, str] = {}
    for key in raw:
        if key not in lookup:
            raise ConfigError(f"{name}.{key}: unknown key (allowed: {', '.join(sorted(lookup))})", source)
        stem = lookup[key][0]
        if stem in seen:
            raise ConfigError(f"{name}.{key}: {name}.{seen[stem]} gives the same value in another unit", source)
        seen[stem] = key
    return raw


def _read_section(name: str, raw: Mapping[str, Any], source: str | None) -> dict[str, Any]:
    """SI values by stem for one (checked) section."""
    lookup = _key_lookup(name)
    out: dict[str, Any] = {}
    for key, value in raw.items():
        stem, kind, factor = lookup[key]
        where = f"{name}.{key}"
        if kind == "vec3_m":
            if not isinstance(value, (list, tuple)) or len(value) != 3:
                raise ConfigError(f"{where}: must be a list of three numbers [dx, dy, dz], got {brief(value)}", source)
            out[stem] = tuple(_number(v, where, source) for v in value)
            for v in out[stem]:
                _in_bounds(name, stem, key, v, factor, source)
        elif stem in ("width", "height"):
            if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
                raise ConfigError(f"{where}: must be a positive whole number of pixels, got {brief(value)}", source)
            _in_bounds(name, stem, key, value, factor, source)
            out[stem] = int(value)
        else:
            out[stem] = _number(value, where, source) * factor
            _in_bounds(name, stem, key, out[stem], factor, source)
    return out


_INTRINSIC_STEMS = {"hfov", "fx", "fy", "cx", "cy"}


def _merge(defaults: Mapping[str, Mapping[str, Any]], data: Mapping[str, Mapping[str, Any]]) -> dict:
    """Overlay ``data`` on ``defaults`` section by section, by stem (so a value's unit may change).

    Giving any of hfov / fx / fy / cx / cy replaces all of the default intrinsics.
    """
    merged = {name: dict(defaults.get(name, {})) for name in _SCHEMA}
    for name, user in data.items():
        lookup = _key_lookup(name)
        stems = {lookup[k][0] for k in user}
        if name == "camera" and stems & _INTRINSIC_STEMS:
            stems |= _INTRINSIC_STEMS
        merged[name] = {k: v for k, v in merged[name].items() if lookup[k][0] not in stems}
        merged[name].update(user)
    return merged


def _positive(section: dict, name: str, stems, source):
    for stem in stems:
        if not section[stem] > 0:
            raise ConfigError(f"{name}.{stem}: must be positive, got {section[stem]!r}", source)


def robot_config_from_mapping(
    data: Any, source: str | None = None, defaults: Mapping[str, Mapping[str, Any]] | None = None
) -> RobotConfig:
    """Validate a nested mapping into a :class:`RobotConfig`.

    ``defaults`` (a mapping in the same file form, normally the packaged
    default) fills the keys ``data`` leaves out. Raises
    :class:`~vgnav.errors.ConfigError` naming ``source`` and the key.
    """
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"must be a mapping with sections {', '.join(_SCHEMA)}, got {type(data).__name__}", source)
    perception = _perception(data.get("perception"), source)
    data = {k: v for k, v in data.items() if k != "perception"}
    for key in data:
        if key not in _SCHEMA:
            raise ConfigError(f"{key}: unknown section (allowed: {', '.join([*_SCHEMA, 'perception'])})", source)
    checked = {name: _check_section(name, data[name] if data[name] is not None else {}, source) for name in data}
    merged = _merge(defaults or {}, checked)
    resolved: dict[str, dict[str, Any]] = {}
    for name in _SCHEMA:
        section = _read_section(name, merged[name], source)
        required = [stem for stem, _ in _SCHEMA[name] if stem not in _INTRINSIC_STEMS]
        missing = [stem for stem in required if stem not in section]
        if missing:
            raise ConfigError(f"{name}: missing {', '.join(missing)}", source)
        resolved[name] = section

    b, c, p, t, st = (resolved[k] for k in ("base", "camera", "pan", "tilt", "strategies"))
    _positive(b, "base", ("radius", "max_speed", "max_accel", "max_turn_rate", "max_turn_accel"), source)
    if b["safety_margin"] < 0:
        raise ConfigError(f"base.safety_margin_m: must not be negative, got {b['safety_margin']:g}", source)
    _positive(c, "camera", ("frame_rate", "max_range"), source)
    _positive(p, "pan", ("max_rate",), source)
    if not c["offset"][2] > 0:
        raise ConfigError(f"camera.offset_m: the optical centre must be above the floor (dz > 0), got {c['offset'][2]:g}", source)

    if "fx" in c and "hfov" in c:
        raise ConfigError("camera: give either hfov or fx_px, not both", source)
    try:
        if "fx" in c:
            fx = c["fx"]
            intr = CameraIntrinsics(
                c["width"], c["height"], fx, c.get("fy", fx), c.get("cx", c["width"] / 2), c.get("cy", c["height"] / 2)
            )
        else:
            if "fy" in c or "cx" in c or "cy" in c:
                raise ConfigError("camera: fy_px, cx_px and cy_px need fx_px", source)
            if "hfov" not in c:
                raise ConfigError("camera: give hfov_deg (or hfov_rad) or fx_px", source)
            intr = CameraIntrinsics.from_fov(c["width"], c["height"], c["hfov"])
    except ConfigError as err:
        raise ConfigError(err.message, source) from None

    if not p["min"] < p["max"]:
        raise ConfigError(
            f"pan: min ({math.degrees(p['min']):g} deg) must be below max ({math.degrees(p['max']):g} deg)", source
        )
    if p["min"] < -2 * math.pi or p["max"] > 2 * math.pi:
        raise ConfigError("pan: limits must lie within +-360 deg", source)
    for stem in STRATEGIES:
        if not -math.pi / 2 < t[stem] < math.pi / 2:
            raise ConfigError(
                f"tilt.{stem}: must be between -90 and 90 deg, got {math.degrees(t[stem]):g} deg", source
            )

    strategies = _strategy_config(st, source)
    if strategies.centring_gain_per_s / c["frame_rate"] >= 1.0:
        raise ConfigError(f"strategies.centring_gain_per_s ({strategies.centring_gain_per_s:g}) times the frame period "
                          f"(1/{c['frame_rate']:g} s) must stay below 1: the discrete pan loop overshoots beyond", source)
    return RobotConfig(
        base=BaseConfig(b["radius"], b["max_speed"], b["max_accel"], b["max_turn_rate"], b["max_turn_accel"],
                        b["safety_margin"]),
        camera=CameraConfig(intr, c["frame_rate"], c["offset"], c["max_range"]),
        pan=PanConfig(p["min"], p["max"], p["max_rate"]),
        tilt=TiltConfig(t["wall_following"], t["door_servoing"]),
        strategies=strategies,
        perception=perception_config(perception["sensor"], c["offset"][2], perception["fiducial_above_camera"],
                                     perception["post_foot_height"], source),
        source=source or "default",
    )


_PERCEPTION_KEYS = {"sensor": None, "fiducial_above_camera_m": (0.0, 2.0), "post_foot_height_m": (0.0, 2.0)}
_PERCEPTION_DEFAULTS = {"sensor": "geometric", "fiducial_above_camera": 0.25, "post_foot_height": 0.0}


def _perception(raw: Any, source: str | None) -> dict:
    """The ``perception:`` section: ``sensor: geometric | rendered`` (default geometric), and the posts' heights
    the robot assumes, ``fiducial_above_camera_m`` (0.25) and ``post_foot_height_m`` (0)."""
    out = dict(_PERCEPTION_DEFAULTS)
    if raw is None:
        return out
    if not isinstance(raw, Mapping) or set(raw) - set(_PERCEPTION_KEYS):
        raise ConfigError(f"perception: must be a mapping of {', '.join(_PERCEPTION_KEYS)}", source)
    sensor = raw.get("sensor", "geometric")
    if sensor not in SENSORS:
        raise ConfigError(f"perception.sensor: must be one of {', '.join(SENSORS)}, got {brief(sensor)}", source)
    out["sensor"] = sensor
    for key, (lo, hi) in ((k, b) for k, b in _PERCEPTION_KEYS.items() if b is not None):
        if key in raw:
            value = _number(raw[key], f"perception.{key}", source)
            if not lo <= value <= hi:
                raise ConfigError(f"perception.{key}: must be between {lo:g} and {hi:g} m, got {value:.4g}", source)
            out[key.removesuffix("_m")] = value
    return out


def _strategy_config(section: Mapping[str, float], source: str | None) -> StrategyConfig:
    """The ``strategies:`` section (SI values by stem), checked: lengths and rates positive, angles in range."""
    _positive(section, "strategies", ("wall_distance", "wall_speed", "convergence_rate", "end_length", "min_run",
                                      "min_line", "odometry_move", "pass", "centring_gain"), source)
    for stem in ("stop_before", "door_setpoint_margin"):
        if not section[stem] >= 0:
            raise ConfigError(f"strategies.{stem}: must not be negative, got {section[stem]!r}", source)
    if not 0 < section["approach"] < math.pi / 2:
        raise ConfigError(f"strategies.approach: must be between 0 and 90 deg, got {math.degrees(section['approach']):g} deg",
                          source)
    if not section["min_line"] <= 1:
        raise ConfigError(f"strategies.min_line_fraction: must be at most 1 (the image width), got {section['min_line']:g}",
                          source)
    if not 0 < section["min_visual_angle"] < section["max_visual_angle"] < math.pi:
        raise ConfigError("strategies: need 0 < min_visual_angle < max_visual_angle < 180 deg", source)
    if not section["door_setpoint_margin"] < section["max_visual_angle"] - section["min_visual_angle"]:
        raise ConfigError("strategies.door_setpoint_margin: must be less than max_visual_angle - min_visual_angle", source)
    return StrategyConfig(**{_STRATEGY_FIELDS[stem]: value for stem, value in section.items()})


_ANGLE_STEMS = {"approach", "door_setpoint_margin", "min_visual_angle", "max_visual_angle"}


def _strategies_to_mapping(cfg: StrategyConfig) -> dict[str, float]:
    """The ``strategies:`` section in file form (angles in degrees)."""
    units = {kind: next(iter(_UNITS[kind])) for kind in _UNITS}
    out = {}
    for stem, kind in _SCHEMA["strategies"]:
        value = getattr(cfg, _STRATEGY_FIELDS[stem])
        if stem in _ANGLE_STEMS:
            out[f"{stem}_deg"] = round(math.degrees(value), 9)  # 60, not 59.99999999999999
        else:
            out[stem + units[kind]] = value
    return out


def robot_config_to_mapping(cfg: RobotConfig) -> dict[str, dict[str, Any]]:
    """The configuration as a nested mapping in file form (angles in degrees), loadable again."""
    deg = math.degrees
    K = cfg.camera.intrinsics
    per = cfg.perception
    given = {"sensor": per.sensor, "fiducial_above_camera_m": per.fiducial_above_camera_m,
             "post_foot_height_m": per.post_foot_height_m}
    given = {k: v for k, v in given.items() if v != _PERCEPTION_DEFAULTS[k.removesuffix("_m")]}
    perception = {"perception": given} if given else {}
    return {
        "base": {
            "radius_m": cfg.base.radius_m,
            "max_speed_m_s": cfg.base.max_speed_m_s,
            "max_accel_m_s2": cfg.base.max_accel_m_s2,
            "max_turn_rate_rad_s": cfg.base.max_turn_rate_rad_s,
            "max_turn_accel_rad_s2": cfg.base.max_turn_accel_rad_s2,
            "safety_margin_m": cfg.base.safety_margin_m,
        },
        "camera": {
            "width_px": K.width_px,
            "height_px": K.height_px,
            "fx_px": K.fx_px,
            "fy_px": K.fy_px,
            "cx_px": K.cx_px,
            "cy_px": K.cy_px,
            "frame_rate_hz": cfg.camera.frame_rate_hz,
            "offset_m": list(cfg.camera.offset_m),
            "max_range_m": cfg.camera.max_range_m,
        },
        "pan": {"min_deg": deg(cfg.pan.min_rad), "max_deg": deg(cfg.pan.max_rad), "max_rate_rad_s": cfg.pan.max_rate_rad_s},
        "tilt": {f"{s}_deg": deg(cfg.tilt_rad(s)) for s in STRATEGIES},
        "strategies": _strategies_to_mapping(cfg.strategies),
        **perception,
    }
