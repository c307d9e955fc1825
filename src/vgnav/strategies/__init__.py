"""Relative positioning strategies: wall following, door servoing."""

from vgnav.strategies.base import Command, Proprioception, Reason, Status, Strategy, StrategyStep
from vgnav.strategies.wall_following import WallFollowing, WallFollowingParams

__all__ = ["Command", "Proprioception", "Reason", "Status", "Strategy", "StrategyStep", "WallFollowing",
           "WallFollowingParams"]
