"""Pictures of the relational model: floor, landmarks, places and gateways (the paper's Figs. 6-9)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_places", "plot_place_graph", "place_transitions"]


def plot_places(model, path, title=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(12, 8))
    poly = model.plan.free_space
    for ring in [poly.exterior, *poly.interiors]:
        xy = np.asarray(ring.coords)
        ax.plot(xy[:, 0], xy[:, 1], color="0.2", lw=2)
    cmap = plt.get_cmap("tab20")
    for k, p in enumerate(model.places):
        for g in getattr(p.polygon, "geoms", [p.polygon]):
            if g.geom_type == "Polygon" and not g.is_empty:
                xy = np.asarray(g.exterior.coords)
                ax.fill(xy[:, 0], xy[:, 1], color=cmap(k % 20), alpha=0.12 if p.kind == "wall" else 0.25, lw=0)
    for g in model.gateways:
        for part in getattr(g.polygon, "geoms", [g.polygon]):
            if part.geom_type == "Polygon":
                xy = np.asarray(part.exterior.coords)
                ax.plot(xy[:, 0], xy[:, 1], color="tab:red", lw=0.3, alpha=0.5)
    from vgnav.places.cover import uncovered

    gaps = uncovered(model.plan.free_space.buffer(-model.clearance_m), model.places)
    for k, g in enumerate(getattr(gaps, "geoms", [gaps])):
        if g.geom_type == "Polygon" and not g.is_empty:
            xy = np.asarray(g.exterior.coords)
            ax.fill(xy[:, 0], xy[:, 1], color="red", alpha=0.8, lw=0, label="uncovered" if k == 0 else None)
    for d in model.landmarks.doorways:
        for a, b in d.faces:
            ax.plot([a[0], b[0]], [a[1], b[1]], color="tab:green", lw=3)
        ax.annotate(d.id, d.doorway.midpoint, fontsize=8, color="darkgreen")
    if not gaps.is_empty:
        ax.legend(loc="upper right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_title(title or f"{model.plan.name}: {len(model.places)} places, {len(model.gateways)} gateways, "
                          f"uncovered {model.uncovered_area_m2:.2f} m2")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def place_transitions(G) -> list[tuple[str, str, str, str]]:
    """The place graph seen place to place: ``(from_place, to_place, strategy, landmark)`` for each strategy edge,
    a gateway target standing for each of its places other than the one left (duplicates dropped)."""
    out = set()
    for u, v, d in G.edges(data=True):
        if not d.get("strategy"):
            continue
        to = [q for q in G.nodes[v]["places"] if q != u] if G.nodes[v]["kind"] == "gateway" else [v]
        for q in to:
            out.add((u, q, d["strategy"], d["landmark"]))
    return sorted(out)


def _short(place_id: str) -> str:
    parts = place_id.split(":")  # door:D1:front -> D1 f, wall:W12 -> W12
    return parts[1] + (" " + parts[2][0] + parts[2][len(parts[2].split("#")[0]):] if len(parts) > 2 else "")


_STRATEGY_COLOUR = {"door": "tab:orange", "wall": "tab:blue", "odometry": "0.45"}


def plot_place_graph(G, path, plan=None, title=None):
    """The place graph (the paper's Fig. 10), in two panels.

    Left, over the floor: each place as a node at its anchor (beside its landmark; doors orange, walls
    blue) and each strategy as an arrow from there to the pose it ends in. Right: the graph seen place
    to place (:func:`place_transitions`), laid out as a diagram, door servoing edges thick orange,
    wall following thin blue.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(18, 8), gridspec_kw={"width_ratios": [1.3, 1]})
    places = [(n, d) for n, d in G.nodes(data=True) if d["kind"] == "place"]
    _strategies_on_floor(ax, G, places, plan)
    _place_diagram(bx, G, places)
    fig.suptitle(title or f"place graph: {sum(bool(d.get('strategy')) for *_, d in G.edges(data=True))} strategy edges")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _strategies_on_floor(ax, G, places, plan=None):
    """Over the floor (m): each place (``places``, ``(id, data)``) as a node at its anchor and each strategy edge
    of ``G`` once, as an arrow from there to the pose it ends in (an odometry move from the pose it leaves)."""
    from matplotlib.patches import FancyArrowPatch

    colour = _STRATEGY_COLOUR
    if plan is not None:
        for ring in [plan.free_space.exterior, *plan.free_space.interiors]:
            xy = np.asarray(ring.coords)
            ax.plot(xy[:, 0], xy[:, 1], color="0.6", lw=1.5)
    anchor = {n: np.asarray(d.get("anchor") or d["polygon"].representative_point().coords[0]) for n, d in places}
    drawn = set()
    for u, v, d in G.edges(data=True):
        if not d.get("strategy") or (u, d["text"]) in drawn:
            continue
        drawn.add((u, d["text"]))
        if d["strategy"] == "odometry":  # a short straight move from the pose it leaves
            ax.add_patch(FancyArrowPatch(d["from_position"], d["end"], arrowstyle="-|>", mutation_scale=6,
                                         color=colour["odometry"], lw=0.6, ls=":", alpha=0.8, zorder=3))
            continue
        ax.add_patch(FancyArrowPatch(anchor[u], d["end"], arrowstyle="-|>", mutation_scale=9,
                                     connectionstyle="arc3,rad=0.12", color=colour[d["strategy"]],
                                     lw=1.3 if d["strategy"] == "door" else 0.7, alpha=0.8, zorder=3))
    for n, d in places:
        ax.scatter(*anchor[n], s=36, color=colour.get(d["place_kind"], "0.3"), edgecolor="k", lw=0.5, zorder=4)
        ax.annotate(_short(n), anchor[n], xytext=(3, 3), textcoords="offset points", fontsize=7, zorder=5)
    ax.plot([], [], color="tab:orange", lw=1.3, label="RelPosition(door, side) : Pass(door)")
    ax.plot([], [], color="tab:blue", lw=0.7, label="FollowWall(wall, side) : Stop(corner or end)")
    ax.plot([], [], color="0.45", lw=0.6, ls=":", label="GoTo(x, y): an odometry move between fixes")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_title("strategies: from each place (at its landmark) to the pose they end in")


