"""The ``vgnav`` command line: parsing and printing only, one module a command.

Each command's module (``robot``, ``servo`` and its tasks ``servo_ibvs``, ``servo_wall``, ``servo_door``,
``places``, ``plan``, ``graph``, ``run``, ``demo``, ``figure``, ``bench``) registers its parser with
``add_parser(subparsers, parents)`` and does its work in ``run(args) -> int``, the exit status.

Every failure a user can cause is a :class:`~vgnav.errors.VgnavError`,
printed as one line ``vgnav: error: SOURCE: MESSAGE`` on stderr with exit
status 2; nothing goes to stdout and no output file is left behind.
"""

from __future__ import annotations

import argparse
import logging
import os
import re
import sys
import warnings
from typing import Sequence

from vgnav._version import __version__
from vgnav.cli import bench, demo, figure, graph, places, plan, robot, run, servo
from vgnav.cli.common import Parser
from vgnav.cli.flags import robot_file_flags
from vgnav.errors import ArgumentError, VgnavError
from vgnav.figures import FIGURE4_STARTS  # the paper's Fig. 4 starts, which ``vgnav servo wall --figure4`` runs

__all__ = ["main", "build_parser", "negative_values_joined", "FIGURE4_STARTS"]

log = logging.getLogger("vgnav")

COMMANDS = (robot, servo, places, plan, graph, run, demo, figure, bench)
"""The commands' modules, in the order ``vgnav --help`` lists them."""


def build_parser() -> argparse.ArgumentParser:
    """The ``vgnav`` parser: the global flags, then each command's parser (:data:`COMMANDS`)."""
    parser = Parser(
        prog="vgnav",
        description="Visually guided navigation: visual servoing for local moves, a place graph for global ones.",
    )
    parser.add_argument("--version", action="version", version=f"vgnav {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    parents = [robot_file_flags()]
    for command in COMMANDS:
        command.add_parser(subparsers, parents)
    return parser


_NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d)")  # -2,0.5,10 or -.5: a value, not a flag


def negative_values_joined(argv: Sequence[str]) -> list[str]:
    """``argv`` with each long flag that is followed by a negative number or number list written as one
    token (``--start -2,0.5,10`` -> ``--start=-2,0.5,10``), which argparse would otherwise read as a flag."""
    out, args = [], list(argv)
    k = 0
    while k < len(args):
        a = args[k]
        if a.startswith("--") and "=" not in a and k + 1 < len(args) and _NEGATIVE_VALUE.match(args[k + 1]):
            out.append(f"{a}={args[k + 1]}")
            k += 2
            continue
        out.append(a)
        k += 1
    return out


_FLAG_OF = {"blocked_doors": "--block", "distance_m": "--distance", "stop_before_m": "--stop-before",
            "side_m": "--side", "depth_m": "--depth",
            "heading_deg": "--heading", "offset_m": "--offset", "width_m": "--width", "floor_plan": "MAP"}
"""The flag of a library parameter whose name is not the flag's (``noise_px`` is ``--noise-px``)."""


def _as_flag(err: VgnavError) -> VgnavError:
    """A library's :class:`ArgumentError` names its parameter (``noise_px``); the user typed a flag
    (``--noise-px``): the error names that."""
    if isinstance(err, ArgumentError) and err.source and re.fullmatch(r"[a-z][a-z0-9_]*", err.source):
        err.source = _FLAG_OF.get(err.source, "--" + err.source.replace("_", "-"))
    return err


def _dispatch(parser, argv: Sequence[str] | None) -> int:
    """Parse ``argv``, set up logging and warnings by ``--verbose``, run the command."""
    args = parser.parse_args(negative_values_joined(sys.argv[1:] if argv is None else argv))
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="vgnav: %(message)s", stream=sys.stderr)
    # libraries' warnings (shapely, numpy, PIL) are not the user's errors: logged with --verbose only
    warnings.simplefilter("default" if args.verbose else "ignore")
    logging.captureWarnings(bool(args.verbose))
    func = getattr(args, "func", None)
    if func is None:
        raise ArgumentError("choose a command (see 'vgnav --help')")
    return func(args)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command ``argv`` (default ``sys.argv[1:]``); its exit status: 0 done, 1 the task failed,
    2 the user's error (one line on stderr), 3 an internal error, 130 interrupted."""
    parser = build_parser()
    try:
        return _dispatch(parser, argv)
    except VgnavError as err:
        print(f"vgnav: error: {_as_flag(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vgnav: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (vgnav ... | head): not an error of ours
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - so that Python's exit flush does not fail again
        except OSError:
            pass
        return 0
    except Exception as err:  # never a traceback to a user
        log.info("internal error", exc_info=True)  # the traceback, with --verbose
        print(f"vgnav: internal error: {type(err).__name__}: {' '.join(str(err).split())} "
              "(please report it)", file=sys.stderr)
        return 3
