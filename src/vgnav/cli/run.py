"""``vgnav run``: plan on the place graph and run the plan's strategies with the simulated sensor in the
loop, replanning when a strategy fails (:meth:`~vgnav.sim.setup.NavigationSetup.navigate`)."""

from __future__ import annotations

import math

from vgnav.cli.common import floats, output_path, plot_path, print_json
from vgnav.cli.flags import add_noise_flags, add_output_flags, add_place_flags, add_errors_flag, add_sensor_flags
from vgnav.cli.place_setup import navigation_for, place_robot, recorded_map_line
from vgnav.cli.simulated_run import goal_xy, run_navigation, summary_lines, write_run_outputs

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    from vgnav.navigation.params import NavigationParams

    p = subparsers.add_parser("run", parents=parents, help="plan and run a navigation in simulation",
                              description="Plan on the place graph and run the plan's strategies with the simulated "
                                          "sensor in the loop, replanning when a strategy fails. Exit 0 when the goal "
                                          "is reached, 1 when not.")
    add_place_flags(p, map_optional=True)
    p.add_argument("--start", required=True, metavar="X,Y,THETA_DEG")
    p.add_argument("--goal", required=True, help="a landmark id, a place id, or X,Y / X,Y,THETA_DEG")
    p.add_argument("--graph", metavar="FILE", help="a place graph saved by 'vgnav places --save' (JSON or GraphML)")
    add_noise_flags(p)
    p.add_argument("--block", nargs="+", metavar="DOOR_ID", default=[],
                   help="put a panel across these doorways at run time (the plan does not know)")
    p.add_argument("--max-odometry-m", type=float, default=2.0, metavar="M",
                   help="the longest stretch run on odometry without a landmark fix (default 2 m)")
    p.add_argument("--max-odometry-along-m", type=float, default=None, metavar="M",
                   help="the longest run on odometry along a wall line in view, which holds the heading and the "
                        f"position across it (default {NavigationParams.max_odometry_along_m:g} m)")
    add_output_flags(p, "draw floor, places, plan and executed path")
    p.add_argument("--gif", metavar="FILE", help="animate the run with the camera's view cone (and, rendered, "
                                                  "the camera's images with the features it found)")
    add_sensor_flags(p)
    add_errors_flag(p)
    p.add_argument("--trajectory", metavar="FILE.csv", help="write t, x, y, theta, pan per frame")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def run(args) -> int:
    """Plan and run from ``--start`` to ``--goal``; write the outputs asked for; print the run (with --json
    its record, :func:`~vgnav.io.run_file.run_to_mapping`). Exit 1 when the goal is not reached."""
    from vgnav.navigation import NavigationParams
    from vgnav.places.graph import parse_goal

    plot, gif = plot_path(args.plot), plot_path(args.gif, "--gif", (".gif",))
    trajectory = output_path(args.trajectory, "--trajectory", (".csv",))
    params = NavigationParams(max_odometry_m=args.max_odometry_m,
                              **({} if args.max_odometry_along_m is None
                                 else {"max_odometry_along_m": args.max_odometry_along_m}))
    x, y, th = floats(args.start, 3, "--start")
    parse_goal(args.goal)
    cfg = place_robot(args)
    start = (x, y, math.radians(th))
    result, nav, camera = run_navigation(
        lambda: navigation_for(args, cfg, blocked_doors=args.block, noise_px=args.noise_px, seed=args.seed,
                               keep_free=[(x, y)] + ([goal_xy(args.goal)] if goal_xy(args.goal) else [])),
        cfg, start, args.goal, params, frames=args.frames, gif=gif is not None, quiet=args.quiet)
    write_run_outputs(result, nav, start, goal_xy(args.goal), plot, gif, trajectory, camera)
    if args.json:
        from vgnav.io.run_file import run_to_mapping

        print_json(run_to_mapping(result, nav.plan))
    else:
        recorded = recorded_map_line(nav)
        print("\n".join(([recorded] if recorded else []) + summary_lines(result)))
    return 0 if result.succeeded else 1
