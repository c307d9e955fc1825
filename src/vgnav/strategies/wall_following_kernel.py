"""Wall following's tick compiled (numba): :mod:`vgnav.strategies.wall_following_tick`'s laws, the same functions.

:class:`~vgnav.strategies.wall_following.WallFollowing` steps its records with :func:`wall_following_tick` each
frame, and the batch (:mod:`vgnav.sim.batch`) steps one set of records per episode with the same function inside
its compiled loop: one episode of a batch and one run of the strategy are the same computation.
"""

from __future__ import annotations

from vgnav.geometry.kernels import compiled
from vgnav.strategies import wall_following_tick as tick

__all__ = ["wall_following_tick", "relative_pose", "virtual_line", "image_law", "speed", "room_speed",
           "odometry_turn_rate", "errors_from_odometry", "pan_rate", "applied_rates"]

wall_following_tick = compiled(tick.wall_following_tick)
relative_pose = compiled(tick.relative_pose)
virtual_line = compiled(tick.virtual_line)
image_law = compiled(tick.image_law)
speed = compiled(tick.speed)
room_speed = compiled(tick.room_speed)
odometry_turn_rate = compiled(tick.odometry_turn_rate)
errors_from_odometry = compiled(tick.errors_from_odometry)
pan_rate = compiled(tick.pan_rate)
applied_rates = compiled(tick.applied_rates)
