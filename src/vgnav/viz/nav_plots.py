"""Pictures of a navigation run: the floor, places, the plan and the executed path; an animation of the run."""

from __future__ import annotations

import math

import numpy as np

from vgnav.viz.run_plots import _plt, draw_floor, draw_view_cone

__all__ = ["plot_navigation", "animate_navigation"]


def _places(ax, G):
    for n, d in G.nodes(data=True):
        if d["kind"] != "place":
            continue
        for g in getattr(d["polygon"], "geoms", [d["polygon"]]):
            if g.geom_type == "Polygon" and not g.is_empty:
                xy = np.asarray(g.exterior.coords)
                ax.fill(xy[:, 0], xy[:, 1], color="tab:blue" if d["place_kind"] == "wall" else "tab:orange",
                        alpha=0.04, lw=0)


def _plan_ends(G, texts):
    """The end pose of each planned strategy (the first edge with that text)."""
    ends = []
    for t in texts:
        for _, _, d in G.edges(data=True):
            if d.get("text") == t and "end" in d:
                ends.append(d["end"])
                break
    return np.array(ends).reshape(-1, 2)


def plot_navigation(G, world, result, start, goal_xy, path, hfov_rad: float, title: str | None = None):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(12, 7.5))
    _places(ax, G)
    draw_floor(ax, world)
    tr = result.trajectory
    for k, texts in enumerate(result.plans):
        ends = _plan_ends(G, texts)
        origin = result.plan_starts[k] if k < len(result.plan_starts) else start[:2]
        pts = np.vstack([origin, ends]) if len(ends) else np.array([origin])
        ax.plot(pts[:, 0], pts[:, 1], "--", color="tab:purple" if k == 0 else "tab:red", lw=1.2,
                label="plan: strategy end poses" if k == 0 else f"replan {k}")
        ax.plot(ends[:, 0], ends[:, 1], "s", color="tab:purple" if k == 0 else "tab:red", ms=5)
    ax.plot(tr[:, 1], tr[:, 2], color="k", lw=1.5, label="executed path")
    step = max(1, len(tr) // 25)
    for row in tr[::step]:
        draw_view_cone(ax, row[1], row[2], row[3], row[4], hfov_rad, reach_m=0.8)
    ax.plot(*start[:2], "o", color="tab:green", ms=9, label="start")
    if goal_xy is not None:
        ax.plot(*goal_xy, "*", color="tab:red", ms=14, label="goal")
    ax.legend(loc="upper right", fontsize=8)
    outcome = getattr(result, "outcome", "success")
    truth = "" if outcome == "success" else f"; the truth: {outcome.replace('_', ' ')}" + (
        f", {result.truth['error_m']:.2f} m off" if (result.truth or {}).get("error_m") is not None else "")
    ax.set_title(title or f"{result.status.value}{' (' + result.reason + ')' if result.reason else ''}: "
                          f"{len(result.executed)} strategies, {result.path_length_m:.1f} m, {result.time_s:.0f} s, "
                          f"{result.replans} replans, {result.collisions} contacts{truth}", **({"fontsize": 10} if truth else {}))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def animate_navigation(world, result, path, hfov_rad: float, radius_m: float, frames: int = 120, fps: int = 10,
                       camera=None):
    """A GIF of the run: the robot's disc, heading and the camera's view cone, the path so far, the strategy;
    with ``camera`` (a :class:`~vgnav.viz.camera_view.CameraLog`), the camera's image nearest each frame's time
    with the features it detected and recognised, beside the floor plan."""
    plt = _plt()
    from matplotlib.animation import FuncAnimation, PillowWriter
    import matplotlib.patches as mp

    tr = result.trajectory
    idx = np.unique(np.linspace(0, len(tr) - 1, min(frames, len(tr))).round().astype(int))
    bounds_t = np.cumsum([0.0] + [e["duration_s"] for e in result.executed]) + tr[0, 0]
    has_camera = camera is not None and camera.at(tr[0, 0]) is not None
    if has_camera:
        fig, (ax, cam_ax) = plt.subplots(1, 2, figsize=(10, 3.8), gridspec_kw={"width_ratios": [1.25, 1]})
        fig.subplots_adjust(left=0.06, right=0.99, top=0.93, bottom=0.1, wspace=0.08)
        first = camera.at(tr[0, 0])
        image = cam_ax.imshow(first, interpolation="nearest")
        cam_ax.set_axis_off()
        cam_ax.set_title("camera: segments (cyan), recognised lines (green), door posts (red)", fontsize=8)
    else:
        fig, ax = plt.subplots(figsize=(9, 5.6))
    draw_floor(ax, world)
    line, = ax.plot([], [], color="k", lw=1.2)
    disc = mp.Circle((tr[0, 1], tr[0, 2]), radius_m, color="tab:blue", alpha=0.6)
    ax.add_patch(disc)
    cone = mp.Polygon(np.zeros((3, 2)), closed=True, color="tab:orange", alpha=0.3, lw=0)
    ax.add_patch(cone)
    nose, = ax.plot([], [], color="w", lw=2)
    label = ax.text(0.01, 0.99, "", transform=ax.transAxes, va="top", fontsize=8,
                    bbox=dict(facecolor="white", alpha=0.8, lw=0))

    def draw(i):
        t, x, y, th, pan = tr[i]
        line.set_data(tr[: i + 1, 1], tr[: i + 1, 2])
        disc.center = (x, y)
        a = th + pan
        reach = 1.5
        cone.set_xy([[x, y], [x + reach * math.cos(a + hfov_rad / 2), y + reach * math.sin(a + hfov_rad / 2)],
                     [x + reach * math.cos(a - hfov_rad / 2), y + reach * math.sin(a - hfov_rad / 2)]])
        nose.set_data([x, x + radius_m * math.cos(th)], [y, y + radius_m * math.sin(th)])
        k = int(np.searchsorted(bounds_t, t, side="right")) - 1
        text = result.executed[min(max(k, 0), len(result.executed) - 1)]["text"] if result.executed else ""
        label.set_text(f"t = {t:5.1f} s   {text}")
        if has_camera:
            image.set_data(camera.at(t))
        return line, disc, cone, nose, label

    anim = FuncAnimation(fig, draw, frames=list(idx), blit=False)
    anim.save(path, writer=PillowWriter(fps=fps), dpi=80 if has_camera else None)
    plt.close(fig)
