"""One landmark's places on the floor plan (the paper's Figs. 6 and 7), and the gateways (Fig. 9).

The data come from :mod:`vgnav.places.landmark_places` (what bounds a
doorway's or a wall's places) and the place model's gateways; here they are
only drawn. Lengths in metres on both axes, aspect equal.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.viz.run_plots import _plt

__all__ = ["LANDMARK_FIGSIZE", "GATEWAYS_FIGSIZE", "DPI", "place_name", "gateway_labels", "label_points",
           "draw_plan", "draw_region", "draw_door_view", "draw_wall_view", "draw_corner_view", "plot_landmark",
           "draw_gateways", "plot_gateways", "map_axes", "fill_axes", "finish", "wrap"]

LANDMARK_FIGSIZE = (12.0, 8.0)  # inches: the picture of `vgnav places MAP --landmark ID --plot FILE`
GATEWAYS_FIGSIZE = (16.0, 9.0)  # ... and of `--gateways`
DPI = 100

DOOR_COLOURS = {"front": "tab:orange", "back": "tab:purple"}
WALL_COLOURS = {"right": "tab:blue", "left": "tab:cyan"}
HATCHES = {"front": "//", "back": "\\\\", "right": "//", "left": "\\\\"}


def place_name(place_id: str) -> str:
    """A place id without its kind: ``door:D1:front`` -> ``D1 front``, ``wall:W12:right#2`` -> ``W12 right#2``."""
    parts = place_id.split(":")
    return " ".join(parts[1:]) if len(parts) > 1 else place_id


def gateway_labels(gateways) -> dict[str, str]:
    """``G1``, ``G2``, ... for the gateways in their order (that of ``vgnav places MAP --json``)."""
    return {g.id: f"G{k}" for k, g in enumerate(gateways, 1)}


