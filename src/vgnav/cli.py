"""The ``vgnav`` command line: parsing and printing only.

Every failure a user can cause is a :class:`~vgnav.errors.VgnavError`,
printed as one line ``vgnav: error: SOURCE: MESSAGE`` on stderr with exit
status 2; nothing goes to stdout and no output file is left behind.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import math
import os
import re
import sys
import warnings
from pathlib import Path
from typing import Sequence

import numpy as np

from vgnav._version import __version__
from vgnav.errors import ArgumentError, VgnavError, brief
from vgnav.figures import DEMO_GOAL, DEMO_START, FIGURE4_STARTS  # the demo's route; the paper's Fig. 4 starts

__all__ = ["main", "build_parser"]

log = logging.getLogger("vgnav")

PLOT_SUFFIXES = (".png", ".pdf", ".svg")


class _Parser(argparse.ArgumentParser):
    """argparse that raises :class:`ArgumentError` instead of printing usage and exiting."""

    def error(self, message):  # noqa: D401 - argparse's hook
        raise ArgumentError(f"{message} (see '{self.prog} --help')")


def _floats(text: str, n: int, flag: str) -> list[float]:
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise ArgumentError(f"expected {n} comma-separated numbers, got {text!r}", flag)
    return values


def _output_path(text: str | None, flag: str, suffixes=None, what: str = "file") -> Path | None:
    """``text`` as the path of a file to write, checked before any work: a file name (not a folder) ending
    in one of ``suffixes`` (any when None), in a folder that exists and may be written; None for None."""
    if text is None:
        return None
    path = Path(text)
    if not path.name or path.is_dir():
        raise ArgumentError(f"{brief(text)} is a folder, not a file name", flag)
    if suffixes is not None and path.suffix.lower() not in suffixes:
        raise ArgumentError(f"{what} must end in {', '.join(suffixes)}, got {brief(text)}", flag)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ArgumentError(f"folder {brief(str(path.parent))} does not exist", flag)
    if not os.access(folder, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise ArgumentError(f"{brief(text)} cannot be written (no permission)", flag)
    return path


def _plot_path(text: str | None, flag: str = "--plot", suffixes=PLOT_SUFFIXES) -> Path | None:
    """``text`` as the path of a picture to write (:func:`_output_path`)."""
    return _output_path(text, flag, suffixes, "picture")


def _output_folder(text: str, flag: str) -> Path:
    """``text`` as a folder to write into: an existing folder, or a new one in a folder that exists."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise ArgumentError(f"{brief(text)} is a file, not a folder", flag)
    parent = path.parent if str(path.parent) else Path(".")
    if not path.exists() and not parent.is_dir():
        raise ArgumentError(f"folder {brief(str(path.parent))} does not exist", flag)
    if not os.access(path if path.exists() else parent, os.W_OK):
        raise ArgumentError(f"{brief(text)} cannot be written (no permission)", flag)
    return path


