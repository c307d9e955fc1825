"""The sonar ring (vgnav.sim.sonar): its readings against walls of known geometry, its convex corners' diffraction
echoes, its inset mounts, its 10 Hz hold, its seeded noise and the clearance its echoes give."""

import math

import numpy as np
import pytest

from free_points import free_points
from vgnav.floorplan import FloorPlan
from vgnav.floorplan.loaders import load_floor_plan
from vgnav.sim.sonar import (SONAR_BEAM_RAD, SONAR_CORNER_RANGE_M, SONAR_COUNT, SONAR_MAX_INCIDENCE_RAD,
                             SONAR_MIN_RANGE_M, SONAR_NOISE_M, SonarRing, clearance_from_echoes, echo_points,
                             ring_radius_m, sonar_mounts, true_ranges)
from vgnav.sim.world import World

RADIUS_M = 0.2
ROOM = World(FloorPlan.from_rings([(0, 0), (8, 0), (8, 6), (0, 6)], name="room"))
TOL_M = 4 * SONAR_NOISE_M
OFFICE = World(load_floor_plan("default"))
PILLAR_CORNER = np.array([4.4, 9.4])  # the office pillar's corner, its free diagonal (1, 1) / sqrt(2)
DOOR_POST = np.array([3.9, 5.05])  # door D1's post, its free diagonal (-1, 1) / sqrt(2)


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


def diagonal_pose(corner, diagonal_deg, distance_m, off_axis_deg=0.0):
    """The centre ``distance_m`` from ``corner`` along the bearing ``diagonal_deg``, and the heading that puts the
    corner ``off_axis_deg`` to the left of beam 0's axis (0: facing it)."""
    d = math.radians(diagonal_deg)
    x, y = np.asarray(corner, float) + distance_m * np.array([math.cos(d), math.sin(d)])
    return x, y, d + math.pi - math.radians(off_axis_deg)


def cones_holding(x, y, theta, point):
    """The beams whose cone, seen from their transducer, holds ``point`` within the sonar ranges."""
    c, s = math.cos(theta), math.sin(theta)
    beams = []
    for i, (mx, my, bearing) in enumerate(sonar_mounts(RADIUS_M)):
        dx, dy = point[0] - (x + c * mx - s * my), point[1] - (y + s * mx + c * my)
        off = abs((math.atan2(dy, dx) - theta - bearing + math.pi) % (2 * math.pi) - math.pi)
        if off <= SONAR_BEAM_RAD / 2 and SONAR_MIN_RANGE_M <= math.hypot(dx, dy) <= SONAR_CORNER_RANGE_M:
            beams.append(i)
    return beams


def test_the_pillar_corner_met_diagonally_at_3_cm_gives_the_clearance():
    """Both faces at 45 deg, beyond 30 deg from every ray of the beam facing the corner: only its diffraction echo
    tells the corner (before it, the estimate was 2.1 m too high here)."""
    x, y, theta = diagonal_pose(PILLAR_CORNER, 45.0, RADIUS_M + 0.03)
    ring = SonarRing(RADIUS_M, seed=6)
    r = ring.read(0.0, x, y, theta, OFFICE.obstacle_edges)
    assert abs(r[0] - (0.03 + SONAR_MIN_RANGE_M)) < TOL_M
    assert OFFICE.clearance_m(x, y, RADIUS_M) == pytest.approx(0.03)
    assert abs(ring.clearance_m() - OFFICE.clearance_m(x, y, RADIUS_M)) < 0.05


@pytest.mark.parametrize("distance_m, heard", [(1.0, True), (1.5, True), (1.6, False), (2.0, False)])
def test_a_door_post_met_diagonally_is_heard_within_the_corner_range_only(distance_m, heard):
    """Door D1's post, the centre ``distance_m`` from it on its free diagonal, beam 0 facing it: its transducer is
    ``distance_m - ring`` from the post, heard up to SONAR_CORNER_RANGE_M; farther, beam 0 reads only specular
    echoes (none near: its rays meet the wall's faces at 45 +- 12.5 deg), not the post."""
    x, y, theta = diagonal_pose(DOOR_POST, 135.0, distance_m)
    post_range = distance_m - ring_radius_m(RADIUS_M)
    assert cones_holding(x, y, theta, DOOR_POST) == ([0] if heard else [])
    assert OFFICE.line_of_sight((x, y), DOOR_POST[None, :]).all()
    r = true_ranges(x, y, theta, sonar_mounts(RADIUS_M), OFFICE.obstacle_edges)
    if heard:
        assert r[0] == pytest.approx(post_range, abs=1e-9)
    else:
        assert not r[0] < post_range + 0.5


