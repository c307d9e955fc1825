"""The sonar ring (vgnav.sim.sonar): its readings against walls of known geometry, its inset mounts, its 10 Hz hold,
its seeded noise and the clearance its echoes give."""

import math

import numpy as np
import pytest

from free_points import free_points
from vgnav.floorplan import FloorPlan
from vgnav.floorplan.loaders import load_floor_plan
from vgnav.sim.sonar import (SONAR_BEAM_RAD, SONAR_COUNT, SONAR_MAX_INCIDENCE_RAD, SONAR_MIN_RANGE_M, SONAR_NOISE_M,
                             SonarRing, clearance_from_echoes, echo_points, ring_radius_m, sonar_mounts, true_ranges)
from vgnav.sim.world import World

RADIUS_M = 0.2
ROOM = World(FloorPlan.from_rings([(0, 0), (8, 0), (8, 6), (0, 6)], name="room"))
TOL_M = 4 * SONAR_NOISE_M


def wall_through(point, normal_rad, half_length_m=4.0):
    """One obstacle piece (1, 4) through ``point`` whose normal has the bearing ``normal_rad``."""
    d = np.array([-math.sin(normal_rad), math.cos(normal_rad)])
    a, b = np.asarray(point, float) - half_length_m * d, np.asarray(point, float) + half_length_m * d
    return np.array([[a[0], a[1], b[0], b[1]]])


def test_the_mounts_are_an_inset_ring_facing_outward():
    m = sonar_mounts(RADIUS_M)
    assert m.shape == (SONAR_COUNT, 3)
    np.testing.assert_allclose(np.hypot(m[:, 0], m[:, 1]), RADIUS_M - SONAR_MIN_RANGE_M)
    np.testing.assert_allclose(np.arctan2(m[:, 1], m[:, 0]) % (2 * np.pi), m[:, 2], atol=1e-12)
    np.testing.assert_allclose(np.diff(m[:, 2]), 2 * np.pi / SONAR_COUNT)
    assert ring_radius_m(0.1) == 0.0


def test_a_wall_met_head_on_is_read_on_the_forward_beam_and_gives_the_clearance():
    ring = SonarRing(RADIUS_M, seed=1)
    x, y = 6.0, 3.0  # the wall x = 8 two metres ahead
    r = ring.read(0.0, x, y, 0.0, ROOM.obstacle_edges)
    assert abs(r[0] - (2.0 - ring_radius_m(RADIUS_M))) < TOL_M
    assert abs(r[4] - (3.0 - ring_radius_m(RADIUS_M))) < TOL_M  # the left wall y = 6
    assert abs(ring.clearance_m() - ROOM.clearance_m(x, y, RADIUS_M)) < TOL_M


def test_a_turned_robot_reads_the_same_wall_on_the_beam_that_faces_it():
    heading = 2 * 2 * np.pi / SONAR_COUNT  # beam 14 (bearing -45 deg) now faces +x
    r = true_ranges(6.0, 3.0, heading, sonar_mounts(RADIUS_M), ROOM.obstacle_edges)
    assert abs(r[14] - (2.0 - ring_radius_m(RADIUS_M))) < 1e-9


@pytest.mark.parametrize("incidence_deg, echoes", [(0.0, True), (15.0, True), (42.0, True), (43.0, False),
                                                   (50.0, False), (70.0, False)])
def test_a_wall_met_obliquely_gives_no_echo(incidence_deg, echoes):
    """Beam 0's axis meets the wall at ``incidence_deg``: no echo beyond 30 deg plus half the cone (42.5 deg: the
    cone's edge ray meets the wall at 29.5 deg at 42, at 30.5 deg at 43)."""
    assert math.degrees(SONAR_MAX_INCIDENCE_RAD + SONAR_BEAM_RAD / 2) == pytest.approx(42.5)
    edges = wall_through((2.0, 0.0), math.radians(incidence_deg))
    r = true_ranges(0.0, 0.0, 0.0, sonar_mounts(RADIUS_M), edges)
    assert np.isfinite(r[0]) == echoes
    assert np.isfinite(r).any()  # the beam that faces the wall hears it


def test_no_echo_beyond_five_metres():
    mounts = sonar_mounts(RADIUS_M)
    ring = ring_radius_m(RADIUS_M)
    near = true_ranges(0.0, 0.0, 0.0, mounts, wall_through((4.95 + ring, 0.0), 0.0, 1.0))
    far = true_ranges(0.0, 0.0, 0.0, mounts, wall_through((5.05 + ring, 0.0), 0.0, 1.0))
    assert abs(near[0] - 4.95) < 1e-9 and np.isinf(far).all()


