"""Pictures of the relational model: floor, landmarks, places and gateways (the paper's Figs. 6-9)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_places"]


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
    for d in model.landmarks.doorways:
        for a, b in d.faces:
            ax.plot([a[0], b[0]], [a[1], b[1]], color="tab:green", lw=3)
        ax.annotate(d.id, d.doorway.midpoint, fontsize=8, color="darkgreen")
    ax.set_aspect("equal")
    ax.set_title(title or f"{model.plan.name}: {len(model.places)} places, {len(model.gateways)} gateways, "
                          f"uncovered {model.uncovered_area_m2:.2f} m2")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
