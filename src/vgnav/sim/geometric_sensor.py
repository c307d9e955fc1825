"""The simulator's geometric camera: the true scene's landmark features by projection, named by their ids, with
noise and faults.

Each frame the :class:`GeometricSensor` turns the camera's true pose (known only to the simulator) into a
:class:`~vgnav.interfaces.Measurement`: the pixel and normalized image coordinates of every visible landmark feature
(:class:`~vgnav.perception.sight.Sight` of the world's scene), tagged with the landmark's id (as fiducial markers would
be): the fast oracle. The rendered camera (:mod:`vgnav.sim.rendered_sensor`) gives images instead, in which the
robot recognises its landmarks itself.

A :class:`CameraModel` is what the simulator's body asks each frame: ``measure(t_s, wTc, attend)``, ``wTc`` the
camera's true pose, ``attend`` (a set of landmark ids, or None for all) the region of interest of the running task
(a camera may leave out the other landmarks: the geometric one does, to save time).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from vgnav.geometry.se3 import se3_inverse
from vgnav.interfaces import LineObservation, Measurement, PointObservation
from vgnav.perception.sight import Sight
from vgnav.perception.sight_kernel import line_of_pixels
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["CameraModel", "SensorNoise", "MAX_NOISE_PX", "check_noise", "GeometricSensor"]


@dataclass(frozen=True)
class SensorNoise:
    """Noise and faults: Gaussian pixel noise ``pixel_sigma_px`` on every point and line end point,
    ``latency_frames`` of delay, and frames dropped with ``drop_probability``."""

    pixel_sigma_px: float = 0.0
    latency_frames: int = 0
    drop_probability: float = 0.0

    def __post_init__(self):
        if not (self.pixel_sigma_px >= 0 and math.isfinite(self.pixel_sigma_px)):
            raise ValueError("pixel_sigma_px must be a non-negative number")
        if self.latency_frames < 0:
            raise ValueError("latency_frames must be >= 0")
        if not 0 <= self.drop_probability < 1:
            raise ValueError("drop_probability must be in [0, 1)")


class CameraModel(Protocol):
    """A simulated camera: one frame from the camera's true pose ``wTc`` (a labelling camera's
    :class:`~vgnav.interfaces.Measurement`, an image camera's :class:`~vgnav.interfaces.ports.CameraFrame`, or
    ``None`` when the frame is dropped or not yet delivered); ``attend`` the region of interest (module docstring)."""

    def observe(self, t_s: float, wTc: np.ndarray, attend=None): ...


MAX_NOISE_PX = 20.0  # the largest pixel noise (sigma) a run takes: beyond, no feature is worth servoing on


def check_noise(noise_px, seed=0) -> None:
    """A sensor's pixel noise ``noise_px`` (sigma, 0 to ``MAX_NOISE_PX``) and its generator's ``seed`` (a
    non-negative int or a sequence of them): an :class:`~vgnav.errors.ArgumentError` names the one at fault."""
    from vgnav.errors import ArgumentError

    if isinstance(noise_px, bool) or not (isinstance(noise_px, (int, float)) and 0.0 <= noise_px <= MAX_NOISE_PX):
        raise ArgumentError(f"must be a non-negative number of pixels up to {MAX_NOISE_PX:g}, got {noise_px!r}",
                            "noise_px")
    values = np.asarray(seed, dtype=object).ravel()
    if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) and v >= 0 for v in values):
        raise ArgumentError(f"must be a non-negative integer, got {seed!r}", "seed")


@dataclass
class GeometricSensor:
    """Projects the world's landmarks through the pinhole model, then applies :class:`SensorNoise`.

    ``rng`` (a seeded ``numpy.random.Generator``) drives the noise and the
    dropped frames, so the same seed gives the same measurements.

    What is in view, and the visible part of each wall, is :class:`~vgnav.perception.sight.Sight`'s
    (``occlusion_step_m``, ``wall_inset_m`` and ``refine_tol_m`` are its).
    """

    world: object  # the World (vgnav.sim.world) the camera is in
    intrinsics: CameraIntrinsics
    max_range_m: float
    noise: SensorNoise = field(default_factory=SensorNoise)
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    occlusion_step_m: float = 0.05
    wall_inset_m: float = 0.04
    refine_tol_m: float = 1e-3  # a partly occluded wall's visible ends are bisected to this
    _queue: deque = field(default_factory=deque, init=False, repr=False)

    def __post_init__(self):
        self._sight = Sight(self.world.scene, self.intrinsics, self.max_range_m, self.occlusion_step_m,
                            self.wall_inset_m, self.refine_tol_m)

    @classmethod
    def for_robot(cls, world, robot, noise_px: float = 0.0, seed=0, true_intrinsics=None) -> "GeometricSensor":
        """The sensor of ``robot``'s camera (its intrinsics, or the true camera's ``true_intrinsics`` when its
        calibration errs, and its range) in ``world``, with Gaussian pixel noise of ``noise_px`` (sigma, px) drawn
        from a generator seeded with ``seed`` (an int or a sequence of ints, as :func:`numpy.random.default_rng`
        takes), both checked by :func:`check_noise`."""
        check_noise(noise_px, seed)
        return cls(world, true_intrinsics or robot.camera.intrinsics, robot.camera.max_range_m, SensorNoise(pixel_sigma_px=float(noise_px)),
                   np.random.default_rng(seed))

    def observe(self, t_s: float, wTc: np.ndarray, attend=None) -> Measurement | None:
        """This frame's measurement (:meth:`measure`): the :class:`CameraModel`'s call."""
        return self.measure(t_s, wTc, attend)

    def measure(self, t_s: float, wTc: np.ndarray, attend=None) -> Measurement | None:
        """The noisy, delayed measurement of this frame (None while the latency fills, or dropped)."""
        m = self._noisy(self.true_measurement(t_s, wTc, attend))
        self._queue.append(m)
        if len(self._queue) <= self.noise.latency_frames:
            return None
        out = self._queue.popleft()
        if self.noise.drop_probability > 0 and self.rng.random() < self.noise.drop_probability:
            return None
        return out

    # --- the noiseless projection --------------------------------------------------------

    def true_measurement(self, t_s: float, wTc: np.ndarray, attend=None) -> Measurement:
        """Every visible feature (of the landmarks in ``attend``, when given) without noise or faults."""
        cTw = se3_inverse(wTc)
        return Measurement(t_s, self._sight.posts(wTc, attend, cTw), self._sight.lines(wTc, attend, cTw))

    # --- noise ----------------------------------------------------------------------------

    def _noisy(self, m: Measurement) -> Measurement:
        sigma = self.noise.pixel_sigma_px
        if sigma == 0:
            return m
        K = self.intrinsics
        points = []
        for p in m.points:
            uv = p.uv + self.rng.normal(0.0, sigma, 2)
            points.append(PointObservation(p.landmark_id, p.index, uv, K.to_normalized(uv)))
        lines = []
        for ln in m.lines:
            uv = ln.ends_uv + self.rng.normal(0.0, sigma, (2, 2))
            xy = np.empty((2, 2))
            rho, theta = line_of_pixels(uv, K.fx_px, K.fy_px, K.cx_px, K.cy_px, xy)
            lines.append(LineObservation(ln.landmark_id, rho, theta, uv, xy))
        return Measurement(m.t_s, tuple(points), tuple(lines))