def _json_safe(value):
    """NaN and infinities become null, so the output is strict JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def _print_json(obj) -> None:
    print(json.dumps(_json_safe(obj), indent=2, allow_nan=False))


def _limits(args):
    """The input limits of a command (:class:`~vgnav.inputs.InputLimits`): its flags, else the defaults."""
    from vgnav.inputs import DEFAULT_LIMITS, InputLimits

    given = {k: getattr(args, k) for k in ("max_bytes", "max_cells", "max_vertices", "allow_image_outside")
             if getattr(args, k, None) is not None}
    return InputLimits(**{**DEFAULT_LIMITS.__dict__, **given}) if given else DEFAULT_LIMITS


def _load_robot(args):
    """The robot file (or the packaged robot) with the command's camera model: ``--sensor`` (the rendered one
    tilts door servoing down, :func:`~vgnav.sim.rendered_sensor.robot_for_sensor`) and ``--image-size``."""
    from vgnav.io import load_robot_config

    cfg = load_robot_config(args.robot, _limits(args))
    if getattr(args, "sensor", None) is not None:
        from vgnav.perception.camera_models import robot_for_sensor

        cfg = robot_for_sensor(cfg, args.sensor)
    if getattr(args, "image_size", None) is not None:
        from vgnav.perception.camera_models import rendered_camera

        w, h = _image_size(args.image_size)
        cfg = rendered_camera(cfg, w, h)
    return cfg


def _image_size(text: str) -> tuple[int, int]:
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or not (16 <= int(m.group(1)) <= 4096 and 16 <= int(m.group(2)) <= 4096):
        raise ArgumentError(f"must be WIDTHxHEIGHT in pixels (16 to 4096 each), got {brief(text)}", "--image-size")
    return int(m.group(1)), int(m.group(2))


@contextlib.contextmanager
def _camera_outputs(args, cfg, gif: bool = False):
    """The observers of a rendered camera's frames the command asks for: ``--frames DIR`` (every image as a PNG,
    written into a new folder beside DIR and moved there when the run is over) and, with ``gif``, the marked
    thumbnails of the GIF's camera panel. Yields ``(observer, camera_log)``; a geometric sensor has no images,
    so --frames needs --sensor rendered."""
    from vgnav.viz.camera_view import CameraLog, FrameWriter, observers

    frames = getattr(args, "frames", None)
    if cfg.sensor != "rendered":
        if frames is not None:
            raise ArgumentError("needs --sensor rendered (the geometric sensor makes no images)", "--frames")
        yield None, None
        return
    log_ = CameraLog() if gif else None
    if frames is None:
        yield observers(log_), log_
        return
    import shutil
    import tempfile

    target = _output_folder(frames, "--frames")
    parent = target.parent if str(target.parent) else Path(".")
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))
    try:
        yield observers(FrameWriter(tmp), log_), log_
        target.mkdir(exist_ok=True)
        for f in sorted(tmp.iterdir()):
            os.replace(f, target / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _load_map(args):
    from vgnav.floorplan import load_floor_plan

    return load_floor_plan(_map_argument(args), _limits(args))


# --- vgnav robot --------------------------------------------------------------------------


def cmd_robot(args) -> int:
    from vgnav.io import dump_robot_config
    from vgnav.robot import robot_config_to_mapping

    cfg = _load_robot(args)
    if args.json:
        _print_json(robot_config_to_mapping(cfg))
    else:
        print(f"# robot configuration from {cfg.source}")
        print(dump_robot_config(cfg), end="")
    return 0


# --- vgnav servo ibvs ---------------------------------------------------------------------


def cmd_servo_ibvs(args) -> int:
    from vgnav.geometry.se3 import se3_inverse
    from vgnav.servo import AdaptiveGain, ConstantGain, ServoTask
    from vgnav.sim.geometric_sensor import check_noise
    from vgnav.sim.free_camera import (
        StartOffset,
        check_ibvs_setup,
        desired_pose_facing,
        perturbed_pose,
        point_features,
        run_free_camera_ibvs,
        sample_start_offsets,
        square_target,
    )

    plot = _plot_path(args.plot)
    cfg = _load_robot(args)
    K = cfg.camera.intrinsics
    check_noise(0.0, args.seed)
    check_ibvs_setup(args.side, args.depth, K, args.max_steps)
    points = square_target(args.side)
    wTc_d = desired_pose_facing(args.depth)
    _, desired = point_features(wTc_d, points, K)

    if args.start is not None:
        tx, ty, dz, rx, ry, rz = _floats(args.start, 6, "--start")
        offset = StartOffset(tx, ty, dz, *np.radians([rx, ry, rz]))
        proj, _ = point_features(perturbed_pose(wTc_d, offset), points, K)
        if not proj.in_image.all():
            raise ArgumentError("not every point is in the image from this start pose", "--start")
    else:
        drawn = sample_start_offsets(np.random.default_rng(args.seed), 1, K, points, wTc_d)
        if not drawn:
            raise ArgumentError("no start pose with every point in the image could be drawn", "--seed")
        offset = drawn[0]

    dt = cfg.camera.frame_period_s
    if args.adaptive is not None:
        l0, linf, slope = _floats(args.adaptive, 3, "--adaptive")
        try:
            gain = AdaptiveGain(l0, linf, slope)
        except VgnavError as err:
            raise ArgumentError(err.message, "--adaptive") from None
        lambda_max = gain.lambda_0
    else:
        try:
            gain = ConstantGain(args.gain if args.gain is not None else 1.0)
        except VgnavError as err:
            raise ArgumentError(err.message, "--gain") from None
        lambda_max = gain.lambda_
    try:
        check_ibvs_setup(args.side, args.depth, K, args.max_steps, dt, lambda_max)
    except ArgumentError as err:
        raise ArgumentError(err.message, "--adaptive" if args.adaptive is not None else "--gain") from None

    task = ServoTask(desired, gain=gain, interaction=args.interaction)
    with np.errstate(all="ignore"):  # a diverging run reports its status; no numpy warnings on stderr
        run = run_free_camera_ibvs(task, points, perturbed_pose(wTc_d, offset), K, dt, max_steps=args.max_steps)

    final = se3_inverse(wTc_d) @ run.poses[-1]
    rot_err_deg = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(final[:3, :3]) - 1.0) / 2.0))))
    ratios = run.error_ratios()
    tail = ratios[run.error_norms[1:] < 1e-3 * run.error_norms[0]] if run.succeeded else ratios[:0]
    summary = {
        "status": run.status,
        "reason": run.reason,
        "interaction": task.interaction.value,
        "gain": gain.lambda_ if args.adaptive is None else {"lambda_0": gain.lambda_0, "lambda_inf": gain.lambda_inf,
                                                             "slope_0": gain.slope_0},
        "start": dict(zip(["tx_m", "ty_m", "dz_m", "rx_deg", "ry_deg", "rz_deg"], offset.as_list())),
        "steps": run.steps,
        "time_s": run.time_s,
        "dt_s": dt,
        "initial_error": float(run.error_norms[0]),
        "final_error": float(run.error_norms[-1]),
        "error_ratio_near_goal": float(np.median(tail)) if tail.size else None,
        "expected_ratio": 1.0 - lambda_max * dt,
        "min_margin_px": run.min_margin_px,
        "final_position_error_m": float(np.linalg.norm(final[:3, 3])),
        "final_rotation_error_deg": rot_err_deg,
    }
    if plot is not None:
        from vgnav.io import atomic_output
        from vgnav.viz import plot_free_camera_run

        title = f"4-point IBVS, {task.interaction.value} L, start {np.round(offset.as_list(), 2).tolist()}"
        with atomic_output(plot, "--plot") as tmp:
            plot_free_camera_run(run, K, tmp, title=title)
    if args.json:
        _print_json(summary)
    else:
        s = summary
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
    return 0 if run.succeeded else 1


def _trajectory_rows(trajectory) -> list[list[float]]:
    """``[t (s), x (m), y (m), theta (deg), pan (deg)]`` rows for JSON."""
    return [[round(t, 4), round(x, 5), round(y, 5), round(math.degrees(th), 4), round(math.degrees(pan), 4)]
            for t, x, y, th, pan in trajectory.tolist()]




def _modes_text(modes: dict) -> str:
    """``image 6.16, pose 0.11, odometry 3.09`` (metres driven in each mode of a strategy)."""
    return ", ".join(f"{k} {v:.2f}" for k, v in modes.items())


def cmd_servo_wall(args) -> int:
    from vgnav.sim.geometric_sensor import check_noise
    from vgnav.sim.experiments import check_wall_setup, wall_following_run
    from vgnav.sim.scenarios import wall_scenario

    plot = _plot_path(args.plot)
    cfg = _load_robot(args)
    distance = cfg.strategies.wall_distance_m if args.distance is None else args.distance
    stop_before = cfg.strategies.stop_before_m if args.stop_before is None else args.stop_before
    check_wall_setup(cfg, distance, stop_before)
    check_noise(args.noise_px, args.seed)
    scenario = wall_scenario(distance_m=distance, post_height_m=cfg.camera.height_m)
    if args.figure4:
        if plot is None:
            raise ArgumentError("needs --plot FILE", "--figure4")
        from vgnav.io import atomic_output
        from vgnav.viz.run_plots import plot_wall_runs

        runs, summaries = [], []
        for h, o in FIGURE4_STARTS:
            with np.errstate(all="ignore"):
                r = wall_following_run(cfg, h, o, stop_before_m=stop_before, noise_px=args.noise_px,
                                       seed=args.seed, scenario=scenario)
            ep, m = r.episode, r.metrics
            runs.append((f"heading {h:g} deg, offset {o:+g} m: {ep.status.value}", ep))
            summaries.append({"heading_deg": h, "offset_m": o, "status": ep.status, "reason": ep.reason, **m})
        with atomic_output(plot, "--plot") as tmp:
            plot_wall_runs(runs, scenario, cfg, tmp, title="wall following from the paper's Fig. 4 headings",
                           stop_before_m=stop_before)
        if args.json:
            _print_json({"runs": summaries})
        else:
            for s in summaries:
                conv = "never" if s["converged_after_m"] is None else f"after {s['converged_after_m']:.2f} m"
                print(f"heading {s['heading_deg']:g} deg, offset {s['offset_m']:+g} m: {s['status'].value}, "
                      f"within 2 cm / 1 deg {conv}, stopped at x = {s['stop_x_m']:.3f} m")
            print(f"  picture: {plot}")
        return 0 if all(s["status"] == "succeeded" for s in summaries) else 1
    if args.heading is None or args.offset is None:
        raise ArgumentError("needs --heading DEG and --offset M (or --figure4)", "servo wall")
    check_wall_setup(cfg, distance, stop_before, args.heading, args.offset)
    with np.errstate(all="ignore"), _camera_outputs(args, cfg) as (observer, _):
        run = wall_following_run(cfg, args.heading, args.offset, stop_before_m=stop_before,
                                 noise_px=args.noise_px, seed=args.seed, scenario=scenario, observer=observer)
    ep, strategy, m = run.episode, run.strategy, run.metrics
    end_detected = run.wall_end_detected
    summary = {
        "status": ep.status,
        "reason": ep.reason,
        "steps": ep.steps,
        "time_s": ep.time_s,
        "converged_after_m": m["converged_after_m"],
        "settle_m": m["settle_m"],
        "max_lateral_error_after_m": m["max_lateral_error_after_m"],
        "max_heading_error_after_deg": m["max_heading_error_after_deg"],
        "final_lateral_error_m": m["final_lateral_error_m"],
        "final_heading_error_deg": m["final_heading_error_deg"],
        "wall_end_detected": end_detected,
        "stop_x_m": m["stop_x_m"],
        "stop_target_x_m": scenario.wall_end_x_m() - stop_before,
        "min_clearance_m": ep.min_clearance_m,
        "contacts": ep.contacts,
        "travel_m": m["travel_m"],
        "mode_distance_m": m["mode_distance_m"],
        "trajectory": _trajectory_rows(ep.trajectory),
    }
    if plot is not None:
        from vgnav.io import atomic_output
        from vgnav.viz.run_plots import plot_wall_run

        title = (f"wall following: heading {args.heading:g} deg, offset {args.offset:+g} m, "
                 f"noise {args.noise_px:g} px: {ep.status.value}" + (f" ({ep.reason})" if ep.reason else ""))
        with atomic_output(plot, "--plot") as tmp:
            plot_wall_run(ep, scenario, cfg, strategy, m, tmp, title=title)
    if args.json:
        _print_json(summary)
    else:
        s = summary
        print(f"wall following: {s['status'].value}" + (f" ({s['reason']})" if s["reason"] else "")
              + f" after {s['steps']} steps ({s['time_s']:.1f} s simulated, {s['travel_m']:.2f} m travelled)")
        conv = "never" if s["converged_after_m"] is None else f"after {s['converged_after_m']:.2f} m"
        print(f"  within 2 cm / 1 deg {conv}; after {s['settle_m']:g} m: max lateral error "
              f"{(s['max_lateral_error_after_m'] or 0) * 100:.2f} cm, max heading error {s['max_heading_error_after_deg'] or 0:.3f} deg")
        print(f"  wall end detected: {s['wall_end_detected']}; stopped at x = {s['stop_x_m']:.3f} m "
              f"(target {s['stop_target_x_m']:.2f} m); closest approach to the wall {s['min_clearance_m']:.3f} m")
        print(f"  metres per mode: {_modes_text(s['mode_distance_m'])}")
        if plot is not None:
            print(f"  picture: {plot}")
    return 0 if ep.status == "succeeded" else 1


def cmd_servo_door(args) -> int:
    from vgnav.sim.experiments import check_door_setup, door_servoing_run, door_world
    from vgnav.sim.geometric_sensor import check_noise
    from vgnav.sim.scenarios import in_door_place, sample_door_starts
    from vgnav.places.horopter import door_visual_angles

    plot = _plot_path(args.plot)
    cfg = _load_robot(args)
    check_door_setup(cfg, args.width)
    check_noise(args.noise_px, args.seed)
    scenario = door_world(cfg, args.width)
    if args.start is not None:
        x, y, th_deg = _floats(args.start, 3, "--start")
        start = (x, y, math.radians(th_deg))
        check_door_setup(cfg, args.width, start)
    else:
        drawn = sample_door_starts(scenario, cfg, np.random.default_rng(args.seed), 1, max_draws=20000)
        if not drawn:
            raise ArgumentError("the doorway's place is empty for this robot (range, field of view): "
                                "no start could be drawn; give --start", "--robot" if args.robot else "--width")
        start = drawn[0]
    alpha_max, _ = door_visual_angles(cfg)
    in_place = in_door_place(scenario, start[0], start[1], cfg.strategies.min_visual_angle_rad, alpha_max,
                             cfg.camera.max_range_m)
    with np.errstate(all="ignore"), _camera_outputs(args, cfg) as (observer, _):
        run = door_servoing_run(cfg, start, args.width, noise_px=args.noise_px, seed=args.seed, observer=observer)
    ep, strategy, m, setpoint = run.episode, run.strategy, run.metrics, run.setpoint
    traj = _trajectory_rows(ep.trajectory)
    summary = {
        "status": ep.status,
        "reason": ep.reason,
        "steps": ep.steps,
        "time_s": ep.time_s,
        "width_m": args.width,
        "start": [start[0], start[1], math.degrees(start[2])],
        "start_in_place": in_place,
        "setpoint": list(setpoint),
        "setpoint_visual_angle_deg": math.degrees(strategy.alpha_setpoint),
        "final_position_error_m": m["final_position_error_m"],
        "max_visual_angle_deg": m["max_visual_angle_deg"],
        "largest_fitting_visual_angle_deg": math.degrees(strategy.alpha_max),
        "passed": m["passed"],
        "min_clearance_m": ep.min_clearance_m,
        "contacts": ep.contacts,
        "mode_distance_m": m["mode_distance_m"],
        "trajectory": traj,
    }
    if plot is not None:
        from vgnav.io import atomic_output
        from vgnav.viz.run_plots import plot_door_run

        title = (f"door servoing: {args.width:g} m door, start ({start[0]:.2f}, {start[1]:.2f}, "
                 f"{math.degrees(start[2]):.0f} deg), noise {args.noise_px:g} px: {ep.status.value}"
                 + (f" ({ep.reason})" if ep.reason else ""))
        with atomic_output(plot, "--plot") as tmp:
            plot_door_run(ep, scenario, cfg, strategy, setpoint, tmp, title=title)
    if args.json:
        _print_json(summary)
    else:
        s = summary
        print(f"door servoing: {s['status'].value}" + (f" ({s['reason']})" if s["reason"] else "")
              + f" after {s['steps']} steps ({s['time_s']:.1f} s simulated)")
        err = s["final_position_error_m"]
        print(f"  setpoint ({setpoint[0]:.3f}, 0) reached within "
              + ("-" if err is None else f"{err * 100:.1f} cm")
              + f"; largest visual angle {s['max_visual_angle_deg'] or 0:.1f} deg "
              f"(fits up to {s['largest_fitting_visual_angle_deg']:.1f})")
        print(f"  passed: {s['passed']}; closest approach to the door frame {s['min_clearance_m']:.3f} m")
        print(f"  metres per mode: {_modes_text(s['mode_distance_m'])}")
        if not in_place:
            print("  note: the start is outside the doorway's place")
        if plot is not None:
            print(f"  picture: {plot}")
    return 0 if ep.status == "succeeded" else 1


def _geojson_coords(geom):
    """GeoJSON coordinates of a Polygon (or the largest part of a MultiPolygon)."""
    from shapely.geometry import mapping

    if geom.geom_type != "Polygon":
        parts = [g for g in getattr(geom, "geoms", []) if g.geom_type == "Polygon"]
        geom = max(parts, key=lambda g: g.area) if parts else geom
    return mapping(geom)["coordinates"] if not geom.is_empty else []


def _place_robot(args):
    """The robot of a command that builds places: the robot file, with what the place flags give in its
    stead (:func:`~vgnav.places.build.place_robot`), one configuration for the whole command."""
    from vgnav.places.build import place_robot

    return place_robot(_load_robot(args), args.fov_deg, args.min_visual_angle_deg, args.max_visual_angle_deg,
                       args.range_m)


@contextlib.contextmanager
def _build_progress(args, name: str):
    """A progress bar on stderr while the places of ``name`` build (none with --quiet or off a terminal):
    yields the ``progress(done, total, what)`` callback, or None."""
    log.info("building places for %s", name)
    if getattr(args, "quiet", False) or not sys.stderr.isatty():
        yield None
        return
    from tqdm import tqdm

    with tqdm(desc=f"places of {name}", unit="landmark", file=sys.stderr, leave=False) as bar:
        def progress(done, total, what):
            bar.total = total
            bar.set_postfix_str(what, refresh=False)
            bar.update(done - bar.n)
        yield progress


def _place_model(args, cfg=None, plan=None):
    """The place model of ``args.map`` (or of ``plan``, already loaded) for ``cfg`` (default: :func:`_place_robot`)."""
    from vgnav.places.build import build_place_model

    cfg = cfg if cfg is not None else _place_robot(args)
    plan = plan if plan is not None else _load_map(args)
    with _build_progress(args, plan.name) as progress:
        return build_place_model(plan, cfg, progress)


def _map_argument(args) -> str:
    if args.map is None:
        raise ArgumentError("give the floor plan (MAP), or a place graph with --graph FILE", "MAP")
    return args.map


def _setup(args, cfg, **world):
    """The navigation set-up (:func:`~vgnav.navigation.navigation_setup`) of a command's MAP and --graph."""
    from vgnav.sim.setup import navigation_setup

    graph = getattr(args, "graph", None)
    plan = _load_map(args) if args.map is not None or graph is None else None
    if graph is not None:
        return navigation_setup(plan, cfg, graph=_load_graph(args), graph_source=graph, **world)
    with _build_progress(args, plan.name) as progress:
        return navigation_setup(plan, cfg, build_progress=progress, **world)


