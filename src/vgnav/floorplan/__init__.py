"""Floor plans: free space with holes, doorways, and their files."""

from vgnav.floorplan.loaders import load_floor_plan
from vgnav.floorplan.model import Doorway, FloorPlan

__all__ = ["Doorway", "FloorPlan", "load_floor_plan"]