def _polygons(geom):
    return [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon" and not g.is_empty]


def label_points(polygons, min_separation_m: float, candidates: int = 40) -> list[np.ndarray]:
    """A point inside each polygon for its label, chosen greedily (smallest polygon first) among its pole of
    inaccessibility and about ``candidates`` grid points of it: the one farthest from the labels already
    placed, the pole whenever it is at least ``min_separation_m`` from all of them."""
    from shapely.ops import polylabel

    from vgnav.places.graph import place_samples

    out: list[np.ndarray | None] = [None] * len(polygons)
    placed: list[np.ndarray] = []
    for k in sorted(range(len(polygons)), key=lambda i: polygons[i].area):
        poly = max(_polygons(polygons[k]) or [polygons[k]], key=lambda g: g.area)
        if poly.is_empty:
            out[k] = np.zeros(2)
            continue
        pole = np.asarray(polylabel(poly, 0.01).coords[0]) if poly.geom_type == "Polygon" else \
            np.asarray(poly.representative_point().coords[0])
        options = np.vstack([pole, place_samples(poly, candidates)])
        if placed:
            gap = np.min(np.linalg.norm(options[:, None, :] - np.asarray(placed)[None, :, :], axis=2), axis=1)
            best = 0 if gap[0] >= min_separation_m else int(np.argmax(gap))
        else:
            best = 0
        out[k] = options[best]
        placed.append(options[best])
    return out


def _path(geom):
    """A matplotlib Path of ``geom``'s polygons, holes included."""
    from matplotlib.path import Path

    verts, codes = [], []
    for g in _polygons(geom):
        for ring in [g.exterior, *g.interiors]:
            xy = np.asarray(ring.coords)
            verts.append(xy)
            codes += [Path.MOVETO] + [Path.LINETO] * (len(xy) - 2) + [Path.CLOSEPOLY]
    return Path(np.concatenate(verts), codes) if verts else None


def draw_region(ax, geom, label=None, **style):
    """Fill ``geom`` (a Polygon or MultiPolygon, holes kept) with ``style`` (PathPatch keywords)."""
    from matplotlib.patches import PathPatch

    path = _path(geom)
    if path is None:
        return None
    patch = PathPatch(path, label=label, **style)
    ax.add_patch(patch)
    return patch


def draw_plan(ax, plan, walls_lw: float = 1.8):
    """The floor plan: its outline and obstacles (filled grey); axes in metres, aspect equal."""
    poly = plan.free_space
    for ring in [poly.exterior, *poly.interiors]:
        xy = np.asarray(ring.coords)
        ax.plot(xy[:, 0], xy[:, 1], color="0.15", lw=walls_lw, zorder=4)
    for ring in poly.interiors:
        xy = np.asarray(ring.coords)
        ax.fill(xy[:, 0], xy[:, 1], color="0.65", zorder=3)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def _view(ax, plan, geoms, points=(), margin_m: float = 0.6, min_span_m: float = 4.0):
    """Limit the axes to ``geoms`` and ``points`` plus ``margin_m`` (at least ``min_span_m`` across), within the
    floor plan's bounds plus the margin."""
    xs, ys = [], []
    for g in geoms:
        if g is not None and not g.is_empty:
            x0, y0, x1, y1 = g.bounds
            xs += [x0, x1]
            ys += [y0, y1]
    for p in points:
        if p is not None:
            xs.append(float(p[0]))
            ys.append(float(p[1]))
    X0, Y0, X1, Y1 = plan.free_space.bounds
    if not xs:
        xs, ys = [X0, X1], [Y0, Y1]
    for v in (xs, ys):  # at least min_span_m across, so a short wall's surroundings show
        c, half = 0.5 * (min(v) + max(v)), 0.5 * max(max(v) - min(v), min_span_m - 2 * margin_m)
        v += [c - half, c + half]
    ax.set_xlim(max(min(xs) - margin_m, X0 - margin_m), min(max(xs) + margin_m, X1 + margin_m))
    ax.set_ylim(max(min(ys) - margin_m, Y0 - margin_m), min(max(ys) + margin_m, Y1 + margin_m))


def _text(ax, xy, text, **kw):
    style = dict(fontsize=9, ha="center", va="center", zorder=8, clip_on=True,
                 bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="none", alpha=0.85))
    style.update(kw)
    return ax.text(float(xy[0]), float(xy[1]), text, **style)


def _lens(a, b, r: float, n: int = 720) -> np.ndarray:
    """The boundary of the points within ``r`` of both ``a`` and ``b`` (the range limit of a pair of posts)."""
    from shapely.geometry import Point

    lens = Point(a).buffer(r, 256).intersection(Point(b).buffer(r, 256))
    return np.asarray(lens.exterior.coords) if not lens.is_empty else np.zeros((0, 2))


def draw_door_view(ax, view, plan, zoom_m: float | None = None):
    """A doorway's places on both sides (the paper's Fig. 6): where both posts are in sight (grey), each side's
    place (hatched), the far and near horopters with their angles, the range and near limits round the posts,
    the field of view at the near horopter (the posts at the image's edges), the posts and the setpoints."""
    for s in view.sides:
        _door_side(ax, view, s)
    _door_posts(ax, view)
    a, b = view.sides[0].post_a, view.sides[0].post_b
    geoms = [p.polygon for s in view.sides for p in s.places]
    if zoom_m is None:
        _view(ax, plan, geoms, [s.far.apex for s in view.sides] + [s.setpoint for s in view.sides], margin_m=0.8)
    else:  # the doorway close up
        m = 0.5 * (a + b)
        ax.set_xlim(m[0] - zoom_m, m[0] + zoom_m)
        ax.set_ylim(m[1] - zoom_m, m[1] + zoom_m)
    fill_axes(ax)
    _door_range_limits(ax, view)