def _recorded_map_line(nav) -> str | None:
    """``# floor plan 'NAME' recorded in the place graph FILE`` when no MAP was given."""
    if nav.graph_source is None or nav.plan.source is None or not nav.plan.source.startswith(nav.graph_source):
        return None
    return f"# floor plan {nav.plan.name!r} (sha256 {nav.plan.digest[:12]}), recorded in the place graph {nav.graph_source}"


def _picked_landmark(args, cfg, plan) -> str | None:
    """``--landmark ID`` as a landmark id of ``plan`` (checked before its places build), or None."""
    if args.landmark is None:
        return None
    from vgnav.floorplan.landmarks import ExtractionParams, extract_landmarks
    from vgnav.places.landmark_places import resolve_landmark

    return resolve_landmark(extract_landmarks(plan, ExtractionParams.for_robot(cfg)), args.landmark, plan.name)


def cmd_places(args) -> int:
    plot = _plot_path(args.plot)
    save = _output_path(args.save, "--save")
    picture = "--landmark" if args.landmark is not None else "--gateways" if args.gateways else None
    if picture and plot is None:
        raise ArgumentError("needs --plot FILE (it chooses what the picture shows)", picture)
    from vgnav.places.door_place import face_for_side, side_of_place

    cfg = _place_robot(args)
    plan = _load_map(args)
    landmark = _picked_landmark(args, cfg, plan)
    model = _place_model(args, cfg, plan)
    lm = model.landmarks
    doors = {d.id: d for d in lm.doorways}

    def posts(a, b):
        return [list(map(float, a)), list(map(float, b))]

    def door_json(d):
        return {"id": d.id, "kind": "door", "posts": posts(d.doorway.post_a, d.doorway.post_b),
                "faces": [posts(a, b) for a, b in (d.faces or ((d.doorway.post_a, d.doorway.post_b),))]}

    def place_json(p):
        out = {"id": p.id, "kind": p.kind, "landmark": p.landmark}
        if p.kind == "door" and p.landmark in doors:  # the face of the wall this side's place is built on
            face = face_for_side(doors[p.landmark], side_of_place(p.id))
            out["posts"] = posts(face.post_a, face.post_b)
        return {**out, "area_m2": p.polygon.area, "polygon": _geojson_coords(p.polygon)}

    summary = {
        "map": model.plan.name,
        "free_area_m2": model.free_area_m2,
        "uncovered_area_m2": model.uncovered_area_m2,
        "robot_radius_m": model.robot_radius_m,
        "clearance_m": model.clearance_m,
        "landmarks": [door_json(d) for d in lm.doorways]
        + [{"id": w.id, "kind": "wall", "segment": [list(w.start), list(w.end)]} for w in lm.walls]
        + [{"id": c.id, "kind": "corner", "point": list(c.point), "walls": list(c.walls),
            "approachable_from": [p.id for p in model.places if p.landmark in c.walls]} for c in lm.corners],
        "too_narrow_doors": len(lm.too_narrow),
        "too_narrow": [{**door_json(d), "width_m": d.doorway.width_m} for d in lm.too_narrow],
        "places": [place_json(p) for p in model.places],
        "gateways": [{"id": g.id, "places": list(g.places), "polygon": _geojson_coords(g.polygon)} for g in model.gateways],
    }
    if save is not None:
        from vgnav.io.place_graph_file import save_place_graph

        save_place_graph(model.graph, save, "--save")
    if plot is not None:
        from vgnav.io import atomic_output

        with atomic_output(plot, "--plot") as tmp:
            if landmark is not None:
                from vgnav.viz.landmark_plots import plot_landmark

                plot_landmark(model, landmark, tmp)
            elif args.gateways:
                from vgnav.viz.landmark_plots import plot_gateways

                plot_gateways(model, tmp)
            else:
                from vgnav.viz.place_plots import plot_places

                plot_places(model, tmp)
    if args.json:
        _print_json(summary)
    else:
        shrunk = model.graph.graph["drive_region"].area  # free space shrunk by the robot's clearance
        print(f"{model.plan.name}: {len(lm.doorways)} doorways, {len(lm.walls)} walls, {len(lm.corners)} corners; "
              f"{len(model.places)} places, {len(model.gateways)} gateways")
        print(f"  free area {model.free_area_m2:.2f} m2; uncovered {model.uncovered_area_m2:.3f} m2 "
              f"({100 * model.uncovered_area_m2 / max(shrunk, 1e-9):.2f} % of free space shrunk by the robot's clearance, {model.clearance_m:g} m)")
        if landmark is not None:
            from vgnav.places.landmark_places import landmark_places

            own = landmark_places(model, landmark)
            print(f"  {landmark}: " + (", ".join(f"{p.id} ({p.polygon.area:.2f} m2)" for p in own) or "no places"))
        if args.gateways:
            from vgnav.viz.landmark_plots import gateway_labels

            labels = gateway_labels(model.gateways)
            for g in model.gateways:
                print(f"  {labels[g.id]:>5s}  {g.id} ({g.polygon.area:.2f} m2)")
        for path, what in ((plot, "picture"), (save, "place graph")):
            if path is not None:
                print(f"  {what}: {path}")
    return 0


