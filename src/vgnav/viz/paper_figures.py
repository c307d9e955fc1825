"""The paper's figures as it lays them out (Figs. 3-10), drawn from what :mod:`vgnav.figures` computes (Figs. 3 and
5, camera views, by :mod:`vgnav.viz.camera_figures`).

Each picture has a fixed size (``FIGURE_SIZES``, inches, at ``DPI``), so a
figure's PNG is always the same number of pixels.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.viz.landmark_plots import (DOOR_COLOURS, WALL_COLOURS, draw_gateways, draw_plan, draw_region, finish,
                                      map_axes, place_name, plot_landmark, wrap)
from vgnav.viz.camera_figures import plot_camera_views
from vgnav.viz.run_plots import _plt, draw_view_cone

__all__ = ["FIGURE_SIZES", "DPI", "plot_figure3", "plot_figure4", "plot_figure5", "plot_figure6", "plot_figure7",
           "plot_figure8", "plot_figure9", "plot_figure10", "node_name"]

DPI = 100
FIGURE_SIZES = {"fig3": (14.0, 6.4), "fig4": (12.0, 8.0), "fig5": (14.0, 6.4), "fig6": (12.0, 8.0),
                "fig7": (12.0, 8.0), "fig8": (12.0, 8.0), "fig9": (16.0, 9.0), "fig10": (16.0, 6.0)}


def plot_figure3(panels, path, title: str):
    """The paper's Fig. 3: the initial and desired views of the wall/floor line (``panels``, two
    :class:`~vgnav.viz.camera_figures.CameraPanel`), side by side."""
    plot_camera_views(panels, path, title, FIGURE_SIZES["fig3"], DPI)


def plot_figure5(panels, path, title: str):
    """The paper's Fig. 5: the initial and desired views of a doorway (``panels``), side by side."""
    plot_camera_views(panels, path, title, FIGURE_SIZES["fig5"], DPI)


def plot_figure4(runs, path, title: str | None = None):
    """The paper's Fig. 4: one panel per run (``runs``: ``(heading_deg, offset_m, episode, scenario)`` in the
    paper's order, -30, -120, 0, -90 deg), the trajectory in millimetres, along the wall from the start and
    across it from the desired line (positive away from the wall), the desired line dashed; axes scaled
    differently, as the paper's."""
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=FIGURE_SIZES["fig4"])
    for ax, (heading, offset, ep, sc) in zip(axes.ravel(), runs):
        tr = ep.trajectory
        x_mm = (tr[:, 1] - sc.start_x_m) * 1000.0
        y_mm = np.array([sc.lateral_error_m(y) for y in tr[:, 2]]) * 1000.0
        ax.axhline(0.0, color="k", ls="--", lw=1.0, label="desired line")
        ax.plot(x_mm, y_mm, color="tab:blue", lw=1.6, label="robot's path")
        ax.plot(x_mm[0], y_mm[0], "o", color="tab:blue", ms=5)
        L = 600.0  # the start heading, 600 mm long in the data (drawn steeper: the axes are scaled differently)
        h = math.radians(heading) * (1 if sc.side == "right" else -1)
        ax.annotate("", (x_mm[0] + L * math.cos(h), y_mm[0] + L * math.sin(h)), (x_mm[0], y_mm[0]),
                    arrowprops=dict(arrowstyle="-|>", color="tab:red", lw=1.4))
        ax.plot([], [], color="tab:red", lw=1.4, label="start heading")
        ax.set_title(f"heading = {heading:g} deg", fontsize=11)
        ax.set_xlim(min(-500.0, float(x_mm.min()) - 200.0), max(10000.0, float(x_mm.max()) + 200.0))
        lim = max(1000.0, 1.1 * float(np.abs(y_mm).max()))
        ax.set_ylim(-lim, lim)
        ax.set_xlabel("along the wall (mm)")
        ax.set_ylabel("from the desired line (mm)")
        ax.grid(True, alpha=0.3)
        ax.text(0.98, 0.04, f"start {offset * 1000:+.0f} mm off the line, the wall {sc.distance_m * 1000:.0f} mm "
                f"below it; {ep.status.value}", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=8, color="0.3")
    axes[0, 0].legend(loc="upper right", fontsize=8)
    fig.suptitle(title or "Fig. 4: wall following from four initial headings (mm)", fontsize=12)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def plot_figure6(model, door_id: str, path, title: str):
    """The paper's Fig. 6: a doorway's places (:func:`~vgnav.viz.landmark_plots.plot_landmark`)."""
    plot_landmark(model, door_id, path, title=title, figsize=FIGURE_SIZES["fig6"], dpi=DPI)