def _door_side(ax, view, s):
    """One side ``s`` of a doorway's view: where both posts are in sight, its places, its far and near horopters
    (:func:`_door_horopters`), the field of view (``view.hfov_rad``) at the near horopter's apex with the posts at
    its edges, the near limit (``view.near_m``) round each post, and its setpoint (m). The legend's labels go with
    the front side."""
    deg = math.degrees
    colour = DOOR_COLOURS[s.side]
    draw_region(ax, s.seen, facecolor="0.55", alpha=0.16, edgecolor="none", zorder=1,
                label="both posts in sight" if s.side == "front" else None)
    for k, p in enumerate(s.places):
        draw_region(ax, p.polygon, facecolor=colour, alpha=0.35, edgecolor=colour, hatch=HATCHES[s.side], lw=1.2,
                    zorder=2, label=f"place {place_name(p.id)} ({p.polygon.area:.1f} m2)")
    _door_horopters(ax, s)
    # the field of view at the near horopter's apex: the posts at its edges
    apex, to_door = s.near.apex, -s.normal
    reach = float(np.linalg.norm(apex - s.post_a)) * 1.15
    c = math.atan2(to_door[1], to_door[0])
    wedge = np.array([apex, apex + reach * np.array([math.cos(c + view.hfov_rad / 2), math.sin(c + view.hfov_rad / 2)]),
                      apex + reach * np.array([math.cos(c - view.hfov_rad / 2), math.sin(c - view.hfov_rad / 2)])])
    ax.fill(wedge[:, 0], wedge[:, 1], color="tab:green", alpha=0.12, lw=0, zorder=3,
            label=f"field of view {deg(view.hfov_rad):.0f} deg at the near horopter" if s.side == "front" else None)
    ax.plot(*apex, "o", color="darkgreen", ms=4, zorder=6)
    if view.near_m > 0:
        t = np.linspace(0, 2 * math.pi, 90)
        for q in (s.post_a, s.post_b):
            ax.plot(q[0] + view.near_m * np.cos(t), q[1] + view.near_m * np.sin(t), ":", color="tab:brown",
                    lw=1.0, zorder=5)
    if s.setpoint is not None:
        ax.plot(*s.setpoint, "X", color="tab:red", ms=9, mec="white", zorder=7,
                label=(f"setpoints (posts seen under {deg(view.setpoint_angle_rad):.0f} deg)"
                       if s.side == "front" else None))


def _door_horopters(ax, s):
    """A doorway side's far horopter (the posts seen under the least angle, red dashed) and near one (the posts
    filling the field of view, green), each with its angle (deg) written beside the arc, off the axis."""
    deg = math.degrees
    for h, style, name in ((s.far, "--", "far"), (s.near, "-", "near")):
        ax.plot(h.arc[:, 0], h.arc[:, 1], style, color="tab:red" if name == "far" else "tab:green", lw=1.4,
                zorder=5, label=(f"horopter {deg(h.angle_rad):.0f} deg: the posts seen under the least angle"
                                 if name == "far" else
                                 f"horopter {deg(h.angle_rad):.0f} deg: the posts fill the field of view")
                if s.side == "front" else None)
        q = h.arc[int(0.3 * (len(h.arc) - 1))]  # beside the arc, off the axis (the setpoint is on it)
        out = (q - h.centre) / np.linalg.norm(q - h.centre)
        _text(ax, q + 0.22 * out, f"{deg(h.angle_rad):.0f}\N{DEGREE SIGN}",
              color="tab:red" if name == "far" else "darkgreen", fontsize=10, fontweight="bold")


def _door_posts(ax, view):
    """A doorway's posts (each side's: the corners of the wall's face on that side), each side's name beside its
    face, the doorway's id, and the legend's entries for the posts and the near limit."""
    a, b = view.sides[0].post_a, view.sides[0].post_b
    for s in view.sides:  # each side's posts: the corners of the wall's face on that side
        for q in (s.post_a, s.post_b):
            ax.plot(*q, "o", color="darkgreen", ms=8, mec="k", zorder=7)
    for s in view.sides:
        mid = 0.5 * (s.post_a + s.post_b)
        _text(ax, mid + 0.45 * s.normal, s.side, fontsize=8, color=DOOR_COLOURS[s.side])
    if view.near_m > 0:
        ax.plot([], [], ":", color="tab:brown", label=f"near limit {view.near_m:.2f} m round each post")
    _text(ax, 0.5 * (a + b) + 0.25 * np.array([1.0, 1.0]) * 0, view.id.split(":")[1], fontsize=11, fontweight="bold",
          color="darkgreen")
    ax.plot([], [], "o", color="darkgreen", mec="k", label="posts A, B of each side's face of the wall")


