"""The camera and its features: pinhole model, points, lines, interaction matrices."""

from vgnav.vision.camera import CameraIntrinsics, PointProjection, project_points
from vgnav.vision.features import (
    Feature,
    LineFeature,
    PointFeature,
    line_interaction_matrix,
    point_interaction_matrix,
    stack_interaction_matrices,
)
from vgnav.vision.lines import (
    SegmentProjection,
    clip_segment_to_rectangle,
    line_through_image_points,
    nearest_line_representation,
    normalize_line,
    plane_through_line,
    project_line,
    project_segments,
)

__all__ = [
    "CameraIntrinsics",
    "PointProjection",
    "project_points",
    "Feature",
    "LineFeature",
    "PointFeature",
    "line_interaction_matrix",
    "point_interaction_matrix",
    "stack_interaction_matrices",
    "SegmentProjection",
    "clip_segment_to_rectangle",
    "line_through_image_points",
    "nearest_line_representation",
    "normalize_line",
    "plane_through_line",
    "project_line",
    "project_segments",
]
