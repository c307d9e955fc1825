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

from vgnav.vision.camera import CameraIntrinsics

__all__ = ["RenderOptions", "Renderer", "FLOOR", "CEILING", "NOTHING"]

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
    frame_width_m: float = 0.06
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


def _value_noise(a: np.ndarray, b: np.ndarray, cell_m: float, seed: int) -> np.ndarray:
    """Smooth noise in [-1, 1] over the plane ``(a, b)`` (m): hashed values on a ``cell_m`` lattice,
    bilinearly interpolated with a smoothstep."""
    ga, gb = a / cell_m, b / cell_m
    ia, ib = np.floor(ga), np.floor(gb)
    fa, fb = ga - ia, gb - ib
    fa, fb = fa * fa * (3 - 2 * fa), fb * fb * (3 - 2 * fb)
    ia, ib = ia.astype(np.int64), ib.astype(np.int64)

    def h(i, j):
        n = (i * 73856093) ^ (j * 19349663) ^ (seed * 83492791)
        n = (n ^ (n >> 13)) * 1274126177
        return ((n & 0xFFFF) / 32767.5) - 1.0
    top = h(ia, ib) * (1 - fa) + h(ia + 1, ib) * fa
    bottom = h(ia, ib + 1) * (1 - fa) + h(ia + 1, ib + 1) * fa
    return top * (1 - fb) + bottom * fb