def _load_graph(args):
    from vgnav.io.place_graph_file import load_place_graph

    return load_place_graph(args.graph, _limits(args))


def cmd_plan(args) -> int:
    from vgnav.navigation import NavigationParams

    x, y, _ = _floats(args.start, 3, "--start")
    nav = _setup(args, _place_robot(args))
    cost, steps = nav.plan_route((x, y), args.goal, NavigationParams())
    driven = sum(s.length_m for s in steps)
    odometry = sum(s.length_m for s in steps if s.strategy == "odometry")
    share = odometry / driven if driven > 0 else 0.0
    if args.json:
        _print_json({"map": nav.plan.name, "map_sha256": nav.plan.digest, "steps": [s.to_dict() for s in steps],
                     "cost_m": cost,
                     "path_m": driven, "odometry_m": odometry, "odometry_share": share})
    else:
        recorded = _recorded_map_line(nav)
        if recorded:
            print(recorded)
        for s in steps:
            print(s.text)
        print(f"# cost {cost:.2f} m, {len(steps)} strategies, {driven:.2f} m"
              + (f" ({odometry:.2f} m, {100 * share:.0f} %, on odometry moves)" if odometry else ""))
    return 0


def cmd_graph(args) -> int:
    from vgnav.io.place_graph_file import check_graph_robot, graph_floor_plan, save_place_graph

    plot = _plot_path(args.plot)
    _output_path(args.save, "--save")
    if args.graph:
        G = _load_graph(args)
        check_graph_robot(G, _place_robot(args), args.graph)
        plan = graph_floor_plan(G, None if args.map is None else _load_map(args), args.graph, args.map)
    else:
        model = _place_model(args)
        G, plan = model.graph, model.plan
    if args.save:
        save_place_graph(G, args.save, "--save")
    if plot is not None:
        from vgnav.io import atomic_output
        from vgnav.viz.place_plots import plot_place_graph

        with atomic_output(plot, "--plot") as tmp:
            plot_place_graph(G, tmp, plan)
    strategy = [(u, v, d) for u, v, d in G.edges(data=True) if d.get("strategy")]
    if args.json:
        _print_json({
            "nodes": [{"id": n, "kind": d["kind"], "landmarks": d.get("landmarks", []),
                       "visible": d.get("visible", []), "approachable": d.get("approachable", [])}
                      for n, d in G.nodes(data=True)],
            "edges": [{"from": u, "to": v, "strategy": d["strategy"], "landmark": d["landmark"], "text": d["text"],
                       "cost_m": d["cost"]} for u, v, d in strategy],
        })
    else:
        kinds = [d["kind"] for _, d in G.nodes(data=True)]
        print(f"{plan.name}: {kinds.count('place')} places, {kinds.count('gateway')} gateways, "
              f"{len(strategy)} strategy edges ({sum(d['strategy'] == 'door' for *_, d in strategy)} door servoing, "
              f"{sum(d['strategy'] == 'wall' for *_, d in strategy)} wall following)")
        for path, what in ((plot, "picture"), (args.save, "graph")):
            if path is not None:
                print(f"  {what}: {path}")
    return 0




