"""The robot configuration as a nested mapping (a robot file's form): its schema, units and bounds, read and written.

:func:`robot_config_from_mapping` validates a nested mapping (as read from YAML) whose keys carry their unit as a
suffix: ``radius_m``, ``max_speed_m_s``, ``hfov_deg`` or ``hfov_rad``, ``max_rate_rad_s`` or ``max_rate_deg_s``;
:func:`robot_config_to_mapping` writes it back. The documented default is the package's
``data/robot_default.yaml`` (see :mod:`vgnav.io.robot_file`).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

from vgnav.errors import ConfigError, brief
from vgnav.robot.errors_mapping import error_model_from_mapping, error_model_to_mapping
from vgnav.robot.config import (SENSORS, STRATEGIES, BaseConfig, CameraConfig, PanConfig, RobotConfig, StrategyConfig, TiltConfig, perception_config)
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["BOUNDS", "robot_config_from_mapping", "robot_config_to_mapping", "place_robot_mapping"]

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
        ("track_width", "m"),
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
    ("base", "safety_margin"): (0.0, 0.5), ("base", "track_width"): (0.02, 2.0),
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
    merged = {name: dict(defaults.get(name, {})) for name in _SCHEMA}  # (the perception section is merged apart)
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
    errors = error_model_from_mapping(data.get("errors") if isinstance(data, Mapping) else None, source,
                                      error_model_from_mapping((defaults or {}).get("errors"), source))
    if isinstance(data, Mapping):
        data = {k: v for k, v in data.items() if k != "errors"}
    perception, resolved = _resolved_sections(data, source, defaults)
    b, c, p, t, st = (resolved[k] for k in ("base", "camera", "pan", "tilt", "strategies"))
    _check_base_and_camera(b, c, p, source)
    intr = _intrinsics(c, source)
    _check_head(p, t, source)
    strategies = _strategy_config(st, source)
    if strategies.centring_gain_per_s / c["frame_rate"] >= 1.0:
        raise ConfigError(f"strategies.centring_gain_per_s ({strategies.centring_gain_per_s:g}) times the frame period "
                          f"(1/{c['frame_rate']:g} s) must stay below 1: the discrete pan loop overshoots beyond", source)
    return RobotConfig(
        base=BaseConfig(b["radius"], b["max_speed"], b["max_accel"], b["max_turn_rate"], b["max_turn_accel"],
                        b["safety_margin"], b["track_width"]),
        camera=CameraConfig(intr, c["frame_rate"], c["offset"], c["max_range"]),
        pan=PanConfig(p["min"], p["max"], p["max_rate"]),
        tilt=TiltConfig(t["wall_following"], t["door_servoing"]),
        strategies=strategies,
        perception=perception_config(perception["sensor"], c["offset"][2], perception["fiducial_above_camera"],
                                     perception["post_foot_height"], source),
        source=source or "default",
        errors=errors,
    )


def _resolved_sections(data: Any, source: str | None, defaults: Mapping[str, Mapping[str, Any]] | None):
    """``(perception, resolved)``: the ``perception`` section read (:func:`_perception`, over the defaults'), and
    every other section's SI values by stem (``data`` checked, overlaid on ``defaults`` and read,
    :func:`_check_section`, :func:`_merge`, :func:`_read_section`). A mapping that is not one, an unknown section
    or a section that lacks a value (besides the intrinsics) is a :class:`~vgnav.errors.ConfigError`."""
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"must be a mapping with sections {', '.join(_SCHEMA)}, got {type(data).__name__}", source)
    given = data.get("perception")
    base = (defaults or {}).get("perception") or {}
    perception = _perception({**base, **given} if isinstance(given, Mapping) else base if given is None else given,
                             source)
    data = {k: v for k, v in data.items() if k != "perception"}
    for key in data:
        if key not in _SCHEMA:
            raise ConfigError(f"{key}: unknown section (allowed: {', '.join([*_SCHEMA, 'perception', 'errors'])})", source)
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
    return perception, resolved


def _check_base_and_camera(b: dict, c: dict, p: dict, source: str | None) -> None:
    """Refuse a base, camera or pan section (SI values by stem) whose rates, limits or range are not positive, a
    negative safety margin, or a camera whose optical centre is not above the floor (``offset`` dz > 0 m)."""
    _positive(b, "base", ("radius", "max_speed", "max_accel", "max_turn_rate", "max_turn_accel"), source)
    if not b["track_width"] <= 2 * b["radius"]:
        raise ConfigError(f"base.track_width_m: the wheels must lie within the disc (at most 2 x radius_m = "
                          f"{2 * b['radius']:g}), got {b['track_width']:g}", source)
    if b["safety_margin"] < 0:
        raise ConfigError(f"base.safety_margin_m: must not be negative, got {b['safety_margin']:g}", source)
    _positive(c, "camera", ("frame_rate", "max_range"), source)
    _positive(p, "pan", ("max_rate",), source)
    if not c["offset"][2] > 0:
        raise ConfigError(f"camera.offset_m: the optical centre must be above the floor (dz > 0), got {c['offset'][2]:g}", source)


def _intrinsics(c: dict, source: str | None) -> CameraIntrinsics:
    """The camera's intrinsics from its section (SI values by stem): from ``fx`` (px; ``fy`` defaults to it, the
    principal point to the image's centre) or from ``hfov`` (rad), never both; ``fy``, ``cx`` or ``cy`` without
    ``fx`` is a :class:`~vgnav.errors.ConfigError`."""
    if "fx" in c and "hfov" in c:
        raise ConfigError("camera: give either hfov or fx_px, not both", source)
    try:
        if "fx" in c:
            fx = c["fx"]
            return CameraIntrinsics(
                c["width"], c["height"], fx, c.get("fy", fx), c.get("cx", c["width"] / 2), c.get("cy", c["height"] / 2)
            )
        if "fy" in c or "cx" in c or "cy" in c:
            raise ConfigError("camera: fy_px, cx_px and cy_px need fx_px", source)
        if "hfov" not in c:
            raise ConfigError("camera: give hfov_deg (or hfov_rad) or fx_px", source)
        return CameraIntrinsics.from_fov(c["width"], c["height"], c["hfov"])
    except ConfigError as err:
        raise ConfigError(err.message, source) from None


def _check_head(p: dict, t: dict, source: str | None) -> None:
    """Refuse pan limits (rad) out of order or beyond +-360 deg, and a strategy's tilt (rad) not strictly between
    -90 and 90 deg."""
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
            "track_width_m": cfg.base.track_width_m,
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
        **({} if cfg.errors.is_none else {"errors": error_model_to_mapping(cfg.errors)}),
    }


def place_robot_mapping(cfg: RobotConfig) -> dict[str, dict[str, Any]]:
    """What of the robot its places follow from, in file form (:func:`robot_config_to_mapping` without the wheels'
    track width and the simulator's ``errors``): what a place graph records of the robot it was built for."""
    out = robot_config_to_mapping(cfg)
    out.pop("errors", None)
    out["base"] = {k: v for k, v in out["base"].items() if k != "track_width_m"}
    return out
