"""Pictures of closed-loop strategy runs: the floor with the path and view cones, and the servo's view.

Beside the map, as visual servoing users expect: the image-plane feature
tracks, the errors and the velocities over time.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.sim.evaluate import travel_along

__all__ = ["draw_floor", "draw_view_cone", "plot_wall_run", "plot_wall_runs"]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def draw_floor(ax, world, bounds=None):
    """Walls as thick lines, obstacles filled, doors marked."""
    poly = world.plan.free_space
    for ring in [poly.exterior, *poly.interiors]:
        xy = np.asarray(ring.coords)
        ax.plot(xy[:, 0], xy[:, 1], color="0.15", lw=2)
    for ring in poly.interiors:
        xy = np.asarray(ring.coords)
        ax.fill(xy[:, 0], xy[:, 1], color="0.6")
    for door in world.doors:
        ax.plot(door.posts[:, 0], door.posts[:, 1], "o", color="tab:green", ms=5)
    for block in world.blocks:
        xy = np.asarray(block.coords)
        ax.plot(xy[:, 0], xy[:, 1], color="tab:red", lw=3)
    if bounds is not None:
        ax.set_xlim(bounds[0], bounds[2])
        ax.set_ylim(bounds[1], bounds[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw_view_cone(ax, x, y, heading_rad, pan_rad, hfov_rad, reach_m=1.2, color="tab:orange"):
    """The camera's horizontal field of view as a wedge on the floor."""
    a = heading_rad + pan_rad
    left, right = a + hfov_rad / 2, a - hfov_rad / 2
    pts = np.array([[x, y], [x + reach_m * math.cos(left), y + reach_m * math.sin(left)],
                    [x + reach_m * math.cos(right), y + reach_m * math.sin(right)]])
    ax.fill(pts[:, 0], pts[:, 1], color=color, alpha=0.18, lw=0)


def _draw_robot(ax, x, y, th, radius, color):
    import matplotlib.patches as mp

    ax.add_patch(mp.Circle((x, y), radius, fill=False, color=color, lw=1.2))
    ax.plot([x, x + radius * math.cos(th)], [y, y + radius * math.sin(th)], color=color, lw=1.2)


def _image_line_endpoints(rho, theta, K):
    """Two pixel points spanning the image line ``(rho, theta)`` (normalized) across the image."""
    x0, x1, y0, y1 = K.normalized_bounds
    c, s = math.cos(theta), math.sin(theta)
    p = np.array([rho * c, rho * s])
    d = np.array([-s, c])
    t = np.linspace(-5, 5, 2)
    return K.to_pixels(p + t[:, None] * d)


