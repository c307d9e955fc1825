"""The camera as a sensor: image features of the visible landmarks, with noise and faults.

Each frame a :class:`Sensor` turns the camera pose (known only to the
simulator) into a :class:`Measurement`: the pixel and normalized image
coordinates of every visible landmark feature, tagged with the landmark's
id (as fiducial markers would be). Strategies consume measurements and the
landmark model only. :class:`GeometricSensor` projects the world's
landmarks; a later sensor may render images and detect features behind the
same interface.

Visible means: in front of the camera, inside the image, within range and
not occluded by walls. A wall/floor line may be partly visible: the
measurement is its visible part, with its two end points in the image.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from vgnav.geometry.se3 import se3_inverse
from vgnav.sim.world import WallLandmark, World
from vgnav.vision.camera import CameraIntrinsics
from vgnav.sim.wall_view import floor_stretch_image, line_of_pixels, longest_unoccluded, visible_posts, visible_wall_parts

__all__ = [
    "PointObservation",
    "LineObservation",
    "Measurement",
    "SensorNoise",
    "Sensor",
    "GeometricSensor",
]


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
    """What one camera frame saw, captured at ``t_s`` (simulated seconds).

    A labelling sensor (:class:`GeometricSensor`) fills ``points`` and ``lines`` with landmark ids; a camera
    (:class:`~vgnav.sim.rendered_sensor.RenderedSensor`) gives only what it detected: the image's line
    ``segments`` (N, 4, pixels ``u0, v0, u1, v1``) and the ``image`` itself; recognition
    (:class:`~vgnav.sim.rendered_sensor.Recognition`) then names the landmarks it can, and lists in
    ``missing`` the ``(landmark_id, reason)`` of those it looked for and could not: ``not_found``, ``ambiguous``.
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


class Sensor(Protocol):
    """One frame from a camera pose; ``None`` when the frame is dropped (or not yet delivered).

    ``attend`` (a set of landmark ids, or None for all) is the region of interest of the running task:
    a sensor may leave out the other landmarks (the simulated one does, to save time).
    """

    def measure(self, t_s: float, wTc: np.ndarray, attend=None) -> Measurement | None: ...


@dataclass
class GeometricSensor:
    """Projects the world's landmarks through the pinhole model, then applies :class:`SensorNoise`.

    ``rng`` (a seeded ``numpy.random.Generator``) drives the noise and the
    dropped frames, so the same seed gives the same measurements.

    A wall's visible part is found by sight lines to points ``wall_inset_m``
    off its line into the room: the landmark walls are the floor plan's
    outline simplified at 3 cm (:mod:`~vgnav.floorplan.landmarks`), which may
    pass up to that far outside the plan's own free space (a slanted or
    stepped wall), so points just off the line can lie inside the real wall
    and every sight line to them would be cut. 4 cm is the inset the wall
    places are built with (:class:`~vgnav.places.wall_place.WallPlaceParams`).
    """

    world: World
    intrinsics: CameraIntrinsics
    max_range_m: float
    noise: SensorNoise = field(default_factory=SensorNoise)
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    occlusion_step_m: float = 0.05
    wall_inset_m: float = 0.04
    refine_tol_m: float = 1e-3  # a partly occluded wall's visible ends are bisected to this
    _queue: deque = field(default_factory=deque, init=False, repr=False)

    @classmethod
    def for_robot(cls, world: World, robot, noise_px: float = 0.0, seed=0) -> "GeometricSensor":
        """The sensor of ``robot``'s camera (its intrinsics and range) in ``world``, with Gaussian pixel
        noise of ``noise_px`` (sigma, px) drawn from a generator seeded with ``seed`` (an int or a sequence
        of ints, as :func:`numpy.random.default_rng` takes), both checked by :func:`check_noise`."""
        check_noise(noise_px, seed)
        return cls(world, robot.camera.intrinsics, robot.camera.max_range_m, SensorNoise(pixel_sigma_px=float(noise_px)),
                   np.random.default_rng(seed))

    def measure(self, t_s: float, wTc: np.ndarray, attend=None) -> Measurement | None:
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
        eye = wTc[:3, 3]
        points = []
        doors = self.world.door_sides()
        if len(doors.ids):
            K = self.intrinsics
            index, side, xy, uv = visible_posts(cTw, eye, doors.midpoints, doors.normals, doors.posts, K.fx_px, K.fy_px,
                                                K.cx_px, K.cy_px, float(K.width_px), float(K.height_px),
                                                float(self.max_range_m))
            if attend is not None:
                keep = [doors.ids[j // 2] in attend for j in index]
                index, xy, uv = index[keep], xy[keep], uv[keep]
            if len(index):
                seen = self.world.line_of_sight(eye[:2], doors.sight[index // 2, side[index // 2], index % 2])
                for j, x, u in zip(index[seen], xy[seen], uv[seen]):
                    points.append(PointObservation(doors.ids[j // 2], int(j % 2), u, x))
        return Measurement(t_s, tuple(points), self.visible_lines(wTc, attend, cTw))

    def visible_lines(self, wTc: np.ndarray, attend=None, cTw: np.ndarray | None = None) -> tuple:
        """The wall/floor lines :meth:`true_measurement` sees from ``wTc`` (of the walls in ``attend``, when given),
        without the doorways' posts: what a recognition's prediction of the walls needs."""
        cTw = se3_inverse(wTc) if cTw is None else cTw
        eye = wTc[:3, 3]
        lines = []
        walls = self.world.walls
        parts = visible_wall_parts(cTw, self.world.wall_starts[:, :2], self.world.wall_ends[:, :2],
                                   self.world.wall_lengths, eye, np.asarray(self.intrinsics.normalized_bounds),
                                   1e-3, float(self.max_range_m))
        for k in np.flatnonzero(~np.isnan(parts[:, 0])):
            if attend is not None and walls[k].id not in attend:
                continue
            obs = self._wall_observation(walls[k], (parts[k, 0], parts[k, 1]), cTw, eye)
            if obs is not None:
                lines.append(obs)
        return tuple(lines)

    def _wall_observation(self, wall: WallLandmark, t, cTw, eye) -> LineObservation | None:
        """The line of a wall's stretch ``t = (t0, t1)`` (m along it: the part imaged and within range,
        :func:`~vgnav.sim.wall_view.visible_wall_parts`), cut to its longest unoccluded run (sight lines to
        points ``wall_inset_m`` off it into the room, its ends bisected to ``refine_tol_m``:
        :func:`~vgnav.sim.wall_view.longest_unoccluded`)."""
        (sx, sy), (dx, dy) = wall.start, wall.direction
        off = self.wall_inset_m * wall.normal
        ok, t0, t1 = longest_unoccluded(float(eye[0]), float(eye[1]), float(sx), float(sy), float(dx), float(dy),
                                        float(off[0]), float(off[1]), float(t[0]), float(t[1]),
                                        self.world.obstacle_edges, float(self.occlusion_step_m),
                                        float(self.refine_tol_m))
        if not ok:
            return None
        K = self.intrinsics
        uv, xy = np.empty((2, 2)), np.empty((2, 2))
        rho, theta = floor_stretch_image(cTw, float(sx), float(sy), float(dx), float(dy), t0, t1, K.fx_px, K.fy_px,
                                         K.cx_px, K.cy_px, uv, xy)
        return LineObservation(wall.id, rho, theta, uv, xy)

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
