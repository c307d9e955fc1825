"""The paper's figures, each from one call (``vgnav figure NAME``): Figs. 3-5 on the paper's set-ups, the rest on
the embedded office.

What each figure needs is computed here, once, by :class:`PaperFigures`
(the rendered camera's views of Figs. 3 and 5, the place model, the Fig. 4
runs, the Fig. 8 run, the plans of Figs. 9 and 10);
:mod:`vgnav.viz.paper_figures` draws it, and :data:`CAPTIONS` says for
each what the paper's figure shows, what vgnav's shows and what differs
(the index page of ``vgnav figure all`` prints them).

| figure | the paper | vgnav (Figs. 3-5 on the paper's set-ups, the rest on the default office) |
|---|---|---|
| ``fig3`` | initial and desired view of the wall/floor line | the rendered camera's two views of the Fig. 4 wall |
| ``fig4`` | wall following from four headings (mm) | the same headings on the Fig. 4 wall, simulated |
| ``fig5`` | initial and desired view of a doorway | the rendered camera's two views of a 0.9 m doorway |
| ``fig6`` | a doorway's visibility region | doorway D1's two places |
| ``fig7`` | a corner's approachability region | corner C2 of room R1 |
| ``fig8`` | a door, then a wall, to a corner | a run R1 -> D1 -> W34 -> corner C24 |
| ``fig9`` | the gateways (some) | the hand-over gateways of two plans |
| ``fig10`` | the place graph (part) | those plans' places and gateways |

The package: :mod:`~vgnav.figures.setups` (the figures' names and set-ups), :mod:`~vgnav.figures.captions` (what
each shows), :mod:`~vgnav.figures.camera_views` (Figs. 3 and 5: the rendered camera's views and their numbers) and
:mod:`~vgnav.figures.paper` (:class:`PaperFigures`: the data of every figure, computed once, and the drawing).
"""

from vgnav.figures.camera_views import CameraPair, CameraView, distance_to_line_px, floor_line_uv
from vgnav.figures.captions import CAPTIONS, Caption
from vgnav.figures.paper import PaperFigures
from vgnav.figures.setups import (DEMO_GOAL, DEMO_START, FIG3_START, FIG5_DOOR_WIDTH_M, FIG5_START, FIG6_DOOR,
                                  FIG7_CORNER, FIG8_GOAL, FIG8_START, FIGURE4_STARTS, FIGURE_NAMES)

__all__ = ["FIGURE_NAMES", "FIGURE4_STARTS", "FIG3_START", "FIG5_START", "FIG5_DOOR_WIDTH_M", "DEMO_START", "DEMO_GOAL",
           "FIG6_DOOR", "FIG7_CORNER", "FIG8_START", "FIG8_GOAL", "Caption", "CAPTIONS", "CameraView", "CameraPair",
           "floor_line_uv", "distance_to_line_px", "PaperFigures"]
