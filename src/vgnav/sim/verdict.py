"""A run's verdict beside the truth: what the robot says it did, what it truly did, and the outcome.

The robot reports ``status`` by its own belief. The simulator judges the same run by the true trajectory and the true
world (never shown to the robot):

- a pose goal is truly reached when the true final position is within ``position_tolerance_m`` of it (and the true
  heading within ``heading_tolerance_deg`` of a given one): else ``not_converging``;
- a place goal when the true final position lies in the place: else ``not_in_goal_place``;
- a doorway goal (``door:D1``) when the true trajectory crossed the true doorway (between its posts) during the last
  strategy and ended on the other side of it from where that strategy began: else ``not_passed``;
- a wall goal (``wall:W3``) when the true final position is within the strategy's end length (``end_length_m``: how
  near the end its vision tells the end) of the true wall's stop point: ``wall_distance_m`` off the true wall on the
  robot's side, ``stop_before_m`` short of the end it was heading for: else ``not_at_stop_point``.

:data:`OUTCOMES`: ``success`` (the robot says succeeded and it did), ``failure`` (it says failed, and it did fail),
``silent_failure`` (it says succeeded; the truth says not) and ``false_failure`` (it says failed; the truth is within
tolerance of the goal).
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Point

from vgnav.interfaces import Status
from vgnav.sim.wheels import crosses

__all__ = ["OUTCOMES", "truth_of", "outcome_of"]

OUTCOMES = ("success", "failure", "silent_failure", "false_failure")


def _pose_truth(goal, final, params) -> tuple[float, str | None]:
    x, y, th = final
    gx, gy = goal.xy
    error = float(math.hypot(x - gx, y - gy))
    heading_off = (goal.theta_rad is not None and abs(math.degrees(math.remainder(th - goal.theta_rad, math.tau)))
                   > params.heading_tolerance_deg)
    return error, "not_converging" if error > params.position_tolerance_m or heading_off else None


def _door_truth(world, door_id: str, rows: np.ndarray, since_s: float) -> tuple[float | None, str | None]:
    """Whether the true trajectory ``rows`` passed the true doorway ``door_id`` after ``since_s``."""
    d = world.landmark(door_id).doorway
    (ax, ay), (bx, by) = d.post_a, d.post_b
    part = rows[rows[:, 0] >= since_s - 1e-9]
    xy = part[:, 1:3]
    crossed = any(crosses(xy[i, 0], xy[i, 1], xy[i + 1, 0], xy[i + 1, 1], ax, ay, bx, by)
                  for i in range(len(xy) - 1))
    side = lambda p: float(np.dot(np.asarray(p) - d.midpoint, d.normal))  # noqa: E731
    passed = crossed and side(xy[0]) * side(xy[-1]) < 0
    return None, None if passed else "not_passed"


def _wall_truth(world, wall_id: str, final, strategies) -> tuple[float, str | None]:
    """The true final pose's distance from the true wall's stop point (module docstring)."""
    w = world.landmark(wall_id)
    x, y, th = final
    p = np.array([x, y]) - w.start
    side = 1.0 if float(np.dot(p, w.normal)) >= 0 else -1.0
    forward = 1.0 if math.cos(th) * w.direction[0] + math.sin(th) * w.direction[1] >= 0 else -1.0
    end_along = w.length_m if forward > 0 else 0.0
    stop = w.start + (end_along - forward * strategies.stop_before_m) * w.direction \
        + side * strategies.wall_distance_m * w.normal
    error = float(math.hypot(x - stop[0], y - stop[1]))
    return error, None if error <= strategies.end_length_m else "not_at_stop_point"


def truth_of(goal, rows: np.ndarray, world, G, params, strategies, last_step_s: float) -> dict:
    """The truth of a run to ``goal`` (a :class:`~vgnav.places.graph.Goal`) whose true trajectory is ``rows``
    (``[t, x, y, theta, pan]``) in ``world``: ``x_m``, ``y_m``, ``theta_deg`` (the true final pose),
    ``error_m`` (to the pose goal, out of the place, off the wall's stop point; None for a doorway), ``reached``
    and ``reason`` (None, or why the goal was truly not reached; module docstring). ``last_step_s``: how long the
    last strategy ran (a doorway is judged on it)."""
    final = (float(rows[-1, 1]), float(rows[-1, 2]), float(rows[-1, 3]))
    if goal.kind == "pose":
        error, reason = _pose_truth(goal, final, params)
    elif goal.node.startswith("door:") and goal.node.count(":") == 1:
        error, reason = _door_truth(world, goal.node, rows, float(rows[-1, 0]) - last_step_s)
    elif goal.node.startswith("wall:") and goal.node.count(":") == 1:
        error, reason = _wall_truth(world, goal.node, final, strategies)
    elif goal.node in G.nodes:
        error = float(G.nodes[goal.node]["polygon"].distance(Point(final[0], final[1])))
        reason = "not_in_goal_place" if error > 0 else None
    else:
        error, reason = None, None
    return {"x_m": final[0], "y_m": final[1], "theta_deg": math.degrees(final[2]), "error_m": error,
            "reached": reason is None, "reason": reason}


def outcome_of(status: Status, truth: dict) -> str:
    """The outcome (:data:`OUTCOMES`) of a run the robot reports as ``status``, its ``truth`` (:func:`truth_of`)."""
    if status == Status.SUCCEEDED:
        return "success" if truth["reached"] else "silent_failure"
    return "false_failure" if truth["reached"] else "failure"