def plot_figure7(model, corner_id: str, path, title: str):
    """The paper's Fig. 7: a corner's approachability region (:func:`~vgnav.viz.landmark_plots.plot_landmark`)."""
    plot_landmark(model, corner_id, path, title=title, figsize=FIGURE_SIZES["fig7"], dpi=DPI)


def _view_of(ax, plan, geoms, points, margin_m=0.8):
    from vgnav.viz.landmark_plots import _view

    _view(ax, plan, geoms, points, margin_m)


def plot_figure8(model, world, result, handovers, labels, path, title: str, hfov_rad: float):
    """The paper's Fig. 8: a run's path over the places its strategies ran from (hatched) and the gateways it
    handed over in (checkered, labelled as in Fig. 9), with the landmarks: doorways' posts, the walls
    followed, the corner reached. ``handovers``: the run's :class:`~vgnav.places.route_gateways.Handover` list."""
    fig, ax, lax = map_axes(FIGURE_SIZES["fig8"], 0.3, title=title)
    draw_plan(ax, model.plan)
    places = {p.id: p for p in model.places}
    gateways = {g.id: g for g in model.gateways}
    geoms = []
    for h in handovers:
        p = places.get(h.place)
        if p is None:
            continue
        side = p.id.split("#")[0].rsplit(":", 1)[-1]
        colour = DOOR_COLOURS.get(side) if p.kind == "door" else WALL_COLOURS.get(side, "tab:blue")
        draw_region(ax, p.polygon, facecolor=colour, alpha=0.3, edgecolor=colour, hatch="//" if p.kind == "door" else
                    "\\\\", lw=1.0, zorder=2, label=f"place {place_name(p.id)}: {h.text}")
        geoms.append(p.polygon)
    for h in handovers:
        g = gateways.get(h.gateway)
        if g is None:
            continue
        draw_region(ax, g.polygon, facecolor="none", edgecolor="k", hatch="++", lw=1.6, zorder=3,
                    label=f"gateway {labels[g.id]}: {place_name(g.places[0])} \N{INTERSECTION} "
                          f"{place_name(g.places[1])}, where {h.text.split(' :')[0]} hands over")
        xy = np.asarray(g.polygon.representative_point().coords[0])
        ax.text(*xy, labels[g.id], fontsize=10, fontweight="bold", ha="center", va="center", zorder=9,
                bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="k", lw=0.6))
    tr = result.trajectory
    for row in tr[:: max(1, len(tr) // 30)]:
        draw_view_cone(ax, row[1], row[2], row[3], row[4], hfov_rad, reach_m=0.6)
    ax.plot(tr[:, 1], tr[:, 2], color="k", lw=1.8, zorder=6, label=f"executed path ({result.path_length_m:.1f} m)")
    ax.plot(tr[0, 1], tr[0, 2], "o", color="tab:green", ms=10, mec="k", zorder=7, label="start")
    ends = np.array([h.pose for h in handovers]).reshape(-1, 2)
    ax.plot(ends[:, 0], ends[:, 1], "s", color="tab:red", ms=7, mec="k", zorder=7, label="where each strategy ended")
    for d in model.landmarks.doorways:
        for a, b in d.faces:
            ax.plot([a[0], b[0]], [a[1], b[1]], "o", color="darkgreen", ms=5, zorder=7)
    walls = {w.id: w for w in model.landmarks.walls}
    corners = {c.id: c for c in model.landmarks.corners}
    points = []
    for h in handovers:
        lm = h.place.split(":")
        if lm[0] == "wall" and f"wall:{lm[1]}" in walls:
            w = walls[f"wall:{lm[1]}"]
            ax.plot([w.start[0], w.end[0]], [w.start[1], w.end[1]], color="tab:blue", lw=5, zorder=5,
                    solid_capstyle="butt", label=f"wall {lm[1]} (followed)")
        if "Stop(corner:" in h.text:
            cid = h.text.split("Stop(")[1].rstrip(")")
            c = corners.get(cid)
            if c is not None:
                ax.plot(*c.point, "*", color="tab:red", ms=18, mec="k", zorder=8, label=f"corner {cid.split(':')[1]}")
                points.append(c.point)
    ax.plot([], [], "o", color="darkgreen", ms=5, label="doorways' posts")
    _view_of(ax, model.plan, geoms, points + [tuple(r[1:3]) for r in tr[:: max(1, len(tr) // 50)]])
    finish(fig, ax, lax, path, DPI, width=44)


def node_name(G, node: str, labels) -> str:
    """A place graph node named by its places: a gateway ``G12: D4 back ∩ W6 right``, a place ``D1 back``."""
    d = G.nodes[node]
    if d["kind"] == "gateway":
        a, b = d["places"]
        return f"{labels.get(node, node)}\n{place_name(a)} \N{INTERSECTION} {place_name(b)}"
    return place_name(node)


def plot_figure9(model, gateway_ids, labels, path, title: str):
    """The paper's Fig. 9: the gateways ``gateway_ids`` (the place graph's nodes Fig. 10 draws) strongly, over
    all the places faintly, each labelled with ``labels`` and its places in the legend."""
    fig, ax, lax = map_axes(FIGURE_SIZES["fig9"], 0.22, title=title)
    draw_plan(ax, model.plan)
    shown = [g for g in model.gateways if g.id in set(gateway_ids)]
    handles = draw_gateways(ax, model, shown, labels, legend_names=True, font_size=9)
    X0, Y0, X1, Y1 = model.plan.free_space.bounds
    ax.set_xlim(X0 - 0.3, X1 + 0.3)
    ax.set_ylim(Y0 - 0.3, Y1 + 0.3)
    ax.fill([], [], color="tab:orange", alpha=0.2, label="doorways' places (faint)")
    ax.fill([], [], color="tab:blue", alpha=0.12, label="walls' places (faint)")
    extra, names = ax.get_legend_handles_labels()
    finish(fig, ax, lax, path, DPI, handles=handles + extra, width=40)


def _layered(R):
    """Positions for the route graph: a column per step along the routes, a row per route (a node the routes
    share between their rows)."""
    return {n: (float(min(k for _, k in d["at"])), -float(np.mean(sorted({r for r, _ in d["at"]}))))
            for n, d in R.nodes(data=True)}


def _route_positions(R, goals):
    """:func:`_layered`'s positions, and one a column to the right of each goal's node (key ``goal:<text>``)."""
    pos = _layered(R)
    for node, text in goals:
        if node in pos:
            gx, gy = pos[node]
            pos[f"goal:{text}"] = (gx + 1.0, gy)
    return pos


def _draw_strategy_edges(ax, R, pos) -> None:
    """``R``'s edges as arrows coloured by strategy (door servoing orange, wall following blue), each strategy's
    task expression written once (one strategy to several gateways: beside its node, between the arrows)."""
    from matplotlib.patches import FancyArrowPatch

    colour = {"door": "tab:orange", "wall": "tab:blue"}
    fans: dict[tuple, list] = {}  # one strategy to several gateways (its end lies in them all): one label
    for u, v, d in R.edges(data=True):
        fans.setdefault((u, d["text"]), []).append(v)
    for (u, text), targets in fans.items():
        c = colour.get(R.edges[u, targets[0]]["strategy"], "0.4")
        x0, y0 = pos[u]
        for v in targets:
            x1, y1 = pos[v]
            ax.add_patch(FancyArrowPatch((x0, y0), (x1, y1), arrowstyle="-|>", mutation_scale=18, color=c, lw=2.2,
                                         shrinkA=40, shrinkB=48, zorder=2))
        if len(targets) > 1:  # beside the node, between the arrows
            at, ha, va = (x0 + 0.25, y0), "left", "center"
        else:
            x1, y1 = pos[targets[0]]
            at, ha, va = (0.5 * (x0 + x1), 0.5 * (y0 + y1) + 0.1), "center", "bottom"
        ax.text(*at, text.replace(" : ", "\n: "), fontsize=9, ha=ha, va=va, color=c, zorder=4,
                bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="none", alpha=0.9))


def _draw_goal_edges(ax, goals, pos) -> None:
    """A dashed arrow from each goal's node to the goal (a box with its text): the last stretch on pose fixes."""
    from matplotlib.patches import FancyArrowPatch

    for node, text in goals:
        key = f"goal:{text}"
        if key not in pos:
            continue
        (x0, y0), (x1, y1) = pos[node], pos[key]
        ax.add_patch(FancyArrowPatch((x0, y0), (x1, y1), arrowstyle="-|>", mutation_scale=16, color="0.4", lw=1.4,
                                     ls="--", shrinkA=48, shrinkB=30, zorder=2))
        ax.text(0.5 * (x0 + x1), 0.5 * (y0 + y1) + 0.1, wrap("last stretch on pose fixes", 16), fontsize=9,
                ha="center", va="bottom", color="0.35")
        ax.text(x1, y1, wrap(text, 14), fontsize=9, ha="center", va="center", zorder=5,
                bbox=dict(boxstyle="round,pad=0.4", facecolor="tab:red", alpha=0.25, edgecolor="k"))


def _draw_route_nodes(ax, G, R, labels, pos) -> None:
    """``R``'s nodes named by their places (:func:`node_name`): places in bold squares, gateways in rounded boxes."""
    for n, d in R.nodes(data=True):
        x, y = pos[n]
        kind = d["kind"]
        face = "#fde7c8" if kind == "place" else "white"
        ax.text(x, y, node_name(G, n, labels), fontsize=10, ha="center", va="center", zorder=5,
                fontweight="bold" if kind == "place" else "normal",
                bbox=dict(boxstyle="round,pad=0.45" if kind == "gateway" else "square,pad=0.45", facecolor=face,
                          edgecolor="k", lw=1.0))


def plot_figure10(G, R, labels, path, title: str, goals=()):
    """The paper's Fig. 10: the route graph ``R`` (:func:`~vgnav.places.route_gateways.route_graph`) as a diagram,
    each node named by its places (:func:`node_name`), each edge labelled with its strategy's task expression;
    door servoing orange, wall following blue. ``goals``: ``(node, text)`` pairs, a dashed edge from a node to a
    goal the plan reaches on a last stretch (its ``text``)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=FIGURE_SIZES["fig10"])
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.92)
    pos = _route_positions(R, goals)
    xs = [p[0] for p in pos.values()]
    ys = [p[1] for p in pos.values()]
    ax.set_xlim(min(xs) - 0.6, max(xs) + 0.6)
    ax.set_ylim(min(ys) - 0.6, max(ys) + 0.4)
    _draw_strategy_edges(ax, R, pos)
    _draw_goal_edges(ax, goals, pos)
    _draw_route_nodes(ax, G, R, labels, pos)
    ax.plot([], [], color="tab:orange", lw=2.2, label="door servoing: RelPosition(door, side) : Pass(door)")
    ax.plot([], [], color="tab:blue", lw=2.2, label="wall following: FollowWall(wall, side) : Stop(corner or end)")
    ax.plot([], [], "s", mfc="#fde7c8", mec="k", ms=10, lw=0, label="a place the robot starts or ends in")
    ax.plot([], [], "o", mfc="white", mec="k", ms=10, lw=0, label="a gateway: G<k> (as in Fig. 9), its two places")
    ax.legend(loc="lower left", fontsize=8, frameon=False, ncol=2)
    ax.set_axis_off()
    fig.suptitle(title, fontsize=11)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
