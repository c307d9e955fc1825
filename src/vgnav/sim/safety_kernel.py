"""The safety monitor's laws compiled (numba): :mod:`vgnav.sim.safety`'s, the same functions, for the batch."""

from __future__ import annotations

from vgnav.geometry.kernels import compiled
from vgnav.sim import safety

__all__ = ["braking_reach", "probe_point", "held"]

braking_reach = compiled(safety.braking_reach)
probe_point = compiled(safety.probe_point)
held = compiled(safety.held)
