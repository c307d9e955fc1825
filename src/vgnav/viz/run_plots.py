"""Pictures of closed-loop strategy runs: the floor with the path and view cones, and the servo's view.

Beside the map, as visual servoing users expect: the image-plane feature
tracks, the errors and the velocities over time.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.geometry.paths import travel_along

__all__ = ["draw_floor", "draw_view_cone", "plot_wall_run", "plot_wall_runs", "plot_door_run", "plot_landmarks"]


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
    stop_before = strategy.params.stop_before_m
    plt = _plt()
    fig = plt.figure(figsize=(16, 9))
    gs = fig.add_gridspec(2, 4, height_ratios=[1.0, 1.1])
    ax_map = fig.add_subplot(gs[0, :])
    ax_img, ax_err = fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[1, 1])
    ax_feat, ax_vel = fig.add_subplot(gs[1, 2]), fig.add_subplot(gs[1, 3])
    _wall_map(ax_map, ep, scenario, robot, stop_before_m=stop_before)
    _wall_image(ax_img, ep, strategy, robot.camera.intrinsics, plt)
    _wall_errors(ax_err, ep, scenario, metrics)
    t = ep.trajectory[:-1, 0] if len(ep.commands) < len(ep.trajectory) else ep.trajectory[:, 0]
    _commands(ax_vel, t[: len(ep.commands)], ep.commands)
    _wall_image_errors(ax_feat, ep)
    fig.suptitle(title or "wall following")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _wall_image(ax, ep, strategy, K, plt):
    """The image (px): the measured wall line's end points over the run (colour: time, s), the desired line
    dashed."""
    ax.add_patch(plt.Rectangle((0, 0), K.width_px, K.height_px, fill=False, color="0.3"))
    ends = [(i, m.line(strategy.wall_id)) for i, m in enumerate(ep.measurements) if m is not None]
    ends = [(i, ln) for i, ln in ends if ln is not None]
    if ends:
        idx = np.array([i for i, _ in ends])
        uv = np.array([ln.ends_uv for _, ln in ends])
        for j in range(2):
            ax.scatter(uv[:, j, 0], uv[:, j, 1], c=idx * ep.dt_s, s=3, cmap="viridis")
    d = _image_line_endpoints(*strategy.s_d, K)
    ax.plot(d[:, 0], d[:, 1], "r--", lw=1.5, label="desired line")
    ax.set_xlim(-20, K.width_px + 20)
    ax.set_ylim(K.height_px + 20, -20)
    ax.set_aspect("equal")
    ax.set_title("image: line end points (colour = time)")
    ax.legend(fontsize=8, loc="lower left")


def _wall_errors(ax, ep, scenario, metrics):
    """The true lateral (cm) and heading (deg) errors against the travel (m), the settling travel dotted and the
    +-2 band shaded."""
    s = travel_along(ep.trajectory)
    lat = np.array([scenario.lateral_error_m(y) for y in ep.trajectory[:, 2]])
    head = np.degrees(np.unwrap(ep.trajectory[:, 3]))
    head = head - 360 * np.round(head[-1] / 360)
    ax.plot(s, lat * 100, label="lateral (cm)")
    ax.plot(s, head, label="heading (deg)")
    ax.axvline(metrics["settle_m"], color="0.5", ls=":")
    ax.axhspan(-2, 2, color="tab:green", alpha=0.1)
    ax.set_xlabel("travel (m)")
    span = max(5.0, min(130.0, 1.05 * max(np.abs(head).max(), np.abs(lat * 100).max())))
    ax.set_ylim(-span, span)
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.set_title("true errors vs travel (band: +-2)")


def _commands(ax, t_s, commands):
    """The commands (rows ``v`` m/s, ``w`` rad/s, pan rate rad/s) against the time ``t_s`` (s)."""
    ax.plot(t_s, commands[:, 0], label="v (m/s)")
    ax.plot(t_s, commands[:, 1], label="w (rad/s)")
    ax.plot(t_s, commands[:, 2], label="pan rate (rad/s)", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.set_title("commands")


def _wall_image_errors(ax, ep):
    """The image errors ``rho - rho_d`` and ``theta - theta_d`` (rad) in the virtual pan-0 camera against time (s)."""
    e = np.array([[i.get("e_rho", np.nan), i.get("e_theta", np.nan)] for i in ep.infos])
    tt = ep.trajectory[: len(e), 0]
    ax.plot(tt, e[:, 0], label="rho - rho_d")
    ax.plot(tt, e[:, 1], label="theta - theta_d (rad)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.set_title("image error (virtual pan-0 camera)")


def _wall_map(ax, ep, scenario, robot, color="tab:blue", label=None, cones=12, stop_before_m=None):
    """The floor, the desired line, the stop point (``stop_before_m`` before the end; default the robot's) and the path."""
    if stop_before_m is None:
        stop_before_m = robot.strategies.stop_before_m
    tr = ep.trajectory
    d = scenario.distance_m
    y_lo, y_hi = (-d - 0.8, 2.2) if scenario.side == "right" else (-2.2, d + 0.8)
    draw_floor(ax, scenario.world, bounds=(-1.0, y_lo, scenario.length_m + 1.0, y_hi))
    ax.axhline(0.0, color="tab:green", ls="--", lw=0.8)
    ax.axvline(scenario.wall_end_x_m() - stop_before_m, color="0.5", ls=":", lw=0.8)
    hfov = robot.camera.intrinsics.hfov_rad
    for k in range(0, len(tr), max(1, len(tr) // cones)):
        draw_view_cone(ax, tr[k, 1], tr[k, 2], tr[k, 3], tr[k, 4], hfov, color=color)
    ax.plot(tr[:, 1], tr[:, 2], color=color, lw=1.5, label=label)
    _draw_robot(ax, *tr[0, 1:4], robot.base.radius_m, "0.4")
    _draw_robot(ax, *tr[-1, 1:4], robot.base.radius_m, color)


def plot_wall_runs(runs, scenario, robot, path, title=None, stop_before_m=None):
    """Several runs on one page (the paper's Fig. 4): ``runs`` is a list of (label, episode); the stop point
    ``stop_before_m`` before the end (default: the robot's ``strategies.stop_before_m``)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(14, 5.5))
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    for (label, ep), c in zip(runs, colors):
        _wall_map(ax, ep, scenario, robot, color=c, label=label, cones=5, stop_before_m=stop_before_m)
    ax.legend(fontsize=9, loc="upper right")
    ax.set_title(title or "wall following")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_door_run(ep, scenario, robot, strategy, setpoint, path, title=None):
    """One door-servoing run: map with horopters, post tracks in the image, distance and angle, commands."""
    plt = _plt()
    fig = plt.figure(figsize=(16, 9))
    gs = fig.add_gridspec(2, 4, height_ratios=[1.2, 1.0])
    ax_map = fig.add_subplot(gs[0, :2])
    ax_img = fig.add_subplot(gs[0, 2:])
    ax_d, ax_a, ax_vel = fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[1, 1]), fig.add_subplot(gs[1, 2:])
    _door_map(ax_map, ep, scenario, robot, strategy, setpoint)
    _door_image(ax_img, ep, strategy, robot.camera.intrinsics, plt)
    _door_errors(ax_d, ep, strategy, setpoint)
    _door_visual_angle(ax_a, ep.trajectory, scenario, strategy)
    _commands(ax_vel, ep.trajectory[: len(ep.commands), 0], ep.commands)
    fig.suptitle(title or "door servoing")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _door_map(ax, ep, scenario, robot, strategy, setpoint):
    """The floor before the door with the horopters of the smallest, the setpoint's and the largest usable visual
    angle (circles through the posts), view cones along the path, the path and the setpoint (m)."""
    tr = ep.trajectory
    x_lo = min(-2.0, tr[:, 1].min() - 0.5)
    y_lo, y_hi = min(-1.5, tr[:, 2].min() - 0.5), max(1.5, tr[:, 2].max() + 0.5)
    draw_floor(ax, scenario.world, bounds=(x_lo, y_lo, 1.2, y_hi))
    w = scenario.width_m
    alpha_min = robot.strategies.min_visual_angle_rad
    for alpha, style in ((alpha_min, ":"), (strategy.alpha_max, "--"), (strategy.alpha_setpoint, "-.")):
        c = -0.5 * w / math.tan(alpha)
        r = 0.5 * w / math.sin(alpha)
        t = np.linspace(0, 2 * math.pi, 200)
        ax.plot(c + r * np.cos(t), r * np.sin(t), style, color="tab:purple", lw=0.8)
    hfov = robot.camera.intrinsics.hfov_rad
    for k in range(0, len(tr), max(1, len(tr) // 14)):
        draw_view_cone(ax, tr[k, 1], tr[k, 2], tr[k, 3], tr[k, 4], hfov, reach_m=0.6)
    ax.plot(tr[:, 1], tr[:, 2], color="tab:blue", lw=1.5)
    ax.plot(*setpoint, "x", color="tab:red", ms=10, mew=2)
    _draw_robot(ax, *tr[0, 1:4], robot.base.radius_m, "0.4")
    _draw_robot(ax, *tr[-1, 1:4], robot.base.radius_m, "tab:blue")
    ax.set_title(f"path; horopters {math.degrees(alpha_min):g} deg (dotted), setpoint angle (dash-dot), "
                 "largest usable (dashed)")


def _door_image(ax, ep, strategy, K, plt):
    """The image (px): each post's measured points over the run, and where the setpoint would see them."""
    ax.add_patch(plt.Rectangle((0, 0), K.width_px, K.height_px, fill=False, color="0.3"))
    for j, color in ((0, "tab:orange"), (1, "tab:green")):
        pts = [(i, m.point(strategy.door_id, j)) for i, m in enumerate(ep.measurements) if m is not None]
        pts = [(i, p) for i, p in pts if p is not None]
        if pts:
            uv = np.array([p.uv for _, p in pts])
            ax.plot(uv[:, 0], uv[:, 1], ".", color=color, ms=2, label=f"post {'AB'[j]}")
    sd = K.to_pixels(strategy.desired_post_images())
    ax.plot(sd[:, 0], sd[:, 1], "rx", ms=10, mew=2, label="desired (from the setpoint)")
    ax.set_xlim(-20, K.width_px + 20)
    ax.set_ylim(K.height_px + 20, -20)
    ax.set_aspect("equal")
    ax.legend(fontsize=8)
    ax.set_title("image: post tracks")


def _door_errors(ax, ep, strategy, setpoint):
    """Against time (s), log scale: the true distance to the setpoint (m) and the posts' image error
    ``|s - s_d|`` (normalized, pan-centred; NaN where a post is not seen)."""
    tr = ep.trajectory
    t = tr[:, 0]
    ax.plot(t, np.hypot(tr[:, 1] - setpoint[0], tr[:, 2] - setpoint[1]), label="true distance to setpoint (m)")
    sd = strategy.desired_post_images()
    err = []
    for m_ in ep.measurements:
        pa = m_.point(strategy.door_id, 0) if m_ is not None else None
        pb = m_.point(strategy.door_id, 1) if m_ is not None else None
        err.append(np.linalg.norm(np.concatenate([pa.xy - sd[0], pb.xy - sd[1]])) if pa is not None and pb is not None
                   else np.nan)
    ax.plot(t[: len(err)], err, label="|s - s_d| of the posts (image, pan-centred)", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_title("errors")
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)


def _door_visual_angle(ax, tr, scenario, strategy):
    """The true visual angle of the posts (deg) against time (s), before the door (x < 0), with the largest
    usable angle dashed and the setpoint's dash-dotted."""
    from vgnav.places.horopter import visual_angle

    a, b = scenario.posts_xy
    ang = [math.degrees(visual_angle(p, a, b)) if p[0] < 0 else np.nan for p in tr[:, 1:3]]
    ax.plot(tr[:, 0], ang)
    ax.axhline(math.degrees(strategy.alpha_max), color="tab:red", ls="--", lw=0.8)
    ax.axhline(math.degrees(strategy.alpha_setpoint), color="0.5", ls="-.", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_title("visual angle (deg)")
    ax.grid(True, alpha=0.3)


def plot_landmarks(plan, landmarks, path, title=None):
    """The outline, walls (thin coloured), corners (dots) and doorways (green cuts with their ids)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 8))
    poly = plan.free_space
    for ring in [poly.exterior, *poly.interiors]:
        xy = np.asarray(ring.coords)
        ax.plot(xy[:, 0], xy[:, 1], color="0.75", lw=3)
    for w in landmarks.walls:
        ax.plot([w.start[0], w.end[0]], [w.start[1], w.end[1]], color="tab:blue", lw=1)
    if landmarks.corners:
        c = np.array([k.point for k in landmarks.corners])
        ax.plot(c[:, 0], c[:, 1], ".", color="tab:purple", ms=4)
    for d in landmarks.doorways:
        for a, b in d.faces:
            ax.plot([a[0], b[0]], [a[1], b[1]], color="tab:green", lw=2.5)
        m = d.doorway.midpoint
        ax.annotate(d.id.split(":")[1], m, color="darkgreen", fontsize=9, ha="center", va="bottom")
    ax.set_aspect("equal")
    ax.set_title(title or f"{plan.name}: {len(landmarks.walls)} walls, {len(landmarks.doorways)} doorways")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