def plot_wall_run(ep, scenario, robot, strategy, metrics, path, title=None):
    """One wall-following run: map, image tracks, errors vs travel, velocities vs time."""
    plt = _plt()
    fig = plt.figure(figsize=(16, 9))
    gs = fig.add_gridspec(2, 4, height_ratios=[1.0, 1.1])
    ax_map = fig.add_subplot(gs[0, :])
    ax_img, ax_err = fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[1, 1])
    ax_feat, ax_vel = fig.add_subplot(gs[1, 2]), fig.add_subplot(gs[1, 3])
    _wall_map(ax_map, ep, scenario, robot)
    K = robot.camera.intrinsics
    # image: measured line end points over time, desired line dashed
    ax_img.add_patch(plt.Rectangle((0, 0), K.width_px, K.height_px, fill=False, color="0.3"))
    ends = [(i, m.line(strategy.wall_id)) for i, m in enumerate(ep.measurements) if m is not None]
    ends = [(i, ln) for i, ln in ends if ln is not None]
    if ends:
        idx = np.array([i for i, _ in ends])
        uv = np.array([ln.ends_uv for _, ln in ends])
        for j in range(2):
            ax_img.scatter(uv[:, j, 0], uv[:, j, 1], c=idx * ep.dt_s, s=3, cmap="viridis")
    d = _image_line_endpoints(*strategy.s_d, K)
    ax_img.plot(d[:, 0], d[:, 1], "r--", lw=1.5, label="desired line")
    ax_img.set_xlim(-20, K.width_px + 20)
    ax_img.set_ylim(K.height_px + 20, -20)
    ax_img.set_aspect("equal")
    ax_img.set_title("image: line end points (colour = time)")
    ax_img.legend(fontsize=8, loc="lower left")
    # errors against travel
    s = travel_along(ep.trajectory)
    lat = np.array([scenario.lateral_error_m(y) for y in ep.trajectory[:, 2]])
    head = np.degrees(np.unwrap(ep.trajectory[:, 3]))
    head = head - 360 * np.round(head[-1] / 360)
    ax_err.plot(s, lat * 100, label="lateral (cm)")
    ax_err.plot(s, head, label="heading (deg)")
    ax_err.axvline(metrics["settle_m"], color="0.5", ls=":")
    ax_err.axhspan(-2, 2, color="tab:green", alpha=0.1)
    ax_err.set_xlabel("travel (m)")
    ax_err.set_ylim(-max(5, min(120, np.abs(head).max() * 1.05)), max(5, min(120, np.abs(lat * 100).max() * 1.05)))
    ax_err.legend(fontsize=8)
    ax_err.grid(True, alpha=0.3)
    ax_err.set_title("true errors vs travel (band: +-2)")
    # velocities
    t = ep.trajectory[:-1, 0] if len(ep.commands) < len(ep.trajectory) else ep.trajectory[:, 0]
    t = t[: len(ep.commands)]
    ax_vel.plot(t, ep.commands[:, 0], label="v (m/s)")
    ax_vel.plot(t, ep.commands[:, 1], label="w (rad/s)")
    ax_vel.plot(t, ep.commands[:, 2], label="pan rate (rad/s)", lw=0.8)
    ax_vel.set_xlabel("time (s)")
    ax_vel.legend(fontsize=8)
    ax_vel.grid(True, alpha=0.3)
    ax_vel.set_title("commands")
    # image errors in the virtual pan-0 camera
    e = np.array([[i.get("e_rho", np.nan), i.get("e_theta", np.nan)] for i in ep.infos])
    tt = ep.trajectory[: len(e), 0]
    ax_feat.plot(tt, e[:, 0], label="rho - rho_d")
    ax_feat.plot(tt, e[:, 1], label="theta - theta_d (rad)")
    ax_feat.set_xlabel("time (s)")
    ax_feat.legend(fontsize=8)
    ax_feat.grid(True, alpha=0.3)
    ax_feat.set_title("image error (virtual pan-0 camera)")
    fig.suptitle(title or "wall following")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _wall_map(ax, ep, scenario, robot, color="tab:blue", label=None):
    tr = ep.trajectory
    draw_floor(ax, scenario.world, bounds=(-1.0, -scenario.distance_m - 0.8, scenario.length_m + 1.0, 2.2))
    ax.axhline(0.0, color="tab:green", ls="--", lw=0.8)
    ax.axvline(scenario.wall_end_x_m() - 1.0, color="0.5", ls=":", lw=0.8)
    hfov = robot.camera.intrinsics.hfov_rad
    for k in range(0, len(tr), max(1, len(tr) // 12)):
        draw_view_cone(ax, tr[k, 1], tr[k, 2], tr[k, 3], tr[k, 4], hfov)
    ax.plot(tr[:, 1], tr[:, 2], color=color, lw=1.5, label=label)
    _draw_robot(ax, *tr[0, 1:4], robot.base.radius_m, "0.4")
    _draw_robot(ax, *tr[-1, 1:4], robot.base.radius_m, color)


def plot_wall_runs(runs, scenario, robot, path, title=None):
    """Several runs on one page (the paper's Fig. 4): ``runs`` is a list of (label, episode)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(14, 5.5))
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    for (label, ep), c in zip(runs, colors):
        _wall_map(ax, ep, scenario, robot, color=c, label=label)
    ax.legend(fontsize=9, loc="upper right")
    ax.set_title(title or "wall following")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
