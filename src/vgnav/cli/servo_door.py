"""``vgnav servo door``: door servoing in closed loop, to the setpoint and through the doorway
(:func:`~vgnav.sim.experiments.door_servoing_run`)."""

from __future__ import annotations

import math

import numpy as np

from vgnav.cli.common import camera_outputs, floats, load_robot, modes_text, plot_path, print_json
from vgnav.cli.flags import add_noise_flags, add_output_flags, add_errors_flag, add_sensor_flags
from vgnav.errors import ArgumentError

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser(
        "door", parents=parents, help="door servoing in closed loop: reach the setpoint, pass through",
        description="In the door's frame: the doorway centred at the origin, its axis along x, its posts at "
                    "(0, +-width/2) in a 0.1 m wall; the robot starts at x < 0. Exit 1 when it fails.",
    )
    p.add_argument("--start", metavar="X,Y,THETA_DEG",
                   help="start pose (default: drawn in the doorway's place with --seed); "
                        "write --start=-2,0.5,10 for a negative x")
    p.add_argument("--width", type=float, default=0.9, metavar="M", help="door width (default 0.9 m)")
    add_noise_flags(p, "seed of the start draw and the sensor noise (default 0)")
    add_sensor_flags(p)
    add_errors_flag(p)
    add_output_flags(p)
    p.set_defaults(func=run)


def run(args) -> int:
    """One run from ``--start`` (or a start drawn in the doorway's place); exit 1 when it fails."""
    from vgnav.places.horopter import door_visual_angles
    from vgnav.sim.experiments import check_door_setup, door_servoing_run, door_world
    from vgnav.sim.geometric_sensor import check_noise
    from vgnav.sim.scenarios import in_door_place

    plot = plot_path(args.plot)
    cfg = load_robot(args)
    check_door_setup(cfg, args.width)
    check_noise(args.noise_px, args.seed)
    scenario = door_world(cfg, args.width)
    start = _start(args, cfg, scenario)
    alpha_max, _ = door_visual_angles(cfg)
    in_place = in_door_place(scenario, start[0], start[1], cfg.strategies.min_visual_angle_rad, alpha_max,
                             cfg.camera.max_range_m)
    with np.errstate(all="ignore"), camera_outputs(cfg, args.frames) as (observer, _):
        door_run = door_servoing_run(cfg, start, args.width, noise_px=args.noise_px, seed=args.seed,
                                     observer=observer)
    ep = door_run.episode
    summary = _summary(door_run, args.width, start, in_place)
    if plot is not None:
        from vgnav.io import atomic_output
        from vgnav.viz.run_plots import plot_door_run

        title = (f"door servoing: {args.width:g} m door, start ({start[0]:.2f}, {start[1]:.2f}, "
                 f"{math.degrees(start[2]):.0f} deg), noise {args.noise_px:g} px: {ep.status.value}"
                 + (f" ({ep.reason})" if ep.reason else ""))
        with atomic_output(plot, "--plot") as tmp:
            plot_door_run(ep, scenario, cfg, door_run.strategy, door_run.setpoint, tmp, title=title)
    if args.json:
        print_json(summary)
    else:
        _print_summary(summary, plot)
    return 0 if ep.outcome == "success" else 1


def _start(args, cfg, scenario) -> tuple[float, float, float]:
    """``--start X,Y,THETA_DEG`` as ``(x_m, y_m, theta_rad)``, checked, or a start drawn with ``--seed``."""
    from vgnav.sim.experiments import check_door_setup
    from vgnav.sim.scenarios import sample_door_starts

    if args.start is not None:
        x, y, th_deg = floats(args.start, 3, "--start")
        start = (x, y, math.radians(th_deg))
        check_door_setup(cfg, args.width, start)
        return start
    drawn = sample_door_starts(scenario, cfg, np.random.default_rng(args.seed), 1, max_draws=20000)
    if not drawn:
        raise ArgumentError("the doorway's place is empty for this robot (range, field of view): "
                            "no start could be drawn; give --start", "--robot" if args.robot else "--width")
    return drawn[0]


def _summary(door_run, width_m: float, start, in_place: bool) -> dict:
    """The episode's outcome, the set-up, the run's metrics and its trajectory."""
    from vgnav.io.run_file import trajectory_rows

    ep, strategy, m = door_run.episode, door_run.strategy, door_run.metrics
    return {
        "status": ep.status,
        "reason": ep.reason,
        "outcome": ep.outcome,
        "truth": ep.truth,
        "steps": ep.steps,
        "time_s": ep.time_s,
        "width_m": width_m,
        "start": [start[0], start[1], math.degrees(start[2])],
        "start_in_place": in_place,
        "setpoint": list(door_run.setpoint),
        "setpoint_visual_angle_deg": math.degrees(strategy.alpha_setpoint),
        "final_position_error_m": m["final_position_error_m"],
        "max_visual_angle_deg": m["max_visual_angle_deg"],
        "largest_fitting_visual_angle_deg": math.degrees(strategy.alpha_max),
        "passed": m["passed"],
        "min_clearance_m": ep.min_clearance_m,
        "contacts": ep.contacts,
        "mode_distance_m": m["mode_distance_m"],
        "trajectory": trajectory_rows(ep.trajectory),
    }


def _print_summary(s: dict, plot) -> None:
    print(f"door servoing: {s['status'].value}" + (f" ({s['reason']})" if s["reason"] else "")
          + f" after {s['steps']} steps ({s['time_s']:.1f} s simulated)")
    err = s["final_position_error_m"]
    print(f"  setpoint ({s['setpoint'][0]:.3f}, 0) reached within "
          + ("-" if err is None else f"{err * 100:.1f} cm")
          + f"; largest visual angle {s['max_visual_angle_deg'] or 0:.1f} deg "
          f"(fits up to {s['largest_fitting_visual_angle_deg']:.1f})")
    print(f"  passed: {s['passed']}; closest approach to the door frame {s['min_clearance_m']:.3f} m")
    print(f"  metres per mode: {modes_text(s['mode_distance_m'])}")
    print(f"  the truth: {s['outcome'].replace('_', ' ')}" + (f" ({s['truth']['reason']})" if s["truth"]["reason"] else ""))
    if not s["start_in_place"]:
        print("  note: the start is outside the doorway's place")
    if plot is not None:
        print(f"  picture: {plot}")
