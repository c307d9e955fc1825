"""The figures' names and set-ups: Fig. 4's starts (Fig. 3's initial view the first), Fig. 5's doorway and start, the
office's landmarks and routes of Figs. 6-10 and the demo's route."""

from __future__ import annotations

import math

__all__ = ["FIGURE_NAMES", "FIGURE4_STARTS", "FIG3_START", "FIG5_START", "FIG5_DOOR_WIDTH_M", "DEMO_START", "DEMO_GOAL",
           "FIG6_DOOR", "FIG7_CORNER", "FIG8_START", "FIG8_GOAL", "pose_of"]

FIGURE_NAMES = ("fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10")
FIGURE4_STARTS = ((-30.0, 1.0), (-120.0, 0.5), (0.0, -1.0), (-90.0, 1.0))  # (heading deg, offset m), the paper's order
FIG3_START = FIGURE4_STARTS[0]  # Fig. 3's initial view: Fig. 4's first start
FIG5_START = "-2.6,0.6,0"       # Fig. 5's initial view: 2.6 m before the doorway, 0.6 m left of its axis
FIG5_DOOR_WIDTH_M = 0.9         # the door set-up's doorway (vgnav servo door's default)
DEMO_START = "3.5,2.5,0"      # room R1 of the default map, facing along the room
DEMO_GOAL = "15,2.5,90"       # room R3: through D1, along the corridor, through D3
FIG6_DOOR = "door:D1"         # between room R1 and the corridor
FIG7_CORNER = "corner:C2"     # room R1's south-west corner, between walls W2 and W3
FIG8_START = "3.5,2.5,90"     # room R1, facing doorway D1
FIG8_GOAL = "corner:C24"      # the corridor's west end: through D1, then along W34


def pose_of(text: str) -> tuple[float, float, float]:
    """A set-up's pose ``"X,Y,THETA_DEG"`` as ``(x_m, y_m, theta_rad)``."""
    x, y, th = (float(v) for v in text.split(","))
    return x, y, math.radians(th)