class Renderer:
    """Renders ``world`` as its camera with ``intrinsics`` sees it from ``wTc`` (:meth:`render`)."""

    def __init__(self, world, intrinsics: CameraIntrinsics, options: RenderOptions | None = None):
        self.world, self.K, self.options = world, intrinsics, options or RenderOptions()
        o = self.options
        self.rays_c = undistorted_rays(intrinsics, o.k1, o.k2)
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
        self.normal = np.column_stack([-ab[:, 1], ab[:, 0]]) / np.maximum(self.length, 1e-12)[:, None]
        self.posts = (np.array([p[:2] for d in world.doors for f in (d.faces if d.faces is not None else [d.posts])
                                for p in f]).reshape(-1, 2))
        # per segment, the posts within a frame's width of it (the frame is drawn only there)
        self.near_posts = []
        for a, b in zip(self.a, self.b):
            ab = b - a
            t = np.clip(((self.posts - a) @ ab) / max(ab @ ab, 1e-12), 0, 1) if len(self.posts) else np.zeros(0)
            d = np.linalg.norm(self.posts - (a + t[:, None] * ab), axis=1) if len(self.posts) else np.zeros(0)
            self.near_posts.append(np.flatnonzero(d <= self.options.frame_width_m + 1e-9))
        self.has_post = np.array([len(n) > 0 for n in self.near_posts], bool)

    # --- geometry ----------------------------------------------------------------------------------

    def _cast(self, p, q, ids):
        """Horizontal distances along unit directions ``q`` (M, 2) from ``p`` to segments ``ids`` (M, C)
        (inf where a ray misses its candidate), and the hit segment of each ray (M,) among them."""
        a, ab = self.a[ids], (self.b - self.a)[ids]
        ap = a - p
        den = q[:, None, 0] * ab[..., 1] - q[:, None, 1] * ab[..., 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ap[..., 0] * ab[..., 1] - ap[..., 1] * ab[..., 0]) / den
            s = (ap[..., 0] * q[:, None, 1] - ap[..., 1] * q[:, None, 0]) / den
        ok = (np.abs(den) > 1e-12) & (t > 1e-9) & (s >= -1e-9) & (s <= 1 + 1e-9)
        t = np.where(ok, t, np.inf)
        k = np.argmin(t, axis=1)
        rows = np.arange(len(q))
        return t[rows, k], ids[rows, k]

    def _cast_one(self, p, q, ids):
        """:meth:`_cast` with one candidate segment per ray (M,): the horizontal distance, inf on a miss."""
        a, ab = self.a[ids], (self.b - self.a)[ids]
        ap = a - p
        den = q[:, 0] * ab[:, 1] - q[:, 1] * ab[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ap[:, 0] * ab[:, 1] - ap[:, 1] * ab[:, 0]) / den
            s = (ap[:, 0] * q[:, 1] - ap[:, 1] * q[:, 0]) / den
        ok = (np.abs(den) > 1e-12) & (t > 1e-9) & (s >= -1e-9) & (s <= 1 + 1e-9)
        return np.where(ok, t, np.inf)

    def surfaces(self, wTc: np.ndarray):
        """Per pixel (H*W,): the surface label (a segment index, ``FLOOR``, ``CEILING``), the hit point in the
        world (H*W, 3) and the ray's horizontal distance to it."""
        R, e = wTc[:3, :3], wTc[:3, 3]
        D = R @ self.rays_c
        hxy = np.hypot(D[0], D[1])
        q = (D[:2] / np.maximum(hxy, 1e-12)).T
        slope = D[2] / np.maximum(hxy, 1e-12)
        # azimuth samples over the pixels' range, a quarter pixel apart: each names its candidate segments
        axis = R[:2, 2] if np.hypot(*R[:2, 2]) > 1e-6 else R[:2, 0]
        heading = math.atan2(axis[1], axis[0])
        rel = np.mod(np.arctan2(q[:, 1], q[:, 0]) - heading + math.pi, 2 * math.pi) - math.pi
        step = 0.25 * math.atan(1.0 / self.K.fx_px)
        lo, hi = float(rel.min()), float(rel.max())
        n = max(2, int(math.ceil((hi - lo) / step)) + 1)
        az = heading + lo + step * np.arange(n)
        qs = np.column_stack([np.cos(az), np.sin(az)])
        walls = np.broadcast_to(np.arange(self.n_walls), (n, self.n_walls))
        t_wall, id_wall = self._cast(e[:2], qs, np.ascontiguousarray(walls))
        sample_lintel = np.full(n, -1)
        if len(self.a) > self.n_walls:
            lint = np.broadcast_to(np.arange(self.n_walls, len(self.a)), (n, len(self.a) - self.n_walls))
            t_l, id_l = self._cast(e[:2], qs, np.ascontiguousarray(lint))
            sample_lintel = np.where(t_l < t_wall, id_l, -1)
        k = np.clip(np.rint((rel - lo) / step).astype(int), 0, n - 1)
        nb = np.stack([np.clip(k - 1, 0, n - 1), k, np.clip(k + 1, 0, n - 1)], axis=1)
        cand = id_wall[nb]
        seg = cand[:, 1]  # most pixels: one candidate, their sample's
        r_wall = self._cast_one(e[:2], q, seg)
        edge = (cand[:, 0] != cand[:, 1]) | (cand[:, 2] != cand[:, 1])  # near a corner or an occlusion
        if edge.any():
            r_wall[edge], seg[edge] = self._cast(e[:2], q[edge], cand[edge])
        lint_ids = sample_lintel[nb]
        has_lintel = (lint_ids >= 0).any(axis=1)
        r_lint = np.full(len(q), np.inf)
        seg_lint = np.full(len(q), -1)
        if has_lintel.any():
            cand = np.where(lint_ids >= 0, lint_ids, lint_ids.max(axis=1, keepdims=True))  # gaps: a real candidate
            rl, sl = self._cast(e[:2], q[has_lintel], cand[has_lintel])
            valid = (lint_ids[has_lintel] >= 0).any(axis=1)
            r_lint[has_lintel] = np.where(valid, rl, np.inf)
            seg_lint[has_lintel] = sl
        wall_h, door_h = self.world.wall_height_m, self.options.door_height_m
        z_wall = e[2] + slope * r_wall
        z_lint = e[2] + slope * r_lint
        label = np.full(len(q), CEILING)
        r = np.full(len(q), np.inf)
        down = slope < 0
        r_floor = np.where(down, -e[2] / np.where(down, slope, -1.0), np.inf)
        floor = down & (r_floor <= r_wall)
        label[floor], r[floor] = FLOOR, r_floor[floor]
        wall = ~floor & (z_wall >= 0) & (z_wall <= wall_h) & np.isfinite(r_wall)
        label[wall], r[wall] = seg[wall], r_wall[wall]
        lintel = (r_lint < r_wall) & (z_lint >= door_h) & (z_lint <= wall_h) & (~floor | (r_lint < r_floor))
        label[lintel], r[lintel] = seg_lint[lintel], r_lint[lintel]
        finite = np.where(np.isfinite(r), r, 0.0)
        hit = np.column_stack([e[0] + q[:, 0] * finite, e[1] + q[:, 1] * finite, e[2] + slope * finite])
        return label, hit, r

    # --- appearance --------------------------------------------------------------------------------

    def render(self, wTc: np.ndarray, rng: np.random.Generator | None = None, labels: bool = False):
        """The RGB image (H, W, 3) uint8 from camera pose ``wTc`` (4 x 4, world from camera); with
        ``labels`` also the surface label image (H, W) (segment index, ``FLOOR``, ``CEILING``)."""
        o, H, W = self.options, self.K.height_px, self.K.width_px
        label, hit, r = self.surfaces(wTc)
        rgb = np.tile(CEILING_RGB, (len(label), 1))
        is_floor = label == FLOOR
        is_seg = label >= 0
        tex = o.texture
        if is_floor.any():
            x, y = hit[is_floor, 0], hit[is_floor, 1]
            shade = 1.0 + tex * (0.7 * _value_noise(x, y, 0.35, 1) + 0.3 * _value_noise(x, y, 0.09, 2))
            rgb[is_floor] = FLOOR_RGB * shade[:, None]
        if is_seg.any():
            sid = label[is_seg]
            p = hit[is_seg]
            along = np.einsum("ij,ij->i", p[:, :2] - self.a[sid], (self.b - self.a)[sid]) / np.maximum(self.length[sid], 1e-12)
            lambert = 0.75 + 0.25 * np.abs(self.normal[sid] @ LIGHT_XY)
            shade = lambert * (1.0 + tex * (0.7 * _value_noise(along + 7.0 * sid, p[:, 2], 0.4, 3)
                                            + 0.3 * _value_noise(along, p[:, 2], 0.1, 4)))
            colour = np.tile(WALL_RGB, (len(sid), 1))
            frame = self._in_frame(p, sid)
            colour[frame] = FRAME_RGB
            rgb[is_seg] = colour * shade[:, None]
        fade = 1.0 / (1.0 + 0.015 * np.where(np.isfinite(r), r, 0.0))
        img = np.clip(rgb * fade[:, None] * o.exposure, 0.0, 1.0).reshape(H, W, 3) * 255.0
        if o.blur_px > 0:
            from scipy.ndimage import gaussian_filter

            img = gaussian_filter(img, sigma=(o.blur_px, o.blur_px, 0))
        if o.pixel_noise_px > 0:
            img = img + (rng or np.random.default_rng(0)).normal(0.0, o.pixel_noise_px, img.shape)
        out = np.clip(np.rint(img), 0, 255).astype(np.uint8)
        return (out, label.reshape(H, W)) if labels else out

    def _in_frame(self, p: np.ndarray, sid: np.ndarray) -> np.ndarray:
        """Which points ``p`` (N, 3) on segments ``sid`` are on a door frame: on a wall within
        ``frame_width_m`` of a post horizontally, up to the head; on a lintel, within ``frame_width_m``
        above the opening."""
        o = self.options
        head = o.door_height_m + o.frame_width_m
        low = p[:, 2] <= head
        frame = self.is_lintel[sid] & low
        for k in np.unique(sid[self.has_post[sid] & low]):
            rows = np.flatnonzero((sid == k) & low)
            posts = self.posts[self.near_posts[k]]
            d2 = ((p[rows, None, :2] - posts[None]) ** 2).sum(axis=2).min(axis=1)
            frame[rows] |= d2 <= o.frame_width_m ** 2
        return frame
