"""Robot configuration files (YAML): the packaged default, loading, dumping."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import yaml

from vgnav.errors import ConfigError
from vgnav.robot import RobotConfig, robot_config_from_mapping, robot_config_to_mapping

__all__ = ["DEFAULT_ROBOT_FILE", "default_robot_config", "load_robot_config", "dump_robot_config"]

DEFAULT_ROBOT_FILE = "robot_default.yaml"


class _StrictLoader(yaml.SafeLoader):
    """Safe YAML that refuses duplicate keys and reads ``1e-9`` as a number (YAML 1.1 wants ``1.0e-9``)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


_StrictLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _parse_yaml(text: str, source: str):
    try:
        return yaml.load(text, Loader=_StrictLoader)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise ConfigError(f"not valid YAML{where}: {problem}", source) from None


def _default_mapping() -> dict:
    text = resources.files("vgnav.data").joinpath(DEFAULT_ROBOT_FILE).read_text(encoding="utf-8")
    return _parse_yaml(text, DEFAULT_ROBOT_FILE)


def default_robot_config() -> RobotConfig:
    """The documented default robot (``vgnav/data/robot_default.yaml``)."""
    return robot_config_from_mapping(_default_mapping(), source="default")


def load_robot_config(path: str | Path | None = None) -> RobotConfig:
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
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError("no such file", source) from None
    except IsADirectoryError:
        raise ConfigError("is a directory, not a robot configuration file", source) from None
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError(f"cannot read: {getattr(err, 'strerror', None) or err}", source) from None
    return robot_config_from_mapping(_parse_yaml(text, source), source=source, defaults=_default_mapping())


def dump_robot_config(cfg: RobotConfig) -> str:
    """YAML text of ``cfg`` that :func:`load_robot_config` reads back to the same configuration."""
    return yaml.safe_dump(robot_config_to_mapping(cfg), sort_keys=False)
