"""The robot file's ``errors:`` section: :class:`~vgnav.robot.errors.ErrorModel` read and written.

The section is a preset's name (``errors: realistic``) or a mapping of the model's fields, each key with its unit
as a suffix (``wheel_scale_fraction``, ``wheel_drift_deg_m`` or ``wheel_drift_rad_m``, ``tilt_deg`` or
``tilt_rad``, ``walls_m``, ``principal_point_px``, ``obstacles_per_100m2``) and ``proximity: exact | sonar``;
``preset: NAME`` in the mapping starts from that preset (default ``none``), the keys given override it. Each value
is bounded (:data:`ERROR_BOUNDS`): an error larger than any robot's is a mistake, not a study.
"""

from __future__ import annotations

import math
from dataclasses import fields, replace
from typing import Any, Mapping

from vgnav.errors import ConfigError, brief
from vgnav.robot.errors import ERROR_PRESETS, NO_ERRORS, PROXIMITY_SENSORS, ErrorModel

__all__ = ["ERROR_BOUNDS", "error_model_from_mapping", "error_model_to_mapping"]

_DEG = math.pi / 180.0
_ANGLE = {"_rad": 1.0, "_deg": _DEG}
# field -> (file stem, {suffix: factor to SI}, (lo, hi) in SI)
_KEYS: dict[str, tuple[str, dict[str, float], tuple[float, float]]] = {
    "wheel_scale": ("wheel_scale", {"_fraction": 1.0}, (0.0, 0.2)),
    "wheel_drift_rad_m": ("wheel_drift", {"_rad_m": 1.0, "_deg_m": _DEG}, (0.0, 10 * _DEG)),
    "turn_scale": ("turn_scale", {"_fraction": 1.0}, (0.0, 0.2)),
    "wheel_noise_k_m": ("wheel_noise_k", {"_m": 1.0}, (0.0, 1e-2)),
    "slip": ("slip", {"_fraction": 1.0}, (0.0, 0.5)),
    "sill_kick_rad": ("sill_kick", _ANGLE, (0.0, 10 * _DEG)),
    "start_xy_m": ("start_xy", {"_m": 1.0}, (0.0, 2.0)),
    "start_heading_rad": ("start_heading", _ANGLE, (0.0, 45 * _DEG)),
    "focal": ("focal", {"_fraction": 1.0}, (0.0, 0.2)),
    "principal_point_px": ("principal_point", {"_px": 1.0}, (0.0, 50.0)),
    "tilt_rad": ("tilt", _ANGLE, (0.0, 10 * _DEG)),
    "camera_height_m": ("camera_height", {"_m": 1.0}, (0.0, 0.2)),
    "pan_offset_rad": ("pan_offset", _ANGLE, (0.0, 10 * _DEG)),
    "walls_m": ("walls", {"_m": 1.0}, (0.0, 0.2)),
    "posts_m": ("posts", {"_m": 1.0}, (0.0, 0.2)),
    "obstacles_per_100m2": ("obstacles", {"_per_100m2": 1.0}, (0.0, 50.0)),
}
ERROR_BOUNDS = {name: bounds for name, (_, _, bounds) in _KEYS.items()}
"""Each error's range in SI (a standard deviation is not negative; none is larger than any robot's)."""
_LOOKUP = {stem + suffix: (name, factor) for name, (stem, units, _) in _KEYS.items() for suffix, factor in units.items()}


def _preset(name: Any, where: str, source: str | None) -> ErrorModel:
    if not isinstance(name, str) or name not in ERROR_PRESETS:
        raise ConfigError(f"{where}: must be one of {', '.join(ERROR_PRESETS)}, got {brief(name)}", source)
    return ERROR_PRESETS[name]


def _value(key: str, value: Any, source: str | None) -> tuple[str, float]:
    name, factor = _LOOKUP[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(f"errors.{key}: must be a finite number, got {brief(value)}", source)
    lo, hi = ERROR_BOUNDS[name]
    si = float(value) * factor
    if not lo <= si <= hi:
        unit = key[len(_KEYS[name][0]) + 1:]
        raise ConfigError(f"errors.{key}: must be between {lo / factor:.4g} and {hi / factor:.4g} {unit}, got "
                          f"{float(value):.4g}", source)
    return name, si


def error_model_from_mapping(raw: Any, source: str | None = None, base: ErrorModel = NO_ERRORS) -> ErrorModel:
    """The ``errors:`` section (module docstring) over ``base``; a bad one is a :class:`~vgnav.errors.ConfigError`
    naming ``source`` and the key."""
    if raw is None:
        return base
    if isinstance(raw, str):
        return _preset(raw, "errors", source)
    if not isinstance(raw, Mapping):
        raise ConfigError(f"errors: must be a preset ({', '.join(ERROR_PRESETS)}) or a mapping, got "
                          f"{type(raw).__name__}", source)
    model = _preset(raw["preset"], "errors.preset", source) if "preset" in raw else base
    given: dict[str, Any] = {}
    for key, value in raw.items():
        if key == "preset":
            continue
        if key == "proximity":
            if value not in PROXIMITY_SENSORS:
                raise ConfigError(f"errors.proximity: must be one of {', '.join(PROXIMITY_SENSORS)}, got "
                                  f"{brief(value)}", source)
            given["proximity"] = value
            continue
        if key not in _LOOKUP:
            raise ConfigError(f"errors.{key}: unknown key (allowed: preset, proximity, {', '.join(sorted(_LOOKUP))})",
                              source)
        name, si = _value(key, value, source)
        if name in given:
            raise ConfigError(f"errors.{key}: gives {name} a second time, in another unit", source)
        given[name] = si
    return replace(model, **given)


def error_model_to_mapping(model: ErrorModel) -> dict[str, Any]:
    """The section in file form (angles in degrees), every field written: :func:`error_model_from_mapping` reads it
    back to the same model."""
    out: dict[str, Any] = {}
    for f in fields(model):
        if f.name == "proximity":
            out["proximity"] = model.proximity
            continue
        stem, units, _ = _KEYS[f.name]
        suffix = "_deg_m" if "_deg_m" in units else "_deg" if "_deg" in units else next(iter(units))
        value = getattr(model, f.name) / units[suffix]
        out[stem + suffix] = round(value, 12) if suffix.startswith("_deg") else value
    return out