def _navigation(args, start_text: str, goal_text: str, params, gif: bool = False):
    """Plan and run; returns (result, navigation set-up, start, camera log for the GIF or None)."""
    from vgnav.places.graph import parse_goal

    x, y, th = _floats(start_text, 3, "--start")
    parse_goal(goal_text)
    cfg = _place_robot(args)
    with _camera_outputs(args, cfg, gif) as (observer, camera):
        nav = _setup(args, cfg, blocked_doors=args.block, noise_px=args.noise_px, seed=args.seed)
        if observer is not None:
            nav.sensor.observer = observer
        progress = (lambda message: print(f"vgnav: {message}", file=sys.stderr)) if not args.quiet else None
        start = (x, y, math.radians(th))
        result = nav.navigate(start, goal_text, params, progress=progress)
    return result, nav, start, camera


def _goal_xy(goal_text: str):
    from vgnav.places.graph import parse_goal

    goal = parse_goal(goal_text)
    return goal.xy


def _write_run_outputs(result, nav, start, goal_xy, plot=None, gif=None, trajectory=None, camera=None):
    from vgnav.io import atomic_output

    G, world, cfg = nav.graph, nav.world, nav.robot
    hfov = cfg.camera.intrinsics.hfov_rad
    if plot is not None:
        from vgnav.viz.nav_plots import plot_navigation

        with atomic_output(plot, "--plot") as tmp:
            plot_navigation(G, world, result, start, goal_xy, tmp, hfov)
    if gif is not None:
        from vgnav.viz.nav_plots import animate_navigation

        with atomic_output(gif, "--gif") as tmp:
            animate_navigation(world, result, tmp, hfov, cfg.base.radius_m, camera=camera)
    if trajectory is not None:
        with atomic_output(trajectory, "--trajectory") as tmp:
            rows = ["t_s,x_m,y_m,theta_deg,pan_deg"] + [",".join(f"{v:.6g}" for v in row)
                                                        for row in _trajectory_rows(result.trajectory)]
            tmp.write_text("\n".join(rows) + "\n")