def _door_range_limits(ax, view):
    """The range limit on each side of a doorway: where both posts are within ``view.range_m`` (m) of the eye
    (:func:`_lens`), dotted, and its legend entry (noting when no part of it falls within the picture)."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    shown = False
    for s in view.sides:  # the range limit: where both posts are within range, on each side
        lens = _lens(s.post_a, s.post_b, view.range_m)
        if len(lens):
            on_side = (lens - 0.5 * (s.post_a + s.post_b)) @ s.normal > 0
            shown |= bool(np.any(on_side & (lens[:, 0] > x0) & (lens[:, 0] < x1) & (lens[:, 1] > y0) & (lens[:, 1] < y1)))
            lens = np.where(on_side[:, None], lens, np.nan)
            ax.plot(lens[:, 0], lens[:, 1], ":", color="0.25", lw=1.3, zorder=5)
    ax.plot([], [], ":", color="0.25", lw=1.3, label=f"range {view.range_m:g} m: both posts within it"
            + ("" if shown else " (beyond this picture: the far horopter binds first)"))


def _arrow(ax, a, b, colour, lw=2.0, label=None, style="-|>", ls="-"):
    from matplotlib.patches import FancyArrowPatch

    ax.add_patch(FancyArrowPatch(tuple(a), tuple(b), arrowstyle=style, mutation_scale=16, color=colour, lw=lw, ls=ls,
                                 zorder=6, label=label))


def _approach(ax, run, colour):
    """From a pose of the run's place: the way wall following takes to its line (at ``approach_rad``) and along
    it to the stop point."""
    from vgnav.places.planning import wall_entry

    if run.stop is None or not run.places:
        return
    place = max(run.places, key=lambda p: p.polygon.area).polygon
    p = np.asarray(place.representative_point().coords[0])
    entry = wall_entry(p, run.stop, run.along, run.approach_rad)
    if (entry - run.stop) @ run.along > 0:  # joins past the stop point: head for the stop point
        entry = run.stop
    ax.plot(*p, "o", color=colour, ms=6, mec="k", zorder=7)
    _arrow(ax, p, entry, colour, lw=1.2, ls="--", style="-")
    _arrow(ax, entry, run.stop, colour, lw=1.2, ls="--")


def _run_line(ax, run, colour, label, shift_m: float = 0.0):
    """The line a run follows, as an arrow to its stop point (a square); ``shift_m`` moves the arrow off the
    line to its right, so that the two ways along one wall can both be seen."""
    if run.line is None:
        return
    right = np.array([run.along[1], -run.along[0]]) * shift_m
    _arrow(ax, run.line[0] + right, run.line[1] + right, colour, lw=2.2, label=label)
    ax.plot(*run.stop, "s", color=colour, ms=7, mec="k", zorder=7)


def draw_wall_view(ax, view, plan):
    """A wall's band and places: the stretch of wall they are built on (thick), the band where some piece of its
    wall/floor line is seen well enough to lock on (light), each travel direction's place (hatched) and the line
    followed to its stop point."""
    if view.band.is_empty:
        ax.plot([], [], lw=0, label="no band: nowhere is enough of its wall/floor line seen to lock on"
                + (" (the wall is shorter than the least piece, "
                   f"{view.min_length_m:g} m)" if np.linalg.norm(view.end - view.start) < view.min_length_m else ""))
    draw_region(ax, view.band, facecolor="tab:blue", alpha=0.12, edgecolor="tab:blue", lw=0.6, zorder=1,
                label=f"band: >= {view.min_length_m:g} m of its wall/floor line seen to lock on ({view.band.area:.1f} m2)")
    for run in view.runs:
        colour = WALL_COLOURS[run.side]
        for p in run.places:
            draw_region(ax, p.polygon, facecolor=colour, alpha=0.3, edgecolor=colour, hatch=HATCHES[run.side], lw=1.0,
                        zorder=2, label=f"place {place_name(p.id)} ({p.polygon.area:.1f} m2): room to run {run.side}")
        _run_line(ax, run, colour, f"FollowWall({view.id}, {run.side}): {run.distance_m:.2f} m off the wall, to "
                  "its stop point (square)" if run.line is not None else None, shift_m=0.08)
        if run.line is None:
            ax.plot([], [], color=colour, label=f"{run.side}: no clear stop point, not followed that way")
    ax.plot(*np.array([view.start, view.end]).T, color="tab:blue", lw=5, solid_capstyle="butt", zorder=5,
            label=f"{view.id.split(':')[1]}: the stretch of wall ({np.linalg.norm(view.end - view.start):.2f} m)")
    ax.plot(*view.start, "o", color="tab:blue", ms=6, zorder=6)
    mid = 0.5 * (view.start + view.end)
    d = (view.end - view.start) / np.linalg.norm(view.end - view.start)
    _text(ax, mid + 0.35 * np.array([-d[1], d[0]]), view.id.split(":")[1], fontsize=11, fontweight="bold",
          color="tab:blue")
    _text(ax, view.start - 0.3 * d, "start", fontsize=7, color="tab:blue")
    _text(ax, view.end + 0.3 * d, "end", fontsize=7, color="tab:blue")
    geoms = [view.band] + [p.polygon for r in view.runs for p in r.places]
    _view(ax, plan, geoms, [view.start, view.end], margin_m=0.8)


def draw_corner_view(ax, view, plan):
    """A corner's approachability region (the paper's Fig. 7): the two walls leading to it (thick), their bands
    (light), the place of following each towards the corner (hatched), the lines followed to the stop points
    before it and, from a pose of each place, the way the strategy takes (dashed: onto its line at the approach
    angle, then along it)."""
    name = view.id.split(":")[1]
    for band, run, seg in zip(view.bands, view.approaches, view.walls):
        colour = WALL_COLOURS[run.side]
        draw_region(ax, band, facecolor=colour, alpha=0.08, edgecolor=colour, lw=0.5, zorder=1)
        for p in run.places:
            draw_region(ax, p.polygon, facecolor=colour, alpha=0.3, edgecolor=colour, hatch=HATCHES[run.side], lw=1.0,
                        zorder=2, label=f"place {place_name(p.id)} ({p.polygon.area:.1f} m2): {run.wall.split(':')[1]}"
                                        f" followed towards {name}")
        if not run.places:
            ax.plot([], [], color=colour, lw=0, label=f"{place_name(run.wall)} {run.side}: no place (nowhere it is "
                    "taken up with room to run towards the corner)")
        _run_line(ax, run, colour, f"FollowWall({run.wall}, {run.side}) : Stop({view.id})")
        _approach(ax, run, colour)
        ax.plot(*seg.T, color=colour, lw=5, solid_capstyle="butt", zorder=5)
        m = seg.mean(axis=0)
        d = (seg[1] - seg[0]) / np.linalg.norm(seg[1] - seg[0])
        _text(ax, m - 0.25 * np.array([-d[1], d[0]]), run.wall.split(":")[1], fontsize=10, fontweight="bold",
              color=colour)
    ax.plot([], [], "--", color="0.3", lw=1.2, label="from a pose of each place: the way wall following takes, onto "
            f"its line at {math.degrees(view.approaches[0].approach_rad):.0f} deg, then along it")
    ax.fill([], [], color="tab:blue", alpha=0.12, label="the walls' whole bands, both travel directions")
    ax.plot(*view.point, "*", color="tab:red", ms=18, mec="k", zorder=8, label=f"corner {name}")
    _text(ax, view.point + 0.35 * (view.point - np.mean([s.mean(axis=0) for s in view.walls], axis=0)) /
          max(1e-9, np.linalg.norm(view.point - np.mean([s.mean(axis=0) for s in view.walls], axis=0))),
          name, fontsize=11, fontweight="bold", color="tab:red")
    geoms = [p.polygon for r in view.approaches for p in r.places]
    _view(ax, plan, geoms, [view.point], margin_m=0.8)


def map_axes(figsize, legend_width: float = 0.3, title: str | None = None):
    """A figure of ``figsize`` with the map's axes on the left and an axes for the legend (no frame) on the
    right, ``legend_width`` of the width; fixed margins, so the picture's size is ``figsize`` times the dpi."""
    plt = _plt()
    fig = plt.figure(figsize=figsize)
    top = 0.93 if title else 0.97
    ax = fig.add_axes([0.06, 0.07, 0.92 - legend_width - 0.06, top - 0.07])
    lax = fig.add_axes([0.95 - legend_width, 0.07, legend_width + 0.04, top - 0.07])
    lax.set_axis_off()
    if title:
        fig.suptitle(title, fontsize=11, y=0.985)
    return fig, ax, lax


