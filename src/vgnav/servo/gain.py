"""Servo gains lambda: constant, and adaptive (larger as the error shrinks)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from vgnav.errors import VgnavError

__all__ = ["ConstantGain", "AdaptiveGain"]


@dataclass(frozen=True)
class ConstantGain:
    """``lambda(e) = lambda_`` (1/s)."""

    lambda_: float = 0.5

    def __post_init__(self):
        if not (math.isfinite(self.lambda_) and self.lambda_ > 0):
            raise VgnavError(f"gain lambda must be positive and finite, got {float(self.lambda_):g}")

    def __call__(self, error_norm_inf: float) -> float:
        return self.lambda_


@dataclass(frozen=True)
class AdaptiveGain:
    """A gain that grows as the error shrinks (the form ViSP's vpAdaptiveGain uses).

    ``lambda(x) = (lambda_0 - lambda_inf) exp(-slope_0 x / (lambda_0 - lambda_inf)) + lambda_inf``

    with ``x = |e|_inf``: ``lambda(0) = lambda_0`` near the goal (fast final
    convergence), ``lambda -> lambda_inf`` for large errors (gentle start),
    and ``slope_0 = -dlambda/dx`` at ``x = 0``. Units 1/s.
    """

    lambda_0: float = 4.0
    lambda_inf: float = 0.4
    slope_0: float = 30.0

    def __post_init__(self):
        values = (self.lambda_0, self.lambda_inf, self.slope_0)
        if not (all(math.isfinite(v) for v in values) and self.lambda_0 > self.lambda_inf > 0 and self.slope_0 > 0):
            raise VgnavError(
                "adaptive gain needs finite lambda_0 > lambda_inf > 0 and slope_0 > 0, got "
                f"{float(self.lambda_0):g}, {float(self.lambda_inf):g}, {float(self.slope_0):g}"
            )

    def __call__(self, error_norm_inf: float) -> float:
        span = self.lambda_0 - self.lambda_inf
        return span * math.exp(-self.slope_0 * error_norm_inf / span) + self.lambda_inf
