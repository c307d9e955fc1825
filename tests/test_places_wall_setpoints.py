"""Wall following's setpoints (places.wall_setpoints): following_distance measured from the wall's real face,
only against a near-parallel opposite wall, keeping the clearance from obstacles along the wall;
following_stop_before moving a wall's stop point back until it is clear."""

import math

import numpy as np
import pytest
import shapely
import shapely.affinity
from shapely.geometry import LineString, Point, Polygon, box

from vgnav.places.wall_setpoints import following_distance, following_stop_before

# --- following_distance ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("width, expected", [(1.0, 0.5), (2.4, 1.2), (3.5, 1.5), (6.0, 1.5)])
def test_a_corridor_is_followed_in_its_middle_or_at_the_desired_distance(width, expected):
    """A 10 m corridor, the wall along y = 0 (free space on its left): half the width where that is less than
    the desired 1.5 m, the desired distance where the corridor is wider than twice that."""
    free = box(0.0, 0.0, 10.0, width)
    assert following_distance(free, (0.0, 0.0), (10.0, 0.0), 1.5) == pytest.approx(expected, abs=1e-6)


@pytest.mark.parametrize("offset", [0.015, -0.015, 0.02, -0.02])
def test_a_landmark_line_a_centimetre_or_two_off_the_wall_face_still_measures_the_corridor(offset):
    """The landmark line is the simplified outline: it may lie 1-2 cm off the real wall face, into the room
    (offset > 0) or behind the face, inside the wall (offset < 0). The corridor is still about 1 m wide, so
    the distance is about half of it, not about 0 (as a ray starting inside the wall would measure)."""
    free = box(0.0, 0.0, 10.0, 1.0)
    d = following_distance(free, (0.0, offset), (10.0, offset), 1.5)
    assert d == pytest.approx(0.5, abs=0.025)


def test_a_thin_wall_behind_the_landmark_line_does_not_count_as_the_corridor():
    """Two corridors 1.0 m wide either side of a 0.1 m wall; the landmark line lies 4 cm inside the wall (an
    occupancy grid's outline simplified at 7.5 cm): the ray from behind the line must not take the free
    stretch on the wall's far side (which ends before the line) for the corridor."""
    free = box(0.0, -1.1, 10.0, -0.1).union(box(0.0, 0.0, 10.0, 1.0))
    assert following_distance(free, (0.0, -0.04), (10.0, -0.04), 1.5) == pytest.approx(0.5, abs=0.03)


def test_an_acute_corner_is_no_corridor_but_a_parallel_opposite_wall_is():
    """A triangular room (45 deg corners): the rays cast from the wall along y = 0 meet the hypotenuse 2-8 m
    off, and it is no corridor's other side: the desired distance. A trapezoid with the same acute corners
    and a parallel opposite wall 1.0 m off is a corridor: half its width."""
    wall = ((0.0, 0.0), (10.0, 0.0))
    triangle = Polygon([(0.0, 0.0), (10.0, 0.0), (0.0, 10.0)])
    assert following_distance(triangle, *wall, 1.5) == pytest.approx(1.5)
    trapezoid = Polygon([(0.0, 0.0), (10.0, 0.0), (9.0, 1.0), (1.0, 1.0)])
    assert following_distance(trapezoid, *wall, 1.5) == pytest.approx(0.5, abs=1e-6)


# --- the followed line keeps the clearance from obstacles along the wall --------------------------------------

ROOM = box(0, 0, 8, 3)


# the ray samples of following_distance lie at 20, 35, 50, 65, 80 % of the wall (x = 1.6, 2.8, 4.0, 5.2, 6.4):
# the pillar stands between two of them, so it is no corridor's opposite wall and only the clearance sees it
PILLAR_BOTTOM = box(3.25, 1.4, 3.55, 1.7)  # near face 1.4 m off the bottom wall y = 0


PILLAR_TOP = box(4.45, 1.3, 4.75, 1.6)     # near face 1.4 m off the top wall y = 3


@pytest.mark.parametrize("start, end, pillar", [((0.0, 0.0), (8.0, 0.0), PILLAR_BOTTOM),
                                                ((8.0, 3.0), (0.0, 3.0), PILLAR_TOP)])