def _summary_lines(result) -> list[str]:
    lines = [f"{result.status.value}{' (' + result.reason + ')' if result.reason else ''}: "
             f"{result.path_length_m:.2f} m in {result.time_s:.1f} s (simulated), {result.replans} replans, "
             f"{result.collisions} contacts"]
    for e in result.executed:
        lines.append(f"  {e['status'].value:9s} {e['duration_s']:6.1f} s  {e['text']}"
                     + (f"  ({e['reason']})" if e["reason"] else ""))
    if result.final_position_error_m is not None:
        lines.append(f"  final position error {result.final_position_error_m:.3f} m; last stretch: {result.approach}")
    return lines


def cmd_run(args) -> int:
    plot, gif = _plot_path(args.plot), _plot_path(args.gif, "--gif", (".gif",))
    traj = _output_path(args.trajectory, "--trajectory", (".csv",))
    from vgnav.navigation import NavigationParams

    params = NavigationParams(max_odometry_m=args.max_odometry_m,
                              **({} if args.max_odometry_along_m is None
                                 else {"max_odometry_along_m": args.max_odometry_along_m}))
    result, nav, start, camera = _navigation(args, args.start, args.goal, params, gif=gif is not None)
    _write_run_outputs(result, nav, start, _goal_xy(args.goal), plot, gif, traj, camera)
    if args.json:
        _print_json(_json_safe({"map": nav.plan.name, "map_sha256": nav.plan.digest, **result.to_dict()}))
    else:
        recorded = _recorded_map_line(nav)
        print("\n".join(([recorded] if recorded else []) + _summary_lines(result)))
    return 0 if result.status == "succeeded" else 1


def cmd_bench(args) -> int:
    from vgnav.bench import run_benchmarks

    if args.maps and not Path(args.maps).is_dir():
        raise ArgumentError(f"{brief(args.maps)} is not a folder", "--maps")
    _output_path(args.json, "--json", (".json",))
    run_benchmarks(quick=args.quick, json_path=args.json, peers=args.peers, maps_dir=args.maps, only=args.only)
    return 0


def cmd_demo(args) -> int:
    from vgnav.navigation import NavigationParams

    out = _output_folder(args.out, "--out")
    out.mkdir(exist_ok=True)
    print(f"vgnav demo: the default office, from {DEMO_START} (room R1) to {DEMO_GOAL} (room R3)")
    demo = argparse.Namespace(**vars(args), map="default", graph=None, block=[], fov_deg=None,
                              min_visual_angle_deg=None, max_visual_angle_deg=None, range_m=None)
    result, nav, start, camera = _navigation(demo, DEMO_START, DEMO_GOAL, NavigationParams(), gif=True)
    from vgnav.io import atomic_output
    from vgnav.viz.place_plots import plot_place_graph

    _write_run_outputs(result, nav, start, _goal_xy(DEMO_GOAL), out / "run.png", out / "run.gif", out / "trajectory.csv",
                       camera)
    with atomic_output(out / "place_graph.png") as tmp:
        plot_place_graph(nav.graph, tmp, nav.plan)
    with atomic_output(out / "run.json") as tmp:
        tmp.write_text(json.dumps(_json_safe(result.to_dict()), indent=1))
    print("plan:")
    for t in result.plan:
        print(f"  {t}")
    print("\n".join(_summary_lines(result)))
    print(f"pictures: {out / 'run.png'}, {out / 'run.gif'}, {out / 'place_graph.png'}; "
          f"data: {out / 'run.json'}, {out / 'trajectory.csv'}")
    return 0 if result.status == "succeeded" else 1


