"""Floor plans: free space with holes, doorways, their files, and the landmarks extracted from them."""

from vgnav.floorplan.landmarks import ExtractionParams, Landmarks, extract_landmarks
from vgnav.floorplan.loaders import load_floor_plan
from vgnav.floorplan.model import Doorway, FloorPlan

__all__ = ["Doorway", "FloorPlan", "load_floor_plan", "ExtractionParams", "Landmarks", "extract_landmarks"]
