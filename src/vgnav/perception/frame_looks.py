"""Where recognition looks in one camera frame: the line segments of its attention windows, each window's pixels
rendered and detected once, and the grey levels read anywhere, rendered where first read
(:mod:`vgnav.vision.attention`; the frame is the camera's :class:`~vgnav.interfaces.ports.CameraFrame`)."""

from __future__ import annotations

import numpy as np

from vgnav.interfaces import CameraFrame
from vgnav.vision.attention import Window, clip_segments
from vgnav.vision.detection import line_segments

__all__ = ["FrameLooks", "FrameGrey", "FULL_FRAME_FRACTION", "BOX_READ_PX"]


FULL_FRAME_FRACTION = 0.5
"""Windows covering this much of the image or more are not worth cutting: the whole frame is detected once."""


class FrameLooks:
    """The line segments of one frame where recognition looks (:mod:`vgnav.vision.attention`): each window's
    pixels rendered and detected once; ``grey`` reads the grey levels anywhere (:class:`FrameGrey`)."""

    def __init__(self, frame: CameraFrame):
        self.frame, self.W, self.H = frame, frame.W, frame.H
        self.grey = FrameGrey(frame)
        self._found = {}
        self._full = None

    def _detect(self, w: Window) -> np.ndarray:
        key = (w.x0, w.y0, w.x1, w.y1)
        if key not in self._found:
            grey = self.grey.window(w.x0, w.y0, w.x1, w.y1)
            segs = line_segments(grey)
            self._found[key] = segs + np.array([w.x0, w.y0, w.x0, w.y0], float) if len(segs) else segs
        return clip_segments(self._found[key], w)

    def full(self) -> np.ndarray:
        if self._full is None:
            self._full = self._detect(Window(0, 0, self.W, self.H))
        return self._full

    def covers_frame(self, windows: list) -> bool:
        """Whether detecting in ``windows`` means detecting in the whole frame (:data:`FULL_FRAME_FRACTION`)."""
        return sum(w.area for w in windows) >= FULL_FRAME_FRACTION * self.W * self.H

    def segments(self, windows: list) -> np.ndarray:
        """The segments found in ``windows`` (N, 4, image pixels)."""
        if self._full is not None or self.covers_frame(windows):
            return self.full()
        found = [self._detect(w) for w in windows]
        return np.vstack(found) if found else np.zeros((0, 4))

    def all_segments(self) -> np.ndarray:
        """Every segment detected this frame (as each window found it)."""
        if self._full is not None:
            return self._full
        return np.vstack(list(self._found.values())) if self._found else np.zeros((0, 4))


BOX_READ_PX = 4096
"""Pixels read scattered within a box this small (px) are rendered as the box at once (a window's cost is mostly
its fixed part); else a column's run of rows at a time, unless more than 16 columns are read."""


class FrameGrey:
    """A frame's grey levels (uint8, OpenCV's RGB to grey), read like an (H, W) array: the pixels read are
    rendered on first reading (their box when it is small or many columns are read, else a column's run of rows
    at a time)."""

    def __init__(self, frame: CameraFrame):
        self.frame = frame
        self.shape = (frame.H, frame.W)
        self._grey = self._done = None  # allocated when first read (a frame followed by moving edges never is)

    def _allocate(self) -> None:
        if self._grey is None:
            self._grey, self._done = np.zeros(self.shape, np.uint8), np.zeros(self.shape, bool)

    def window(self, x0: int, y0: int, x1: int, y1: int) -> np.ndarray:
        """The grey pixels ``[y0, y1) x [x0, x1)`` (a view), rendered where not yet."""
        self._allocate()
        if not self._done[y0:y1, x0:x1].all():
            import cv2

            self._grey[y0:y1, x0:x1] = cv2.cvtColor(self.frame.window(x0, y0, x1, y1), cv2.COLOR_RGB2GRAY)
            self._done[y0:y1, x0:x1] = True
        return self._grey[y0:y1, x0:x1]

    def __getitem__(self, index):
        j, i = index
        ja, ia = np.atleast_1d(np.asarray(j)), np.atleast_1d(np.asarray(i))
        self._allocate()
        if ja.size and not self._done[ja, ia].all():
            columns = np.unique(ia)
            box = (int(ia.max()) - int(ia.min()) + 1) * (int(ja.max()) - int(ja.min()) + 1)
            if len(columns) > 16 or box <= BOX_READ_PX:
                self.window(int(ia.min()), int(ja.min()), int(ia.max()) + 1, int(ja.max()) + 1)
            else:
                for c in columns:
                    rows = ja[ia == c]
                    self.window(int(c), int(rows.min()), int(c) + 1, int(rows.max()) + 1)
        return self._grey[j, i]