def cmd_figure(args) -> int:
    from vgnav.figures import FIGURE_NAMES, PaperFigures
    from vgnav.io import atomic_output

    out = _output_folder(args.out, "--out")
    names = list(FIGURE_NAMES) if args.name == "all" else [args.name]
    out.mkdir(exist_ok=True)
    with _build_progress(args, "default office") as progress:
        figures = PaperFigures(progress=progress)
        entries = []
        for name in names:
            target = out / f"{name}.png"
            with atomic_output(target, "--out") as tmp:
                caption = figures.draw(name, tmp)
            entries.append((target.name, caption))
            print(f"{name}: {target}  ({caption.title})")
    if args.name == "all":
        from vgnav.viz.figure_index import index_html

        with atomic_output(out / "index.html", "--out") as tmp:
            tmp.write_text(index_html(entries), encoding="utf-8")
        print(f"index: {out / 'index.html'}")
    return 0


def _add_sensor_flags(p, frames: bool = True):
    p.add_argument("--sensor", choices=["geometric", "rendered"], default=None,
                   help="the camera: geometric (features projected from the map's landmarks, with their ids: the fast "
                        "oracle) or rendered (an image rendered each frame, its edges detected, landmarks recognised "
                        "by prediction without ids); default the robot file's (geometric)")
    p.add_argument("--image-size", metavar="WxH", help="the camera's image size (default: the robot file's, "
                                                       "640x480); 320x240 renders four times faster")
    if frames:
        p.add_argument("--frames", metavar="DIR", help="write every camera image into DIR as PNG (--sensor rendered)")


def _add_limit_flags(p):
    from vgnav.inputs import DEFAULT_LIMITS as L

    g = p.add_argument_group("input limits (what a map, robot or graph file may be)")
    g.add_argument("--max-bytes", type=int, metavar="N", help=f"the largest input file (default {L.max_bytes})")
    g.add_argument("--max-cells", type=int, metavar="N",
                   help=f"the most cells of an occupancy grid's image (default {L.max_cells}: 4000 x 4000)")
    g.add_argument("--max-vertices", type=int, metavar="N",
                   help=f"the most vertices of a floor plan's free space (default {L.max_vertices})")
    g.add_argument("--allow-image-outside", action="store_true", default=None,
                   help="let a map_server YAML name an image outside its own folder")


def _add_place_flags(p, robot_file, map_optional: bool = False):
    _add_limit_flags(p)
    if map_optional:
        p.add_argument("map", metavar="MAP", nargs="?",
                       help="floor plan file, or 'default' (with --graph: checked against the graph's own)")
    else:
        p.add_argument("map", metavar="MAP", help="floor plan file, or 'default'")
    p.add_argument("--fov-deg", type=float, metavar="DEG",
                   help="the camera's horizontal field of view (default: the robot file's camera)")
    p.add_argument("--min-visual-angle-deg", type=float, metavar="DEG",
                   help="door places: the posts seen under at least this angle (default: the robot file's strategies)")
    p.add_argument("--max-visual-angle-deg", type=float, metavar="DEG",
                   help="door places: ... and at most this (default: the robot file's strategies)")
    p.add_argument("--range-m", type=float, metavar="M", help="the camera's range (default: the robot file's camera)")


def _choose_servo_task(args) -> int:
    raise ArgumentError("choose a servo task: ibvs, wall or door (see 'vgnav servo --help')")


