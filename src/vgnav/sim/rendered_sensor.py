"""The simulator's camera: an image rendered each frame from the camera's true pose.

:class:`RenderedSensor` renders the world from the camera's true pose (:class:`~vgnav.sim.render.Renderer`):
:meth:`~RenderedSensor.observe` gives the frame (:class:`~vgnav.sim.render.RenderedFrame`, its pixels rendered
where they are read), in which the robot's recognition (:class:`~vgnav.perception.recognition.Recognition`) finds
its landmarks without ids; :meth:`~RenderedSensor.measure` renders the whole image and detects its straight edges
(:func:`~vgnav.vision.detection.line_segments`): a :class:`~vgnav.interfaces.Measurement` with those segments and
the image, no landmark ids.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vgnav.interfaces import Measurement
from vgnav.sim.render import RenderedFrame, Renderer, RenderOptions
from vgnav.vision.detection import line_segments

__all__ = ["DEFAULT_RENDER", "RenderedSensor"]

DEFAULT_RENDER = RenderOptions(pixel_noise_px=2.0, blur_px=0.5)  # a little sensor noise and lens blur


@dataclass
class RenderedSensor:
    """Renders ``world`` from the true camera pose and detects its line segments: a measurement with
    ``segments`` and the ``image``, no landmark ids. ``rng`` drives the image noise."""

    world: object  # the World (vgnav.sim.world) the camera renders
    intrinsics: object
    options: RenderOptions = DEFAULT_RENDER
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    _renderer: Renderer = field(init=False, repr=False)

    def __post_init__(self):
        self._renderer = Renderer(self.world, self.intrinsics, self.options)

    def measure(self, t_s: float, wTc: np.ndarray, attend=None) -> Measurement:
        image = self._renderer.render(wTc, self.rng)
        return Measurement(t_s, segments=line_segments(image), image=image)

    def capture(self, wTc: np.ndarray) -> RenderedFrame:
        """This tick's frame from the true camera pose, its pixels rendered where they are looked at
        (:class:`~vgnav.sim.render.RenderedFrame`)."""
        return self._renderer.frame(wTc, self.rng)

    def observe(self, t_s: float, wTc: np.ndarray, attend=None) -> RenderedFrame:
        """What the simulated body hands the robot each frame (:class:`~vgnav.sim.geometric_sensor.CameraModel`):
        the frame from the true camera pose (:meth:`capture`)."""
        return self.capture(wTc)
