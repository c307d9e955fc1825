"""Floor plans: free space with holes, doorways."""

from vgnav.floorplan.model import Doorway, FloorPlan

__all__ = ["Doorway", "FloorPlan"]
