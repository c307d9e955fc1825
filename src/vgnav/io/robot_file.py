"""Robot configuration files (YAML): the packaged default, loading, dumping."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import yaml

from vgnav.errors import ConfigError
from vgnav.inputs import DEFAULT_LIMITS, InputLimits, parse_yaml, read_input_text
from vgnav.robot import RobotConfig, robot_config_from_mapping, robot_config_to_mapping

__all__ = ["DEFAULT_ROBOT_FILE", "default_robot_config", "load_robot_config", "dump_robot_config"]

DEFAULT_ROBOT_FILE = "robot_default.yaml"


def _parse_yaml(text: str, source: str, limits: InputLimits = DEFAULT_LIMITS):
    return parse_yaml(text, source, ConfigError, limits)


def _default_mapping() -> dict:
    text = resources.files("vgnav.data").joinpath(DEFAULT_ROBOT_FILE).read_text(encoding="utf-8")
    return _parse_yaml(text, DEFAULT_ROBOT_FILE)


def default_robot_config() -> RobotConfig:
    """The documented default robot (``vgnav/data/robot_default.yaml``)."""
    return robot_config_from_mapping(_default_mapping(), source="default")


def load_robot_config(path: str | Path | None = None, limits: InputLimits = DEFAULT_LIMITS) -> RobotConfig:
    """Load a robot YAML file over the default; ``None`` gives the default.

    Keys the file leaves out keep their default values. Raises
    :class:`~vgnav.errors.ConfigError` naming the file for an unreadable
    file, broken YAML, unknown keys or invalid values.
    """
    if path is None:
        return default_robot_config()
    source = str(path)
    if not source.strip():
        raise ConfigError("the robot file name is empty", "--robot")
    text = read_input_text(path, source, ConfigError, limits)
    return robot_config_from_mapping(_parse_yaml(text, source, limits), source=source, defaults=_default_mapping())


def dump_robot_config(cfg: RobotConfig) -> str:
    """YAML text of ``cfg`` that :func:`load_robot_config` reads back to the same configuration."""
    return yaml.safe_dump(robot_config_to_mapping(cfg), sort_keys=False)
