"""What one camera frame tells the robot: its landmarks' features (points and lines), by landmark id.

A labelling camera (the simulator's geometric oracle) names every feature by its landmark's id; an image
camera gives a :class:`~vgnav.interfaces.ports.CameraFrame`, and the robot's recognition
(:class:`~vgnav.perception.recognition.Recognition`) names what it can and lists what it looked for in vain.
Image features are in normalized coordinates (``xy``) and pixels (``uv``), MODEL.md 2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PointObservation", "LineObservation", "Measurement"]


@dataclass(frozen=True)
class PointObservation:
    """Feature ``index`` (0 = post A, 1 = post B) of landmark ``landmark_id``: pixels ``uv`` and normalized ``xy``."""

    landmark_id: str
    index: int
    uv: np.ndarray
    xy: np.ndarray


@dataclass(frozen=True)
class LineObservation:
    """The visible part of a line landmark: ``(rho, theta)`` (normalized) and its end points (pixels and normalized)."""

    landmark_id: str
    rho: float
    theta: float
    ends_uv: np.ndarray  # (2, 2)
    ends_xy: np.ndarray  # (2, 2)


@dataclass(frozen=True)
class Measurement:
    """What one camera frame saw, captured at ``t_s`` (seconds).

    A labelling sensor fills ``points`` and ``lines`` with landmark ids; a camera's recognition gives what it
    recognised, and keeps the image's line ``segments`` (N, 4, pixels ``u0, v0, u1, v1``) it detected, the
    ``image`` (when asked to) and in ``missing`` the ``(landmark_id, reason)`` of the landmarks it looked for and
    could not name: ``not_found``, ``ambiguous``.
    """

    t_s: float
    points: tuple[PointObservation, ...] = ()
    lines: tuple[LineObservation, ...] = ()
    segments: np.ndarray | None = None
    image: np.ndarray | None = None
    missing: tuple[tuple[str, str], ...] = ()

    def why_missing(self, landmark_id: str) -> str | None:
        """The reason recognition gave for not naming ``landmark_id`` in this frame (None: not looked for)."""
        for lid, reason in self.missing:
            if lid == landmark_id:
                return reason
        return None

    def point(self, landmark_id: str, index: int) -> PointObservation | None:
        for p in self.points:
            if p.landmark_id == landmark_id and p.index == index:
                return p
        return None

    def line(self, landmark_id: str) -> LineObservation | None:
        for ln in self.lines:
            if ln.landmark_id == landmark_id:
                return ln
        return None
