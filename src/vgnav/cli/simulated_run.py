"""What ``vgnav run`` and ``vgnav demo`` share: a navigation run in simulation with the camera's outputs
asked for, the pictures and the trajectory written after it, its summary as text."""

from __future__ import annotations

import sys

from vgnav.cli.common import camera_outputs

__all__ = ["run_navigation", "goal_xy", "write_run_outputs", "summary_lines"]


def _progress_line(message: str) -> None:
    print(f"vgnav: {message}", file=sys.stderr)


def run_navigation(setup, cfg, start, goal: str, params, *, frames=None, gif: bool = False, quiet: bool = False):
    """Run from ``start = (x_m, y_m, theta_rad)`` to ``goal`` on the set-up ``setup()`` makes for ``cfg``
    (it is made once the camera's outputs are checked), with the frames (``--frames``) and the GIF's camera
    panel (``gif``) observed; each strategy's start and end on stderr unless ``quiet``. Returns
    ``(result, navigation set-up, camera log for the GIF or None)``."""
    with camera_outputs(cfg, frames, gif) as (observer, camera):
        nav = setup()
        if observer is not None:
            nav.sensor.observer = observer
        result = nav.navigate(start, goal, params, progress=None if quiet else _progress_line)
    return result, nav, camera


def goal_xy(goal: str):
    """The position of a pose goal (``X,Y`` or ``X,Y,THETA_DEG``) to mark on the plot; None for a landmark."""
    from vgnav.places.graph import parse_goal

    return parse_goal(goal).xy


def write_run_outputs(result, nav, start, goal_at, plot=None, gif=None, trajectory=None, camera=None) -> None:
    """The picture of the run (``plot``), its animation (``gif``, with the ``camera`` log's panel) and its
    trajectory as CSV, each written whole or not at all."""
    from vgnav.io import atomic_output

    hfov = nav.robot.camera.intrinsics.hfov_rad
    if plot is not None:
        from vgnav.viz.nav_plots import plot_navigation

        with atomic_output(plot, "--plot") as tmp:
            plot_navigation(nav.graph, nav.world, result, start, goal_at, tmp, hfov)
    if gif is not None:
        from vgnav.viz.nav_plots import animate_navigation

        with atomic_output(gif, "--gif") as tmp:
            animate_navigation(nav.world, result, tmp, hfov, nav.robot.base.radius_m, camera=camera)
    if trajectory is not None:
        from vgnav.io.run_file import write_trajectory_csv

        write_trajectory_csv(result.trajectory, trajectory, "--trajectory")


def summary_lines(result) -> list[str]:
    """The run's outcome, each strategy it ran (status, duration, text, reason) and the final error."""
    lines = [f"{result.status.value}{' (' + result.reason + ')' if result.reason else ''}: "
             f"{result.path_length_m:.2f} m in {result.time_s:.1f} s (simulated), {result.replans} replans, "
             f"{result.collisions} contacts"]
    for e in result.executed:
        lines.append(f"  {e['status'].value:9s} {e['duration_s']:6.1f} s  {e['text']}"
                     + (f"  ({e['reason']})" if e["reason"] else ""))
    truth = result.truth
    if truth and result.outcome != "success":
        lines.append(f"  the truth: {result.outcome.replace('_', ' ')}" + (f" ({truth['reason']})" if truth.get("reason")
                                                                            else "")
                     + (f", {truth['error_m']:.3f} m off" if truth.get("error_m") is not None else ""))
    if result.final_position_error_m is not None:
        lines.append(f"  final position error {result.final_position_error_m:.3f} m; last stretch: {result.approach}")
    return lines
