"""Visibility polygons against brute-force line of sight."""

from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon, box

from vgnav import VgnavError
from vgnav.floorplan.loaders import load_floor_plan
from vgnav.geometry.sampling import uniform_points_in
from vgnav.places import visibility_polygon

DATA = Path(__file__).parent / "data" / "maps"


def samples(poly, rng, n):
    return uniform_points_in(poly, n, rng)


def disagreements(F, observer, points, band=1e-3):
    V = visibility_polygon(F, observer)
    bad = n = 0
    for q in points:
        if V.boundary.distance(Point(q)) < band:
            continue
        n += 1
        bad += F.covers(LineString([observer, q])) != V.covers(Point(q))
    return bad, n


@pytest.mark.parametrize("source", ["default", DATA / "0a1b29dba355df2ab02630133187bfab.json",
                                    DATA / "0004d52d1aeeb8ae6de39d6bd993e992.json"])
def test_agrees_with_brute_force_ray_casting(source):
    F = load_floor_plan(source).free_space
    rng = np.random.default_rng(1)
    for observer in samples(F, rng, 3):
        bad, n = disagreements(F, observer, samples(F, rng, 300))
        assert n > 250 and bad == 0


def test_convex_room_is_all_visible():
    F = box(0, 0, 5, 3)
    assert visibility_polygon(F, (1, 1)).symmetric_difference(F).area < 1e-9


def test_l_shape():
    F = Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)])
    V = visibility_polygon(F, (3.5, 0.5))
    # from the end of the horizontal arm: the arm, and the part of the vertical arm under the line through (1, 1)
    assert V.covers(Point(0.5, 0.5)) and not V.covers(Point(0.5, 3.5))
    expected = Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (0, 1 + 0.5 / 2.5 * 1.0)])
    assert V.symmetric_difference(expected).area < 1e-9


@pytest.mark.parametrize("observer", [(2.5, 0.0), (1.0, 1.0), (0.0, 0.0), (2.5, 1e-10), (1.0 - 1e-9, 1.0 - 1e-9), (1.0 - 1e-9, 2.0)])
def test_observer_on_or_near_the_boundary(observer):
    F = Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)])
    rng = np.random.default_rng(2)
    bad, n = disagreements(F, observer, samples(F, rng, 400))
    assert bad == 0 and n > 300


def test_collinear_vertices_and_holes():
    F = Polygon([(0, 0), (1, 0), (2, 0), (3, 0), (3, 3), (1.5, 3), (0, 3)], [[(1, 1), (2, 1), (2, 2), (1, 2)]])
    rng = np.random.default_rng(3)
    for observer in [(0.5, 0.5), (2.0, 0.0), (1.5, 0.5), (2.5, 2.5)]:
        bad, n = disagreements(F, observer, samples(F, rng, 300))
        assert bad == 0
    # the hole hides the square's far corner from the opposite one
    assert not visibility_polygon(F, (0.5, 0.5)).covers(Point(2.6, 2.6))


def test_observer_outside_is_an_error():
    with pytest.raises(VgnavError, match="outside free space"):
        visibility_polygon(box(0, 0, 1, 1), (2, 2))
