"""The image lines' laws compiled (numba): :mod:`vgnav.vision.line_laws`, the kernels' and the scalar paths of
:mod:`vgnav.vision.lines` (imported there on first use, so that ``import vgnav.vision`` loads no numba)."""

from __future__ import annotations

from vgnav.geometry.kernels import compiled
from vgnav.vision import line_laws

__all__ = ["normalize_scalar", "line_scalar", "nearest_line_scalar"]

normalize_scalar = compiled(line_laws.normalize_scalar)
line_scalar = compiled(line_laws.line_scalar)
nearest_line_scalar = compiled(line_laws.nearest_line_scalar)
