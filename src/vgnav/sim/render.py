"""Rendered camera images of the extruded floor plan: a vectorized ray caster, exact per pixel.

The world (:class:`~vgnav.sim.world.World`) is a flat floor (z = 0) with vertical walls of
``wall_height_m`` along every boundary edge of free space, doorways open up to ``door_height_m`` under a
lintel, and a door frame (its two posts, ``frame_width_m`` wide, and its head) drawn on the walls round
each opening. Panels blocking a doorway at run time are walls.

Each pixel ``(u, v)`` (its centre, ``u = i + 1/2``: the continuous pixel coordinates of
:mod:`vgnav.vision.camera`) is a ray ``d_c = (x, y, 1)``, ``x = (u - cx)/fx``, ``y = (v - cy)/fy`` (through
the inverse of the lens distortion when there is one, so a distorted image is rendered exactly, not
resampled), ``d_w = wRc d_c`` in the world. Walls are vertical, so what a ray hits is decided in the floor
plane: the ray's horizontal direction meets the wall segments at horizontal distance ``r`` where its height
is ``z(r) = e_z + r d_z / |d_xy|`` (``e`` the optical centre). To keep the cost per frame low the 2-D
casting is done once per *azimuth sample* (a quarter of a pixel's angle apart over the image's azimuth
range), which names the candidate segments; each pixel then intersects its own ray exactly with the
candidates of its three nearest samples. A pixel is the lintel where the ray passes the opening above the
door's height, else the wall it meets when ``0 <= z(r) <= wall_height_m``, else the floor at
``r = -e_z |d_xy| / d_z`` (a ray going down), else the ceiling. The image is exact at pixel centres: an
edge lies within half a pixel of its pinhole projection (no anti-aliasing).

Shading: walls and floor carry smooth value-noise texture (low contrast, no lines of their own), walls a
Lambert term from one light direction, everything a mild fall-off with distance; then exposure gain, blur,
Gaussian pixel noise (seeded) as :class:`RenderOptions` asks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.floorplan.door_frame import FRAME_WIDTH_M, frame_walls
from vgnav.sim.raycast_kernel import (claim_window, expose, frame_profiles, shade_claimed, texture_table, wedge_segments,
                               window_indices)
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["RenderOptions", "Renderer", "RenderedFrame", "FLOOR", "CEILING", "NOTHING"]

FLOOR, CEILING, NOTHING = -1, -2, -3  # surface labels besides the segment indices


@dataclass(frozen=True)
class RenderOptions:
    """What the rendered image looks like beyond the geometry.

    ``door_height_m``: the openings' height (the lintel above); ``frame_width_m``: the door frame's width
    on the wall round each opening; ``pixel_noise_px``: Gaussian noise sigma (grey levels of 255);
    ``blur_px``: Gaussian blur sigma (px); ``exposure``: a gain on the radiance; ``k1``, ``k2``: radial
    distortion ``x_d = x (1 + k1 r^2 + k2 r^4)`` of normalized coordinates; ``texture``: texture contrast
    (0 for flat surfaces)."""

    door_height_m: float = 2.0
    frame_width_m: float = FRAME_WIDTH_M
    pixel_noise_px: float = 0.0
    blur_px: float = 0.0
    exposure: float = 1.0
    k1: float = 0.0
    k2: float = 0.0
    texture: float = 0.08


WALL_RGB = np.array([0.78, 0.74, 0.66])
FRAME_RGB = np.array([0.30, 0.20, 0.12])
FLOOR_RGB = np.array([0.52, 0.46, 0.40])
CEILING_RGB = np.array([0.90, 0.90, 0.92])
COLOURS = np.array([WALL_RGB, FRAME_RGB, FLOOR_RGB, CEILING_RGB])
LIGHT_XY = np.array([0.6, 0.8])  # the light's horizontal direction (walls facing it are brighter)


def undistorted_rays(intrinsics: CameraIntrinsics, k1: float = 0.0, k2: float = 0.0) -> np.ndarray:
    """The camera-frame rays ``(x, y, 1)`` through every pixel centre (3, H*W), row by row; with radial
    distortion, the undistorted ``(x, y)`` whose distorted image is the pixel centre (fixed-point
    iteration of ``x = x_d / (1 + k1 r^2 + k2 r^4)``)."""
    K = intrinsics
    u = np.arange(K.width_px) + 0.5
    v = np.arange(K.height_px) + 0.5
    uu, vv = np.meshgrid(u, v)
    xd = (uu.ravel() - K.cx_px) / K.fx_px
    yd = (vv.ravel() - K.cy_px) / K.fy_px
    x, y = xd.copy(), yd.copy()
    if k1 or k2:
        for _ in range(20):
            r2 = x * x + y * y
            f = 1.0 + k1 * r2 + k2 * r2 * r2
            x, y = xd / f, yd / f
    return np.vstack([x, y, np.ones_like(x)])


class Renderer:
    """Renders ``world`` as its camera with ``intrinsics`` sees it from ``wTc`` (:meth:`render`)."""

    def __init__(self, world, intrinsics: CameraIntrinsics, options: RenderOptions | None = None):
        self.world, self.K, self.options = world, intrinsics, options or RenderOptions()
        o = self.options
        self.rays_c = undistorted_rays(intrinsics, o.k1, o.k2)
        self._tables = {}  # per tilt: the pixels' rays relative to the heading (see _rays)
        walls = []
        for ring in [world.plan.free_space.exterior, *world.plan.free_space.interiors]:
            c = np.asarray(ring.coords, float)
            walls += [(c[k], c[k + 1]) for k in range(len(c) - 1)]
        for block in world.blocks:
            c = np.asarray(block.coords, float)
            walls += [(c[k], c[k + 1]) for k in range(len(c) - 1)]
        lintels = []
        for d in world.doors:
            faces = d.faces if d.faces is not None else [d.posts]
            lintels += [(np.asarray(f[0][:2], float), np.asarray(f[1][:2], float)) for f in faces]
        self.n_walls = len(walls)
        segs = walls + lintels
        self.a = np.array([s[0] for s in segs]).reshape(-1, 2)
        self.b = np.array([s[1] for s in segs]).reshape(-1, 2)
        self.is_lintel = np.arange(len(segs)) >= self.n_walls
        ab = self.b - self.a
        self.length = np.linalg.norm(ab, axis=1)
        self.unit = ab / np.maximum(self.length, 1e-12)[:, None]
        self.normal = np.column_stack([-self.unit[:, 1], self.unit[:, 0]])
        self.posts = (np.array([p[:2] for d in world.doors for f in (d.faces if d.faces is not None else [d.posts])
                                for p in f]).reshape(-1, 2))
        post_dir = np.array([d.doorway.direction for d in world.doors
                             for f in (d.faces if d.faces is not None else [d.posts]) for _ in f]).reshape(-1, 2)
        # per segment, the posts it frames (the frame is drawn only there: vgnav.floorplan.door_frame), on the
        # walls of the door's face only (a thick wall's jambs, across it, keep the wall's colour)
        self.near_posts = frame_walls(self.a, self.b, self.posts, post_dir, self.options.frame_width_m)
        self.post_ptr = np.concatenate([[0], np.cumsum([len(n) for n in self.near_posts])]).astype(np.int64)
        self.post_xy = (self.posts[np.concatenate(self.near_posts).astype(int)] if len(self.posts)
                        else np.zeros((0, 2))).reshape(-1, 2)
        self.lambert = 0.75 + 0.25 * np.abs(self.normal @ LIGHT_XY)
        self.texture = texture_table().astype(np.float64)  # read as float64 (the same values, no conversions)
        self.blur_kernel = blur_kernel(self.options.blur_px)
        self._spare = None  # a dead frame's buffers (RenderedFrame)
        n = intrinsics.width_px * intrinsics.height_px
        self._every_pixel = np.arange(n, dtype=np.int64)  # the whole frame's pixels, shaded at once (RenderedFrame)
        self._noise = np.random.default_rng(12345).standard_normal(n + (1 << 20), dtype=np.float32)  # see raycast.expose

    def _rays(self, wTc: np.ndarray):
        """Per pixel, its ray's horizontal unit direction ``q_rel`` (N, 2) relative to the camera's heading, the
        slope ``dz / |d_xy|`` (float32 both), the sample index of its azimuth (N,) (int32), with the samples'
        range ``lo``, ``hi``, ``step`` (rad) and count; and the heading (rad). The camera turns about the
        vertical only (pan and base), so all but the heading depend on the tilt alone and are kept per tilt."""
        R = wTc[:3, :3]
        axis = R[:2, 2] if np.hypot(*R[:2, 2]) > 1e-6 else R[:2, 0]
        heading = math.atan2(axis[1], axis[0])
        c, s = math.cos(heading), math.sin(heading)
        R0 = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ R  # the camera turned back to heading 0
        upright = abs(R0[2, 0]) < 1e-9 and abs(R0[1, 2]) < 1e-9  # no roll: the x axis horizontal
        key = round(math.atan2(-R0[2, 2], R0[0, 2]), 12) if upright else None
        table = self._tables.get(key) if key is not None else None
        if table is None:
            D = R0 @ self.rays_c
            hxy = np.maximum(np.hypot(D[0], D[1]), 1e-12)
            q_rel = (D[:2] / hxy).T
            rel = np.arctan2(q_rel[:, 1], q_rel[:, 0])
            step = 0.25 * math.atan(1.0 / self.K.fx_px)
            lo, hi = float(rel.min()), float(rel.max())
            n = max(2, int(math.ceil((hi - lo) / step)) + 1)
            k = np.clip(np.rint((rel - lo) / step), 0, n - 1).astype(np.int32)
            table = (np.ascontiguousarray(q_rel, np.float32), np.ascontiguousarray(D[2] / hxy, np.float32), k,
                     lo, hi, step, n)
            if key is not None:
                if len(self._tables) > 8:
                    self._tables.clear()
                self._tables[key] = table
        return table, heading

    def frame(self, wTc: np.ndarray, rng: np.random.Generator | None = None) -> "RenderedFrame":
        """The frame seen from camera pose ``wTc`` (4 x 4, world from camera), its pixels rendered when asked for
        (:class:`RenderedFrame`); ``rng`` draws its sensor noise."""
        return RenderedFrame(self, wTc, rng)

    def render(self, wTc: np.ndarray, rng: np.random.Generator | None = None, labels: bool = False):
        """The RGB image (H, W, 3) uint8 from camera pose ``wTc`` (4 x 4, world from camera); with
        ``labels`` also the surface label image (H, W) (segment index, ``FLOOR``, ``CEILING``)."""
        frame = self.frame(wTc, rng)
        image = frame.image()
        return (image, frame.labels()) if labels else image


class RenderedFrame:
    """One frame of a :class:`Renderer`: the cast from its pose is done once (when first needed), the pixels are shaded
    when a window of the image is asked for (:meth:`window`, :meth:`profiles`), each pixel once. A window's pixels
    are exactly those of the whole image at that place (the blur reads a margin round it; the noise of pixel ``p``
    is the same draw whichever window exposes it), so a detector looking only where it expects features sees what
    it would in the full frame at a fraction of the cost."""

    def __init__(self, renderer: Renderer, wTc: np.ndarray, rng: np.random.Generator | None = None):
        r, o = renderer, renderer.options
        self.renderer, self.wTc = r, np.asarray(wTc, float)
        self.H, self.W = r.K.height_px, r.K.width_px
        self.e = np.ascontiguousarray(self.wTc[:3, 3], dtype=float)
        self._scene = None  # the 2-D cast's set-up, done when the first pixel is shaded (_cast)
        self._offset = (int((rng or np.random.default_rng(0)).integers(len(r._noise) - self.H * self.W + 1))
                        if o.pixel_noise_px > 0 else 0)
        spare, r._spare = r._spare, None  # the buffers of a frame no longer held (see __del__), else new ones
        if spare is None:
            spare = (np.empty((self.H * self.W, 3), np.float32), np.empty(self.H * self.W, np.int32),
                     np.zeros((self.H, self.W), bool))
        else:
            spare[2].fill(False)
        # shaded radiance (before blur and noise), surface labels, and which pixels are shaded: only shaded pixels
        # are ever read, so a reused buffer needs no clearing but the mask's
        self._rgb, self._label, self._done = spare
        self._pad = blur_radius_px(o.blur_px)
        self._noise_sigma = float(o.pixel_noise_px)
        self.pixels_shaded = 0

    def __del__(self):
        r = getattr(self, "renderer", None)
        if r is not None and getattr(self, "_done", None) is not None and r._spare is None:
            r._spare = (self._rgb, self._label, self._done)  # a frame each tick: its buffers serve the next one

    def _shade(self, y0: int, y1: int, x0: int, x1: int) -> None:
        if self.pixels_shaded == 0 and (x0, y0, x1, y1) == (0, 0, self.W, self.H):  # the whole frame, none yet
            self._done.fill(True)
            self._shade_pixels(self.renderer._every_pixel)
        else:
            self._shade_pixels(claim_window(self._done, x0, y0, x1, y1))

    def _cast(self) -> None:
        """The frame's rays (per tilt, :meth:`Renderer._rays`) and the segments its view may meet with the azimuth
        samples each is tested on: once, when the first pixel is shaded (a frame nothing is looked at in costs
        nothing). The samples themselves are cast as the pixels shaded read them (:func:`~vgnav.sim.raycast_kernel.
        shade_claimed`): per sample the nearest wall and lintel, whether it is cast, whether its pixels'
        neighbourhood is claimed. ``_scene``: what shading a pixel of this frame reads, in
        :func:`~vgnav.sim.raycast_kernel.shade_claimed`'s order."""
        r, o = self.renderer, self.renderer.options
        (q_rel, slope, sample_of, lo, hi, step, n), heading = r._rays(self.wTc)
        cand, first, last = wedge_segments(self.e[0], self.e[1], heading, lo, hi, step, n, r.a, r.b)
        self._scene = (sample_of, np.zeros(n, bool), np.zeros(n, bool), heading, lo, step, cand, first, last, r.n_walls,
                       np.full(n, -1, np.int64), np.full(n, -1, np.int64), q_rel, slope, self.e, r.a, r.b, r.normal,
                       r.unit, r.lambert, r.post_ptr, r.post_xy, float(r.world.wall_height_m), float(o.door_height_m),
                       float(o.frame_width_m), r.texture, float(o.texture), float(o.exposure), COLOURS, self._rgb,
                       self._label)

    def _shade_pixels(self, pix: np.ndarray) -> None:
        if not len(pix):
            return
        if self._scene is None:
            self._cast()
        shade_claimed(pix, *self._scene)
        self.pixels_shaded += len(pix)

    def window(self, x0: int, y0: int, x1: int, y1: int) -> np.ndarray:
        """The image's pixels ``[y0, y1) x [x0, x1)`` (clipped to the image), (h, w, 3) uint8."""
        H, W, pad = self.H, self.W, self._pad
        x0, x1, y0, y1 = max(0, int(x0)), min(W, int(x1)), max(0, int(y0)), min(H, int(y1))
        if x1 <= x0 or y1 <= y0:
            return np.zeros((0, 0, 3), np.uint8)
        px0, px1, py0, py1 = max(0, x0 - pad), min(W, x1 + pad), max(0, y0 - pad), min(H, y1 + pad)
        self._shade(py0, py1, px0, px1)
        rgb = self._rgb.reshape(H, W, 3)[py0:py1, px0:px1]
        o = self.renderer.options
        if o.blur_px > 0:
            import cv2

            rgb = cv2.GaussianBlur(rgb, (0, 0), o.blur_px, borderType=cv2.BORDER_REPLICATE)
        rgb = np.ascontiguousarray(rgb[y0 - py0:y1 - py0, x0 - px0:x1 - px0]).reshape(-1, 3)
        pix = window_indices(W, x0, y0, x1, y1)
        out = np.empty((len(pix), 3), np.uint8)
        expose(rgb, pix, float(o.pixel_noise_px), self.renderer._noise, self._offset, out)
        return out.reshape(y1 - y0, x1 - x0, 3)

    def profiles(self, axis: int, index, start, length: int) -> np.ndarray:
        """Grey levels (N, ``length``) uint8 of N short pixel profiles, as the whole image's grey (OpenCV's RGB to
        grey) has them there (to a level, :func:`~vgnav.sim.raycast_kernel.profile_grey`): profile ``k`` runs from pixel
        ``start[k]`` along the image's other axis at pixel ``index[k]`` of ``axis`` (0: down column ``index[k]``,
        1: along row ``index[k]``), every pixel inside the image. Only the pixels the profiles and their blur
        read are shaded: a moving-edge tracker (:mod:`vgnav.vision.moving_edges`) reads a few pixels across each
        edge it follows, not a window round it."""
        if self._scene is None:
            self._cast()
        r = self.renderer
        grey, shaded = frame_profiles(self._done, int(axis), np.ascontiguousarray(index, np.int64),
                                      np.ascontiguousarray(start, np.int64), int(length), self._pad, self.W, self.H,
                                      r.blur_kernel, self._noise_sigma, r._noise, self._offset, *self._scene)
        self.pixels_shaded += shaded
        return grey

    def image(self) -> np.ndarray:
        """The whole image (H, W, 3) uint8."""
        return self.window(0, 0, self.W, self.H)

    def labels(self) -> np.ndarray:
        """The surface label image (H, W): segment index, ``FLOOR``, ``CEILING``."""
        self._shade(0, self.H, 0, self.W)
        return self._label.reshape(self.H, self.W).astype(np.int64)


def blur_radius_px(sigma_px: float) -> int:
    """The half-width (px) of OpenCV's Gaussian kernel for ``sigma_px`` on float images
    (``ksize = round(8 sigma + 1) | 1``): how far the blur reads beyond a window."""
    if sigma_px <= 0:
        return 0
    return (int(round(8.0 * sigma_px + 1.0)) | 1) // 2


def blur_kernel(sigma_px: float) -> np.ndarray:
    """The 1-D Gaussian kernel (float32) OpenCV's blur of ``sigma_px`` applies along each axis of a float image (one
    tap of 1 for no blur)."""
    if sigma_px <= 0:
        return np.ones(1, np.float32)
    import cv2

    return cv2.getGaussianKernel(2 * blur_radius_px(sigma_px) + 1, sigma_px, cv2.CV_32F).ravel().astype(np.float32)
