"""``vgnav servo wall``: wall following in closed loop (the paper's Fig. 4 set-up,
:func:`~vgnav.sim.experiments.wall_following_run`)."""

from __future__ import annotations

import math

import numpy as np

from vgnav.cli.common import camera_outputs, load_robot, modes_text, plot_path, print_json
from vgnav.cli.flags import add_noise_flags, add_output_flags, add_errors_flag, add_sensor_flags
from vgnav.errors import ArgumentError
from vgnav.figures import FIGURE4_STARTS
from vgnav.strategies.wall_following import LAWS

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser(
        "wall", parents=parents, help="wall following in closed loop (the paper's Fig. 4 set-up)",
        description="Follow a 12 m wall along y = -distance (wall on the right) from x = 2 m, at a lateral "
                    "offset from the desired line (positive away from the wall) and a heading measured "
                    "counter-clockwise from the wall's direction; stop before its end. Exit 1 when it fails.",
    )
    p.add_argument("--heading", type=float, metavar="DEG", help="start heading relative to the wall (deg)")
    p.add_argument("--offset", type=float, metavar="M", help="start offset from the desired line (m)")
    p.add_argument("--distance", type=float, metavar="M",
                   help="desired distance (default: the robot file's strategies.wall_distance_m)")
    p.add_argument("--stop-before", type=float, metavar="M",
                   help="stop this far before the end (default: the robot file's strategies.stop_before_m)")
    p.add_argument("--law", choices=LAWS, default="designed",
                   help="the image law: designed (on the line's rho and theta, critically damped; the default) or "
                        "paper (the paper's eq. 6, w = -k_p (rho - rho_d), the forward speed set)")
    p.add_argument("--kp", type=float, metavar="RAD_S",
                   help="with --law paper: k_p, rad/s per unit of rho (default: the designed law's rho gain)")
    add_noise_flags(p)
    add_sensor_flags(p)
    add_errors_flag(p)
    p.add_argument("--figure4", action="store_true", help="the four runs of the paper's Fig. 4 on one page (with --plot)")
    add_output_flags(p)
    p.set_defaults(func=run)


def run(args) -> int:
    """One run from ``--heading`` and ``--offset``, or with ``--figure4`` the paper's four; exit 1 when one fails."""
    from vgnav.sim.experiments import check_wall_setup
    from vgnav.sim.geometric_sensor import check_noise
    from vgnav.sim.scenarios import wall_scenario

    plot = plot_path(args.plot)
    cfg = load_robot(args)
    distance = cfg.strategies.wall_distance_m if args.distance is None else args.distance
    stop_before = cfg.strategies.stop_before_m if args.stop_before is None else args.stop_before
    check_wall_setup(cfg, distance, stop_before)
    check_noise(args.noise_px, args.seed)
    if args.kp is not None and (args.law != "paper" or not (math.isfinite(args.kp) and args.kp > 0)):
        raise ArgumentError("takes a positive number with --law paper", "--kp")
    scenario = wall_scenario(distance_m=distance, post_height_m=cfg.camera.height_m)
    if args.figure4:
        return _figure4(args, cfg, scenario, stop_before, plot)
    if args.heading is None or args.offset is None:
        raise ArgumentError("needs --heading DEG and --offset M (or --figure4)", "servo wall")
    check_wall_setup(cfg, distance, stop_before, args.heading, args.offset)
    return _one_run(args, cfg, scenario, stop_before, plot)


def _figure4(args, cfg, scenario, stop_before: float, plot) -> int:
    """The four runs of the paper's Fig. 4 (:data:`~vgnav.figures.FIGURE4_STARTS`) on one picture."""
    if plot is None:
        raise ArgumentError("needs --plot FILE", "--figure4")
    from vgnav.io import atomic_output
    from vgnav.sim.experiments import wall_following_run
    from vgnav.viz.run_plots import plot_wall_runs

    runs, summaries = [], []
    for h, o in FIGURE4_STARTS:
        with np.errstate(all="ignore"):
            r = wall_following_run(cfg, h, o, stop_before_m=stop_before, noise_px=args.noise_px,
                                   seed=args.seed, scenario=scenario, **_law(args))
        ep, m = r.episode, r.metrics
        runs.append((f"heading {h:g} deg, offset {o:+g} m: {ep.status.value}", ep))
        summaries.append({"heading_deg": h, "offset_m": o, "law": args.law, "status": ep.status, "reason": ep.reason,
                          "outcome": ep.outcome, "truth": ep.truth, **m})
    with atomic_output(plot, "--plot") as tmp:
        plot_wall_runs(runs, scenario, cfg, tmp, title="wall following from the paper's Fig. 4 headings"
                       + ("" if args.law == "designed" else f", the {args.law} law"),
                       stop_before_m=stop_before)
    if args.json:
        print_json({"runs": summaries})
    else:
        for s in summaries:
            conv = "never" if s["converged_after_m"] is None else f"after {s['converged_after_m']:.2f} m"
            print(f"heading {s['heading_deg']:g} deg, offset {s['offset_m']:+g} m: {s['status'].value}, "
                  f"within 2 cm / 1 deg {conv}, stopped at x = {s['stop_x_m']:.3f} m")
        print(f"  picture: {plot}")
    return 0 if all(s["outcome"] == "success" for s in summaries) else 1


