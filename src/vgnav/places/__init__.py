"""Places (MODEL.md 6): where a landmark can be servoed on: horopters and visibility polygons so far."""

from vgnav.places.horopter import horopter, largest_visual_angle, setpoint_distance, visual_angle
from vgnav.places.visibility import boundary_edges, visibility_polygon

__all__ = ["horopter", "largest_visual_angle", "setpoint_distance", "visual_angle", "boundary_edges",
           "visibility_polygon"]
