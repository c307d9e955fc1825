"""Simulation: the camera in the loop."""

from vgnav.sim.free_camera import (
    FreeCameraRun,
    StartOffset,
    desired_pose_facing,
    perturbed_pose,
    point_features,
    run_free_camera_ibvs,
    sample_start_offsets,
    square_target,
)

__all__ = [
    "FreeCameraRun",
    "StartOffset",
    "desired_pose_facing",
    "perturbed_pose",
    "point_features",
    "run_free_camera_ibvs",
    "sample_start_offsets",
    "square_target",
]
