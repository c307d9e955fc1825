"""The simulator: one adapter of the robot's ports (:class:`~vgnav.sim.body.SimulatedBody`), and what composes a
simulated run.

The world (the true floor plan extruded, its landmarks, the run-time panels: :mod:`~vgnav.sim.world`), the simulated
cameras (the geometric oracle, :mod:`~vgnav.sim.geometric_sensor`; the rendered one, :mod:`~vgnav.sim.rendered_sensor`
with :mod:`~vgnav.sim.render` and its compiled loops) and their factory (:mod:`~vgnav.sim.sensors`), the robot under
its limits and its real wheels (:mod:`~vgnav.sim.robot`, :mod:`~vgnav.sim.wheels`), the body with the safety monitor
and its sonars (:mod:`~vgnav.sim.body`, :mod:`~vgnav.sim.sonar`), a run's errors drawn (:mod:`~vgnav.sim.run_errors`)
and the true floor plan they give (:mod:`~vgnav.sim.true_plan`); a navigation run, its verdict beside the truth
(:mod:`~vgnav.sim.navigation`, :mod:`~vgnav.sim.verdict`), what it needs in one call (:mod:`~vgnav.sim.setup`), the studies over
many runs (:mod:`~vgnav.sim.evaluation`: a module per study); a strategy's episode (:mod:`~vgnav.sim.episode`)
on the paper's set-ups (:mod:`~vgnav.sim.scenarios`, :mod:`~vgnav.sim.experiments`), the wall-following batch
(:mod:`~vgnav.sim.batch`), a free-flying camera for IBVS (:mod:`~vgnav.sim.free_camera`). The names here load on first
use (PEP 562).
"""

from vgnav._lazy import lazy_names

_NAMES = {
    "Episode": "episode", "run_task": "episode",
    "DoorRun": "experiments", "WallRun": "experiments", "check_door_setup": "experiments",
    "check_wall_setup": "experiments", "door_servoing_run": "experiments", "door_world": "experiments",
    "wall_following_run": "experiments", "wall_following_episode": "experiments",
    "FreeCameraRun": "free_camera", "StartOffset": "free_camera", "desired_pose_facing": "free_camera",
    "perturbed_pose": "free_camera", "point_features": "free_camera", "run_free_camera_ibvs": "free_camera",
    "sample_start_offsets": "free_camera", "square_target": "free_camera",
    "RobotState": "robot", "SimulatedRobot": "robot",
    "DoorScenario": "scenarios", "WallScenario": "scenarios", "door_scenario": "scenarios", "wall_scenario": "scenarios",
    "CameraModel": "geometric_sensor", "GeometricSensor": "geometric_sensor", "SensorNoise": "geometric_sensor",
    "check_noise": "geometric_sensor",
    "RenderedSensor": "rendered_sensor",
    "SimulatedCamera": "sensors", "make_sensor": "sensors", "true_post_height_m": "sensors",
    "FIDUCIAL_ABOVE_CAMERA_M": "sensors", "World": "world",
    "SimulatedBody": "body",
    "NavigationResult": "navigation", "navigate": "navigation",
    "NavigationSetup": "setup", "navigation_setup": "setup", "true_world": "setup",
    "RunErrors": "run_errors", "draw_run_errors": "run_errors", "SonarRing": "sonar", "true_floor_plan": "true_plan",
    "OUTCOMES": "verdict",
}

__all__ = sorted(_NAMES)


__getattr__, __dir__ = lazy_names("vgnav.sim", _NAMES, globals())
