"""The camera's projection laws compiled (numba), for the kernels that project: :mod:`vgnav.vision.projection`."""

from __future__ import annotations

from vgnav.geometry.kernels import compiled
from vgnav.vision import projection

__all__ = ["pinhole", "to_pixels"]

pinhole = compiled(projection.pinhole)
""":func:`vgnav.vision.projection.pinhole`, compiled."""

to_pixels = compiled(projection.to_pixels)
""":func:`vgnav.vision.projection.to_pixels`, compiled."""