def _law(args) -> dict:
    """The image law the flags choose (:class:`~vgnav.strategies.wall_following.WallFollowingParams`)."""
    return {"law": args.law, "paper_gain_per_s": args.kp}


def _one_run(args, cfg, scenario, stop_before: float, plot) -> int:
    from vgnav.sim.experiments import wall_following_run

    with np.errstate(all="ignore"), camera_outputs(cfg, args.frames) as (observer, _):
        wall_run = wall_following_run(cfg, args.heading, args.offset, stop_before_m=stop_before,
                                      noise_px=args.noise_px, seed=args.seed, scenario=scenario, observer=observer,
                                      **_law(args))
    ep = wall_run.episode
    summary = _summary(wall_run, scenario.wall_end_x_m() - stop_before)
    if plot is not None:
        from vgnav.io import atomic_output
        from vgnav.viz.run_plots import plot_wall_run

        title = (f"wall following ({args.law} law): heading {args.heading:g} deg, offset {args.offset:+g} m, "
                 f"noise {args.noise_px:g} px: {ep.status.value}" + (f" ({ep.reason})" if ep.reason else ""))
        with atomic_output(plot, "--plot") as tmp:
            plot_wall_run(ep, scenario, cfg, wall_run.strategy, wall_run.metrics, tmp, title=title)
    if args.json:
        print_json(summary)
    else:
        _print_summary(summary, plot)
    return 0 if ep.outcome == "success" else 1


def _summary(wall_run, stop_target_x_m: float) -> dict:
    """The episode's outcome, the run's metrics and its trajectory (rows of :func:`~vgnav.io.run_file.trajectory_rows`)."""
    from vgnav.io.run_file import trajectory_rows

    ep, m = wall_run.episode, wall_run.metrics
    return {
        "law": wall_run.strategy.params.law,
        "status": ep.status,
        "reason": ep.reason,
        "outcome": ep.outcome,
        "truth": ep.truth,
        "steps": ep.steps,
        "time_s": ep.time_s,
        "converged_after_m": m["converged_after_m"],
        "settle_m": m["settle_m"],
        "max_lateral_error_after_m": m["max_lateral_error_after_m"],
        "max_heading_error_after_deg": m["max_heading_error_after_deg"],
        "final_lateral_error_m": m["final_lateral_error_m"],
        "final_heading_error_deg": m["final_heading_error_deg"],
        "wall_end_detected": wall_run.wall_end_detected,
        "stop_x_m": m["stop_x_m"],
        "stop_target_x_m": stop_target_x_m,
        "min_clearance_m": ep.min_clearance_m,
        "contacts": ep.contacts,
        "travel_m": m["travel_m"],
        "mode_distance_m": m["mode_distance_m"],
        "trajectory": trajectory_rows(ep.trajectory),
    }


def _print_summary(s: dict, plot) -> None:
    print(f"wall following: {s['status'].value}" + (f" ({s['reason']})" if s["reason"] else "")
          + f" after {s['steps']} steps ({s['time_s']:.1f} s simulated, {s['travel_m']:.2f} m travelled)")
    conv = "never" if s["converged_after_m"] is None else f"after {s['converged_after_m']:.2f} m"
    print(f"  within 2 cm / 1 deg {conv}; after {s['settle_m']:g} m: max lateral error "
          f"{(s['max_lateral_error_after_m'] or 0) * 100:.2f} cm, max heading error {s['max_heading_error_after_deg'] or 0:.3f} deg")
    print(f"  wall end detected: {s['wall_end_detected']}; stopped at x = {s['stop_x_m']:.3f} m "
          f"(target {s['stop_target_x_m']:.2f} m); closest approach to the wall {s['min_clearance_m']:.3f} m")
    print(f"  metres per mode: {modes_text(s['mode_distance_m'])}")
    t = s["truth"]
    print(f"  the truth: {s['outcome'].replace('_', ' ')}, {t['error_m']:.3f} m from the stop point"
          + (f" ({t['reason']})" if t["reason"] else ""))
    if plot is not None:
        print(f"  picture: {plot}")
