"""``vgnav servo``: a visual servoing task in closed loop in simulation; the task (``ibvs``, ``wall``,
``door``) chooses the module that runs it."""

from __future__ import annotations

from vgnav.cli import servo_door, servo_ibvs, servo_wall
from vgnav.cli.common import Parser
from vgnav.errors import ArgumentError

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    servo = subparsers.add_parser("servo", help="run a visual servoing task in simulation",
                                  description="Closed-loop visual servoing in simulation.")
    tasks = servo.add_subparsers(dest="servo_command", metavar="TASK", parser_class=Parser)
    for task in (servo_ibvs, servo_wall, servo_door):
        task.add_parser(tasks, parents)
    servo.set_defaults(func=run)


def run(args) -> int:
    """``vgnav servo`` without a task."""
    raise ArgumentError("choose a servo task: ibvs, wall or door (see 'vgnav servo --help')")
