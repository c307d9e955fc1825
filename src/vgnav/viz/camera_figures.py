"""The paper's camera-view figures (Figs. 3 and 5): two rendered camera images side by side, the initial and the
desired view, with the features detected and recognised in each drawn over it and the desired features ``s_d``.

Each panel (:class:`CameraPanel`) is an image in vgnav's continuous pixels (:mod:`vgnav.vision.camera`: pixel
``i`` spans ``[i, i + 1]``, so a feature at ``u`` is drawn at ``u``), axes in pixels, ``v`` down as in the
image. Over it: every line segment the detector found (thin), the wall/floor lines the recognition named
(thick, green), the doorway posts it named (crosses, ``A`` and ``B``), and the desired line or posts
(dashed magenta line, open magenta circles). One legend below both panels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.viz.run_plots import _plt

__all__ = ["CameraPanel", "plot_camera_views"]

SEGMENT_COLOUR = "#00c8ff"
LINE_COLOUR = "#28dc28"
POST_COLOUR = "#ff2020"
DESIRED_COLOUR = "#ff30ff"


@dataclass(frozen=True)
class CameraPanel:
    """One camera view: ``title``; ``image`` (H, W, 3 uint8); ``segments`` (N, 4: ``u0, v0, u1, v1`` px), the
    detector's on the whole image; ``measurement``, the recognition's
    (:class:`~vgnav.interfaces.Measurement`: its ``lines`` and ``points`` drawn); ``desired_line_uv`` (2, 2 px:
    the visible ends of the desired line) and/or ``desired_points_uv`` (K, 2 px), drawn dashed / as open circles;
    ``note``, a line of text under the image."""

    title: str
    image: np.ndarray
    segments: np.ndarray
    measurement: object
    desired_line_uv: np.ndarray | None = None
    desired_points_uv: np.ndarray | None = None
    note: str = ""


def _draw_detected(ax, panel: CameraPanel) -> None:
    """The detector's segments, the recognised lines (with their ids) and posts (``A``, ``B``)."""
    for k, (u0, v0, u1, v1) in enumerate(panel.segments):
        ax.plot([u0, u1], [v0, v1], color=SEGMENT_COLOUR, lw=1.0, zorder=3,
                label="line segments detected" if k == 0 else None)
    for ln in panel.measurement.lines:
        (u0, v0), (u1, v1) = ln.ends_uv
        ax.plot([u0, u1], [v0, v1], color=LINE_COLOUR, lw=3.5, alpha=0.85, solid_capstyle="round", zorder=4,
                label=f"wall/floor line recognised ({ln.landmark_id})")
    for p in panel.measurement.points:
        ax.plot(*p.uv, "x", color=POST_COLOUR, ms=12, mew=2.5, zorder=6,
                label=f"door posts recognised ({p.landmark_id})" if p.index == 0 else None)
        ax.annotate("AB"[p.index], p.uv, xytext=(6, -10), textcoords="offset points", color=POST_COLOUR,
                    fontsize=11, fontweight="bold", zorder=7)


def _draw_desired(ax, panel: CameraPanel) -> None:
    """The desired features ``s_d``: the line dashed, the points as open circles."""
    if panel.desired_line_uv is not None:
        (u0, v0), (u1, v1) = panel.desired_line_uv
        ax.plot([u0, u1], [v0, v1], color=DESIRED_COLOUR, lw=2.0, ls=(0, (6, 4)), zorder=5,
                label="desired line s_d (projected from the desired pose)")
    if panel.desired_points_uv is not None:
        P = np.asarray(panel.desired_points_uv, float)
        ax.plot(P[:, 0], P[:, 1], "o", mfc="none", mec=DESIRED_COLOUR, ms=16, mew=2.0, zorder=5,
                label="desired post images s_d (projected from the setpoint)")
        for k, uv in enumerate(P[:2]):
            ax.annotate(f"${'AB'[k]}_d$", uv, xytext=(-22, 10), textcoords="offset points", color=DESIRED_COLOUR,
                        fontsize=11, fontweight="bold", zorder=7)


def _draw_panel(ax, panel: CameraPanel) -> None:
    H, W = panel.image.shape[:2]
    ax.imshow(panel.image, extent=(0, W, H, 0), interpolation="nearest", zorder=1)
    _draw_detected(ax, panel)
    _draw_desired(ax, panel)
    ax.set_xlim(0, W)
    ax.set_ylim(H, 0)
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.set_xticks(np.arange(0, W + 1, 80))
    ax.set_yticks(np.arange(0, H + 1, 80))
    ax.set_title(panel.title, fontsize=11)
    if panel.note:
        ax.text(0.5, -0.14, panel.note, transform=ax.transAxes, ha="center", va="top", fontsize=9, color="0.2")


def plot_camera_views(panels, path, title: str, figsize, dpi: int) -> None:
    """``panels`` (:class:`CameraPanel`, left to right) side by side under ``title``, one legend of everything
    drawn below them, written to ``path`` (``figsize`` inches at ``dpi``)."""
    plt = _plt()
    fig, axes = plt.subplots(1, len(panels), figsize=figsize)
    fig.subplots_adjust(left=0.05, right=0.99, top=0.88, bottom=0.235, wspace=0.12)
    for ax, panel in zip(np.atleast_1d(axes), panels):
        _draw_panel(ax, panel)
    seen = {}  # each label once, from the first panel that draws it
    for ax in np.atleast_1d(axes):
        for h, label in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(label, h)
    fig.legend(list(seen.values()), list(seen), loc="lower center", ncol=2, fontsize=9, frameon=False,
               bbox_to_anchor=(0.5, 0.0))
    fig.suptitle(title, fontsize=12)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
