"""Sensor faults beyond per-frame noise: wrappers around any :class:`~vgnav.sim.sensor.Sensor`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.sim.sensor import Measurement, Sensor

__all__ = ["Blackout"]


@dataclass
class Blackout:
    """The camera goes dark for good at ``t_off_s`` (simulated seconds): every later frame is ``None``."""

    sensor: Sensor
    t_off_s: float

    def measure(self, t_s: float, wTc: np.ndarray, attend=None) -> Measurement | None:
        return self.sensor.measure(t_s, wTc, attend) if t_s < self.t_off_s else None
