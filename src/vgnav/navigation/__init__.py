"""End-to-end navigation: plans from the place graph run by the servoing strategies in the simulator.

:func:`navigation_setup` builds what a run needs (robot, floor plan, place graph, world, sensor);
:func:`navigate` plans and runs; :class:`NavigationParams` holds the executor's budgets.
"""

from vgnav.navigation.executor import GoTo, NavigationParams, NavigationResult, navigate
from vgnav.navigation.setup import NavigationSetup, navigation_setup

__all__ = ["GoTo", "NavigationParams", "NavigationResult", "NavigationSetup", "navigate", "navigation_setup"]
