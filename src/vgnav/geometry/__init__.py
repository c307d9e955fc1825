"""Rigid-body geometry on plain numpy arrays: angles, rotations, SE(3)."""

from vgnav.geometry.angles import wrap_angle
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
    "rot_x",
    "rot_y",
    "rot_z",
    "skew",
    "se3_exp",
    "se3_inverse",
    "transform_points",
]
