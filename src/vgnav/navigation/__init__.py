"""Navigation: plans from the place graph run by the servoing strategies on the robot's body (MODEL.md 6-7).

The pieces, each its own module: :mod:`~vgnav.navigation.localization` (where the robot believes it is, behind the
:class:`~vgnav.interfaces.ports.Localization` port), :mod:`~vgnav.navigation.goto` (a move to a pose on odometry and
landmark fixes), :mod:`~vgnav.navigation.backoff` (getting clear after the safety monitor's stop),
:mod:`~vgnav.navigation.planner` (plans, and what failures taught), :mod:`~vgnav.navigation.runs` (one plan step run
as its task expression), :mod:`~vgnav.navigation.navigate` (the whole navigation). The robot talks to the world through
its :class:`~vgnav.interfaces.ports.Body` only: a simulated run is :func:`vgnav.sim.navigation.navigate`.
"""

from vgnav.navigation.backoff import BackOff
from vgnav.navigation.goto import GoTo, go_to
from vgnav.navigation.localization import OdometryLocalization, PoseUncertainty
from vgnav.navigation.navigate import NavigationOutcome, last_stretch, navigate
from vgnav.navigation.params import NavigationParams
from vgnav.navigation.planner import Planner, fix_sight, stretch_roadmap
from vgnav.navigation.runs import EdgeOutcome, EdgeRunner, Runs

__all__ = ["BackOff", "GoTo", "go_to", "OdometryLocalization", "PoseUncertainty", "NavigationOutcome", "last_stretch",
           "navigate", "NavigationParams", "Planner", "fix_sight", "stretch_roadmap", "EdgeOutcome", "EdgeRunner", "Runs"]
