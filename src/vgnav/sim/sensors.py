"""The simulated cameras' factory: which camera the simulator makes for a robot, and what it shows.

The robot names its camera (:data:`~vgnav.robot.SENSORS`); this module is where the simulator turns that name into
the camera it simulates and the true geometry it shows (the doorways' posts: the geometric camera's fiducials above
the optical centre, the rendered camera's door frames down to the floor), and where the robot's perception of that
camera is put beside it (:class:`SimulatedCamera`): none for the geometric camera (its features come named), a
:class:`~vgnav.perception.recognition.Recognition` on the robot's map for the rendered one. The simulator reads which
camera the robot has, never what its perception assumes of the landmarks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.errors import ArgumentError
from vgnav.interfaces import Measurement, Proprioception
from vgnav.navigation.localization import OdometryLocalization, PoseUncertainty
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.perception.recognition import Recognition
from vgnav.robot import SENSORS
from vgnav.sim.geometric_sensor import CameraModel, GeometricSensor, check_noise
from vgnav.sim.rendered_sensor import DEFAULT_RENDER, RenderedSensor
from vgnav.sim.render import RenderOptions

__all__ = ["SENSORS", "FIDUCIAL_ABOVE_CAMERA_M", "FRAME_POST_HEIGHT_M", "SimulatedCamera", "true_post_height_m",
           "make_sensor", "rendered_recognition", "RecognitionProbe"]

FIDUCIAL_ABOVE_CAMERA_M = 0.25
"""The geometric camera's door fiducials (its doorways' posts, seen as points) sit this far above the robot's optical
centre, so that their elevation in the image gives their depth (:mod:`vgnav.platform.landmark_geometry`)."""
FRAME_POST_HEIGHT_M = 0.0
"""A rendered doorway's posts (its frame's inner edges) are seen where they meet the floor."""


def _kind(robot, sensor: str | None) -> str:
    kind = robot.sensor if sensor is None else sensor
    if kind not in SENSORS:
        raise ArgumentError(f"must be one of {', '.join(SENSORS)}, got {kind!r}", "sensor")
    return kind


def true_post_height_m(robot, sensor: str | None = None) -> float:
    """Where the simulated camera ``sensor`` (default the robot's) shows a doorway's posts (m above the floor): the
    geometric camera's fiducials ``FIDUCIAL_ABOVE_CAMERA_M`` above the robot's optical centre, the rendered
    camera's door frames where they meet the floor (``FRAME_POST_HEIGHT_M``)."""
    if _kind(robot, sensor) == "geometric":
        return robot.camera.height_m + FIDUCIAL_ABOVE_CAMERA_M
    return FRAME_POST_HEIGHT_M


@dataclass
class SimulatedCamera:
    """A simulated camera and the robot's perception of it: ``model``, what the simulated body measures each frame
    from the camera's true pose (:class:`~vgnav.sim.geometric_sensor.CameraModel`), and ``perception``, what the
    robot makes of it (None: the model's features come named by their landmarks' ids)."""

    model: CameraModel
    perception: Recognition | None = None

    @property
    def observer(self):
        """``observer(t_s, image, measurement)``, called with each frame the perception recognises."""
        return None if self.perception is None else self.perception.observer

    @observer.setter
    def observer(self, observer) -> None:
        if self.perception is not None:
            self.perception.observer = observer


def rendered_recognition(world, robot, noise_px: float = 0.0, seed=0, options: RenderOptions | None = None,
                         robot_map: LandmarkMap | None = None, true_intrinsics=None) -> SimulatedCamera:
    """The rendered camera of ``robot`` in ``world`` and the robot's recognition on ``robot_map`` (default: the map
    of the world's floor plan and landmarks, the doorways' posts where the robot's perception sees them); the image
    noise and the recognition's pixel noise ``noise_px`` drawn from one generator seeded ``seed``. The camera images
    through ``true_intrinsics`` (default the robot's calibrated ones, which its recognition thinks with)."""
    check_noise(noise_px, seed)
    rng = np.random.default_rng(seed)
    K = robot.camera.intrinsics
    model = RenderedSensor(world, true_intrinsics or K, options or DEFAULT_RENDER, rng)
    if robot_map is None:
        robot_map = LandmarkMap.for_robot(world.plan, robot, world.landmarks)
    recognition = Recognition(robot_map, K, robot.camera.max_range_m, noise_px=float(noise_px), rng=rng)
    return SimulatedCamera(model, recognition)


def make_sensor(world, robot, noise_px: float = 0.0, seed=0, fault=None, observer=None, sensor: str | None = None,
                robot_map: LandmarkMap | None = None, true_intrinsics=None) -> SimulatedCamera:
    """``robot``'s camera in ``world`` (``sensor``, default the robot's: ``geometric``, a
    :class:`~vgnav.sim.geometric_sensor.GeometricSensor`; ``rendered``, a
    :class:`~vgnav.sim.rendered_sensor.RenderedSensor` and the robot's recognition, :func:`rendered_recognition`,
    which calls ``observer(t_s, image, measurement)`` each frame); ``fault`` wraps the camera. It images through
    ``true_intrinsics`` (default the robot's: a camera as calibrated)."""
    if _kind(robot, sensor) == "geometric":
        made = SimulatedCamera(GeometricSensor.for_robot(world, robot, noise_px, seed, true_intrinsics))
    else:
        made = rendered_recognition(world, robot, noise_px, seed, robot_map=robot_map,
                                    true_intrinsics=true_intrinsics)
        made.observer = observer
    if fault is not None:
        made.model = fault(made.model)
    return made


class RecognitionProbe:
    """The rendered camera of ``world`` and the robot's recognition of it, frame by frame from a believed camera pose
    the caller sets, as a run would have it (for studies of recognition: its accuracy, its speed; its tests).

    :meth:`follow` sets the believed camera pose ``bTc`` (held fixed) and the odometry driven ``travel_m``, from which
    the pose's uncertainty (``uncertainty``, a :class:`~vgnav.navigation.localization.PoseUncertainty`) grows; it
    starts the recognition's tracks afresh. :meth:`measure` recognises the frame rendered from the true camera pose
    ``wTc``. ``camera`` is the :class:`~vgnav.sim.rendered_sensor.RenderedSensor`, ``recognition`` the
    :class:`~vgnav.perception.recognition.Recognition`; both draw from one generator seeded ``seed``."""

    def __init__(self, world, robot, seed=0, uncertainty: PoseUncertainty | None = None,
                 options: RenderOptions | None = None, robot_map: LandmarkMap | None = None):
        made = rendered_recognition(world, robot, seed=seed, options=options, robot_map=robot_map)
        self.camera, self.recognition = made.model, made.perception
        self.uncertainty = uncertainty
        self.follow(np.eye(4))

    def follow(self, bTc: np.ndarray, travel_m: float = 0.0) -> None:
        self.bTc, self.travel_m = bTc, float(travel_m)
        self.localization = OdometryLocalization((0.0, 0.0, 0.0), uncertainty=self.uncertainty)
        self.recognition.follow(self.localization, lambda: self.bTc)

    def measure(self, wTc: np.ndarray, attend=None, t_s: float = 0.0) -> Measurement:
        """The landmarks (of ``attend``, when given) recognised in the frame from ``wTc``, after ``travel_m`` of
        odometry."""
        self.localization.predict(Proprioception(t_s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, self.travel_m))
        return self.recognition.recognise(t_s, self.camera.capture(wTc), attend)
