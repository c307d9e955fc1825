"""``vgnav bench``: vgnav's hot paths timed beside the peers (VisiLibity1, ...) on the same inputs
(:func:`~vgnav.bench.run_benchmarks`)."""

from __future__ import annotations

from pathlib import Path

from vgnav.cli.common import output_path
from vgnav.errors import ArgumentError, brief

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    """``parents`` unused: the benchmarks read no robot file."""
    p = subparsers.add_parser("bench", help="benchmarks side by side with the peers (VisiLibity1, ...)",
                              description="Time vgnav's hot paths and, on the identical inputs, the peers in their own "
                                          "virtual environments (nothing is installed; a peer not there is skipped and "
                                          "named); print each figure, the peer's and their ratio.")
    p.add_argument("--quick", action="store_true", help="fewer inputs per benchmark (a quick look)")
    p.add_argument("--json", metavar="FILE", help="write every figure, the peers' versions and the machine here")
    p.add_argument("--peers", metavar="DIR", help="the peers' environments (default $VGNAV_PEERS, else "
                   "~/.cache/vgnav/peers)")
    p.add_argument("--maps", metavar="DIR", help="HouseExpo homes (JSON) to benchmark on (default "
                   "../shared/maps/houseexpo when there, else the default office)")
    p.add_argument("--only", nargs="+", metavar="NAME", choices=["visibility", "servo", "full-loop", "batch", "builds"],
                   help="run only these: visibility, servo, full-loop, batch, builds (default all)")
    p.set_defaults(func=run)


def run(args) -> int:
    """Check ``--maps`` and ``--json``, then run the benchmarks (they print their figures)."""
    from vgnav.bench import run_benchmarks

    if args.maps and not Path(args.maps).is_dir():
        raise ArgumentError(f"{brief(args.maps)} is not a folder", "--maps")
    output_path(args.json, "--json", (".json",))
    run_benchmarks(quick=args.quick, json_path=args.json, peers=args.peers, maps_dir=args.maps, only=args.only)
    return 0
