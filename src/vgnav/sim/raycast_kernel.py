"""The ray caster's inner loops, compiled (numba): azimuth samples cast in the floor plane, then every pixel.

:mod:`vgnav.sim.render` states the geometry; this module is its per-pixel loop, kept apart so the
renderer reads as the model and the kernel as plain loops. Numba compiles it on first use (cached on disk
afterwards). Inputs are flat arrays: segments ``a``, ``b`` (S, 2), their unit normals, the first
``n_walls`` walls and the rest lintels (the top of a doorway's opening), per segment the door posts within
a frame's width (CSR: ``post_ptr``, ``post_xy``) and its Lambert shade.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["shade_claimed", "frame_profiles", "cast_samples", "wedge_segments", "claim_samples", "cast_azimuths",
           "shade_pixels", "expose", "profile_grey", "claim_boxes", "claim_profiles", "texture_table",
           "TEXTURE_TEXEL_M", "TEXTURE_SIZE"]

TEXTURE_SIZE = 512
TEXTURE_TEXEL_M = 0.01  # the texture repeats every 5.12 m


def texture_table(seed: int = 0) -> np.ndarray:
    """A periodic smooth-noise texture (``TEXTURE_SIZE`` square, values in about [-1, 1], float32): value noise on
    lattices of 32 and 8 texels (0.32 m and 0.08 m), weighted 0.7 and 0.3, wrapped so that it tiles without a
    seam (a seam would be an edge the detector finds)."""
    n = TEXTURE_SIZE
    i = np.arange(n)
    out = np.zeros((n, n), np.float64)
    for cell, weight, salt in ((32, 0.7, 1), (8, 0.3, 2)):
        m = n // cell
        g = np.random.default_rng(seed * 1000 + salt).uniform(-1.0, 1.0, (m, m))
        f = (i % cell) / cell
        f = f * f * (3 - 2 * f)
        i0 = (i // cell) % m
        i1 = (i0 + 1) % m
        rows = g[i0][:, i0] * (1 - f)[None, :] + g[i0][:, i1] * f[None, :]
        rows2 = g[i1][:, i0] * (1 - f)[None, :] + g[i1][:, i1] * f[None, :]
        out += weight * (rows * (1 - f)[:, None] + rows2 * f[:, None])
    return out.astype(np.float32)


@njit(cache=True)
def _hit(ex, ey, qx, qy, ax, ay, bx, by):
    """Horizontal distance from (ex, ey) along (qx, qy) to the segment a-b (inf on a miss)."""
    abx, aby = bx - ax, by - ay
    den = qx * aby - qy * abx
    if abs(den) < 1e-12:
        return math.inf
    apx, apy = ax - ex, ay - ey
    t = (apx * aby - apy * abx) / den
    s = (apx * qy - apy * qx) / den
    if t > 1e-9 and s >= -1e-9 and s <= 1.0 + 1e-9:
        return t
    return math.inf


@njit(cache=True)
def _nearest_candidate(samples, k, ex, ey, qx, qy, a, b):
    """Of the segments named by the azimuth samples ``k - 1``, ``k``, ``k + 1`` (``samples``, -1 for none), the
    one the ray from (ex, ey) along (qx, qy) meets first, and the distance: ``(-1, inf)`` when none."""
    seg, r = -1, math.inf
    last = samples.shape[0] - 1
    for d in range(-1, 2):
        j = samples[min(max(k + d, 0), last)]
        if j >= 0:
            t = _hit(ex, ey, qx, qy, a[j, 0], a[j, 1], b[j, 0], b[j, 1])
            if t < r:
                seg, r = j, t
    return seg, r


@njit(cache=True)
def wedge_segments(ex, ey, heading, lo, hi, step, n, a, b):
    """The segments that may cross the view's azimuths ``heading + [lo, hi]`` (all but those with both ends on the
    same side beyond them: a segment subtends less than 180 deg, and so does the view), ascending, and per one the
    azimuth samples ``heading + lo + step i`` it is tested on: ``first`` to ``last``, those between its ends' one
    sample more either side (the whole view when its ends straddle the direction behind the camera)."""
    m = a.shape[0]
    cand = np.empty(m, np.int64)
    first = np.empty(m, np.int64)
    last = np.empty(m, np.int64)
    k = 0
    for j in range(m):
        ra = _relative_azimuth(a[j, 0] - ex, a[j, 1] - ey, heading)
        rb = _relative_azimuth(b[j, 0] - ex, b[j, 1] - ey, heading)
        if hi - lo < math.pi and ((ra < lo and rb < lo) or (ra > hi and rb > hi)):
            continue
        f, la = 0, n - 1
        if abs(ra - rb) < math.pi:
            f = max(0, int(math.floor((min(ra, rb) - lo) / step)) - 1)
            la = min(n - 1, int(math.ceil((max(ra, rb) - lo) / step)) + 1)
        cand[k], first[k], last[k] = j, f, la
        k += 1
    return cand[:k], first[:k], last[:k]


@njit(cache=True)
def claim_samples(pixels, sample_of, cast, read):
    """The azimuth samples (ascending) the pixels ``pixels`` read (each one's sample ``sample_of[p]`` and its
    neighbours either side, :func:`shade_pixels`) not yet ``cast``, marked cast; ``read`` marks the samples whose
    neighbourhood is claimed already (most pixels share their sample with many others)."""
    last = cast.shape[0] - 1
    new = np.empty(3 * pixels.shape[0], np.int64)
    m = 0
    for j in range(pixels.shape[0]):
        ks = np.int64(sample_of[pixels[j]])
        if read[ks]:
            continue
        read[ks] = True
        for d in range(-1, 2):
            i = min(max(ks + d, 0), last)
            if not cast[i]:
                cast[i] = True
                new[m] = i
                m += 1
    return np.sort(new[:m])


@njit(cache=True)
def cast_azimuths(samples, ex, ey, heading, lo, step, cand, first, last, a, b, n_walls, wall, lintel):
    """For the azimuth samples ``samples`` (ascending) of ``heading + lo + step i``: the nearest wall (``wall[i]``,
    index or -1) and the nearest lintel nearer than it (``lintel[i]``, or -1), among the segments ``cand``
    (ascending) each tested on its samples ``first`` to ``last`` only (:func:`wedge_segments`), the nearest kept,
    the lower index on a tie. A sample's result does not depend on which others are cast with it, so a frame casts
    only the samples its shaded pixels read (:func:`claim_samples`)."""
    m = samples.shape[0]
    best = np.full(m, math.inf)
    best_l = np.full(m, math.inf)
    qx = np.empty(m)
    qy = np.empty(m)
    for k in range(m):
        az = heading + lo + step * samples[k]
        qx[k], qy[k] = math.cos(az), math.sin(az)
        wall[samples[k]] = -1
        lintel[samples[k]] = -1
    for c in range(cand.shape[0]):
        j = cand[c]
        k = np.searchsorted(samples, first[c])
        while k < m and samples[k] <= last[c]:
            i = samples[k]
            t = _hit(ex, ey, qx[k], qy[k], a[j, 0], a[j, 1], b[j, 0], b[j, 1])
            if j < n_walls:
                if t < best[k]:
                    best[k], wall[i] = t, j
            elif t < best_l[k]:
                best_l[k], lintel[i] = t, j
            k += 1
    for k in range(m):
        i = samples[k]
        if lintel[i] >= 0 and not best_l[k] < best[k]:
            lintel[i] = -1


@njit(cache=True)
def cast_samples(ex, ey, heading, lo, hi, step, n, a, b, n_walls):
    """All ``n`` azimuth samples of the view ``heading + [lo, hi]`` cast (:func:`wedge_segments`,
    :func:`cast_azimuths`): per sample the nearest wall and the nearest lintel nearer than it (-1 for none)."""
    cand, first, last = wedge_segments(ex, ey, heading, lo, hi, step, n, a, b)
    wall = np.full(n, -1, np.int64)
    lintel = np.full(n, -1, np.int64)
    cast_azimuths(np.arange(n), ex, ey, heading, lo, step, cand, first, last, a, b, n_walls, wall, lintel)
    return wall, lintel


@njit(cache=True)
def _relative_azimuth(dx, dy, heading):
    """The azimuth of ``(dx, dy)`` relative to ``heading``, in [-pi, pi)."""
    r = math.atan2(dy, dx) - heading
    return (r + math.pi) % (2.0 * math.pi) - math.pi


# The per-pixel loop reads its arrays here, in one function: a helper handed arrays, called per pixel, made it 1.4
# to 3 times slower (their reference counts); the helpers it calls per pixel take scalars, or were there before.
@njit(cache=True, fastmath=True)
def shade_pixels(pixels, q_rel, slope, sample_of, heading, e, a, b, normal, unit, lambert, post_ptr, post_xy, n_walls,
                 sample_wall, sample_lintel, wall_h, door_h, frame_w, texture, tex_contrast, exposure, colours, rgb, label):
    """The pixels ``pixels`` (indices, row by row): what each one's ray meets (the floor, a wall, a lintel, or the
    ceiling) and its colour (0-255, float32 ``rgb`` (N, 3)) and surface ``label`` (N,), as :mod:`vgnav.sim.render`
    describes. Per pixel (all float32 or int32, to keep the memory read small): its ray's horizontal direction
    relative to the heading ``q_rel`` (N, 2), slope (N,) and azimuth sample ``sample_of`` (N,) (its neighbours
    either side are tested too). ``unit`` (S, 2): each segment's unit direction a to b. ``colours`` (4, 3): the
    wall's, the door frame's, the floor's and the ceiling's RGB in [0, 1]."""
    c, s = math.cos(heading), math.sin(heading)
    ex, ey, ez = e[0], e[1], e[2]
    size = texture.shape[0]
    last = sample_wall.shape[0] - 1
    any_lintel = _any_segment(sample_lintel)  # no lintel in view: no pixel needs the lintel test
    head = door_h + frame_w
    for j in range(pixels.shape[0]):
        p = pixels[j]
        qx = c * q_rel[p, 0] - s * q_rel[p, 1]
        qy = s * q_rel[p, 0] + c * q_rel[p, 1]
        ks = np.int64(sample_of[p])
        k0, k1, k2 = sample_wall[max(ks - 1, 0)], sample_wall[ks], sample_wall[min(ks + 1, last)]
        seg, r_wall = -1, math.inf
        if k0 == k1 and k2 == k1:
            if k1 >= 0:  # the ray meets its sample's segment: its line, exactly
                den = normal[k1, 0] * qx + normal[k1, 1] * qy
                if den != 0.0:
                    t = (normal[k1, 0] * (a[k1, 0] - ex) + normal[k1, 1] * (a[k1, 1] - ey)) / den
                    if t > 0.0:
                        seg, r_wall = k1, t
        else:  # near a corner or an occlusion: each candidate
            seg, r_wall = _nearest_candidate(sample_wall, ks, ex, ey, qx, qy, a, b)
        seg_l, r_l = -1, math.inf
        sl = slope[p]
        if any_lintel and (sl > 0.0 or ez >= door_h):  # a ray not going up from below the lintel never meets it
            seg_l, r_l = _nearest_candidate(sample_lintel, ks, ex, ey, qx, qy, a, b)
        kind, r, sid = _surface_met(seg, r_wall, seg_l, r_l, sl, ez, wall_h, door_h)
        if kind == -1:
            hx, hy = ex + qx * r, ey + qy * r
            col = 2
            shade = 1.0 + tex_contrast * _sample(texture, hx, hy, size)
        elif kind == 0:
            hx, hy, hz = ex + qx * r, ey + qy * r, ez + sl * r
            along = (hx - a[sid, 0]) * unit[sid, 0] + (hy - a[sid, 1]) * unit[sid, 1]
            shade = lambert[sid] * (1.0 + tex_contrast * _sample(texture, along + 7.0 * sid, hz, size))
            col = 0
            if hz <= head:
                if sid >= n_walls:
                    col = 1
                else:
                    for m in range(post_ptr[sid], post_ptr[sid + 1]):
                        if (hx - post_xy[m, 0]) ** 2 + (hy - post_xy[m, 1]) ** 2 <= frame_w * frame_w:
                            col = 1
                            break
        else:
            col = 3
            shade = 1.0
        fade = exposure * 255.0 / (1.0 + 0.015 * (r if r < math.inf else 0.0)) * shade
        for ch in range(3):
            v = colours[col, ch] * fade
            rgb[p, ch] = 255.0 if v > 255.0 else (0.0 if v < 0.0 else v)
        label[p] = kind if kind < 0 else sid


@njit(cache=True)
def _any_segment(samples):
    """Whether any of the azimuth samples ``samples`` names a segment (is not -1)."""
    for i in range(samples.shape[0]):
        if samples[i] >= 0:
            return True
    return False


@njit(cache=True, fastmath=True, inline="always")
def _surface_met(seg, r_wall, seg_l, r_l, sl, ez, wall_h, door_h):
    """What a pixel's ray of slope ``sl`` from the eye at height ``ez`` (m) meets, from the nearest wall ``seg`` at
    ``r_wall`` and lintel ``seg_l`` at ``r_l`` (m, horizontal): ``(kind, r, sid)``, ``kind`` -2 the ceiling, -1 the
    floor, 0 the wall (up to ``wall_h``) or lintel (from ``door_h``) ``sid``; ``r`` its distance (m, inf: ceiling)."""
    r_floor = -ez / sl if sl < 0.0 else math.inf
    kind, r, sid = -2, math.inf, -1  # the ceiling
    if r_floor <= r_wall:
        kind, r = -1, r_floor
    elif seg >= 0:
        z = ez + sl * r_wall
        if z >= 0.0 and z <= wall_h:
            kind, r, sid = 0, r_wall, seg
    if seg_l >= 0 and r_l < r_wall and (kind != -1 or r_l < r_floor):
        z = ez + sl * r_l
        if z >= door_h and z <= wall_h:
            kind, r, sid = 0, r_l, seg_l
    return kind, r, sid


@njit(cache=True, fastmath=True)
def _sample(texture, u_m, v_m, size):
    """The texture at (u, v) metres, bilinear, tiled."""
    u, v = u_m * 100.0, v_m * 100.0  # texels of TEXTURE_TEXEL_M
    iu, iv = math.floor(u), math.floor(v)
    fu, fv = u - iu, v - iv
    mask = size - 1  # a power of two
    i0, j0 = int(iu) & mask, int(iv) & mask
    i1, j1 = (i0 + 1) & mask, (j0 + 1) & mask
    top = texture[j0, i0] * (1.0 - fu) + texture[j0, i1] * fu
    bottom = texture[j1, i0] * (1.0 - fu) + texture[j1, i1] * fu
    return top * (1.0 - fv) + bottom * fv


@njit(cache=True)
def shade_claimed(pixels, sample_of, cast, read, heading, lo, step, cand, first, last, n_walls, wall, lintel, q_rel,
                  slope, e, a, b, normal, unit, lambert, post_ptr, post_xy, wall_h, door_h, frame_w, texture,
                  tex_contrast, exposure, colours, rgb, label):
    """The pixels ``pixels`` shaded (:func:`shade_pixels`), the azimuth samples they read cast first where they are
    not yet (:func:`claim_samples`, :func:`cast_azimuths`): one call a batch of a frame's pixels. A batch of every
    pixel casts every sample not yet cast (a sample's result does not depend on which others are cast)."""
    if pixels.shape[0] == sample_of.shape[0]:
        new = np.flatnonzero(~cast)
        cast[:] = True
        read[:] = True
    else:
        new = claim_samples(pixels, sample_of, cast, read)
    if new.shape[0]:
        cast_azimuths(new, e[0], e[1], heading, lo, step, cand, first, last, a, b, n_walls, wall, lintel)
    shade_pixels(pixels, q_rel, slope, sample_of, heading, e, a, b, normal, unit, lambert, post_ptr, post_xy, n_walls,
                 wall, lintel, wall_h, door_h, frame_w, texture, tex_contrast, exposure, colours, rgb, label)


@njit(cache=True)
def frame_profiles(done, axis, index, start, length, pad, width, height, kernel, noise_sigma, bank, offset, sample_of,
                   cast, read, heading, lo, step, cand, first, last, n_walls, wall, lintel, q_rel, slope, e, a, b,
                   normal, unit, lambert, post_ptr, post_xy, wall_h, door_h, frame_w, texture, tex_contrast, exposure,
                   colours, rgb, label):
    """:meth:`RenderedFrame.profiles <vgnav.sim.render.RenderedFrame.profiles>` in one call: the pixels the profiles
    and their blur read claimed (:func:`claim_profiles`) and shaded (:func:`shade_claimed`), then the profiles' grey
    levels (:func:`profile_grey`). ``(grey, pixels shaded)``."""
    pix = claim_profiles(done, axis, index, start, length, pad)
    if pix.shape[0]:
        shade_claimed(pix, sample_of, cast, read, heading, lo, step, cand, first, last, n_walls, wall, lintel, q_rel,
                      slope, e, a, b, normal, unit, lambert, post_ptr, post_xy, wall_h, door_h, frame_w, texture,
                      tex_contrast, exposure, colours, rgb, label)
    return profile_grey(rgb, width, height, axis, index, start, length, kernel, noise_sigma, bank, offset), pix.shape[0]


@njit(cache=True)
def expose(rgb, pixels, noise_sigma, bank, offset, out):
    """``out`` (N, 3) uint8: ``rgb`` (N, 3, float 0-255) of the pixels ``pixels`` (their indices in the image) plus
    Gaussian sensor noise of ``noise_sigma`` grey levels (one draw per pixel, on its luminance), rounded and
    clipped. Pixel ``p``'s draw is ``bank[offset + p]`` (standard normal values): a frame's noise is a window of
    the bank at an offset drawn each frame, so it costs one read per pixel, and a pixel's value is the same
    whichever part of the frame is exposed."""
    for j in range(rgb.shape[0]):
        p = j if pixels.shape[0] == 0 else pixels[j]
        d = bank[offset + p] * noise_sigma
        for ch in range(3):
            v = rgb[j, ch] + d + 0.5
            out[j, ch] = 255 if v >= 255.0 else (0 if v <= 0.0 else np.uint8(v))


@njit(cache=True)
def claim_window(done, x0, y0, x1, y1):
    """The indices (row by row, of an image ``done.shape[1]`` wide) of the pixels of ``[y0, y1) x [x0, x1)`` not yet
    ``done``, marked done."""
    box = np.empty((1, 4), np.int64)
    box[0, 0], box[0, 1], box[0, 2], box[0, 3] = x0, y0, x1, y1
    return claim_boxes(done, box)


@njit(cache=True)
def window_indices(width, x0, y0, x1, y1):
    """The indices (row by row, of an image ``width`` wide) of the pixels of ``[y0, y1) x [x0, x1)``."""
    out = np.empty((y1 - y0) * (x1 - x0), np.int64)
    n = 0
    for j in range(y0, y1):
        for i in range(x0, x1):
            out[n] = j * width + i
            n += 1
    return out


@njit(cache=True)
def claim_boxes(done, boxes):
    """The indices (of an image ``done.shape[1]`` wide) of the pixels of the boxes ``boxes`` (N, 4: x0, y0, x1, y1,
    half-open, already clipped to the image) not yet ``done``, each once, marked done."""
    width = done.shape[1]
    total = 0
    for k in range(boxes.shape[0]):
        total += max(0, boxes[k, 2] - boxes[k, 0]) * max(0, boxes[k, 3] - boxes[k, 1])
    out = np.empty(total, np.int64)
    n = 0
    for k in range(boxes.shape[0]):
        for j in range(boxes[k, 1], boxes[k, 3]):
            for i in range(boxes[k, 0], boxes[k, 2]):
                if not done[j, i]:
                    done[j, i] = True
                    out[n] = j * width + i
                    n += 1
    return out[:n]


@njit(cache=True)
def claim_profiles(done, axis, index, start, length, pad):
    """:func:`claim_boxes` for the pixels ``profile_grey``'s profiles read: each profile grown by ``pad`` (the blur's
    reach) on every side, clipped to the image."""
    height, width = done.shape
    boxes = np.empty((index.shape[0], 4), np.int64)
    for k in range(index.shape[0]):
        lo, hi = index[k] - pad, index[k] + pad + 1
        s0, s1 = start[k] - pad, start[k] + length + pad
        if axis == 0:
            boxes[k, 0], boxes[k, 1], boxes[k, 2], boxes[k, 3] = lo, s0, hi, s1
        else:
            boxes[k, 0], boxes[k, 1], boxes[k, 2], boxes[k, 3] = s0, lo, s1, hi
        boxes[k, 0] = min(max(boxes[k, 0], 0), width)
        boxes[k, 2] = min(max(boxes[k, 2], 0), width)
        boxes[k, 1] = min(max(boxes[k, 1], 0), height)
        boxes[k, 3] = min(max(boxes[k, 3], 0), height)
    return claim_boxes(done, boxes)


GREY_R, GREY_G, GREY_B, GREY_SHIFT = 9798, 19235, 3735, 15
"""OpenCV's fixed-point RGB to grey for 8-bit images: ``(R 9798 + G 19235 + B 3735 + 2^14) >> 15``."""


@njit(cache=True)
def profile_grey(rgb, width, height, axis, index, start, length, kernel, noise_sigma, bank, offset):
    """Grey levels (N, ``length``) uint8 of N pixel profiles: profile ``k`` runs along image axis ``1 - axis`` from
    pixel ``start[k]`` at pixel ``index[k]`` of ``axis`` (``axis`` 0: down column ``index[k]``; 1: along row
    ``index[k]``). Each pixel as the whole image has it: the shaded radiance ``rgb`` (H*W, 3, float32) blurred by
    the separable ``kernel`` (float32, odd length; the image's border replicated), exposed with its noise draw
    ``bank[offset + p]`` (:func:`expose`) and turned grey as OpenCV does (``GREY_*``). The blur is OpenCV's
    Gaussian written out in float32, so a level can differ from the image's by one where OpenCV's own rounding
    falls the other way (about one pixel in 10^5). The radiance round each pixel must be shaded already."""
    n = index.shape[0]
    out = np.empty((n, length), np.uint8)
    r = kernel.shape[0] // 2
    span = 2 * r + 1
    if axis == 0:  # a column profile: its rows' horizontal sums, once each
        runs = np.empty((length + 2 * r, 3), np.float32)
        for k in range(n):
            i = index[k]
            for q in range(length + 2 * r):
                jj = min(max(start[k] + q - r, 0), height - 1)
                runs[q, 0], runs[q, 1], runs[q, 2] = _row_sum(rgb, width, jj, i, kernel, r)
            for t in range(length):
                j = start[k] + t
                a0 = a1 = a2 = np.float32(0.0)
                for a in range(span):  # the vertical sum of the rows' horizontal sums, as OpenCV's separable blur
                    ka = kernel[a]
                    a0 += ka * runs[t + a, 0]
                    a1 += ka * runs[t + a, 1]
                    a2 += ka * runs[t + a, 2]
                out[k, t] = _exposed_grey(a0, a1, a2, bank[offset + j * width + i] * noise_sigma)
        return out
    # row profiles: neighbouring rows' profiles share their horizontal sums (cache, once each)
    r_lo, c_lo = (index.min() - r, start.min()) if n else (0, 0)
    rows_n = index.max() + r - r_lo + 1 if n else 1
    cols_n = start.max() + length - c_lo if n else 1
    cache = np.empty((rows_n, cols_n, 3), np.float32)
    have = np.zeros((rows_n, cols_n), np.bool_)
    for k in range(n):
        j = index[k]
        for a in range(span):
            jr = j + a - r
            jj = min(max(jr, 0), height - 1)
            cj = jr - r_lo
            for t in range(length):
                i = start[k] + t
                ci = i - c_lo
                if not have[cj, ci]:
                    cache[cj, ci, 0], cache[cj, ci, 1], cache[cj, ci, 2] = _row_sum(rgb, width, jj, i, kernel, r)
                    have[cj, ci] = True
        for t in range(length):
            i = start[k] + t
            ci = i - c_lo
            a0 = a1 = a2 = np.float32(0.0)
            for a in range(span):
                ka = kernel[a]
                cj = j + a - r - r_lo
                a0 += ka * cache[cj, ci, 0]
                a1 += ka * cache[cj, ci, 1]
                a2 += ka * cache[cj, ci, 2]
            out[k, t] = _exposed_grey(a0, a1, a2, bank[offset + j * width + i] * noise_sigma)
    return out


@njit(cache=True, inline="always")
def _row_sum(rgb, width, j, i, kernel, r):
    """The blur's horizontal sum at pixel ``(i, j)`` (float32 each channel, the row's border replicated): the first
    pass of OpenCV's separable Gaussian."""
    s0 = s1 = s2 = np.float32(0.0)
    for b in range(-r, r + 1):
        p = j * width + min(max(i + b, 0), width - 1)
        wb = kernel[b + r]
        s0 += wb * rgb[p, 0]
        s1 += wb * rgb[p, 1]
        s2 += wb * rgb[p, 2]
    return s0, s1, s2


@njit(cache=True, inline="always")
def _exposed_grey(r, g, b, d):
    """A blurred radiance ``(r, g, b)`` (0-255) exposed with the noise ``d`` (:func:`expose`: rounded, clipped) and
    turned grey by OpenCV's fixed-point weights."""
    out = 0
    for ch in range(3):
        v = (r if ch == 0 else (g if ch == 1 else b)) + d + 0.5
        c = 255 if v >= 255.0 else (0 if v <= 0.0 else int(v))
        out += c * (GREY_R if ch == 0 else (GREY_G if ch == 1 else GREY_B))
    return (out + (1 << (GREY_SHIFT - 1))) >> GREY_SHIFT
