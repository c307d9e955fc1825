"""Contact bookkeeping for a closed-loop run: the smallest clearance seen and the number of contacts."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ContactLog"]


@dataclass
class ContactLog:
    """Fed the robot disc's clearance (m, negative inside a wall) each frame; a contact is counted when the
    disc starts to overlap a wall (not again while it stays overlapping)."""

    min_clearance_m: float = float("inf")
    contacts: int = 0
    touching: bool = False

    def record(self, clearance_m: float) -> float:
        self.min_clearance_m = min(self.min_clearance_m, clearance_m)
        if clearance_m < 0 and not self.touching:
            self.contacts += 1
        self.touching = clearance_m < 0
        return clearance_m