# --- the parser ---------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    from vgnav.navigation.params import NavigationParams
    parser = _Parser(
        prog="vgnav",
        description="Visually guided navigation: visual servoing for local moves, a place graph for global ones.",
    )
    parser.add_argument("--version", action="version", version=f"vgnav {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    robot_file = _Parser(add_help=False)
    robot_file.add_argument("--robot", metavar="FILE", help="robot configuration YAML (default: the packaged one)")

    p = sub.add_parser("robot", parents=[robot_file], help="check and print the robot configuration",
                       description="Validate a robot configuration file and print the values in effect.")
    p.add_argument("--json", action="store_true", help="print JSON instead of YAML")
    p.set_defaults(func=cmd_robot)

    servo = sub.add_parser("servo", help="run a visual servoing task in simulation",
                           description="Closed-loop visual servoing in simulation.")
    servo_sub = servo.add_subparsers(dest="servo_command", metavar="TASK", parser_class=_Parser)
    p = servo_sub.add_parser(
        "ibvs", parents=[robot_file], help="4-point IBVS of a free-flying 6-DOF camera",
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
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a picture of the run (.png, .pdf or .svg)")
    p.set_defaults(func=cmd_servo_ibvs)
    p = servo_sub.add_parser(
        "wall", parents=[robot_file], help="wall following in closed loop (the paper's Fig. 4 set-up)",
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
    p.add_argument("--seed", type=int, default=0, help="seed of the sensor noise (default 0)")
    p.add_argument("--noise-px", type=float, default=0.0, metavar="S", help="Gaussian pixel noise sigma (default 0)")
    _add_sensor_flags(p)
    p.add_argument("--figure4", action="store_true", help="the four runs of the paper's Fig. 4 on one page (with --plot)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a picture of the run (.png, .pdf or .svg)")
    p.set_defaults(func=cmd_servo_wall)
    p = servo_sub.add_parser(
        "door", parents=[robot_file], help="door servoing in closed loop: reach the setpoint, pass through",
        description="In the door's frame: the doorway centred at the origin, its axis along x, its posts at "
                    "(0, +-width/2) in a 0.1 m wall; the robot starts at x < 0. Exit 1 when it fails.",
    )
    p.add_argument("--start", metavar="X,Y,THETA_DEG",
                   help="start pose (default: drawn in the doorway's place with --seed); "
                        "write --start=-2,0.5,10 for a negative x")
    p.add_argument("--width", type=float, default=0.9, metavar="M", help="door width (default 0.9 m)")
    p.add_argument("--seed", type=int, default=0, help="seed of the start draw and the sensor noise (default 0)")
    p.add_argument("--noise-px", type=float, default=0.0, metavar="S", help="Gaussian pixel noise sigma (default 0)")
    _add_sensor_flags(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a picture of the run (.png, .pdf or .svg)")
    p.set_defaults(func=cmd_servo_door)
    servo.set_defaults(func=_choose_servo_task)

    p = sub.add_parser("places", parents=[robot_file], help="landmarks, places, gateways and the place graph of a map",
                       description="Extract landmarks and build the places (MODEL.md 6) of a floor plan.")
    _add_place_flags(p, robot_file)
    _add_sensor_flags(p, frames=False)
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE", help="draw every place (or, with --landmark or --gateways, what they "
                                                  "choose) over the floor (.png, .pdf or .svg)")
    shown = p.add_mutually_exclusive_group()
    shown.add_argument("--landmark", metavar="ID", help="with --plot: one landmark's places alone (door:D1 as the "
                       "paper's Fig. 6, wall:W12, corner:C3 as Fig. 7; the bare D1 too)")
    shown.add_argument("--gateways", action="store_true", help="with --plot: the gateways, labelled G1... in the "
                       "order --json lists them, over the places drawn faintly (the paper's Fig. 9)")
    p.add_argument("--save", metavar="FILE", help="write the place graph: GraphML when FILE ends in .graphml, node-link JSON otherwise")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=cmd_places)

    p = sub.add_parser("plan", parents=[robot_file], help="plan a route as a sequence of strategies",
                       description="Plan from a start pose to a goal (landmark id, place id, X,Y or X,Y,THETA_DEG).")
    _add_place_flags(p, robot_file, map_optional=True)
    _add_sensor_flags(p, frames=False)
    p.add_argument("--start", required=True, metavar="X,Y,THETA_DEG")
    p.add_argument("--goal", required=True)
    p.add_argument("--graph", metavar="FILE", help="a place graph saved by 'vgnav places --save' (JSON or GraphML)")
    p.add_argument("--json", action="store_true")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("graph", parents=[robot_file], help="the place graph: draw it (paper Fig. 10), export it",
                       description="Build (or load with --graph) the place graph of a map; draw it, export it, "
                                   "summarise it.")
    _add_place_flags(p, robot_file, map_optional=True)
    _add_sensor_flags(p, frames=False)
    p.add_argument("--graph", metavar="FILE", help="a place graph saved by 'vgnav places --save' (JSON or GraphML)")
    p.add_argument("--plot", metavar="FILE", help="draw the place graph over the floor (.png, .pdf or .svg)")
    p.add_argument("--save", metavar="FILE", help="write the graph: GraphML when FILE ends in .graphml, node-link JSON otherwise")
    p.add_argument("--json", action="store_true", help="print the nodes and strategy edges as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=cmd_graph)

    p = sub.add_parser("run", parents=[robot_file], help="plan and run a navigation in simulation",
                       description="Plan on the place graph and run the plan's strategies with the simulated sensor "
                                   "in the loop, replanning when a strategy fails. Exit 0 when the goal is reached, "
                                   "1 when not.")
    _add_place_flags(p, robot_file, map_optional=True)
    p.add_argument("--start", required=True, metavar="X,Y,THETA_DEG")
    p.add_argument("--goal", required=True, help="a landmark id, a place id, or X,Y / X,Y,THETA_DEG")
    p.add_argument("--graph", metavar="FILE", help="a place graph saved by 'vgnav places --save' (JSON or GraphML)")
    p.add_argument("--seed", type=int, default=0, help="seed of the sensor noise (default 0)")
    p.add_argument("--noise-px", type=float, default=0.0, metavar="S", help="Gaussian pixel noise sigma (default 0)")
    p.add_argument("--block", nargs="+", metavar="DOOR_ID", default=[],
                   help="put a panel across these doorways at run time (the plan does not know)")
    p.add_argument("--max-odometry-m", type=float, default=2.0, metavar="M",
                   help="the longest stretch run on odometry without a landmark fix (default 2 m)")
    p.add_argument("--max-odometry-along-m", type=float, default=None, metavar="M",
                   help="the longest run on odometry along a wall line in view, which holds the heading and the "
                        f"position across it (default {NavigationParams.max_odometry_along_m:g} m)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="draw floor, places, plan and executed path")
    p.add_argument("--gif", metavar="FILE", help="animate the run with the camera's view cone (and, rendered, "
                                                  "the camera's images with the features it found)")
    _add_sensor_flags(p)
    p.add_argument("--trajectory", metavar="FILE.csv", help="write t, x, y, theta, pan per frame")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("demo", parents=[robot_file], help="the default job: a run across the default office",
                       description=f"Plan and run from {DEMO_START} to {DEMO_GOAL} on the default map (two doorways "
                                   "and a wall following), print a summary and write pictures and data.")
    p.add_argument("--out", default="vgnav-demo", metavar="DIR", help="where to write (default ./vgnav-demo)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--noise-px", type=float, default=0.0, metavar="S", help="Gaussian pixel noise sigma (default 0)")
    _add_sensor_flags(p)
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=cmd_demo)

    p = sub.add_parser("figure", help="the paper's figures (4, 6-10) on the default office, each as the paper lays it out",
                       description="Draw one of the paper's figures on the embedded office (fig4: wall following "
                                   "from four headings; fig6: a doorway's places; fig7: a corner's; fig8: a run, "
                                   "door then wall to a corner; fig9: the gateways; fig10: the place graph) into "
                                   "DIR/NAME.png; 'all' draws them all and writes DIR/index.html with their captions.")
    p.add_argument("name", metavar="NAME", choices=["fig4", "fig6", "fig7", "fig8", "fig9", "fig10", "all"],
                   help="fig4, fig6, fig7, fig8, fig9, fig10 or all")
    p.add_argument("--out", default="vgnav-figures", metavar="DIR",
                   help="where to write (default ./vgnav-figures, made if missing)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=cmd_figure)

    p = sub.add_parser("bench", help="benchmarks side by side with the peers (VisiLibity1, ...)",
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
    p.set_defaults(func=cmd_bench)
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


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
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


if __name__ == "__main__":
    sys.exit(main())
