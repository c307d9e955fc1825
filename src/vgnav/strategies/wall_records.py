"""Wall following's records: its constants, its state, a frame's wall line and a tick's step, field by field.

Each is a numpy structured scalar (a record): the readable code and the compiled tick
(:mod:`vgnav.strategies.wall_following_tick`, :mod:`vgnav.strategies.wall_following_kernel`) read and write
its fields by name, so nothing of the strategy vanishes into a float array. The codes of a step (its kind, how it
steered, its status and reason) are the enumerations below.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from vgnav.interfaces import Reason, Status

__all__ = ["CONSTANTS", "STATE", "LINE", "STEP", "Phase", "StepKind", "Steer", "StepStatus", "StepReason",
           "record", "new_state", "STATUS_OF", "REASON_OF", "STEER_NAMES"]

CONSTANTS = np.dtype([
    # the strategy's tuning (WallFollowingParams)
    ("distance_m", "f8"), ("speed_m_s", "f8"), ("stop_before_m", "f8"),
    ("approach_rad", "f8"), ("end_length_m", "f8"), ("min_image_length_px", "f8"),
    ("side_sign", "f8"),                 # +1: the wall on the right, -1: on the left
    ("pan_gain_per_s", "f8"), ("lost_after_s", "f8"), ("filter_time_s", "f8"), ("not_converging_after_m", "f8"),
    ("converged_m", "f8"), ("error_filter_s", "f8"), ("image_heading_limit_rad", "f8"), ("max_back_m", "f8"),
    ("across_m", "f8"),
    # the camera
    ("tilt_rad", "f8"), ("hfov_rad", "f8"), ("offset_m", "f8", (3,)), ("width_px", "f8"), ("height_px", "f8"),
    ("max_range_m", "f8"), ("frame_period_s", "f8"),
    # the task on the line (WallFollowing.task) and the pose law's gains
    ("rho_d", "f8"), ("theta_d", "f8"),  # s_d, the desired line in the virtual pan-0 camera
    ("combination", "f8", (2,)),         # C (1 x 2)
    ("gain_per_s", "f8"),                # lambda = 2 a v
    ("clj_desired", "f8"),               # C L(s_d) J_w, the matrix the law inverts
    ("clj_v", "f8"),                     # C L(s_d) J_v, the forward speed's share (fed forward)
    ("floor_plane", "f8", (4,)),         # (A, B, C, D) of the floor in the virtual camera
    ("j_w", "f8", (6,)),                 # the platform Jacobian's w column at pan 0
    ("k_y", "f8"), ("k_psi", "f8"),      # w = -k_y y_e - k_psi psi_e near the line
    # the robot's limits
    ("max_speed_m_s", "f8"), ("max_turn_rate_rad_s", "f8"), ("max_accel_m_s2", "f8"),
    ("max_turn_accel_rad_s2", "f8"), ("clearance_m", "f8"),
    ("pan_min_rad", "f8"), ("pan_max_rad", "f8"), ("pan_max_rate_rad_s", "f8"),
])
"""What a wall following knows before its first tick: tuning, camera, task, limits."""

STATE = np.dtype([
    ("phase", "i8"),                     # Phase
    ("last_seen_s", "f8"), ("seen_since_s", "f8"),  # the line's last sighting, and since when it is seen
    ("has_odometry_line", "?"),          # the wall estimated in the odometry frame: n . p = c, direction alpha
    ("line_alpha_rad", "f8"), ("line_c_m", "f8"),
    ("end_along_m", "f8"),               # the wall's end along alpha (NaN: not seen)
    ("start_travel_m", "f8"),            # the odometer when the strategy began
    ("command_v_m_s", "f8"), ("command_w_rad_s", "f8"), ("command_pan_rad_s", "f8"),  # the last command
    ("has_filtered_line", "?"), ("filtered_rho", "f8"), ("filtered_theta_rad", "f8"),  # the low-passed s
    ("last_psi_e_rad", "f8"),
])
"""What a wall following remembers from tick to tick."""

LINE = np.dtype([
    ("seen", "?"), ("rho", "f8"), ("theta_rad", "f8"),
    ("ends_xy", "f8", (2, 2)),           # the visible part's ends, normalized image coordinates
    ("ends_uv", "f8", (2, 2)),           # the same in pixels
])
"""A frame's wall line (its :class:`~vgnav.interfaces.measurement.LineObservation`), or ``seen`` False."""

STEP = np.dtype([
    ("v_m_s", "f8"), ("w_rad_s", "f8"), ("pan_rate_rad_s", "f8"),  # the command
    ("status", "i8"), ("reason", "i8"), ("kind", "i8"), ("steer", "i8"),  # StepStatus, StepReason, StepKind, Steer
    ("y_e_m", "f8"), ("psi_e_rad", "f8"),  # the lateral and heading errors
    ("e_rho", "f8"), ("e_theta_rad", "f8"), ("image_length_px", "f8"),  # the image error, the line's length
    ("servoed", "?"), ("task_error", "f8"), ("clj", "f8"), ("positive", "?"),  # the image law's, when it ran
    ("end_detected", "?"), ("remaining_m", "f8"), ("end_passed", "?"), ("from_following", "?"),
    ("seen", "?"),                       # the line was seen this tick (the search's outcome resets)
])
"""What one tick gives: the command, the codes, and the values of the step's info."""


class Phase(IntEnum):
    FOLLOWING = 0
    FINISHING = 1  # on odometry to the stop point


class StepKind(IntEnum):
    FOLLOWING = 0
    FINISHING = 1
    COASTING = 2  # the line lost briefly: the last command held
    SEARCH = 3


class Steer(IntEnum):
    IMAGE = 0      # the task law on the line
    POSE = 1       # on the pose back-projected from the line
    ODOMETRY = 2   # on the wall estimated in the odometry frame


class StepStatus(IntEnum):
    RUNNING = 0
    SUCCEEDED = 1
    FAILED = 2


class StepReason(IntEnum):
    NONE = 0
    SEARCH_GAVE_UP = 1
    NOT_CONVERGING = 2
    STOP_POINT_PASSED = 3


STATUS_OF = {StepStatus.RUNNING: Status.RUNNING, StepStatus.SUCCEEDED: Status.SUCCEEDED,
             StepStatus.FAILED: Status.FAILED}
REASON_OF = {StepReason.NONE: None, StepReason.SEARCH_GAVE_UP: Reason.FEATURES_LOST,
             StepReason.NOT_CONVERGING: Reason.NOT_CONVERGING, StepReason.STOP_POINT_PASSED: Reason.STOP_POINT_PASSED}
STEER_NAMES = {Steer.IMAGE: "image", Steer.POSE: "pose", Steer.ODOMETRY: "odometry"}


def record(dtype: np.dtype):
    """A zeroed record of ``dtype``, its fields read and written as attributes."""
    return np.zeros(1, dtype).view(np.recarray)[0]


def new_state():
    """A strategy's state before its first tick: following, nothing seen yet, no wall line estimated."""
    S = record(STATE)
    S.phase = Phase.FOLLOWING
    S.last_seen_s, S.seen_since_s = -np.inf, np.inf
    S.end_along_m, S.start_travel_m = np.nan, np.nan
    S.last_psi_e_rad = np.pi
    return S
