"""End-to-end navigation: plans from the place graph run by the servoing strategies in the simulator."""

from vgnav.navigation.executor import GoTo, NavigationParams, NavigationResult, navigate

__all__ = ["GoTo", "NavigationParams", "NavigationResult", "navigate"]
