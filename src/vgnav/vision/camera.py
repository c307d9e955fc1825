"""The pinhole camera: intrinsics, normalized <-> pixel coordinates, points.

Camera frame (MODEL.md 2): z along the optical axis, x right, y down.
A point ``P = (X, Y, Z)`` projects to normalized coordinates
``x = X / Z, y = Y / Z`` (unit focal length) and to pixels
``u = fx x + cx, v = fy y + cy``, i.e. ``[u, v, 1]^T = K [x, y, 1]^T``.
The image is the rectangle ``0 <= u <= width_px, 0 <= v <= height_px``
(continuous pixel coordinates; the default principal point is its centre).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.errors import ConfigError
from vgnav.vision.projection import pinhole, to_pixels

__all__ = ["CameraIntrinsics", "PointProjection", "project_points"]


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels.

    Attributes
    ----------
    width_px, height_px:
        Image size.
    fx_px, fy_px:
        Focal lengths (pixels per unit of normalized coordinate).
    cx_px, cy_px:
        Principal point.
    """

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float

    def __post_init__(self):
        for name in ("width_px", "height_px", "fx_px", "fy_px"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"camera.{name}: must be a positive number, got {value!r}")
        for name in ("cx_px", "cy_px"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"camera.{name}: must be finite, got {getattr(self, name)!r}")

    @classmethod
    def from_fov(cls, width_px: int, height_px: int, hfov_rad: float) -> "CameraIntrinsics":
        """Square pixels, principal point at the centre, ``fx = (w/2) / tan(hfov/2)``."""
        if not (0.0 < hfov_rad < math.pi):
            raise ConfigError(f"camera.hfov: must be between 0 and 180 deg, got {math.degrees(hfov_rad):g} deg")
        f = 0.5 * width_px / math.tan(0.5 * hfov_rad)
        return cls(int(width_px), int(height_px), f, f, 0.5 * width_px, 0.5 * height_px)

    @property
    def K(self) -> np.ndarray:
        """The 3x3 calibration matrix ``[[fx, 0, cx], [0, fy, cy], [0, 0, 1]]``."""
        return np.array([[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]])

    @property
    def hfov_rad(self) -> float:
        """Horizontal field of view: ``atan(cx/fx) + atan((w - cx)/fx)``."""
        return math.atan(self.cx_px / self.fx_px) + math.atan((self.width_px - self.cx_px) / self.fx_px)

    @property
    def vfov_rad(self) -> float:
        """Vertical field of view: ``atan(cy/fy) + atan((h - cy)/fy)``."""
        return math.atan(self.cy_px / self.fy_px) + math.atan((self.height_px - self.cy_px) / self.fy_px)

    @property
    def normalized_bounds(self) -> tuple[float, float, float, float]:
        """The image rectangle in normalized coordinates: ``(x_min, x_max, y_min, y_max)``."""
        return (
            -self.cx_px / self.fx_px,
            (self.width_px - self.cx_px) / self.fx_px,
            -self.cy_px / self.fy_px,
            (self.height_px - self.cy_px) / self.fy_px,
        )

    def to_pixels(self, xy) -> np.ndarray:
        """Normalized ``(..., 2)`` to pixels: ``u = fx x + cx, v = fy y + cy``."""
        xy = np.asarray(xy, dtype=float)
        return np.stack(to_pixels(xy[..., 0], xy[..., 1], self.fx_px, self.fy_px, self.cx_px, self.cy_px), axis=-1)

    def to_normalized(self, uv) -> np.ndarray:
        """Pixels ``(..., 2)`` to normalized: ``x = (u - cx) / fx, y = (v - cy) / fy``."""
        uv = np.asarray(uv, dtype=float)
        return np.stack([(uv[..., 0] - self.cx_px) / self.fx_px, (uv[..., 1] - self.cy_px) / self.fy_px], axis=-1)

    def margin_px(self, xy) -> np.ndarray:
        """Signed distance (pixels) of normalized points ``(..., 2)`` to the image border.

        Positive inside, negative outside, ``-inf`` for NaN (no image).
        """
        uv = self.to_pixels(xy)
        m = np.minimum.reduce([uv[..., 0], self.width_px - uv[..., 0], uv[..., 1], self.height_px - uv[..., 1]])
        return np.where(np.isnan(m), -np.inf, m)

    def in_image(self, xy, margin_px: float = 0.0) -> np.ndarray:
        """Boolean mask: normalized points ``(..., 2)`` inside the image, ``margin_px`` from its edges.

        NaN coordinates (points behind the camera) are outside.
        """
        uv = self.to_pixels(xy)
        with np.errstate(invalid="ignore"):
            return (
                (uv[..., 0] >= margin_px)
                & (uv[..., 0] <= self.width_px - margin_px)
                & (uv[..., 1] >= margin_px)
                & (uv[..., 1] <= self.height_px - margin_px)
            )


@dataclass(frozen=True)
class PointProjection:
    """Images of N points.

    ``xy`` (N, 2) normalized and ``uv`` (N, 2) pixel coordinates are NaN for
    points not in front of the camera; ``depth_m`` (N,) is the camera-frame
    Z; ``in_front`` and ``in_image`` are (N,) masks (``in_image`` implies
    ``in_front``).
    """

    xy: np.ndarray
    uv: np.ndarray
    depth_m: np.ndarray
    in_front: np.ndarray
    in_image: np.ndarray

    @property
    def visible(self) -> np.ndarray:
        """Points in front of the camera and inside the image."""
        return self.in_image


def project_points(P_cam, intrinsics: CameraIntrinsics, min_depth_m: float = 1e-6) -> PointProjection:
    """Project camera-frame points ``P_cam`` (N, 3) or (3,): ``x = X/Z, y = Y/Z``.

    A point with ``Z <= min_depth_m`` is behind the camera (or on its
    optical centre's plane): it has no image, reported as NaN coordinates
    and ``in_front = False``.
    """
    P = np.atleast_2d(np.asarray(P_cam, dtype=float))
    Z = P[:, 2]
    in_front = Z > min_depth_m
    xy = np.full((P.shape[0], 2), np.nan)
    xy[in_front, 0], xy[in_front, 1] = pinhole(P[in_front, 0], P[in_front, 1], Z[in_front])
    in_image = intrinsics.in_image(xy) & in_front
    return PointProjection(xy=xy, uv=intrinsics.to_pixels(xy), depth_m=Z, in_front=in_front, in_image=in_image)
