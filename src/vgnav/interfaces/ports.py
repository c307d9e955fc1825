"""The robot's ports: how its software meets the world (a simulator, or a real robot's driver).

The robot (perception, places, strategies, processes, the task language, navigation) talks to the world through
these interfaces only. :class:`Body` is the base, the pan/tilt head, the camera and the base's safety layer as the
robot's software drives them, tick by tick: :meth:`Body.sense` gives what the robot perceives of one frame
(:class:`Sensing`), :meth:`Body.act` applies a command. :mod:`vgnav.sim.body` is one adapter of it; a ROS 2
driver will be another. :class:`Localization` is where the robot believes it is, with its uncertainty.
:class:`Strategy` and :class:`Process` are what the robot runs on its body.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol

import numpy as np

from vgnav.interfaces.measurement import Measurement
from vgnav.interfaces.motion import Command, Proprioception
from vgnav.interfaces.status import Reason, Status

UNFIXED_VAR_M2 = 1e6
"""The variance (m^2) a fix gives along what it does not fix (a 1 km sigma): a wall line, along itself."""

__all__ = ["UNFIXED_VAR_M2", "CameraFrame", "Sensing", "Body", "Perception", "PoseFix", "Localization", "StrategyStep", "Strategy",
           "Process"]


class CameraFrame(Protocol):
    """One image camera frame, its pixels produced where they are read (a simulated camera renders them then;
    a real one has them all): ``W`` x ``H`` pixels; :meth:`window` the RGB pixels ``[y0, y1) x [x0, x1)``;
    :meth:`profiles` grey levels along short runs of pixels (moving edges); :meth:`image` the whole RGB image."""

    W: int
    H: int

    def window(self, x0: int, y0: int, x1: int, y1: int) -> np.ndarray: ...

    def profiles(self, axis: int, index, start, length: int) -> np.ndarray: ...

    def image(self) -> np.ndarray: ...


@dataclass(frozen=True)
class Sensing:
    """What the body gives the robot for one frame at ``t_s``: its ``proprio`` (odometry, pan encoder, applied
    speeds), the camera's output (a labelling camera's named features in ``measurement``; an image camera's
    ``frame``; neither when the frame was dropped), the proximity readings of the base's safety layer
    (``clearance_m``: the disc's clearance; ``clearance_ahead_m``: 5 cm ahead), or ``stop``: the safety layer
    stopped the robot (``too_close``) and nothing was sensed."""

    t_s: float
    proprio: Proprioception | None = None
    measurement: Measurement | None = None
    frame: CameraFrame | None = None
    proximity: dict = field(default_factory=dict)
    stop: Reason | None = None


class Body(Protocol):
    """The robot's base, pan/tilt head, camera and safety layer, as its software drives them, one frame at a time.

    A run on the body: :meth:`begin` (the safety layer's margin for it), then each frame :meth:`sense` and, unless
    its sensing says ``stop``, :meth:`act`; :meth:`halt` stops the robot where it is (a run cut short), :meth:`end`
    closes the run. Between runs the robot stands; :meth:`proprioception` reads it then.
    """

    frame_period_s: float

    def point_camera(self, tilt_rad: float) -> None:
        """Hold the camera pitched down by ``tilt_rad`` (the running strategy's tilt)."""

    def begin(self, safety_margin_m: float) -> None:
        """A run starts: the safety layer stops the robot when its disc comes nearer a wall than ``safety_margin_m``
        (negative: it only counts contacts)."""

    def sense(self, attend=None) -> Sensing:
        """This frame (the camera attending to the landmark ids ``attend``, None for all)."""

    def act(self, command: Command) -> Reason | None:
        """Apply ``command`` for one frame period; the safety layer may hold the base's speed, or refuse
        (``too_close``: the robot was held against a wall too long) and apply nothing."""

    def halt(self) -> None:
        """Stop the base and the pan at once (their rates to zero)."""

    def end(self) -> None:
        """The run is over."""

    def proprioception(self) -> Proprioception:
        """What the robot knows of itself now."""


class Perception(Protocol):
    """The robot's perception of one frame: named landmark features from what the body sensed."""

    def perceive(self, sensing: Sensing, attend=None) -> Measurement | None: ...


class PoseFix(NamedTuple):
    """What one frame's landmark features say of the robot's pose in the map frame.

    ``xy`` (m) and ``theta_rad``; ``weight`` in [0, 1], the fix's precision against a fix from landmarks within
    ``FIX_NEAR_M`` (:mod:`vgnav.perception.fixes`: it falls with the square of their distance beyond); 0 for a fix
    that confirms the belief as it is (landmarks recognised where they were predicted: nothing to correct, the
    uncertainty restarts from what it fixes). ``normal``:
    None for a full fix; a unit vector for a fix across one wall line only (it fixes the heading and the position
    along its normal, ``normal @ xy``; the position along the line is not fixed)."""

    xy: np.ndarray
    theta_rad: float
    weight: float
    normal: np.ndarray | None = None

    def covariance(self, sigma_xy_m: float, sigma_theta_rad: float) -> np.ndarray:
        """The fix's covariance (3 x 3: x, y, theta) when a fix of weight 1 has one-sigma errors ``sigma_xy_m``
        in position and ``sigma_theta_rad`` in heading: those over the weight, and for a fix across a line
        ``UNFIXED_VAR_M2`` more along the line (which it does not fix). A confirmation (weight 0) corrects nothing and
        has none: a ``ValueError``."""
        if not self.weight > 0:
            raise ValueError("a fix of weight 0 confirms the belief: it has no covariance of its own")
        cov = np.diag([sigma_xy_m ** 2, sigma_xy_m ** 2, sigma_theta_rad ** 2]) / self.weight
        if self.normal is not None:
            along = np.array([-self.normal[1], self.normal[0]], float)
            cov[:2, :2] += UNFIXED_VAR_M2 * np.outer(along, along)
        return cov


class Localization(Protocol):
    """Where the robot believes it is in its map, and how sure it is: predicted from odometry, corrected by pose
    fixes."""

    def predict(self, odometry: Proprioception) -> None:
        """The odometry now (its pose relative to where it started, the distance driven)."""

    def update(self, fix: PoseFix, covariance: np.ndarray | None = None) -> bool:
        """A pose fix with its covariance (default the fix's own); whether it was taken (not an outlier)."""

    @property
    def pose(self) -> tuple[float, float, float]:
        """The believed pose ``(x_m, y_m, theta_rad)`` in the map frame."""

    @property
    def covariance(self) -> np.ndarray:
        """The pose's covariance (3 x 3: x, y, theta; m^2, rad^2)."""

    def camera_pose(self, tilt_rad: float, offset_m) -> np.ndarray:
        """The believed camera pose ``wTc`` (4 x 4): the believed pose, the pan encoder's angle, ``tilt_rad``, the
        camera's ``offset_m`` on the base."""


@dataclass(frozen=True)
class StrategyStep:
    """One tick of a strategy: its command and RUNNING, SUCCEEDED or FAILED with a reason; ``info`` holds values for
    logs and plots."""

    command: Command
    status: Status = Status.RUNNING
    reason: str | None = None
    info: dict[str, Any] = field(default_factory=dict)


class Strategy(Protocol):
    """A relative positioning strategy (MODEL.md 5): a tick-by-tick state machine held at its camera tilt. Each tick
    it takes the latest measurement (None when the frame was dropped) and the robot's proprioception; it never
    blocks and never sees the world."""

    tilt_rad: float

    def update(self, measurement: Measurement | None, proprio: Proprioception) -> StrategyStep: ...


class Process(Protocol):
    """A process of the task language (MODEL.md 7), ticked each control period: ``start(ctx)`` once, ``tick(ctx)``
    every period (RUNNING, SUCCEEDED or FAILED with ``reason``), ``stop(ctx)`` when cut short; it commands the
    ``actuators`` it declares; ``terminates``: whether it can succeed by itself
    (:class:`vgnav.language.runtime.Process` is their base)."""

    name: str
    actuators: frozenset
    terminates: bool
    reason: str | None

    def start(self, ctx) -> None: ...

    def tick(self, ctx) -> Status: ...

    def stop(self, ctx) -> None: ...
