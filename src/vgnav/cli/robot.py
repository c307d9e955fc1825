"""``vgnav robot``: check a robot configuration file and print the values in effect."""

from __future__ import annotations

from vgnav.cli.common import load_robot, print_json

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser("robot", parents=parents, help="check and print the robot configuration",
                              description="Validate a robot configuration file and print the values in effect.")
    p.add_argument("--json", action="store_true", help="print JSON instead of YAML")
    p.set_defaults(func=run)


def run(args) -> int:
    """The robot file (or the packaged robot) as YAML, or with --json as JSON."""
    from vgnav.io import dump_robot_config
    from vgnav.robot import robot_config_to_mapping

    cfg = load_robot(args)
    if args.json:
        print_json(robot_config_to_mapping(cfg))
    else:
        print(f"# robot configuration from {cfg.source}")
        print(dump_robot_config(cfg), end="")
    return 0
