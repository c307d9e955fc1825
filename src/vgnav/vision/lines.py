"""Image lines: (rho, theta) parameters, projection of 3-D lines and segments.

An image line is ``x cos(theta) + y sin(theta) = rho`` in normalized
coordinates. ``(rho, theta)`` and ``(-rho, theta + pi)`` are one line; the
canonical form (:func:`normalize_line`) has ``rho >= 0`` and
``theta in (-pi, pi]`` (``theta in (-pi/2, pi/2]`` when ``rho = 0``).

A 3-D line through camera-frame points ``P1, P2`` projects to the trace on
the image plane ``Z = 1`` of its *interpretation plane* through the optical
centre, whose normal is ``n = P1 x P2``: ``n_x x + n_y y + n_z = 0``, so
``(cos theta, sin theta) = (n_x, n_y) / k`` and ``rho = -n_z / k`` with
``k = |(n_x, n_y)|``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from vgnav.geometry.angles import wrap_angle
from vgnav.vision.camera import CameraIntrinsics

__all__ = [
    "normalize_line",
    "nearest_line_representation",
    "line_through_image_points",
    "rotate_line",
    "project_line",
    "plane_through_line",
    "clip_segment_to_rectangle",
    "SegmentProjection",
    "project_segments",
]


def _kernel():
    """:mod:`vgnav.vision.lines_kernel`, imported on first use (``import vgnav.vision`` loads no numba)."""
    from vgnav.vision import lines_kernel

    return lines_kernel


def normalize_line(rho, theta):
    """Canonical ``(rho, theta)``: ``rho >= 0``, ``theta`` in ``(-pi, pi]``.

    ``(rho, theta) -> (-rho, theta + pi)`` when ``rho < 0``; a line through
    the principal point (``rho = 0``) takes ``theta`` in ``(-pi/2, pi/2]``.
    Element-wise on arrays.
    """
    if isinstance(rho, float) and isinstance(theta, float):  # a scalar (python float or numpy float64)
        return _kernel().normalize_scalar(rho, theta)
    rho = np.asarray(rho, dtype=float)
    theta = np.asarray(theta, dtype=float)
    flip = rho < 0
    rho_n = np.where(flip, -rho, rho) + 0.0  # + 0.0 turns -0.0 into 0.0
    theta_n = np.asarray(wrap_angle(np.where(flip, theta + np.pi, theta)))
    at_centre = rho_n == 0
    theta_half = np.asarray(wrap_angle(2.0 * theta_n)) / 2.0  # representative in (-pi/2, pi/2]
    theta_n = np.where(at_centre, theta_half, theta_n)
    if rho_n.ndim == 0:
        return float(rho_n), float(theta_n)
    return rho_n, theta_n


def nearest_line_representation(rho, theta, rho_ref, theta_ref):
    """The representation of the line ``(rho, theta)`` closest to ``(rho_ref, theta_ref)``.

    Chooses between ``(rho, theta)`` and ``(-rho, theta + pi)`` the one with
    the smaller ``(rho - rho_ref)^2 + wrap(theta - theta_ref)^2``, and
    returns it with ``theta`` unwrapped to within pi of ``theta_ref``, so a
    line crossing the principal point keeps a continuous error.
    """
    if all(isinstance(v, float) for v in (rho, theta, rho_ref, theta_ref)):
        return _kernel().nearest_line_scalar(float(rho), float(theta), float(rho_ref), float(theta_ref))
    d_theta_same = wrap_angle(np.asarray(theta, float) - theta_ref)
    d_theta_flip = wrap_angle(np.asarray(theta, float) + np.pi - theta_ref)
    cost_same = (np.asarray(rho, float) - rho_ref) ** 2 + d_theta_same**2
    cost_flip = (-np.asarray(rho, float) - rho_ref) ** 2 + d_theta_flip**2
    flip = cost_flip < cost_same
    rho_out = np.where(flip, -np.asarray(rho, float), rho)
    theta_out = np.asarray(theta_ref) + np.where(flip, d_theta_flip, d_theta_same)
    if np.ndim(rho_out) == 0:
        return float(rho_out), float(theta_out)
    return rho_out, theta_out


def _line_from_homogeneous(n):
    """(rho, theta) of ``n_x x + n_y y + n_z = 0`` for rows ``n`` (N, 3); NaN when degenerate."""
    n = np.atleast_2d(np.asarray(n, dtype=float))
    k = np.hypot(n[:, 0], n[:, 1])
    scale = np.linalg.norm(n, axis=1)
    ok = k > 1e-12 * np.maximum(scale, 1e-300)
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = np.where(ok, -n[:, 2] / k, np.nan)
        theta = np.where(ok, np.arctan2(n[:, 1], n[:, 0]), np.nan)
    rho, theta = normalize_line(rho, theta)
    return np.asarray(rho), np.asarray(theta), ok


def line_through_image_points(xy1, xy2):
    """The image line through normalized points ``xy1`` and ``xy2`` ((2,) or (N, 2)).

    The homogeneous line is ``[x1, y1, 1] x [x2, y2, 1]``. Returns canonical
    ``(rho, theta)``; NaN when the points coincide.
    """
    if np.ndim(xy1) == 1 and np.ndim(xy2) == 1:
        x1, y1 = float(xy1[0]), float(xy1[1])
        x2, y2 = float(xy2[0]), float(xy2[1])
        return _kernel().line_scalar(y1 - y2, x2 - x1, x1 * y2 - y1 * x2)
    a = np.atleast_2d(np.asarray(xy1, float))
    b = np.atleast_2d(np.asarray(xy2, float))
    ha = np.column_stack([a, np.ones(len(a))])
    hb = np.column_stack([b, np.ones(len(b))])
    rho, theta, _ = _line_from_homogeneous(np.cross(ha, hb))
    if np.ndim(xy1) == 1:
        return float(rho[0]), float(theta[0])
    return rho, theta


def rotate_line(rho, theta, R):
    """The image line ``(rho, theta)`` seen by a camera rotated by ``R`` about its optical centre.

    Points map by ``x' ~ R x``; the homogeneous line ``l = (cos theta,
    sin theta, -rho)`` maps by ``l' = R l`` (R orthonormal). Returns the
    canonical ``(rho', theta')``; NaN when the line goes to infinity.
    """
    c, s, m = math.cos(theta), math.sin(theta), -float(rho)
    R = np.asarray(R, float)
    return _kernel().line_scalar(R[0, 0] * c + R[0, 1] * s + R[0, 2] * m, R[1, 0] * c + R[1, 1] * s + R[1, 2] * m,
                        R[2, 0] * c + R[2, 1] * s + R[2, 2] * m)


def project_line(P1, P2):
    """Project the infinite 3-D line through camera-frame points ``P1``, ``P2``.

    Returns ``(rho, theta, ok)``: canonical parameters of its image, NaN
    with ``ok = False`` when the line passes through the optical centre (it
    images to a point), lies in the plane ``Z = 0`` (its image is at
    infinity) or has no point in front of the camera (parallel to the image
    plane at ``Z < 0``). Scalars for (3,) inputs, arrays for (N, 3). For a
    segment, and whether any of it is in the image, use
    :func:`project_segments`.
    """
    A, B = np.atleast_2d(np.asarray(P1, float)), np.atleast_2d(np.asarray(P2, float))
    rho, theta, ok = _line_from_homogeneous(np.cross(A, B))
    scale = np.maximum(np.abs(A[:, 2]) + np.abs(B[:, 2]), 1e-300)
    behind = (np.abs(B[:, 2] - A[:, 2]) <= 1e-12 * scale) & (A[:, 2] <= 0)
    ok = ok & ~behind
    rho = np.where(ok, rho, np.nan)
    theta = np.where(ok, theta, np.nan)
    if np.ndim(P1) == 1:
        return float(rho[0]), float(theta[0]), bool(ok[0])
    return rho, theta, ok


def plane_through_line(P1, P2, normal_hint=None) -> np.ndarray:
    """A plane ``(A, B, C, D)`` with ``A X + B Y + C Z + D = 0`` containing the 3-D line P1-P2.

    Its unit normal is ``normal_hint`` made orthogonal to the line's
    direction ``u`` (Gram-Schmidt); by default the plane through the line
    perpendicular to the interpretation plane, ``n = u x (P1 x P2)``, which
    never contains the optical centre (``D != 0``) unless the line does.
    """
    P1 = np.asarray(P1, dtype=float)
    P2 = np.asarray(P2, dtype=float)
    u = P2 - P1
    u = u / np.linalg.norm(u)
    if normal_hint is None:
        n = np.cross(u, np.cross(P1, P2))
    else:
        h = np.asarray(normal_hint, dtype=float)
        n = h - (h @ u) * u
    n = n / np.linalg.norm(n)
    return np.array([n[0], n[1], n[2], -(n @ P1)])


def clip_segment_to_rectangle(a, b, bounds):
    """Liang-Barsky clipping of 2-D segments ``a``-``b`` (N, 2) to ``bounds = (x0, x1, y0, y1)``.

    Returns ``(a_clipped, b_clipped, inside)``; clipped ends are NaN where
    no part of the segment lies in the rectangle.
    """
    a = np.atleast_2d(np.asarray(a, float))
    b = np.atleast_2d(np.asarray(b, float))
    x0, x1, y0, y1 = bounds
    d = b - a
    t_lo = np.zeros(len(a))
    t_hi = np.ones(len(a))
    inside = np.all(np.isfinite(a) & np.isfinite(b), axis=1)
    # p t <= q for each of the four edges
    for p, q in ((-d[:, 0], a[:, 0] - x0), (d[:, 0], x1 - a[:, 0]), (-d[:, 1], a[:, 1] - y0), (d[:, 1], y1 - a[:, 1])):
        parallel = p == 0
        inside &= ~(parallel & (q < 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = q / p
        t_lo = np.where(~parallel & (p < 0), np.maximum(t_lo, r), t_lo)
        t_hi = np.where(~parallel & (p > 0), np.minimum(t_hi, r), t_hi)
    inside &= t_lo <= t_hi
    a_c = np.where(inside[:, None], a + t_lo[:, None] * d, np.nan)
    b_c = np.where(inside[:, None], a + t_hi[:, None] * d, np.nan)
    return a_c, b_c, inside


@dataclass(frozen=True)
class SegmentProjection:
    """Images of N 3-D segments.

    ``status`` (N,) is one of ``"visible"`` (some part is inside the image),
    ``"behind"`` (no part in front of the camera), ``"outside_image"`` (in
    front but outside the image) or ``"degenerate"`` (through the optical
    centre). ``rho``/``theta`` are the image line's canonical parameters
    (NaN unless visible). ``ends_xy``/``ends_uv`` (N, 2, 2) are the visible
    part's end points in normalized and pixel coordinates, and
    ``ends_cam`` (N, 2, 3) the matching 3-D points on the segment (NaN
    unless visible).
    """

    rho: np.ndarray
    theta: np.ndarray
    status: np.ndarray
    ends_xy: np.ndarray
    ends_uv: np.ndarray
    ends_cam: np.ndarray

    @property
    def visible(self) -> np.ndarray:
        return self.status == "visible"


def project_segments(P1, P2, intrinsics: CameraIntrinsics, min_depth_m: float = 1e-3) -> SegmentProjection:
    """Project camera-frame segments ``P1``-``P2`` ((3,) or (N, 3)) and keep their visible parts.

    The segment is first clipped to ``Z >= min_depth_m`` (what lies behind
    the camera has no image), projected (``x = X/Z``: a segment in front of
    the camera images to a segment), then clipped to the image rectangle.
    The visible part's ends are mapped back to the segment in 3-D (by the
    ray through each end), so callers can measure it on the floor.
    """
    P1 = np.atleast_2d(np.asarray(P1, float))
    P2 = np.atleast_2d(np.asarray(P2, float))
    n = len(P1)
    d = P2 - P1
    z1, z2 = P1[:, 2], P2[:, 2]
    dz = z2 - z1
    # clip to Z >= min_depth_m
    with np.errstate(divide="ignore", invalid="ignore"):
        t_cross = (min_depth_m - z1) / dz
    t_lo = np.where(z1 >= min_depth_m, 0.0, np.where(dz > 0, t_cross, np.inf))
    t_hi = np.where(z2 >= min_depth_m, 1.0, np.where(dz < 0, t_cross, -np.inf))
    in_front = t_lo <= t_hi
    A = P1 + np.where(in_front, t_lo, 0.0)[:, None] * d
    B = P1 + np.where(in_front, t_hi, 1.0)[:, None] * d
    with np.errstate(divide="ignore", invalid="ignore"):
        a_xy = np.where(in_front[:, None], A[:, :2] / A[:, 2:3], np.nan)
        b_xy = np.where(in_front[:, None], B[:, :2] / B[:, 2:3], np.nan)
    a_c, b_c, inside = clip_segment_to_rectangle(a_xy, b_xy, intrinsics.normalized_bounds)
    rho, theta, ok = _line_from_homogeneous(np.cross(P1, P2))
    status = np.full(n, "visible", dtype=object)
    status[in_front & ~inside] = "outside_image"
    status[~in_front] = "behind"
    status[~ok] = "degenerate"
    vis = status == "visible"
    ends_xy = np.stack([a_c, b_c], axis=1)
    ends_xy[~vis] = np.nan
    # back to 3-D: the point P1 + s d of the segment nearest the ray lambda [x, y, 1]
    # (normal equations of min |P1 + s d - lambda r|^2, solved for all segments at once)
    ends_cam = np.full((n, 2, 3), np.nan)
    idx = np.flatnonzero(vis)
    for j in range(2):
        r = np.column_stack([ends_xy[idx, j, :], np.ones(len(idx))])
        dd = np.einsum("ij,ij->i", d[idx], d[idx])
        dr = np.einsum("ij,ij->i", d[idx], r)
        rr = np.einsum("ij,ij->i", r, r)
        dp = np.einsum("ij,ij->i", d[idx], P1[idx])
        rp = np.einsum("ij,ij->i", r, P1[idx])
        det = dd * rr - dr * dr
        s_param = (-dp * rr + dr * rp) / det
        ends_cam[idx, j] = P1[idx] + s_param[:, None] * d[idx]
    rho = np.where(vis, rho, np.nan)
    theta = np.where(vis, theta, np.nan)
    return SegmentProjection(
        rho=rho,
        theta=theta,
        status=status,
        ends_xy=ends_xy,
        ends_uv=intrinsics.to_pixels(ends_xy),
        ends_cam=ends_cam,
    )
