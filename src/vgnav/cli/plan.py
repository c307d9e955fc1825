"""``vgnav plan``: a route from a start pose to a goal as a sequence of strategies, planned on the place
graph (:meth:`~vgnav.sim.setup.NavigationSetup.plan_route`)."""

from __future__ import annotations

from vgnav.cli.common import floats, print_json
from vgnav.cli.flags import add_place_flags, add_sensor_flags
from vgnav.cli.place_setup import navigation_for, place_robot, recorded_map_line

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser("plan", parents=parents, help="plan a route as a sequence of strategies",
                              description="Plan from a start pose to a goal (landmark id, place id, X,Y or "
                                          "X,Y,THETA_DEG).")
    add_place_flags(p, map_optional=True)
    add_sensor_flags(p, frames=False)
    p.add_argument("--start", required=True, metavar="X,Y,THETA_DEG")
    p.add_argument("--goal", required=True)
    p.add_argument("--graph", metavar="FILE", help="a place graph saved by 'vgnav places --save' (JSON or GraphML)")
    p.add_argument("--json", action="store_true")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=run)


def run(args) -> int:
    """The plan's steps, its cost, the metres driven and the share of them on odometry."""
    from vgnav.navigation import NavigationParams

    x, y, _ = floats(args.start, 3, "--start")
    nav = navigation_for(args, place_robot(args))
    cost, steps = nav.plan_route((x, y), args.goal, NavigationParams())
    driven = sum(s.length_m for s in steps)
    odometry = sum(s.length_m for s in steps if s.strategy == "odometry")
    share = odometry / driven if driven > 0 else 0.0
    if args.json:
        print_json({"map": nav.plan.name, "map_sha256": nav.plan.digest, "steps": [s.to_dict() for s in steps],
                    "cost_m": cost, "path_m": driven, "odometry_m": odometry, "odometry_share": share})
    else:
        recorded = recorded_map_line(nav)
        if recorded:
            print(recorded)
        for s in steps:
            print(s.text)
        print(f"# cost {cost:.2f} m, {len(steps)} strategies, {driven:.2f} m"
              + (f" ({odometry:.2f} m, {100 * share:.0f} %, on odometry moves)" if odometry else ""))
    return 0
