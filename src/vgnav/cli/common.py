"""What the commands share: the parser that raises instead of exiting, values read from flags, output paths
checked before any work, JSON on stdout, and the robot, map and place graph a command loads.

Every check raises an :class:`~vgnav.errors.ArgumentError` naming the flag, which
:func:`vgnav.cli.main` prints as one line.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import re
from pathlib import Path

from vgnav.errors import ArgumentError, brief

__all__ = ["Parser", "PLOT_SUFFIXES", "floats", "output_path", "plot_path", "output_folder", "print_json",
           "limits", "load_robot", "image_size", "camera_outputs", "load_map", "map_argument", "load_graph",
           "modes_text"]

PLOT_SUFFIXES = (".png", ".pdf", ".svg")


class Parser(argparse.ArgumentParser):
    """argparse that raises :class:`ArgumentError` instead of printing usage and exiting."""

    def error(self, message):  # noqa: D401 - argparse's hook
        raise ArgumentError(f"{message} (see '{self.prog} --help')")


def floats(text: str, n: int, flag: str) -> list[float]:
    """``text`` as ``n`` comma-separated finite numbers (``X,Y,THETA_DEG``), given with ``flag``."""
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise ArgumentError(f"expected {n} comma-separated numbers, got {text!r}", flag)
    return values


def output_path(text: str | None, flag: str, suffixes=None, what: str = "file") -> Path | None:
    """``text`` as the path of a file to write, checked before any work: a file name (not a folder) ending
    in one of ``suffixes`` (any when None), in a folder that exists and may be written; None for None."""
    if text is None:
        return None
    path = Path(text)
    if not path.name or path.is_dir():
        raise ArgumentError(f"{brief(text)} is a folder, not a file name", flag)
    if suffixes is not None and path.suffix.lower() not in suffixes:
        raise ArgumentError(f"{what} must end in {', '.join(suffixes)}, got {brief(text)}", flag)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ArgumentError(f"folder {brief(str(path.parent))} does not exist", flag)
    if not os.access(folder, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise ArgumentError(f"{brief(text)} cannot be written (no permission)", flag)
    return path


def plot_path(text: str | None, flag: str = "--plot", suffixes=PLOT_SUFFIXES) -> Path | None:
    """``text`` as the path of a picture to write (:func:`output_path`)."""
    return output_path(text, flag, suffixes, "picture")


def output_folder(text: str, flag: str) -> Path:
    """``text`` as a folder to write into: an existing folder, or a new one in a folder that exists."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise ArgumentError(f"{brief(text)} is a file, not a folder", flag)
    parent = path.parent if str(path.parent) else Path(".")
    if not path.exists() and not parent.is_dir():
        raise ArgumentError(f"folder {brief(str(path.parent))} does not exist", flag)
    if not os.access(path if path.exists() else parent, os.W_OK):
        raise ArgumentError(f"{brief(text)} cannot be written (no permission)", flag)
    return path


def print_json(obj) -> None:
    """``obj`` on stdout as strict JSON (NaN and infinities as null), indented by 2."""
    from vgnav.io.run_file import json_safe

    print(json.dumps(json_safe(obj), indent=2, allow_nan=False))


def modes_text(modes: dict) -> str:
    """``image 6.16, pose 0.11, odometry 3.09`` (metres driven in each mode of a strategy)."""
    return ", ".join(f"{k} {v:.2f}" for k, v in modes.items())


def limits(args):
    """The input limits of a command (:class:`~vgnav.inputs.InputLimits`): its flags, else the defaults."""
    from vgnav.inputs import DEFAULT_LIMITS, InputLimits

    given = {k: getattr(args, k) for k in ("max_bytes", "max_cells", "max_vertices", "allow_image_outside")
             if getattr(args, k, None) is not None}
    return InputLimits(**{**DEFAULT_LIMITS.__dict__, **given}) if given else DEFAULT_LIMITS


