"""The search's plan compiled (numba): :mod:`vgnav.strategies.search_plan`'s laws, the same functions."""

from __future__ import annotations

from vgnav.geometry.kernels import compiled
from vgnav.strategies import search_plan

__all__ = ["plan_start", "plan_look"]

plan_start = compiled(search_plan.plan_start)
plan_look = compiled(search_plan.plan_look)