def test_the_followed_line_keeps_the_clearance_from_a_pillar(start, end, pillar):
    free = ROOM.difference(pillar)
    clearance, slack = 0.25, 0.05
    d = following_distance(free, start, end, 1.5, clearance_m=clearance)
    a, b = np.array(start), np.array(end)
    t = (b - a) / np.linalg.norm(b - a)
    n = np.array([-t[1], t[0]])
    s0 = clearance + slack
    line = LineString([a + s0 * t + d * n, b - s0 * t + d * n])
    assert line.distance(pillar) >= clearance - 1e-9
    assert free.covers(line) and free.boundary.distance(line) >= clearance - 1e-9
    assert d < 1.5
    # not shrunk further than the pillar needs (its near face 1.4 m off: 1.15 m keeps 0.25 m; steps of 5 cm)
    assert d >= 1.1 - 1e-9
    # the desired line itself would pass 0.1 m from the pillar
    assert LineString([a + s0 * t + 1.5 * n, b - s0 * t + 1.5 * n]).distance(pillar) < clearance
    assert following_distance(free, start, end, 1.5) == pytest.approx(1.5)


@pytest.mark.parametrize("start, end", [((0.0, 0.0), (8.0, 0.0)), ((8.0, 3.0), (0.0, 3.0))])
def test_without_a_pillar_the_desired_distance_stays(start, end):
    assert following_distance(ROOM, start, end, 1.5, clearance_m=0.25) == pytest.approx(1.5)
    assert following_distance(ROOM, start, end, 1.5) == pytest.approx(1.5)


# --- following_stop_before ------------------------------------------------------------------------------------

DIST, STOP, CLEAR, STEP = 0.3, 0.4, 0.25, 0.1


# the stop point s before the tip, DIST off the wall, lies (s - DIST) / sqrt(2) from a wall meeting it at 45 deg
S_MIN = DIST + CLEAR * math.sqrt(2.0)


def _room(length: float, height: float, acute_at: str) -> Polygon:
    """Free space on the left of the wall (0, 0)-(length, 0): a right-angled corner at one end and a 45 deg
    corner at the other (``acute_at``: ``end`` or ``start``), the room ``height`` deep."""
    room = Polygon([(0.0, 0.0), (length, 0.0), (length - height, height), (0.0, height)])
    if acute_at == "start":
        room = shapely.affinity.scale(room, xfact=-1.0, origin=(length / 2.0, 0.0))
    return room


def _stop_point(length: float, side: str, s: float) -> Point:
    return Point(length - s, DIST) if side == "right" else Point(s, DIST)


def _clear(free, q) -> bool:
    return free.covers(q) and free.boundary.distance(q) >= CLEAR - 1e-9


@pytest.mark.parametrize("side, tip", [("right", "end"), ("left", "start")])
def test_the_stop_point_moves_back_from_an_acute_corner_until_it_is_clear(side, tip):
    length = 6.0
    free = _room(length, 3.0, acute_at=tip)
    other = "left" if side == "right" else "right"
    wall = ((0.0, 0.0), (length, 0.0))
    # towards the right-angled corner the default stop point is clear: it is kept
    s = following_stop_before(free, *wall, other, DIST, STOP, CLEAR, 1.0, step_m=STEP)
    assert s == pytest.approx(STOP)
    assert _clear(free, _stop_point(length, other, s))
    # towards the acute corner the default one is in free space but too near the other wall
    q = _stop_point(length, side, STOP)
    assert free.covers(q) and free.boundary.distance(q) < CLEAR
    s = following_stop_before(free, *wall, side, DIST, STOP, CLEAR, 1.0, step_m=STEP)
    assert s is not None and s > STOP
    assert _clear(free, _stop_point(length, side, s))
    assert S_MIN - 1e-9 <= s <= S_MIN + STEP + 1e-9  # the first clear point of the steps, not farther back


@pytest.mark.parametrize("side, tip", [("right", "end"), ("left", "start")])
def test_a_wall_too_short_for_a_clear_stop_point_with_a_run_behind_it_cannot_be_followed(side, tip):
    """A 1.5 m wall into a 45 deg corner: the first clear stop point is S_MIN (0.65 m) before the corner, leaving
    0.85 m of wall behind it, less than a 1 m run; with no run asked for it is found. The other way, into the
    right-angled corner, the default stop point is clear and 1.1 m of wall lie behind it."""
    length = 1.5
    free = _room(length, 1.2, acute_at=tip)
    other = "left" if side == "right" else "right"
    wall = ((0.0, 0.0), (length, 0.0))
    assert following_stop_before(free, *wall, side, DIST, STOP, CLEAR, 1.0, step_m=STEP) is None
    s = following_stop_before(free, *wall, side, DIST, STOP, CLEAR, 0.0, step_m=STEP)
    assert s is not None and S_MIN - 1e-9 <= s <= S_MIN + STEP + 1e-9
    assert _clear(free, _stop_point(length, side, s))
    assert following_stop_before(free, *wall, other, DIST, STOP, CLEAR, 1.0, step_m=STEP) == pytest.approx(STOP)