def wrap(text: str, width: int = 48) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) or text


def fill_axes(ax):
    """Widen the x or the y limits about their middle so that the data, at equal aspect, fill the axes' box."""
    fig = ax.figure
    pos = ax.get_position(original=True)
    box = (pos.width * fig.get_figwidth()) / (pos.height * fig.get_figheight())
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    w, h = x1 - x0, y1 - y0
    if w / h < box:
        c, w = 0.5 * (x0 + x1), h * box
        ax.set_xlim(c - w / 2, c + w / 2)
    else:
        c, h = 0.5 * (y0 + y1), w / box
        ax.set_ylim(c - h / 2, c + h / 2)


def finish(fig, ax, lax, path, dpi: int = DPI, handles=None, width: int = 48, fontsize: float = 8):
    """The legend of ``ax`` (or ``handles``) in ``lax``, labels wrapped at ``width`` characters; the map filling
    its axes; written to ``path``."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    else:
        labels = [h.get_label() for h in handles]
    if handles:
        lax.legend(handles, [wrap(t, width) for t in labels], loc="upper left", fontsize=fontsize, frameon=False,
                   borderaxespad=0.0, labelspacing=0.8)
    fill_axes(ax)
    fig.savefig(path, dpi=dpi)
    _plt().close(fig)


def plot_landmark(model, landmark_id: str, path, title: str | None = None, figsize=LANDMARK_FIGSIZE, dpi: int = DPI):
    """One landmark's places alone on the floor plan, written to ``path``: a doorway's (:func:`draw_door_view`),
    a wall's (:func:`draw_wall_view`) or a corner's (:func:`draw_corner_view`)."""
    from vgnav.places.landmark_places import corner_view, door_view, wall_view

    kind = landmark_id.split(":", 1)[0]
    what = {"door": "its places on both sides, bounded by two horopters, the range and the posts' visibility",
            "wall": "its band and its two places, one per travel direction",
            "corner": "approached by following either wall that leads to it"}[kind]
    fig, ax, lax = map_axes(figsize, title=title or f"{model.plan.name}: {landmark_id}, {what}")
    draw_plan(ax, model.plan)
    if kind == "door":
        view = door_view(model, landmark_id)
        draw_door_view(ax, view, model.plan)
        zoom = fig.add_axes([0.66, 0.07, 0.3, 0.4])  # the doorway close up, below the legend
        draw_plan(zoom, model.plan)
        draw_door_view(zoom, view, model.plan, zoom_m=max(1.2, 1.6 * view.sides[0].near.radius_m))
        zoom.set_xlabel("")
        zoom.set_ylabel("")
        zoom.tick_params(labelsize=7)
        zoom.set_title(f"{landmark_id.split(':')[1]} close up", fontsize=8)
    elif kind == "wall":
        draw_wall_view(ax, wall_view(model, landmark_id), model.plan)
    else:
        draw_corner_view(ax, corner_view(model, landmark_id), model.plan)
    finish(fig, ax, lax, path, dpi)


def draw_gateways(ax, model, gateways=None, labels=None, legend_names: bool = False, font_size: float = 7.0):
    """The places faintly (doors orange, walls blue) and ``gateways`` (default all the model's) strongly, each
    filled, outlined and labelled with ``labels`` (default :func:`gateway_labels` of all the model's); with
    ``legend_names`` each label's places go in the legend."""
    from matplotlib.patches import Patch

    labels = labels or gateway_labels(model.gateways)
    gateways = list(model.gateways if gateways is None else gateways)
    for p in model.places:
        draw_region(ax, p.polygon, facecolor="tab:orange" if p.kind == "door" else "tab:blue",
                    alpha=0.05 if p.kind == "wall" else 0.1, edgecolor="none", zorder=1)
    cmap = _plt().get_cmap("tab10")
    handles = []
    few = len(gateways) <= 30
    order = sorted(range(len(gateways)), key=lambda k: -gateways[k].polygon.area)  # the small ones on top
    for k in order:
        g, colour = gateways[k], cmap(k % 10)
        draw_region(ax, g.polygon, facecolor=colour, alpha=0.3 if few else 0.1, edgecolor=colour, lw=0,
                    hatch="++" if few else None, zorder=2)
        draw_region(ax, g.polygon, facecolor="none", edgecolor=colour, lw=1.4 if few else 0.8, zorder=2)
    for k, g in enumerate(gateways):
        colour = cmap(k % 10)
        if legend_names:
            handles.append(Patch(facecolor=colour, alpha=0.5, hatch="++", edgecolor=colour,
                                 label=f"{labels[g.id]}: {place_name(g.places[0])} \N{INTERSECTION} "
                                       f"{place_name(g.places[1])} ({g.polygon.area:.1f} m2)"))
    x0, y0, x1, y1 = model.plan.free_space.bounds
    points = label_points([g.polygon for g in gateways], 0.012 * max(x1 - x0, y1 - y0) * font_size / 7.0 * 2.5)
    for k, (g, xy) in enumerate(zip(gateways, points)):
        _text(ax, xy, labels[g.id], fontsize=font_size, color="k", fontweight="bold",
              bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor=cmap(k % 10), lw=1.0, alpha=0.85))
    for d in model.landmarks.doorways:
        for a, b in d.faces:
            ax.plot([a[0], b[0]], [a[1], b[1]], color="tab:green", lw=3, zorder=5)
    return handles


def plot_gateways(model, path, title: str | None = None, figsize=GATEWAYS_FIGSIZE, dpi: int = DPI):
    """Every gateway of ``model`` (the paper's Fig. 9: where one strategy hands over to the next), labelled
    ``G1``... in the order ``vgnav places MAP --json`` lists them, over the places drawn faintly; the legend
    names each one's places when there are few enough to read (at most 30)."""
    few = len(model.gateways) <= 30
    fig, ax, lax = map_axes(figsize, 0.22 if few else 0.0001, title=title or (
        f"{model.plan.name}: {len(model.gateways)} gateways (overlaps of two landmarks' places: where one strategy "
        "hands over to the next) over the places (faint)"))
    draw_plan(ax, model.plan)
    handles = draw_gateways(ax, model, legend_names=few, font_size=8 if few else 6)
    X0, Y0, X1, Y1 = model.plan.free_space.bounds
    ax.set_xlim(X0 - 0.3, X1 + 0.3)
    ax.set_ylim(Y0 - 0.3, Y1 + 0.3)
    finish(fig, ax, lax, path, dpi, handles=handles)
