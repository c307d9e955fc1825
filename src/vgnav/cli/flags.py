"""The flags several commands take: the robot file, the camera model, the input limits, the map and the
place-model values a study varies."""

from __future__ import annotations

from vgnav.cli.common import Parser

__all__ = ["robot_file_flags", "add_sensor_flags", "add_noise_flags", "add_errors_flag", "add_output_flags",
           "add_limit_flags", "add_place_flags"]


def robot_file_flags() -> Parser:
    """The parent parser of the commands that read a robot: ``--robot FILE``."""
    robot_file = Parser(add_help=False)
    robot_file.add_argument("--robot", metavar="FILE", help="robot configuration YAML (default: the packaged one)")
    return robot_file


def add_sensor_flags(p, frames: bool = True) -> None:
    """``--sensor``, ``--image-size`` and (with ``frames``) ``--frames DIR``."""
    p.add_argument("--sensor", choices=["geometric", "rendered"], default=None,
                   help="the camera: geometric (features projected from the map's landmarks, with their ids: the fast "
                        "oracle) or rendered (an image rendered each frame, its edges detected, landmarks recognised "
                        "by prediction without ids); default the robot file's (geometric)")
    p.add_argument("--image-size", metavar="WxH", help="the camera's image size (default: the robot file's, "
                                                       "640x480); 320x240 renders four times faster")
    if frames:
        p.add_argument("--frames", metavar="DIR", help="write every camera image into DIR as PNG (--sensor rendered)")


def add_noise_flags(p, seed_help: str = "seed of the sensor noise (default 0)") -> None:
    """``--seed`` and ``--noise-px`` (the simulated camera's Gaussian pixel noise), then the sensor flags."""
    p.add_argument("--seed", type=int, default=0, help=seed_help)
    p.add_argument("--noise-px", type=float, default=0.0, metavar="S", help="Gaussian pixel noise sigma (default 0)")


def add_errors_flag(p) -> None:
    """``--errors none|realistic|rough|FILE``: how the simulated robot and world differ from the robot's model."""
    p.add_argument("--errors", metavar="none|realistic|rough|FILE", default=None,
                   help="the errors a real robot has, drawn per run from --seed: none (the ideal robot in its own "
                        "map), realistic (calibrated as a lab calibrates it), rough (uncalibrated), or a YAML file of "
                        "an errors: section (see the packaged robot file); default the robot file's errors (none)")


def add_output_flags(p, plot_help: str = "write a picture of the run (.png, .pdf or .svg)") -> None:
    """``--json`` (one JSON object on stdout) and ``--plot FILE``."""
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help=plot_help)


def add_limit_flags(p) -> None:
    """The input limits (:class:`~vgnav.inputs.InputLimits`) as a group of flags."""
    from vgnav.inputs import DEFAULT_LIMITS as L

    g = p.add_argument_group("input limits (what a map, robot or graph file may be)")
    g.add_argument("--max-bytes", type=int, metavar="N", help=f"the largest input file (default {L.max_bytes})")
    g.add_argument("--max-cells", type=int, metavar="N",
                   help=f"the most cells of an occupancy grid's image (default {L.max_cells}: 4000 x 4000)")
    g.add_argument("--max-vertices", type=int, metavar="N",
                   help=f"the most vertices of a floor plan's free space (default {L.max_vertices})")
    g.add_argument("--allow-image-outside", action="store_true", default=None,
                   help="let a map_server YAML name an image outside its own folder")


def add_place_flags(p, map_optional: bool = False) -> None:
    """The input limits, MAP (optional with ``map_optional``: a place graph may record it) and the values
    of the places' robot (:func:`~vgnav.places.build.place_robot`)."""
    add_limit_flags(p)
    if map_optional:
        p.add_argument("map", metavar="MAP", nargs="?",
                       help="floor plan file, or 'default' (with --graph: checked against the graph's own)")
    else:
        p.add_argument("map", metavar="MAP", help="floor plan file, or 'default'")
    p.add_argument("--fov-deg", type=float, metavar="DEG",
                   help="the camera's horizontal field of view (default: the robot file's camera)")
    p.add_argument("--min-visual-angle-deg", type=float, metavar="DEG",
                   help="door places: the posts seen under at least this angle (default: the robot file's strategies)")
    p.add_argument("--max-visual-angle-deg", type=float, metavar="DEG",
                   help="door places: ... and at most this (default: the robot file's strategies)")
    p.add_argument("--range-m", type=float, metavar="M", help="the camera's range (default: the robot file's camera)")