def _place_diagram(bx, G, places):
    """The graph seen place to place (:func:`place_transitions`) as a diagram (Kamada-Kawai layout): one edge per
    pair of places, door servoing's where there is one (thick), then wall following's and odometry moves' (thin)."""
    import networkx as nx

    colour = _STRATEGY_COLOUR
    moves = place_transitions(G)
    H = nx.DiGraph()
    H.add_nodes_from(n for n, _ in places)
    for u, q, strategy, _ in moves:
        if not H.has_edge(u, q) or strategy == "door":
            H.add_edge(u, q, strategy=strategy)
    pos = nx.kamada_kawai_layout(H.to_undirected()) if H.number_of_edges() else nx.circular_layout(H)
    for strategy, lw, alpha in (("odometry", 0.3, 0.3), ("wall", 0.4, 0.35), ("door", 1.6, 0.9)):
        edges = [(u, q) for u, q, e in H.edges(data=True) if e["strategy"] == strategy]
        nx.draw_networkx_edges(H, pos, edgelist=edges, ax=bx, edge_color=colour[strategy], width=lw, alpha=alpha,
                               arrowsize=7, connectionstyle="arc3,rad=0.1", node_size=120)
    nx.draw_networkx_nodes(H, pos, ax=bx, node_size=120, edgecolors="k", linewidths=0.5,
                           node_color=[colour.get(G.nodes[n]["place_kind"], "0.3") for n in H.nodes])
    nx.draw_networkx_labels(H, pos, {n: _short(n) for n in H.nodes}, ax=bx, font_size=7)
    bx.set_axis_off()
    n_gw = sum(d["kind"] == "gateway" for _, d in G.nodes(data=True))
    bx.set_title(f"place to place: {len(places)} places, {H.number_of_edges()} transitions "
                 f"(through {n_gw} gateways)")
