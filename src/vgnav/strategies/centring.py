"""ServoC's law: the pan keeps a landmark's image midpoint centred (paper 2.3, eq. 7; MODEL.md 5).

The feature is the mean abscissa ``x_m`` of the landmark's image points
(a doorway's two posts), desired ``x_m = 0``. It is a task function
(:class:`~vgnav.servo.ServoTask`) over the pan rate ``w_c`` alone, with
the base's ``(v, w)`` held at what it applies and fed forward:

``d x_m / dt = L_m J [v, w, w_c]``,  ``L_m = (L_x,A + L_x,B) / 2``,

whose pan column is eq. 7, ``L_m J_c = (1 + (x_A^2 + x_B^2)/2) cos(phi) - y_m sin(phi)``.
With ``C = 1``:

``w_c = -(L_m J_c)^-1 (lambda x_m + L_m J_vw [v, w])``,

clipped to the pan's rate limit. ``L`` is taken at the current points
(their depths from the landmark model: :mod:`vgnav.platform.landmark_geometry`),
and the positivity condition ``L_m J_c > 0`` comes with every command.
Door servoing (``vgnav servo door``) and the task language's ServoC
(``vgnav run``) both call :func:`centring_pan_rate`: one pan law.
"""

from __future__ import annotations


import numpy as np

from vgnav.errors import UnderconstrainedTaskError, VgnavError
from vgnav.servo import ConstantGain, ServoCommand
from vgnav.servo.rank import check_rank, require_full_rank
from vgnav.servo.task import positivity
from vgnav.strategies.centring_kernel import centring_law

__all__ = ["centring_command", "centring_law", "centring_pan_rate"]


def centring_command(xy, depths_m, pan_rad: float, tilt_rad: float, offset_m, v_m_s: float, w_rad_s: float,
                     gain_per_s: float) -> ServoCommand:
    """The task-function command (``u = [w_c]``) centring the mean abscissa of the normalized image points
    ``xy`` (N, 2) at camera-frame depths ``depths_m`` (N,), with the base's ``(v, w)`` fed forward.

    It is :class:`~vgnav.servo.ServoTask`'s law for the task of the module's text (``C = 1``, ``L`` at the
    current points, one input: every matrix 1 x 1), written out (:func:`centring_law`):
    ``w_c = (-lambda e - L_m J_vw [v, w]) / (L_m J_c)`` with ``e = x_m - x_m*``, and the same checks (``L_m J_c``
    of full rank at the desired and the current points); the same command to rounding (tested)."""
    xy = np.ascontiguousarray(np.atleast_2d(np.asarray(xy, float)))
    Z = np.ascontiguousarray(np.asarray(depths_m, float).reshape(-1))
    if not np.all(Z > 0):
        raise VgnavError(f"point depth Z must be positive, got {float(Z[~(Z > 0)][0]):g}")
    lam = float(ConstantGain(gain_per_s)(0.0))  # (checks the gain)
    u, e, lj, lj_desired = centring_law(xy, Z, float(pan_rad), float(tilt_rad), float(offset_m[0]),
                                        float(offset_m[1]), float(v_m_s), float(w_rad_s), lam)
    if not abs(lj_desired) > 0:  # as the task's construction checks it
        require_full_rank(np.array([[lj_desired]]), ("pan_rate",))
    LJ = np.array([[lj]])
    rank = check_rank(LJ)
    if not rank.full_rank:
        raise UnderconstrainedTaskError(rank.describe(("pan_rate",)))
    err = np.array([e])
    return ServoCommand(u=np.array([u]), error=err, L=LJ, gain=lam, rank=rank, task_error=err.copy(), CLJ=LJ,
                        CLJ_used=LJ, positive=positivity(LJ, LJ))


def centring_pan_rate(xy, depths_m, pan_rad: float, tilt_rad: float, offset_m, v_m_s: float, w_rad_s: float,
                      gain_per_s: float, max_rate_rad_s: float) -> tuple[float, ServoCommand]:
    """ServoC's pan rate (clipped to ``+-max_rate_rad_s``) and the command it comes from."""
    cmd = centring_command(xy, depths_m, pan_rad, tilt_rad, offset_m, v_m_s, w_rad_s, gain_per_s)
    return float(np.clip(cmd.u[0], -max_rate_rad_s, max_rate_rad_s)), cmd
