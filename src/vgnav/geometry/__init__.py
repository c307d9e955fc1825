"""Rigid-body geometry on plain numpy arrays: angles, SE(2) motions of the floor, SE(3)."""

from vgnav.geometry.angles import wrap_angle
from vgnav.geometry.se2 import rot2, se2_apply, se2_apply_inverse, se2_compose, se2_relative
from vgnav.geometry.se3 import (
    rot_x,
    rot_y,
    rot_z,
    se3_exp,
    se3_inverse,
    skew,
    transform_points,
)

__all__ = [
    "wrap_angle",
    "rot2",
    "se2_apply",
    "se2_apply_inverse",
    "se2_compose",
    "se2_relative",
    "rot_x",
    "rot_y",
    "rot_z",
    "skew",
    "se3_exp",
    "se3_inverse",
    "transform_points",
]
