"""Pictures of a servo run: image trajectories, error decay, commands."""

from __future__ import annotations

import numpy as np

from vgnav.vision.camera import CameraIntrinsics

__all__ = ["plot_free_camera_run"]


def plot_free_camera_run(run, intrinsics: CameraIntrinsics, path, title: str | None = None) -> None:
    """Three panels: the points' image paths (pixels), ``|s - s_d|`` on a log scale, the screw ``T``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_img, ax_err, ax_T) = plt.subplots(1, 3, figsize=(15, 4.6))
    uv = intrinsics.to_pixels(run.image_xy)
    uv_d = intrinsics.to_pixels(run.desired_xy)
    ax_img.add_patch(plt.Rectangle((0, 0), intrinsics.width_px, intrinsics.height_px, fill=False, color="0.3"))
    for i in range(uv.shape[1]):
        (line,) = ax_img.plot(uv[:, i, 0], uv[:, i, 1], lw=1.4)
        ax_img.plot(uv[0, i, 0], uv[0, i, 1], "o", color=line.get_color(), mfc="none")
        ax_img.plot(uv_d[i, 0], uv_d[i, 1], "x", color=line.get_color(), ms=9, mew=2)
    ax_img.set_xlim(-20, intrinsics.width_px + 20)
    ax_img.set_ylim(intrinsics.height_px + 20, -20)  # image v grows downwards
    ax_img.set_aspect("equal")
    ax_img.set_xlabel("u (px)")
    ax_img.set_ylabel("v (px)")
    ax_img.set_title("image: start o, desired x")

    t = np.arange(len(run.error_norms)) * run.dt_s
    ax_err.semilogy(t, run.error_norms)
    ax_err.set_xlabel("time (s)")
    ax_err.set_ylabel("|s - s_d|")
    ax_err.grid(True, which="both", alpha=0.3)
    ax_err.set_title(f"{run.status.value}" + (f" ({run.reason})" if run.reason else "") + f", {run.steps} steps")

    ts = np.arange(len(run.screws)) * run.dt_s
    names = ["vx (m/s)", "vy (m/s)", "vz (m/s)", "wx (rad/s)", "wy (rad/s)", "wz (rad/s)"]
    for j in range(6):
        ax_T.plot(ts, run.screws[:, j], label=names[j], ls="-" if j < 3 else "--")
    ax_T.set_xlabel("time (s)")
    ax_T.set_title("camera screw T")
    ax_T.legend(fontsize=8, ncol=2)
    ax_T.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