def corner_pieces(kind):
    """Obstacle pieces (n, 4) with a vertex at (1, 0) on beam 0's axis (the robot at the origin facing +x): a
    panel's end, a wedge's apex pointing at the robot, a V's apex opening toward it (reflex), a straight wall
    split there (its faces all met beyond 42.5 deg: no specular echo on beam 0), or the panel's end behind an
    oblique wall through (0.5, 0)."""
    v = (1.0, 0.0)
    if kind == "panel end":
        return np.array([[*v, 3.0, 0.5]])
    if kind == "convex wedge":
        return np.array([[*v, 1.8, 0.5], [*v, 1.8, -0.5]])
    if kind == "reflex V":
        return np.array([[*v, 0.2, 0.5], [*v, 0.2, -0.5]])
    if kind == "split wall":
        (ax, ay, bx, by), = wall_through(v, math.radians(60.0), 3.0)
        return np.array([[ax, ay, *v], [*v, bx, by]])
    return np.vstack([corner_pieces("panel end"), wall_through((0.5, 0.0), math.radians(60.0))])


@pytest.mark.parametrize("kind, echoes", [("panel end", True), ("convex wedge", True), ("reflex V", False),
                                          ("split wall", False), ("behind a wall", False)])
def test_only_a_convex_end_point_in_sight_echoes(kind, echoes):
    r = true_ranges(0.0, 0.0, 0.0, sonar_mounts(RADIUS_M), corner_pieces(kind))
    if echoes:
        assert r[0] == pytest.approx(1.0 - ring_radius_m(RADIUS_M), abs=1e-12)
    else:
        assert np.isinf(r[0])


def test_a_corner_near_the_disc_between_two_beams_is_heard():
    """The pillar corner 1 cm from the disc, 11.25 deg off beams 0 and 1 (halfway): seen from the inset
    transducers it is atan2(D sin a, D cos a - ring) = 14.7 deg off both axes, beyond the half cone (the parallax
    gap), yet its corner echo is heard, by a beam whose cone holds it seen from the ring's centre (sonar module
    docstring), and the estimate is within a few centimetres; facing it, it is heard too."""
    x, y, theta = diagonal_pose(PILLAR_CORNER, 45.0, RADIUS_M + 0.01, off_axis_deg=11.25)
    assert cones_holding(x, y, theta, PILLAR_CORNER) == []
    r = true_ranges(x, y, theta, sonar_mounts(RADIUS_M), OFFICE.obstacle_edges)
    true = OFFICE.clearance_m(x, y, RADIUS_M)
    assert abs(clearance_from_echoes(echo_points(r, sonar_mounts(RADIUS_M)), 0.0, 0.0, RADIUS_M) - true) < 0.03
    x, y, theta = diagonal_pose(PILLAR_CORNER, 45.0, RADIUS_M + 0.01, off_axis_deg=5.0)
    r = true_ranges(x, y, theta, sonar_mounts(RADIUS_M), OFFICE.obstacle_edges)
    assert cones_holding(x, y, theta, PILLAR_CORNER) == [0]
    assert clearance_from_echoes(echo_points(r, sonar_mounts(RADIUS_M)), 0.0, 0.0, RADIUS_M) - true < 0.01


def test_near_the_office_walls_the_estimate_is_never_much_off():
    """300 free points of the office with a true clearance under 0.3 m, random headings: the estimate is at least
    the true clearance less the noise, at most 0.05 m too high (walls and convex corners heard at every bearing),
    its median error under 2 cm."""
    rng = np.random.default_rng(5)
    ring = SonarRing(RADIUS_M, rng)
    errors = []
    while len(errors) < 300:
        x, y = free_points(OFFICE.plan, rng, 1)[0]
        true = OFFICE.clearance_m(x, y, RADIUS_M)
        if not 0.0 <= true < 0.3:
            continue
        theta = rng.uniform(-np.pi, np.pi)
        ring.read(0.1 * len(errors), x, y, theta, OFFICE.obstacle_edges)
        errors.append(ring.clearance_m() - true)
    errors = np.array(errors)
    assert errors.min() > -5 * SONAR_NOISE_M
    assert errors.max() < 0.05
    assert np.median(np.abs(errors)) < 0.02
