"""Camera faults beyond per-frame noise: wrappers around any simulated camera
(:class:`~vgnav.sim.geometric_sensor.CameraModel`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.sim.geometric_sensor import CameraModel

__all__ = ["Blackout"]


@dataclass
class Blackout:
    """The camera goes dark for good at ``t_off_s`` (simulated seconds): every later frame is ``None``."""

    sensor: CameraModel
    t_off_s: float

    def observe(self, t_s: float, wTc: np.ndarray, attend=None):
        return self.sensor.observe(t_s, wTc, attend) if t_s < self.t_off_s else None
