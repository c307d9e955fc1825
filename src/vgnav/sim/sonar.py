"""The simulated robot's proximity sensor: a ring of 16 sonars around the base, as on the paper's Nomad-type robot.

Transducer ``i`` faces outward at the bearing ``phi_i = 2 pi i / 16`` in the robot frame (x forward, y left). Its
beam is a cone ``SONAR_BEAM_RAD`` wide (25 deg); it hears an echo from ``SONAR_MIN_RANGE_M`` to
``SONAR_MAX_RANGE_M`` (0.15 m to 5 m, from the transducer), from a surface met at no more than
``SONAR_MAX_INCIDENCE_RAD`` (30 deg between the ray and the surface's normal: a specular echo), or from a convex
corner in its cone (an end point of the obstacle pieces: a door post, a pillar's or a table's edge) in sight within
``SONAR_CORNER_RANGE_M`` (1.5 m: an edge diffracts the pulse back whatever the faces' incidence, but the echo is
weak, so heard near only), and reads the nearest echo of either kind with a Gaussian error of ``SONAR_NOISE_M``
(1 cm, one sigma); no echo reads ``inf``. The cone is sampled by ``SONAR_RAYS`` rays (:mod:`vgnav.sim.sonar_kernel`
casts them against the world's obstacle pieces, :attr:`vgnav.sim.world.World.obstacle_edges`, and states both
laws). The ring fires at ``SONAR_RATE_HZ`` (10 Hz): :class:`SonarRing` holds its reading between firings.

The sonars are blind nearer than 0.15 m, yet the safety margin is a few cm: the transducers are mounted inset, on a
ring of radius ``radius_m - SONAR_MIN_RANGE_M`` about the centre, so that a wall touching the disc's edge lies at
exactly the minimum range and any clearance ``>= 0`` is measurable. A disc smaller than 0.15 m has its ring at the
centre (radius 0): the shortest clearance it measures is then ``0.15 - radius_m``.

An echo is placed on its beam's axis (the sonar does not know which part of the cone answered):
``p_i = (x_i, y_i) + r_i (cos phi_i, sin phi_i)`` in the robot frame, and the disc's clearance, were its centre at
a probe point ``c`` of the robot frame, is estimated as ``min_i |p_i - c| - radius_m``
(:func:`~vgnav.sim.sonar_kernel.clearance_from_echoes`). The centre, the transducer and ``p_i`` are in line, so
``|p_i|`` exceeds the centre's distance to the point that echoed (at most half a cone off the axis) by at most
``(1 - cos(SONAR_BEAM_RAD / 2)) min(ring radius, r_i)``: 2.4 % of the ring's radius (1.2 mm on a 0.2 m disc).

A straight wall is always heard: the cones (25 deg every 22.5 deg) cover every bearing and the one holding the
wall's normal meets it at under 12.5 deg. A convex corner (a door post, a pillar's or a table's edge) seen
diagonally has both its faces met beyond 30 deg, so no ray echoes from it; its diffraction echo does, from up to
``SONAR_CORNER_RANGE_M``. Only convex end points echo so (seen from the transducer, the free wedge that holds it
is wider than a straight angle): a reflex corner's nearest point to the disc lies on a face, which the beam along
that face's normal hears, and a vertex along a straight wall is no edge.

The cones cover every bearing from the disc's centre, not from the inset transducers: a point at ``D`` from the
centre, ``a`` off a beam's axis, is ``atan2(D sin a, D cos a - ring radius)`` off it seen from the transducer, so
a corner near the disc and halfway between two beams would be in neither transducer's cone (a parallax gap, through
which a robot once drove into an unmapped box's corner). A corner's weak echo reaches its transducer off the main
lobe: a corner is heard by the beam whose cone, seen from the ring's centre, holds it, so the ring hears a corner
at any bearing within ``SONAR_CORNER_RANGE_M``.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.sim.sonar_kernel import clearance_from_echoes, sonar_ranges

__all__ = ["SONAR_COUNT", "SONAR_BEAM_RAD", "SONAR_MIN_RANGE_M", "SONAR_MAX_RANGE_M", "SONAR_NOISE_M",
           "SONAR_RATE_HZ", "SONAR_MAX_INCIDENCE_RAD", "SONAR_CORNER_RANGE_M", "SONAR_RAYS", "ring_radius_m",
           "sonar_mounts", "true_ranges", "echo_points", "clearance_from_echoes", "SonarRing"]

SONAR_COUNT = 16
SONAR_BEAM_RAD = math.radians(25.0)  # the cone's full width
SONAR_MIN_RANGE_M = 0.15  # from the transducer: nearer, the echo returns while it still rings
SONAR_MAX_RANGE_M = 5.0
SONAR_NOISE_M = 0.01  # one sigma of the range error
SONAR_RATE_HZ = 10.0
SONAR_MAX_INCIDENCE_RAD = math.radians(30.0)  # between the ray and the surface's normal
SONAR_CORNER_RANGE_M = 1.5  # a corner's diffraction echo is weak: heard from the transducer to this range only
SONAR_RAYS = 9  # rays across a cone, its edges included
_CLOCK_SLACK_S = 1e-9  # 0.3 - 0.2 is 0.0999...: a firing due on the frame that reaches it


def ring_radius_m(radius_m: float) -> float:
    """The radius (m) of the transducers' ring on a disc of ``radius_m``: ``max(radius_m - SONAR_MIN_RANGE_M, 0)``."""
    return max(radius_m - SONAR_MIN_RANGE_M, 0.0)


