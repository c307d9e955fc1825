"""Relative positioning strategies (MODEL.md 5): wall following, door servoing, and the pan search and
centring they share; each a tick-by-tick state machine ending in success or a failure reason."""

from vgnav.interfaces import Command, Proprioception, Reason, Status, Strategy, StrategyStep
from vgnav.strategies.centring import centring_command, centring_pan_rate
from vgnav.strategies.door_servoing import DoorServoing, DoorServoingParams
from vgnav.strategies.search import PanSearch, SearchParams, SearchPlan
from vgnav.strategies.wall_following import WallFollowing, WallFollowingParams

__all__ = ["Command", "Proprioception", "Reason", "Status", "Strategy", "StrategyStep", "centring_command",
           "centring_pan_rate", "DoorServoing", "DoorServoingParams", "PanSearch", "SearchParams", "SearchPlan",
           "WallFollowing", "WallFollowingParams"]
