"""Places (MODEL.md 6): where a landmark can be servoed on. The horopters of a doorway so far."""

from vgnav.places.horopter import horopter, largest_visual_angle, setpoint_distance, visual_angle

__all__ = ["horopter", "largest_visual_angle", "setpoint_distance", "visual_angle"]
