"""``vgnav servo ibvs``: 4-point IBVS of a free-flying 6-DOF camera (:mod:`vgnav.sim.free_camera`)."""

from __future__ import annotations

import numpy as np

from vgnav.cli.common import floats, load_robot, plot_path, print_json
from vgnav.cli.flags import add_output_flags
from vgnav.errors import ArgumentError, VgnavError

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser(
        "ibvs", parents=parents, help="4-point IBVS of a free-flying 6-DOF camera",
        description="Servo a free-flying camera onto four points (a square target) with "
                    "T = -lambda pinv(L) (s - s_d). Exit status 1 when the task fails.",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the random start pose (default 0)")
    p.add_argument("--start", metavar="TX,TY,DZ,RX,RY,RZ",
                   help="start offset from the desired pose: metres, then degrees about the camera's x, y, z "
                        "(write --start=-0.1,... when it begins with a minus sign)")
    p.add_argument("--interaction", choices=["desired", "current", "mean"], default="mean",
                   help="where L is evaluated (default mean)")
    gains = p.add_mutually_exclusive_group()
    gains.add_argument("--gain", type=float, help="constant gain lambda in 1/s (default 1)")
    gains.add_argument("--adaptive", metavar="L0,LINF,SLOPE", help="adaptive gain lambda(0), lambda(inf), slope at 0")
    p.add_argument("--depth", type=float, default=1.0, help="desired depth of the target in m (default 1)")
    p.add_argument("--side", type=float, default=0.3, help="side of the square target in m (default 0.3)")
    p.add_argument("--max-steps", type=int, default=3000, help="step budget (default 3000)")
    add_output_flags(p)
    p.set_defaults(func=run)


def run(args) -> int:
    """Servo from ``--start`` (or a start drawn with ``--seed``) and print the summary
    (:func:`~vgnav.sim.free_camera.free_camera_summary`); exit 1 when the task fails."""
    from vgnav.servo import ServoTask
    from vgnav.sim.free_camera import (check_ibvs_setup, desired_pose_facing, free_camera_summary, largest_gain,
                                       perturbed_pose, point_features, run_free_camera_ibvs, square_target)
    from vgnav.sim.geometric_sensor import check_noise

    plot = plot_path(args.plot)
    cfg = load_robot(args)
    K = cfg.camera.intrinsics
    check_noise(0.0, args.seed)
    check_ibvs_setup(args.side, args.depth, K, args.max_steps)
    points = square_target(args.side)
    wTc_d = desired_pose_facing(args.depth)
    _, desired = point_features(wTc_d, points, K)
    offset = _start_offset(args, K, points, wTc_d)
    dt = cfg.camera.frame_period_s
    gain = _gain(args)
    try:
        check_ibvs_setup(args.side, args.depth, K, args.max_steps, dt, largest_gain(gain))
    except ArgumentError as err:
        raise ArgumentError(err.message, "--adaptive" if args.adaptive is not None else "--gain") from None
    task = ServoTask(desired, gain=gain, interaction=args.interaction)
    with np.errstate(all="ignore"):  # a diverging run reports its status; no numpy warnings on stderr
        ibvs = run_free_camera_ibvs(task, points, perturbed_pose(wTc_d, offset), K, dt, max_steps=args.max_steps)
    summary = free_camera_summary(ibvs, task, offset, wTc_d)
    if plot is not None:
        _plot(ibvs, K, plot, f"4-point IBVS, {task.interaction.value} L, start "
                             f"{np.round(offset.as_list(), 2).tolist()}")
    if args.json:
        print_json(summary)
    else:
        _print_summary(summary, plot)
    return 0 if ibvs.succeeded else 1


def _start_offset(args, K, points, wTc_d):
    """``--start`` as a :class:`~vgnav.sim.free_camera.StartOffset` with every point in the image, or one
    drawn with ``--seed``."""
    from vgnav.sim.free_camera import StartOffset, perturbed_pose, point_features, sample_start_offsets

    if args.start is not None:
        tx, ty, dz, rx, ry, rz = floats(args.start, 6, "--start")
        offset = StartOffset(tx, ty, dz, *np.radians([rx, ry, rz]))
        proj, _ = point_features(perturbed_pose(wTc_d, offset), points, K)
        if not proj.in_image.all():
            raise ArgumentError("not every point is in the image from this start pose", "--start")
        return offset
    drawn = sample_start_offsets(np.random.default_rng(args.seed), 1, K, points, wTc_d)
    if not drawn:
        raise ArgumentError("no start pose with every point in the image could be drawn", "--seed")
    return drawn[0]


def _gain(args):
    """``--adaptive L0,LINF,SLOPE`` as an adaptive gain, else ``--gain`` (default 1/s) as a constant one."""
    from vgnav.servo import AdaptiveGain, ConstantGain

    if args.adaptive is not None:
        l0, linf, slope = floats(args.adaptive, 3, "--adaptive")
        try:
            return AdaptiveGain(l0, linf, slope)
        except VgnavError as err:
            raise ArgumentError(err.message, "--adaptive") from None
    try:
        return ConstantGain(args.gain if args.gain is not None else 1.0)
    except VgnavError as err:
        raise ArgumentError(err.message, "--gain") from None


def _plot(ibvs, K, plot, title: str) -> None:
    from vgnav.io import atomic_output
    from vgnav.viz import plot_free_camera_run

    with atomic_output(plot, "--plot") as tmp:
        plot_free_camera_run(ibvs, K, tmp, title=title)


def _print_summary(s: dict, plot) -> None:
    line = f"4-point IBVS ({s['interaction']} L): {s['status'].value}"
    if s["reason"]:
        line += f" ({s['reason']})"
    print(line + f" after {s['steps']} steps ({s['time_s']:.2f} s simulated)")
    print(f"  start offset: {', '.join(f'{k}={v:.3g}' for k, v in s['start'].items())}")
    where = (f"points stayed >= {s['min_margin_px']:.0f} px inside the image" if s["min_margin_px"] >= 0
             else "a point left the image")
    print(f"  feature error {s['initial_error']:.3g} -> {s['final_error']:.3g}; {where}")
    if s["error_ratio_near_goal"] is not None:
        print(f"  per-step error ratio near the goal {s['error_ratio_near_goal']:.6f} "
              f"(1 - lambda dt = {s['expected_ratio']:.6f})")
    print(f"  final pose error {s['final_position_error_m']:.3g} m, {s['final_rotation_error_deg']:.3g} deg")
    if plot is not None:
        print(f"  picture: {plot}")