def load_robot(args):
    """The robot file (or the packaged robot) with the command's camera model: ``--sensor`` (the rendered one
    tilts door servoing down, :func:`~vgnav.perception.camera_models.robot_for_sensor`) and ``--image-size``."""
    from vgnav.io import load_robot_config

    cfg = load_robot_config(args.robot, limits(args))
    if getattr(args, "sensor", None) is not None:
        from vgnav.perception.camera_models import robot_for_sensor

        cfg = robot_for_sensor(cfg, args.sensor)
    if getattr(args, "image_size", None) is not None:
        from vgnav.perception.camera_models import rendered_camera

        w, h = image_size(args.image_size)
        cfg = rendered_camera(cfg, w, h)
    if getattr(args, "errors", None) is not None:
        from dataclasses import replace

        cfg = replace(cfg, errors=error_model(args.errors, limits(args)))
    return cfg


def error_model(value: str, input_limits=None):
    """``--errors``: a preset's name (:data:`~vgnav.robot.ERROR_PRESETS`) or a YAML file holding an ``errors:``
    section (or the section's mapping itself); a bad one is a :class:`~vgnav.errors.ConfigError` naming it."""
    from vgnav.errors import ConfigError
    from vgnav.inputs import DEFAULT_LIMITS, parse_yaml, read_input_text
    from vgnav.robot import ERROR_PRESETS
    from vgnav.robot.errors_mapping import error_model_from_mapping

    if value in ERROR_PRESETS:
        return ERROR_PRESETS[value]
    if not value.strip():
        raise ConfigError("the errors file name is empty", "--errors")
    lim = input_limits or DEFAULT_LIMITS
    data = parse_yaml(read_input_text(value, value, ConfigError, lim), value, ConfigError, lim)
    if isinstance(data, dict) and set(data) == {"errors"}:
        data = data["errors"]
    return error_model_from_mapping(data, value)


def image_size(text: str) -> tuple[int, int]:
    """``--image-size WxH`` as ``(width, height)`` in pixels, each 16 to 4096."""
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or not (16 <= int(m.group(1)) <= 4096 and 16 <= int(m.group(2)) <= 4096):
        raise ArgumentError(f"must be WIDTHxHEIGHT in pixels (16 to 4096 each), got {brief(text)}", "--image-size")
    return int(m.group(1)), int(m.group(2))


@contextlib.contextmanager
def camera_outputs(cfg, frames: str | None, gif: bool = False):
    """The observers of a rendered camera's frames a command asks for: ``--frames DIR`` (every image as a PNG,
    written into a new folder beside DIR and moved there when the run is over) and, with ``gif``, the marked
    thumbnails of the GIF's camera panel. Yields ``(observer, camera_log)``; a geometric sensor has no images,
    so --frames needs --sensor rendered."""
    from vgnav.viz.camera_view import CameraLog, observers

    if cfg.sensor != "rendered":
        if frames is not None:
            raise ArgumentError("needs --sensor rendered (the geometric sensor makes no images)", "--frames")
        yield None, None
        return
    camera_log = CameraLog() if gif else None
    if frames is None:
        yield observers(camera_log), camera_log
        return
    with _frames_folder(frames) as writer:
        yield observers(writer, camera_log), camera_log


@contextlib.contextmanager
def _frames_folder(frames: str):
    """A :class:`~vgnav.viz.camera_view.FrameWriter` into a new folder beside ``frames``, whose images move
    into ``frames`` when the block ends without an error; the new folder is removed in any case."""
    import shutil
    import tempfile

    from vgnav.viz.camera_view import FrameWriter

    target = output_folder(frames, "--frames")
    parent = target.parent if str(target.parent) else Path(".")
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))
    try:
        yield FrameWriter(tmp)
        target.mkdir(exist_ok=True)
        for f in sorted(tmp.iterdir()):
            os.replace(f, target / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def map_argument(args) -> str:
    """The command's MAP, which it needs unless a place graph (``--graph``) records one."""
    if args.map is None:
        raise ArgumentError("give the floor plan (MAP), or a place graph with --graph FILE", "MAP")
    return args.map


def load_map(args):
    """The floor plan MAP, within the command's input limits."""
    from vgnav.floorplan import load_floor_plan

    return load_floor_plan(map_argument(args), limits(args))


def load_graph(args):
    """The place graph ``--graph FILE``, within the command's input limits."""
    from vgnav.io.place_graph_file import load_place_graph

    return load_place_graph(args.graph, limits(args))
