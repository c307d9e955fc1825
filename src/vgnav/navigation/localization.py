"""Where the robot believes it is: today's localization behind the :class:`~vgnav.interfaces.ports.Localization`
port, dead reckoning, a fix blend and the pose's uncertainty, unchanged from before the port.

:class:`OdometryLocalization` holds an *anchor*, a pose in the map frame and the odometry reading at it, and
believes the anchor composed with the odometry driven since (:meth:`~OdometryLocalization.predict`); it starts at the
robot's known start pose (anchored at the odometry's origin), so until a fix moves it the belief is the start pose
composed with the odometry (dead reckoning). A pose fix (:class:`~vgnav.interfaces.ports.PoseFix`) is an outlier when
it lies farther from the belief than ``FIX_GATE_M`` plus ``FIX_GATE_PER_M`` per metre driven since the last full fix,
over the square root of its weight (a full fix: its distance; a fix across a wall line: along the line's normal);
else it is blended in, a low-pass against pixel noise: the belief moves ``fix_gain`` times the fix's weight of the
way to it (across the line only, for a line's fix), the heading likewise, and the anchor is set there. A fix of weight
0 confirms the belief as it is (landmarks recognised where they were predicted): it moves nothing. The pose's
uncertainty (:class:`PoseUncertainty`) grows with the odometry driven since the last fix of what it fixes: a full
fix restarts the position's and the heading's growth, a fix across a line the heading's.

In a run the robot holds one localization from its start (the belief recognition predicts from and plans start
from; the landmarks recognised where they were predicted confirm it: fixes at the belief, which restart the
uncertainty's growth and move nothing: fixes of weight 0), and the last stretch to a pose runs its own from where it begins
(:class:`~vgnav.navigation.goto.GoTo`: the fixes of doorways and walls blended in).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vgnav.geometry.se2 import se2_apply
from vgnav.interfaces import PoseFix, Proprioception
from vgnav.platform.frames import world_T_camera

__all__ = ["FIX_GATE_M", "FIX_GATE_PER_M", "FIX_GAIN", "PoseUncertainty", "OdometryLocalization"]

FIX_GATE_M, FIX_GATE_PER_M = 0.1, 0.1
"""A fix farther from the estimate than ``FIX_GATE_M`` plus ``FIX_GATE_PER_M`` per metre driven since the last full
fix (the estimate's own drift), divided by the square root of the fix's weight (its landmarks' distance: 0.1 m
within FIX_NEAR_M, 0.25 m at 5 m, before any drift), is an outlier and is not blended in: a short far wall line seen
at a few pixels' precision gives a heading, and so a position, off by metres."""
FIX_GAIN = 0.03  # each fix moves the estimate this fraction (times its weight) of the way to it: a low-pass


@dataclass(frozen=True)
class PoseUncertainty:
    """One-sigma uncertainty of the believed base pose: ``sigma_xy_m`` in each of x and y, ``sigma_theta_rad`` in
    heading, both growing with the distance driven (``per_m``: sigma gained per metre of odometry)."""

    sigma_xy_m: float = 0.05
    sigma_theta_rad: float = math.radians(1.0)
    xy_per_m: float = 0.01
    theta_per_m: float = math.radians(0.2)

    def after(self, travel_m: float) -> tuple[float, float]:
        """``(sigma_xy_m, sigma_theta_rad)`` after ``travel_m`` of odometry."""
        return self.sigma_xy_m + self.xy_per_m * travel_m, self.sigma_theta_rad + self.theta_per_m * travel_m


class OdometryLocalization:
    """The robot's pose in the map frame from odometry and pose fixes (module docstring).

    ``start``: the believed pose ``(x_m, y_m, theta_rad)`` at the odometry reading ``odometry`` (default the
    odometry's origin, ``(0, 0, 0)`` at zero travel); ``uncertainty``: how the pose's uncertainty grows;
    ``fix_gain``: the blend's gain. :meth:`predict` takes each new odometry reading before the pose is read.
    """

    def __init__(self, start, odometry: Proprioception | None = None, uncertainty: PoseUncertainty | None = None,
                 fix_gain: float = FIX_GAIN):
        x, y, th = (float(v) for v in start[:3])
        at = (0.0, 0.0, 0.0) if odometry is None else (odometry.odom_x_m, odometry.odom_y_m, odometry.odom_theta_rad)
        self.anchor = ((x, y, th), at)
        self.uncertainty = uncertainty or PoseUncertainty()
        self.fix_gain = fix_gain
        travel = 0.0 if odometry is None else float(odometry.travel_m)
        self.travel_at_fix = travel  # the odometry's travel at the last full fix
        self.travel_at_heading_fix = travel  # ... at the last fix of the heading (full, or across a line)
        self.odometry = odometry
        self.fixes = 0  # fixes taken
        self.rejected = 0  # fixes left out as outliers

    def predict(self, odometry: Proprioception) -> None:
        self.odometry = odometry

    @property
    def pose(self) -> tuple[float, float, float]:
        """The anchor composed with the odometry since: ``(x_m, y_m, theta_rad)``."""
        xy, th = self.estimate()
        return float(xy[0]), float(xy[1]), th

    def estimate(self) -> tuple[np.ndarray, float]:
        """The pose as ``(xy, theta_rad)``, ``xy`` an array (what pose fixes are computed against)."""
        (fx, fy, ft), (ox, oy, ot) = self.anchor
        p = self.odometry
        if p is None:
            return np.array([fx, fy]), ft
        # the displacement since the anchor, turned from the odometry frame into the map's
        return se2_apply((fx, fy, ft - ot), (p.odom_x_m - ox, p.odom_y_m - oy)), ft + (p.odom_theta_rad - ot)

    @property
    def travel_m(self) -> float:
        """The odometry's travel (m) at the last reading."""
        return 0.0 if self.odometry is None else float(self.odometry.travel_m)

    @property
    def covariance(self) -> np.ndarray:
        """``diag(sigma_xy^2, sigma_xy^2, sigma_theta^2)``: :class:`PoseUncertainty` after the odometry driven since
        the last full fix (position) and the last heading fix (heading)."""
        travel = self.travel_m
        sxy = self.uncertainty.after(max(travel - self.travel_at_fix, 0.0))[0]
        sth = self.uncertainty.after(max(travel - self.travel_at_heading_fix, 0.0))[1]
        return np.diag([sxy * sxy, sxy * sxy, sth * sth])

    def gate_m(self, weight: float) -> float:
        """The outlier gate (m) for a fix of ``weight`` now (module docstring)."""
        return (FIX_GATE_M + FIX_GATE_PER_M * max(self.travel_m - self.travel_at_fix, 0.0)) / math.sqrt(weight)

    def update(self, fix: PoseFix, covariance: np.ndarray | None = None) -> bool:
        """Blend ``fix`` in unless it is an outlier (module docstring); whether it was taken. Today's blend weighs a
        fix by its ``weight`` (the precision its covariance is made of, :meth:`PoseFix.covariance
        <vgnav.interfaces.ports.PoseFix.covariance>`): ``covariance``, when given, sets the weight as a near fix's
        position variance (``PoseUncertainty.sigma_xy_m`` squared) over the fix's variance across what it fixes."""
        weight = fix.weight if covariance is None else self._weight(covariance, fix.normal)
        n = fix.normal
        if weight > 0.0:  # (a fix of weight 0 confirms the belief as it is: nothing to blend, no outlier)
            fxy, ft = np.asarray(fix.xy, float), fix.theta_rad
            xy, th = self.estimate()
            off = fxy - xy
            if (abs(float(n @ off)) if n is not None else float(np.hypot(*off))) > self.gate_m(weight):
                self.rejected += 1
                return False
            a = self.fix_gain * weight
            est = xy + a * (fxy - xy) if n is None else xy + a * n * (n @ (fxy - xy))
            th_est = th + a * math.remainder(ft - th, math.tau)
            p = self.odometry
            self.anchor = ((float(est[0]), float(est[1]), float(th_est)), (p.odom_x_m, p.odom_y_m, p.odom_theta_rad))
        self.travel_at_heading_fix = self.travel_m
        if n is None:
            self.travel_at_fix = self.travel_m
        self.fixes += 1
        return True

    def _weight(self, covariance: np.ndarray, normal) -> float:
        """A fix's weight from its ``covariance``: a near fix's position variance over the fix's across ``normal``
        (or, for a full fix, its larger position variance)."""
        c = np.asarray(covariance, float)[:2, :2]
        var = float(normal @ c @ normal) if normal is not None else float(np.linalg.eigvalsh(c).max())
        return min(1.0, self.uncertainty.sigma_xy_m ** 2 / var)

    def camera_pose(self, tilt_rad: float, offset_m) -> np.ndarray:
        """The believed camera pose ``wTc``: the believed pose (the anchor and the odometry since, composed in scalars:
        once every frame) at the pan encoder's angle and ``tilt_rad``, the camera at ``offset_m`` on the base."""
        (x0, y0, th0), (ox, oy, ot) = self.anchor
        p = self.odometry
        t0 = th0 - ot
        c, s = math.cos(t0), math.sin(t0)
        qx, qy = float(p.odom_x_m) - ox, float(p.odom_y_m) - oy
        x, y, th = qx * c + qy * -s + x0, qx * s + qy * c + y0, th0 + (float(p.odom_theta_rad) - ot)
        return world_T_camera(x, y, th, p.pan_rad, tilt_rad, offset_m)
