"""Reading untrusted input files within limits: regular files only, a byte limit, YAML without alias bombs,
JSON and YAML nesting bounded.

Every map, robot and place-graph file vgnav reads goes through here, so a device (``/dev/zero``), a FIFO,
a file too large, a YAML "billion laughs" (a few hundred bytes whose aliases expand to hundreds of millions
of nodes) or nesting deeper than Python's stack is refused with a one-line
:class:`~vgnav.errors.VgnavError` naming the file, before anything is expanded or allocated.
:class:`InputLimits` holds the limits; the defaults admit every real map vgnav has been measured on
(HouseExpo homes up to 1661 vertices, Nav2 grids) and occupancy grids of 4000 x 4000 cells.
"""

from __future__ import annotations

import json
import os
import re
import stat
from dataclasses import dataclass
from pathlib import Path

import yaml

from vgnav.errors import ArgumentError, VgnavError, brief, clip

__all__ = ["InputLimits", "DEFAULT_LIMITS", "read_input_bytes", "read_input_text", "parse_yaml", "parse_json",
           "brief", "clip", "StrictYamlLoader"]


@dataclass(frozen=True)
class InputLimits:
    """``max_bytes``: the largest input file; ``max_cells``: the most cells of an occupancy grid's image;
    ``max_vertices``: the most vertices of a floor plan's free space (after a grid's outline is simplified);
    ``max_yaml_nodes``: the most nodes a YAML document may expand to through its aliases;
    ``allow_image_outside``: whether a map_server YAML may name an image outside its own folder."""

    max_bytes: int = 64 * 1024 * 1024
    max_cells: int = 16_000_000
    max_vertices: int = 5_000
    max_yaml_nodes: int = 1_000_000
    allow_image_outside: bool = False

    def __post_init__(self):
        for name in ("max_bytes", "max_cells", "max_vertices", "max_yaml_nodes"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ArgumentError(f"must be a whole number of at least 1, got {value!r}", name)


DEFAULT_LIMITS = InputLimits()

def read_input_bytes(path: str | Path, source: str, error: type[VgnavError],
                     limits: InputLimits = DEFAULT_LIMITS) -> bytes:
    """The bytes of ``path``: a regular file (symbolic links followed) of at most ``limits.max_bytes``;
    anything else is an ``error`` naming ``source``. A device or FIFO is refused before it is opened."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise error("no such file", source) from None
    except OSError as err:
        raise error(f"cannot read: {err.strerror or err}", source) from None
    if stat.S_ISDIR(st.st_mode):
        raise error("is a directory, not a file", source)
    if not stat.S_ISREG(st.st_mode):
        raise error("is not a regular file (a device, a FIFO or a socket)", source)
    if st.st_size > limits.max_bytes:
        raise error(f"is {st.st_size} bytes, more than --max-bytes ({limits.max_bytes})", source)
    try:
        with open(path, "rb") as f:
            data = f.read(limits.max_bytes + 1)
    except OSError as err:
        raise error(f"cannot read: {err.strerror or err}", source) from None
    if len(data) > limits.max_bytes:  # it grew while we looked
        raise error(f"is more than --max-bytes ({limits.max_bytes}) bytes", source)
    return data


def read_input_text(path: str | Path, source: str, error: type[VgnavError],
                    limits: InputLimits = DEFAULT_LIMITS) -> str:
    """:func:`read_input_bytes` decoded as UTF-8."""
    try:
        return read_input_bytes(path, source, error, limits).decode("utf-8")
    except UnicodeDecodeError as err:
        raise error(f"is not UTF-8 text (byte {err.start})", source) from None


class StrictYamlLoader(yaml.SafeLoader):
    """Safe YAML that refuses duplicate keys and reads ``1e-9`` as a number (YAML 1.1 wants ``1.0e-9``)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                duplicate = key in seen
            except TypeError:  # an unhashable key: let the constructor say so
                duplicate = False
            if duplicate:
                raise yaml.constructor.ConstructorError(None, None, f"duplicate key {brief(key)}", key_node.start_mark)
            if not isinstance(key, (list, dict)):
                seen.add(key)
        return super().construct_mapping(node, deep=deep)


StrictYamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _expanded_size(root, limit: int) -> int:
    """The number of nodes ``root`` expands to, aliases counted at every use (memoised per node, so the
    count itself costs one visit per distinct node); stops counting past ``limit``."""
    sizes: dict[int, int] = {}
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
        if id(node) in sizes:
            continue
        if isinstance(node, yaml.ScalarNode):
            sizes[id(node)] = 1
            continue
        children = ([c for pair in node.value for c in pair] if isinstance(node, yaml.MappingNode)
                    else list(node.value))
        if not done:
            stack.append((node, True))
            stack.extend((c, False) for c in children if id(c) not in sizes)
            continue
        sizes[id(node)] = min(limit + 1, 1 + sum(sizes.get(id(c), 1) for c in children))
    return sizes[id(root)]


def parse_yaml(text: str, source: str, error: type[VgnavError], limits: InputLimits = DEFAULT_LIMITS):
    """``text`` as one YAML document (:class:`StrictYamlLoader`), refused when its aliases would expand it
    beyond ``limits.max_yaml_nodes`` nodes (checked on the composed node graph, before anything expands)
    or when it nests too deep to read."""
    loader = None
    try:
        loader = StrictYamlLoader(text)
        node = loader.get_single_node()
        if node is None:
            return None
        n = _expanded_size(node, limits.max_yaml_nodes)
        if n > limits.max_yaml_nodes:
            raise error(f"its aliases expand it to more than {limits.max_yaml_nodes} nodes (a YAML alias bomb?)",
                        source)
        return loader.construct_document(node)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise error(f"not valid YAML{where}: {problem}", source) from None
    except RecursionError:
        raise error("not readable YAML: nested too deep", source) from None
    finally:
        if loader is not None:
            loader.dispose()


def parse_json(text: str, source: str, error: type[VgnavError]):
    """``text`` as JSON (NaN and infinities refused: JSON has none), or an ``error`` naming ``source``."""
    def constant(name):
        raise ValueError(f"{name} is not a JSON number")
    try:
        return json.loads(text, parse_constant=constant)
    except json.JSONDecodeError as err:
        raise error(f"not valid JSON at line {err.lineno}, column {err.colno}: {err.msg}", source) from None
    except ValueError as err:
        raise error(f"not valid JSON: {err}", source) from None
    except RecursionError:
        raise error("not readable JSON: nested too deep", source) from None