def test_a_wall_at_the_discs_edge_is_still_read():
    ring = SonarRing(RADIUS_M, seed=2)
    x, y = 8.0 - RADIUS_M, 3.0
    r = ring.read(0.0, x, y, 0.0, ROOM.obstacle_edges)
    assert abs(r[0] - SONAR_MIN_RANGE_M) < TOL_M
    assert abs(ring.clearance_m() - ROOM.clearance_m(x, y, RADIUS_M)) < TOL_M
    inside = true_ranges(x + 0.01, y, 0.0, sonar_mounts(RADIUS_M), ROOM.obstacle_edges)
    assert np.isinf(inside[0])  # in the wall: nearer than the minimum range


def test_a_small_disc_has_its_ring_at_the_centre():
    mounts = sonar_mounts(0.1)
    np.testing.assert_array_equal(mounts[:, :2], 0.0)
    assert np.isinf(true_ranges(0, 0, 0, mounts, wall_through((0.12, 0.0), 0.0))[0])
    assert abs(true_ranges(0, 0, 0, mounts, wall_through((0.2, 0.0), 0.0))[0] - 0.2) < 1e-9


def test_the_reading_is_held_between_firings_at_10_hz():
    ring = SonarRing(RADIUS_M, seed=3)
    edges = ROOM.obstacle_edges
    first = ring.read(0.0, 4.0, 3.0, 0.0, edges)
    np.testing.assert_array_equal(ring.read(0.05, 5.0, 3.0, 0.0, edges), first)  # moved, but held
    assert ring.fired_s == 0.0
    second = ring.read(0.1, 5.0, 3.0, 0.0, edges)
    assert ring.fired_s == 0.1 and abs(second[0] - first[0] + 1.0) < TOL_M
    for t in (0.2, 0.3):  # 0.3 - 0.2 < 0.1 in floating point: still due
        again = ring.read(t, 5.0, 3.0, 0.0, edges)
        assert ring.fired_s == t and not np.array_equal(again, second)
        second = again


def test_the_same_seed_gives_the_same_readings():
    poses = [(4.0 + 0.1 * k, 3.0, 0.05 * k) for k in range(5)]
    runs = []
    for seed in (11, 11, np.random.default_rng(11), 12):
        ring = SonarRing(RADIUS_M, seed)
        runs.append(np.array([ring.read(0.1 * k, *p, ROOM.obstacle_edges) for k, p in enumerate(poses)]))
    np.testing.assert_array_equal(runs[0], runs[1])
    np.testing.assert_array_equal(runs[0], runs[2])
    assert not np.array_equal(runs[0], runs[3])


def test_echo_points_lie_on_the_beams_axes():
    mounts = sonar_mounts(RADIUS_M)
    ranges = np.full(SONAR_COUNT, np.inf)
    ranges[0], ranges[4] = 1.0, 2.0
    pts = echo_points(ranges, mounts)
    ring = ring_radius_m(RADIUS_M)
    np.testing.assert_allclose(pts, [[ring + 1.0, 0.0], [0.0, ring + 2.0]], atol=1e-12)
    assert math.isinf(clearance_from_echoes(echo_points(np.full(SONAR_COUNT, np.inf), mounts), 0.0, 0.0, 0.2))


def test_the_clearance_ahead_is_smaller_when_driving_toward_the_wall():
    ring = SonarRing(RADIUS_M, seed=4)
    x, y = 6.5, 3.0
    ring.read(0.0, x, y, 0.0, ROOM.obstacle_edges)
    ahead, now, behind = ring.clearance_m(0.5, 0.0), ring.clearance_m(), ring.clearance_m(-0.5, 0.0)
    assert ahead < now < behind
    assert abs(ahead - ROOM.clearance_m(x + 0.5, y, RADIUS_M)) < TOL_M


def test_the_estimate_never_much_below_the_true_clearance_in_the_office():
    """Every echo is a point of a wall (plus noise) put on its beam's axis, at least as far as the point: the
    estimate is at least the true clearance less the noise; and it is near it where no wall is met only
    obliquely: most of the office, but for its convex corners seen diagonally (no echo, the estimate too high)."""
    world = World(load_floor_plan("default"))
    rng = np.random.default_rng(5)
    ring = SonarRing(RADIUS_M, rng)
    errors = []
    for k, (x, y) in enumerate(free_points(world.plan, rng, 300)):
        true = world.clearance_m(x, y, RADIUS_M)
        if true < 0:
            continue
        ring.read(0.1 * k, x, y, rng.uniform(-np.pi, np.pi), world.obstacle_edges)
        errors.append(ring.clearance_m() - true)
    errors = np.array(errors)
    assert errors.min() > -5 * SONAR_NOISE_M
    assert np.median(np.abs(errors)) < 0.05