def sonar_mounts(radius_m: float) -> np.ndarray:
    """The transducers in the robot frame, (SONAR_COUNT, 3): ``(x_m, y_m, bearing_rad)``, transducer ``i`` at the
    bearing ``phi_i = 2 pi i / SONAR_COUNT`` on the inset ring (:func:`ring_radius_m`), facing outward."""
    phi = 2.0 * np.pi * np.arange(SONAR_COUNT) / SONAR_COUNT
    rho = ring_radius_m(radius_m)
    return np.column_stack([rho * np.cos(phi), rho * np.sin(phi), phi])


def true_ranges(x_m: float, y_m: float, theta_rad: float, mounts: np.ndarray, edges: np.ndarray,
                noise: np.ndarray | None = None, noise_m: float = SONAR_NOISE_M) -> np.ndarray:
    """The ring's readings (m, ``inf`` for no echo) at the pose (x, y, theta) among the obstacle pieces ``edges``
    (M, 4), with the error ``noise_m * noise`` (``noise``: (SONAR_COUNT,) standard normal draws; none: exact)."""
    z = np.zeros(len(mounts)) if noise is None else np.asarray(noise, np.float64)
    out = np.empty(len(mounts))
    return sonar_ranges(float(x_m), float(y_m), float(theta_rad), np.ascontiguousarray(mounts, np.float64),
                        np.ascontiguousarray(edges, np.float64).reshape(-1, 4), z, float(noise_m), SONAR_BEAM_RAD,
                        SONAR_RAYS, SONAR_MAX_INCIDENCE_RAD, SONAR_MIN_RANGE_M, SONAR_MAX_RANGE_M,
                        SONAR_CORNER_RANGE_M, out)


def echo_points(ranges: np.ndarray, mounts: np.ndarray) -> np.ndarray:
    """The echoes in the robot frame, (m, 2): ``(x_i, y_i) + r_i (cos phi_i, sin phi_i)`` for the beams that echo
    (finite ``ranges[i]``), in the transducers' order."""
    hit = np.isfinite(ranges)
    r, m = ranges[hit], mounts[hit]
    return np.column_stack([m[:, 0] + r * np.cos(m[:, 2]), m[:, 1] + r * np.sin(m[:, 2])])


class SonarRing:
    """The sonar ring of a disc of ``radius_m``, its range errors drawn from ``seed`` (an int, None or a numpy
    ``Generator``, used as is): :meth:`read` fires the ring when the sim time has advanced by at least
    ``1 / SONAR_RATE_HZ`` since the last firing (or on the first read, or when the time went back: a new run) and
    otherwise returns the reading it holds. A firing draws SONAR_COUNT standard normal numbers, echo or not, so the
    same seed and the same poses give the same readings."""

    def __init__(self, radius_m: float, seed=None):
        if not radius_m >= 0.0:
            raise ValueError(f"the sonar ring needs a disc radius >= 0 m, not {radius_m!r}")
        self.radius_m = float(radius_m)
        self.mounts = sonar_mounts(self.radius_m)
        self._rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self._fired_s: float | None = None
        self._ranges = np.full(SONAR_COUNT, np.inf)
        self._echo_xy = np.empty((0, 2))

    def _due(self, t_s: float) -> bool:
        last = self._fired_s
        return last is None or t_s < last or t_s - last >= 1.0 / SONAR_RATE_HZ - _CLOCK_SLACK_S

    def read(self, t_s: float, x_m: float, y_m: float, theta_rad: float, edges: np.ndarray) -> np.ndarray:
        """The ranges (m, (SONAR_COUNT,), ``inf`` for no echo) held at sim time ``t_s`` (s), the ring fired at the
        pose (x, y, theta) among the pieces ``edges`` (M, 4) when a firing is due (class docstring). A copy."""
        if self._due(float(t_s)):
            noise = self._rng.standard_normal(SONAR_COUNT)
            self._ranges = true_ranges(x_m, y_m, theta_rad, self.mounts, edges, noise)
            self._echo_xy = echo_points(self._ranges, self.mounts)
            self._fired_s = float(t_s)
        return self._ranges.copy()

    @property
    def fired_s(self) -> float | None:
        """The sim time (s) of the held reading's firing (None before the first read)."""
        return self._fired_s

    def echo_points(self) -> np.ndarray:
        """The held reading's echoes in the robot frame of its firing, (m, 2) (:func:`echo_points`)."""
        return self._echo_xy.copy()

    def clearance_m(self, probe_dx: float = 0.0, probe_dy: float = 0.0) -> float:
        """The disc's clearance (m) the held echoes give were its centre at (probe_dx, probe_dy) in the robot frame
        of the firing: ``min_i |p_i - probe| - radius_m``, ``inf`` without echoes (module docstring)."""
        return float(clearance_from_echoes(self._echo_xy, float(probe_dx), float(probe_dy), self.radius_m))
