"""Places (MODEL.md 6): where each landmark can be servoed on, their overlaps, the place graph, plans.

Horopters and visual angles, visibility polygons, door and wall places, places as a cover with
gateways, the place graph (networkx) and planning on it, the fixes a map offers the last stretch;
:func:`build_place_model` does it all for a floor plan and a robot in one call.
"""

from vgnav.places.build import PlaceModel, build_place_model, place_params, place_robot, with_overrides
from vgnav.places.cover import Gateway, Place, find_gateways, uncovered
from vgnav.places.door_place import DoorPlaceParams, door_place_region, door_places, in_door_place
from vgnav.places.fix_sight import FixSight
from vgnav.places.graph import GraphParams, build_place_graph, parse_goal, places_at
from vgnav.places.horopter import horopter, largest_visual_angle, setpoint_distance, visual_angle
from vgnav.places.planning import plan_route
from vgnav.places.visibility import boundary_edges, visibility_polygon
from vgnav.places.wall_frame import WallPlaceParams
from vgnav.places.wall_place import in_wall_place, wall_place_region

__all__ = ["PlaceModel", "build_place_model", "place_params", "place_robot", "with_overrides", "Gateway", "Place",
           "find_gateways", "uncovered", "DoorPlaceParams", "door_place_region", "door_places", "in_door_place",
           "FixSight", "GraphParams", "build_place_graph", "parse_goal", "places_at", "horopter",
           "largest_visual_angle", "setpoint_distance", "visual_angle", "plan_route", "boundary_edges",
           "visibility_polygon", "WallPlaceParams", "in_wall_place", "wall_place_region"]
