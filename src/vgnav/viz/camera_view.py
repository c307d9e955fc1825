"""What the rendered camera saw: its images with the detected and recognised features drawn over them.

:func:`draw_features` marks a frame: every detected line segment thin (cyan), each wall/floor line
recognised as a landmark thick (green, with its id), each door post's floor contact (red cross, with the
doorway's id), and the landmarks looked for and not named with the reason (``not_found``, ``ambiguous``).
:class:`CameraLog` keeps marked thumbnails at a stride in time for the run's GIF; :class:`FrameWriter`
writes every camera image as a PNG. Both are observers a :class:`~vgnav.perception.recognition.Recognition`
calls each frame.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["draw_features", "CameraLog", "FrameWriter", "observers"]


def draw_features(image: np.ndarray, m) -> np.ndarray:
    """A copy of ``image`` (RGB uint8) with measurement ``m``'s segments, lines, posts and misses drawn on it."""
    import cv2

    out = np.ascontiguousarray(image.copy())
    scale = max(1, out.shape[1] // 320)
    if m.segments is not None:
        for u0, v0, u1, v1 in m.segments:
            cv2.line(out, (int(u0), int(v0)), (int(u1), int(v1)), (0, 200, 255), 1, cv2.LINE_AA)
    for ln in m.lines:
        (u0, v0), (u1, v1) = ln.ends_uv
        cv2.line(out, (int(u0), int(v0)), (int(u1), int(v1)), (40, 220, 40), 2 * scale, cv2.LINE_AA)
        cv2.putText(out, ln.landmark_id, (int((u0 + u1) / 2), int((v0 + v1) / 2) - 4), cv2.FONT_HERSHEY_SIMPLEX,
                    0.35 * scale, (20, 120, 20), 1, cv2.LINE_AA)
    for p in m.points:
        u, v = int(p.uv[0]), int(p.uv[1])
        cv2.drawMarker(out, (u, v), (230, 30, 30), cv2.MARKER_CROSS, 10 * scale, 2)
        if p.index == 0:
            cv2.putText(out, p.landmark_id, (u + 4, v - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.35 * scale, (200, 20, 20), 1,
                        cv2.LINE_AA)
    for k, (lid, why) in enumerate(m.missing[:4]):
        cv2.putText(out, f"{lid}: {why}", (4, out.shape[0] - 6 - 12 * scale * k), cv2.FONT_HERSHEY_SIMPLEX,
                    0.35 * scale, (255, 255, 255), 1, cv2.LINE_AA)
    return out


class CameraLog:
    """Marked thumbnails (``width_px`` wide) of the camera's frames, one every ``every_s`` of simulated time,
    smoothed a little for display (sensor noise makes a GIF large)."""

    def __init__(self, every_s: float = 0.25, width_px: int = 240):
        self.every_s, self.width_px = every_s, width_px
        self.times: list[float] = []
        self.images: list[np.ndarray] = []

    def __call__(self, t_s: float, image: np.ndarray, m) -> None:
        if self.times and t_s - self.times[-1] < self.every_s - 1e-9:
            return
        import cv2

        small = cv2.GaussianBlur(image, (0, 0), 1.0)
        marked = draw_features(small, m)
        if marked.shape[1] > self.width_px:
            h = round(marked.shape[0] * self.width_px / marked.shape[1])
            marked = cv2.resize(marked, (self.width_px, h), interpolation=cv2.INTER_AREA)
        self.times.append(float(t_s))
        self.images.append(marked)

    def at(self, t_s: float) -> np.ndarray | None:
        """The thumbnail nearest ``t_s`` (None when none was kept)."""
        if not self.times:
            return None
        k = int(np.argmin(np.abs(np.asarray(self.times) - t_s)))
        return self.images[k]


class FrameWriter:
    """Writes each camera image to ``folder`` as ``frame_NNNNNN.png`` (every ``every``-th frame)."""

    def __init__(self, folder: Path, every: int = 1):
        self.folder, self.every, self.count, self.written = Path(folder), max(1, int(every)), 0, 0

    def __call__(self, t_s: float, image: np.ndarray, m) -> None:
        import cv2

        if self.count % self.every == 0:
            cv2.imwrite(str(self.folder / f"frame_{self.count:06d}.png"), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
            self.written += 1
        self.count += 1


def observers(*fns):
    """One observer calling each of ``fns`` (None left out) in turn; None when there is none."""
    fns = [f for f in fns if f is not None]
    if not fns:
        return None

    def call(t_s, image, m):
        for f in fns:
            f(t_s, image, m)
    return call
