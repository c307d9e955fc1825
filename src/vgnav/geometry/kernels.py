"""The geometry's laws compiled for the kernels (numba): the same functions as :mod:`vgnav.geometry.angles`."""

from __future__ import annotations

from numba import njit

from vgnav.geometry import angles

__all__ = ["wrap_scalar"]

wrap_scalar = njit(cache=True)(angles.wrap_scalar)
""":func:`vgnav.geometry.angles.wrap_scalar`, compiled."""
