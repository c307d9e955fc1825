"""The robot's interfaces, at the bottom of the package: what the robot's software and the world (a simulator, a
real robot's driver) exchange, importing nothing of vgnav above them.

- :mod:`~vgnav.interfaces.status`: :class:`Status`, :class:`Reason` (enums);
- :mod:`~vgnav.interfaces.motion`: :class:`Command`, :class:`Proprioception`, the base's limit law
  (:func:`limited_rates`);
- :mod:`~vgnav.interfaces.measurement`: :class:`Measurement` and its observations;
- :mod:`~vgnav.interfaces.ports`: the :class:`Body` port (sense, act) and its :class:`Sensing`, a
  :class:`CameraFrame`, :class:`Perception`, the :class:`Localization` port and its :class:`PoseFix`, the
  :class:`Strategy` and :class:`Process` protocols.
"""

from vgnav.interfaces.measurement import LineObservation, Measurement, PointObservation
from vgnav.interfaces.motion import STOP, Command, Proprioception, applied_base_rates, limited_rates
from vgnav.interfaces.ports import (Body, CameraFrame, Localization, Perception, PoseFix, Process, Sensing, Strategy,
                                    StrategyStep)
from vgnav.interfaces.status import Reason, Status

__all__ = ["Status", "Reason", "Command", "STOP", "Proprioception", "limited_rates", "applied_base_rates",
           "PointObservation", "LineObservation", "Measurement", "CameraFrame", "Sensing", "Body", "Perception",
           "PoseFix", "Localization", "StrategyStep", "Strategy", "Process"]
