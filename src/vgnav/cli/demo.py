"""``vgnav demo``: the default job, a run across the default office from room R1 to room R3 (two doorways
and a wall following), its summary printed, its pictures and data written into a folder."""

from __future__ import annotations

import math

from vgnav.cli.common import floats, load_robot, output_folder
from vgnav.cli.flags import add_noise_flags, add_errors_flag, add_sensor_flags
from vgnav.cli.place_setup import build_progress
from vgnav.cli.simulated_run import goal_xy, run_navigation, summary_lines, write_run_outputs
from vgnav.figures import DEMO_GOAL, DEMO_START

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser("demo", parents=parents, help="the default job: a run across the default office",
                              description=f"Plan and run from {DEMO_START} to {DEMO_GOAL} on the default map (two "
                                          "doorways and a wall following), print a summary and write pictures and "
                                          "data.")
    p.add_argument("--out", default="vgnav-demo", metavar="DIR", help="where to write (default ./vgnav-demo)")
    add_noise_flags(p)
    add_sensor_flags(p)
    add_errors_flag(p)
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def run(args) -> int:
    """Run the demo's route on the default map with the robot of ``--robot``, ``--sensor`` and
    ``--image-size``; write ``run.png``, ``run.gif``, ``place_graph.png``, ``run.json`` and
    ``trajectory.csv`` into ``--out``. Exit 1 when the goal is not reached."""
    from vgnav.io import atomic_output
    from vgnav.io.run_file import write_run_json
    from vgnav.navigation import NavigationParams
    from vgnav.places.build import place_robot
    from vgnav.viz.place_plots import plot_place_graph

    out = output_folder(args.out, "--out")
    out.mkdir(exist_ok=True)
    print(f"vgnav demo: the default office, from {DEMO_START} (room R1) to {DEMO_GOAL} (room R3)")
    x, y, th = floats(DEMO_START, 3, "--start")
    start = (x, y, math.radians(th))
    cfg = place_robot(load_robot(args))
    result, nav, camera = run_navigation(lambda: _default_office(cfg, args.noise_px, args.seed, args.quiet), cfg,
                                         start, DEMO_GOAL, NavigationParams(), frames=args.frames, gif=True,
                                         quiet=args.quiet)
    write_run_outputs(result, nav, start, goal_xy(DEMO_GOAL), out / "run.png", out / "run.gif",
                      out / "trajectory.csv", camera)
    with atomic_output(out / "place_graph.png") as tmp:
        plot_place_graph(nav.graph, tmp, nav.plan)
    write_run_json(result, out / "run.json")
    print("plan:")
    for t in result.plan:
        print(f"  {t}")
    print("\n".join(summary_lines(result)))
    print(f"pictures: {out / 'run.png'}, {out / 'run.gif'}, {out / 'place_graph.png'}; "
          f"data: {out / 'run.json'}, {out / 'trajectory.csv'}")
    return 0 if result.succeeded else 1


def _default_office(cfg, noise_px: float, seed: int, quiet: bool):
    """The navigation set-up of the default office for ``cfg``, its places built here."""
    from vgnav.floorplan import load_floor_plan
    from vgnav.sim.setup import navigation_setup

    plan = load_floor_plan("default")
    with build_progress(plan.name, quiet) as progress:
        return navigation_setup(plan, cfg, build_progress=progress, blocked_doors=[], noise_px=noise_px, seed=seed,
                                keep_free=[_xy(DEMO_START), _xy(DEMO_GOAL)])


def _xy(pose: str) -> tuple[float, float]:
    x, y = (float(v) for v in pose.split(",")[:2])
    return x, y
