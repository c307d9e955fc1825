"""Image features and their interaction matrices (MODEL.md 3).

The interaction matrix ``L`` relates the feature velocity to the camera's
velocity screw ``T = [vx, vy, vz, wx, wy, wz]`` (m/s, rad/s, camera frame,
the camera moving among static landmarks): ``ds/dt = L T``.

Functions broadcast: scalar inputs give one ``(2, 6)`` matrix, arrays of N
features give ``(N, 2, 6)``; :func:`stack_interaction_matrices` turns that
into the ``(2N, 6)`` matrix of a task. The feature classes, like ViSP's
``vpFeaturePoint`` / ``vpFeatureLine``, hold a measurement and know their
interaction matrix and their error with respect to a desired feature.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from vgnav.errors import VgnavError
from vgnav.geometry.angles import wrap_angle
from vgnav.vision.line_interaction import line_interaction_rows, line_rows_cos_sin
from vgnav.vision.lines import nearest_line_representation
from vgnav.vision.point_laws import point_x_row, point_y_row

__all__ = [
    "point_x_row",
    "point_y_row",
    "point_interaction_matrix",
    "line_interaction_matrix",
    "stack_interaction_matrices",
    "Feature",
    "PointFeature",
    "PointFeatures",
    "LineFeature",
    "MeanAbscissaFeature",
]


def point_interaction_matrix(x, y, Z) -> np.ndarray:
    """Interaction matrix of a normalized image point ``(x, y)`` at depth ``Z`` (m): the rows
    :func:`point_x_row` and :func:`point_y_row`.

    ``L_x = [-1/Z, 0, x/Z, x y, -(1 + x^2), y]``
    ``L_y = [0, -1/Z, y/Z, 1 + y^2, -x y, -x]``

    Scalars give ``(2, 6)``; arrays of shape ``(N,)`` give ``(N, 2, 6)``.
    """
    if type(x) is float and type(y) is float and type(Z) is float:  # one point
        if not Z > 0:
            raise VgnavError(f"point depth Z must be positive, got {Z:g}")
        return np.array([point_x_row(x, y, Z), point_y_row(x, y, Z)])
    x, y, Z = (np.asarray(v, dtype=float) for v in (x, y, Z))
    if np.any(~(Z > 0)):
        raise VgnavError(f"point depth Z must be positive, got {float(np.ravel(Z[~(Z > 0)])[0]):g}")
    L = np.zeros(np.broadcast_shapes(x.shape, y.shape, Z.shape) + (2, 6))
    for i, row in enumerate((point_x_row(x, y, Z), point_y_row(x, y, Z))):
        for j, value in enumerate(row):
            L[..., i, j] = value
    return L


def line_interaction_matrix(rho, theta, plane) -> np.ndarray:
    """Interaction matrix of the image line ``x cos(theta) + y sin(theta) = rho``.

    The line lies on the 3-D plane ``A X + B Y + C Z + D = 0`` (camera
    frame, ``plane = (A, B, C, D)``, ``D != 0``: the plane must not contain
    the optical centre). Espiau, Chaumette and Rives (1992):

    ``lambda_rho   = (A rho cos(theta) + B rho sin(theta) + C) / D``
    ``lambda_theta = (A sin(theta) - B cos(theta)) / D``
    ``L_rho   = [lambda_rho cos, lambda_rho sin, -lambda_rho rho, (1 + rho^2) sin, -(1 + rho^2) cos, 0]``
    ``L_theta = [lambda_theta cos, lambda_theta sin, -lambda_theta rho, -rho cos, -rho sin, -1]``

    Rows are rho then theta (the law :func:`~vgnav.vision.line_interaction.line_interaction_rows`, for N
    lines :func:`~vgnav.vision.line_interaction.line_rows_cos_sin` on arrays). Any plane through the 3-D line
    gives the same matrix. Scalars with ``plane`` (4,) give ``(2, 6)``; N lines with
    planes (N, 4) give ``(N, 2, 6)``.
    """
    if type(rho) is float and type(theta) is float and isinstance(plane, tuple) and len(plane) == 4:
        A, B, C, D = (float(v) for v in plane)  # one line: the law on floats
        if abs(D) < 1e-12:
            raise VgnavError("line plane passes through the optical centre (D = 0): choose another plane through the line")
        return np.array(line_interaction_rows(rho, theta, A, B, C, D))
    rho = np.asarray(rho, dtype=float)
    theta = np.asarray(theta, dtype=float)
    plane = np.asarray(plane, dtype=float)
    A, B, C, D = (plane[..., i] for i in range(4))
    if np.any(np.abs(D) < 1e-12):
        raise VgnavError("line plane passes through the optical centre (D = 0): choose another plane through the line")
    L = np.zeros(np.broadcast_shapes(rho.shape, theta.shape, A.shape) + (2, 6))
    for i, row in enumerate(line_rows_cos_sin(rho, np.cos(theta), np.sin(theta), A, B, C, D)):
        for j, value in enumerate(row):
            L[..., i, j] = value
    return L


def stack_interaction_matrices(L) -> np.ndarray:
    """``(N, k, 6)`` per-feature matrices to the ``(N k, 6)`` matrix of a task."""
    L = np.asarray(L, dtype=float)
    return L.reshape(-1, L.shape[-1])


@runtime_checkable
class Feature(Protocol):
    """What a servo task needs of a feature."""

    @property
    def s(self) -> np.ndarray:  # the measured values, (k,)
        ...

    def interaction_matrix(self) -> np.ndarray:  # (k, 6)
        ...

    def error(self, desired: "Feature") -> np.ndarray:  # s - s_d, (k,), angles wrapped
        ...

    def aligned_to(self, desired: "Feature") -> "Feature":  # same feature, representation nearest desired
        ...


@dataclass(frozen=True)
class PointFeature:
    """A normalized image point ``(x, y)`` and its depth ``Z`` (m)."""

    x: float
    y: float
    Z: float

    @property
    def s(self) -> np.ndarray:
        return np.array([self.x, self.y])

    def interaction_matrix(self) -> np.ndarray:
        return point_interaction_matrix(self.x, self.y, self.Z)

    def error(self, desired: "PointFeature") -> np.ndarray:
        """``s - s_d = [x - x_d, y - y_d]``."""
        return self.s - desired.s

    def aligned_to(self, desired: "PointFeature") -> "PointFeature":
        return self


def _kernel():
    """:mod:`vgnav.vision.features_kernel`, imported on first use (``import vgnav.vision`` loads no numba)."""
    module = sys.modules.get("vgnav.vision.features_kernel")
    if module is None:
        from vgnav.vision import features_kernel as module
    return module


class PointFeatures:
    """N normalized image points ``xy`` (N, 2) and their depths ``Z`` (N,) (m) as one feature of 2N values,
    ``s = (x_1, y_1, ..., x_N, y_N)``: the points of a task held as arrays.

    Its interaction matrix stacks the points' rows (:func:`point_x_row`, :func:`point_y_row`),
    ``L = [L_x1; L_y1; ...; L_xN; L_yN]`` (2N x 6), the same numbers as :func:`point_interaction_matrix`
    point by point, built by the rows' law compiled (:func:`~vgnav.vision.features_kernel.point_set_interaction`).
    """

    __slots__ = ("_xy", "_Z", "_s")

    def __init__(self, xy, Z):
        xy, Z = np.ascontiguousarray(xy, dtype=float), np.ascontiguousarray(Z, dtype=float)
        if xy.ndim != 2 or xy.shape[1] != 2 or Z.shape != (xy.shape[0],):
            raise VgnavError(f"points need xy of shape (N, 2) and Z of shape (N,), got {xy.shape} and {Z.shape}")
        self._xy, self._Z, self._s = xy, Z, xy.reshape(-1)

    xy = property(lambda self: self._xy, doc="The normalized image points (N, 2).")
    Z = property(lambda self: self._Z, doc="Their depths (N,), m.")
    s = property(lambda self: self._s, doc="``(x_1, y_1, ..., x_N, y_N)`` (a view of ``xy``).")

    def __repr__(self) -> str:
        return f"PointFeatures(xy={self._xy.tolist()!r}, Z={self._Z.tolist()!r})"

    def interaction_matrix(self) -> np.ndarray:
        L, ok = _kernel().point_set_interaction(self._xy, self._Z)
        if not ok:
            raise VgnavError(f"point depth Z must be positive, got {float(self._Z[~(self._Z > 0)][0]):g}")
        return L

    def error(self, desired: "PointFeatures") -> np.ndarray:
        """``s - s_d``, point by point."""
        if desired._s.shape != self._s.shape:
            raise VgnavError(f"{len(self._xy)} points against {len(desired._xy)} desired ones")
        return self._s - desired._s

    def aligned_to(self, desired: "PointFeatures") -> "PointFeatures":
        return self


@dataclass(frozen=True)
class LineFeature:
    """An image line ``(rho, theta)`` and a 3-D plane ``(A, B, C, D)`` through it (camera frame)."""

    rho: float
    theta: float
    plane: tuple[float, float, float, float]

    @property
    def s(self) -> np.ndarray:
        return np.array([self.rho, self.theta])

    def interaction_matrix(self) -> np.ndarray:
        return line_interaction_matrix(self.rho, self.theta, self.plane)

    def aligned_to(self, desired: "LineFeature") -> "LineFeature":
        """The same line written ``(rho, theta)`` or ``(-rho, theta + pi)``, whichever is nearer ``desired``."""
        rho, theta = nearest_line_representation(self.rho, self.theta, desired.rho, desired.theta)
        return LineFeature(rho, theta, tuple(self.plane))

    def error(self, desired: "LineFeature") -> np.ndarray:
        """``[rho - rho_d, wrap(theta - theta_d)]`` in the representation nearest ``desired``."""
        a = self.aligned_to(desired)
        return np.array([a.rho - desired.rho, wrap_angle(a.theta - desired.theta)])


@dataclass(frozen=True)
class MeanAbscissaFeature:
    """The mean abscissa ``x_m = (1/N) sum x_i`` of image points (paper 2.3: the doorway's image midpoint).

    Its interaction matrix is the mean of the points' ``L_x`` rows (1 x 6),
    which needs their depths.
    """

    points: tuple[PointFeature, ...]

    @property
    def s(self) -> np.ndarray:
        return np.array([sum(p.x for p in self.points) / len(self.points)])

    def interaction_matrix(self) -> np.ndarray:
        n = len(self.points)
        if any(not p.Z > 0 for p in self.points):
            raise VgnavError(f"point depth Z must be positive, got {next(p.Z for p in self.points if not p.Z > 0):g}")
        rows = [point_x_row(p.x, p.y, p.Z) for p in self.points]
        return np.array([[sum(col) for col in zip(*rows)]]) / n  # the mean of the points' L_x rows

    def error(self, desired: "MeanAbscissaFeature") -> np.ndarray:
        return self.s - desired.s

    def aligned_to(self, desired: "MeanAbscissaFeature") -> "MeanAbscissaFeature":
        return self
