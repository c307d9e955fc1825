"""How a strategy, a process or a run stands, and why one failed."""

from __future__ import annotations

from enum import StrEnum

__all__ = ["Status", "Reason"]


class Status(StrEnum):
    """How a strategy, a process or a run stands; a ``str`` enum, so it prints and compares as its value."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


class Reason(StrEnum):
    """Why a strategy, a process or a run failed: reasons a caller can act on (a ``str`` enum: each prints, compares
    and is written to JSON as its value, ``features_lost``)."""

    FEATURES_LOST = "features_lost"
    NOT_CONVERGING = "not_converging"
    TIMEOUT = "timeout"
    TOO_CLOSE = "too_close"  # the safety monitor stopped the robot: its disc nearer a wall than the margin
    STOP_POINT_PASSED = "stop_point_passed"  # the stop point was behind the robot when it came into view
    WRONG_SIDE = "wrong_side"  # RelPosition(door, side): the robot is on the door's other side
    SETPOINT_OUT_OF_VIEW = "setpoint_out_of_view"  # Track(s_d): a setpoint nearer the door than door servoing's min_setpoint_m
    CORNER_NOT_ON_WALL = "corner_not_on_wall"  # Stop(corner:C) after following a wall whose line does not reach C
    NOT_FOUND = "not_found"  # a camera's search: the landmark never recognised in the images
    AMBIGUOUS = "ambiguous"  # a camera's search: detections fitted the landmark's prediction more than one way
    NO_FIX = "no_fix"  # a move on odometry ran out of its budget with no landmark fixing the pose
    STUCK = "stuck"  # backing off found no way that opens the clearance
    NOT_IN_GOAL_PLACE = "not_in_goal_place"  # a place goal's plan ran, and the robot is not in the place
