"""Landmark extraction: walls, corners and doorways from an outline."""

from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from vgnav.floorplan import FloorPlan, load_floor_plan
from vgnav.floorplan.landmarks import ExtractionParams, extract_landmarks, simplify_outline

DATA = Path(__file__).parent / "data" / "maps"


def test_default_map_doorways_are_found_without_being_given():
    plan = load_floor_plan("default")
    bare = FloorPlan(plan.free_space, (), name="bare")
    found = extract_landmarks(bare).doorways
    assert len(found) == len(plan.doorways) == 5
    for given in plan.doorways:
        near = [d for d in found if np.linalg.norm(d.doorway.midpoint - given.midpoint) < 0.2]
        assert len(near) == 1
        d = near[0]
        assert d.doorway.width_m == pytest.approx(0.9, abs=1e-6)
        assert len(d.faces) == 2  # both faces of the 0.15 m wall, diagonals dropped
        ys = sorted(a[1] for a, _ in d.faces)
        assert ys[1] - ys[0] == pytest.approx(0.15, abs=1e-6)


def test_given_doorways_are_used_as_given():
    plan = load_floor_plan("default")
    lm = extract_landmarks(plan)
    assert [d.id for d in lm.doorways] == [f"door:{d.name}" for d in plan.doorways]
    assert all(d.given for d in lm.doorways)


def test_no_door_across_a_plain_corridor():
    """An L-shaped corridor 1 m wide between two rooms' worth of space: its cross-sections are no doors."""
    corridor = Polygon([(0, 0), (10, 0), (10, 1), (1, 1), (1, 8), (0, 8)])
    assert extract_landmarks(FloorPlan(corridor, ())).doorways == []


def test_a_door_between_two_rooms():
    rooms = Polygon([(0, 0), (4, 0), (4, 1.5), (4.1, 1.5), (4.1, 0), (8, 0), (8, 3), (4.1, 3), (4.1, 2.4), (4, 2.4),
                     (4, 3), (0, 3)])
    doors = extract_landmarks(FloorPlan(rooms, ())).doorways
    assert len(doors) == 1
    assert doors[0].doorway.width_m == pytest.approx(0.9)
    assert len(doors[0].faces) == 2


def test_walls_and_corners_have_stable_ids():
    lm = extract_landmarks(FloorPlan(Polygon([(0, 0), (5, 0), (5, 4), (0, 4)]), ()))
    assert [w.id for w in lm.walls] == ["wall:W1", "wall:W2", "wall:W3", "wall:W4"]
    assert [c.id for c in lm.corners] == ["corner:C1", "corner:C2", "corner:C3", "corner:C4"]
    assert all(c.walls[0] != c.walls[1] for c in lm.corners)


def test_simplification_removes_houseexpo_staircases():
    plan = load_floor_plan(DATA / "0a1b29dba355df2ab02630133187bfab.json")
    simple = simplify_outline(plan.free_space, ExtractionParams())
    assert len(simple.exterior.coords) < 0.25 * len(plan.free_space.exterior.coords)
    assert simple.symmetric_difference(plan.free_space).area < 0.02 * plan.free_space.area


# Doorways labelled by hand from the outlines of two HouseExpo homes (centre of each opening, metres):
# every gap of 0.6-1.5 m in a wall between two rooms; the corridor's cross-sections and the wide open
# plan gaps are not doors.
HAND_LABELLED = {
    "0004d52d1aeeb8ae6de39d6bd993e992": [(7.58, 3.10), (5.15, 4.05), (2.90, 3.35)],
    "0a1b29dba355df2ab02630133187bfab": [(5.60, 5.15), (10.70, 5.15), (1.00, 5.15), (6.30, 8.10), (2.60, 1.95)],
}
NOT_DOORS = {"0a1b29dba355df2ab02630133187bfab": [(1.65, 5.60), (2.70, 6.05)]}  # corridor mouth, open-plan gap


@pytest.mark.parametrize("home", sorted(HAND_LABELLED))
def test_houseexpo_doorways_match_the_hand_labels(home):
    found = [d.doorway.midpoint for d in extract_landmarks(load_floor_plan(DATA / f"{home}.json")).doorways]
    labels = [np.array(p) for p in HAND_LABELLED[home]]
    assert len(found) == len(labels)
    for lab in labels:
        assert min(np.linalg.norm(f - lab) for f in found) < 0.2
    for bad in NOT_DOORS.get(home, []):
        assert min(np.linalg.norm(f - np.array(bad)) for f in found) > 0.4


def test_the_faces_of_an_opening_never_cross():
    """Where simplification bevels the wall ends the first cuts found are an opening's diagonals; they are
    re-paired into its two faces (seen on 0a1b29db, 1ee1491a, 604846b5 and a13f74d4)."""
    from pathlib import Path

    from shapely.geometry import LineString

    from vgnav.floorplan import load_floor_plan
    from vgnav.floorplan.landmarks import extract_landmarks

    thick = 0
    for f in sorted((Path(__file__).parent / "data" / "maps").glob("[0-9a-f]*.json")):
        for d in extract_landmarks(load_floor_plan(f)).doorways:
            for i, fa in enumerate(d.faces):
                for fb in d.faces[i + 1:]:
                    thick += 1
                    assert not LineString(fa).crosses(LineString(fb)), (f.name, d.id, d.faces)
                    assert LineString(fa).distance(LineString(fb)) < 0.2  # the two faces of one wall
    assert thick >= 10


# --- fast door tests against shapely's own answers ------------------------------------------------------------

@pytest.mark.parametrize("name", ["0a1b29dba355df2ab02630133187bfab.json", "604846b5e542c957b2691c0d850dcead.json",
                                  "tb3_sandbox.yaml"])
def test_cut_areas_and_chords_agree_with_shapely(name):
    """The cut's parts from its ring chains equal shapely's split of the cut; the chords from crossing the
    boundary's segments equal the piece of ``poly & line`` that holds the probe (the grid's staircases put
    probes on vertices and along edges)."""
    from vgnav.floorplan.door_cuts import DoorTests as _DoorTests
    from vgnav.floorplan.door_cuts import _chord, _chord_geos, _cut_areas, _split_areas

    params = ExtractionParams()
    outline = simplify_outline(load_floor_plan(DATA / name).free_space, params)
    tests = _DoorTests(outline)
    cuts = tests.candidate_cuts(params.min_cut_m, params.max_door_m)
    assert len(cuts) >= 10
    probes = 0
    for c in cuts:
        fast = _cut_areas(outline, tests.rings, tests.boundary, c.a, c.b, tests.where[c.i], tests.where[c.j])
        np.testing.assert_allclose(fast, _split_areas(outline, c.a, c.b), atol=1e-6)
        d = (c.b - c.a) / c.w
        for s in (1.0, -1.0):
            centre = 0.5 * (c.a + c.b) + s * params.probe_m * np.array([-d[1], d[0]])
            if outline.covers(Point(centre)):
                probes += 1
                assert _chord(tests.edges, outline, centre, d, 10 * c.w) == pytest.approx(
                    _chord_geos(outline, centre, d, 10 * c.w), abs=1e-9)
    assert probes >= 10


def test_both_faces_of_a_bevelled_wall_end_are_found():
    """0a1b29db's door at (2.6, 1.95): a 0.1 m wall whose ends simplification bevels. Both faces are found
    (lengthened past its posts, shapely's split of a face missed them by rounding and split nothing)."""
    lm = extract_landmarks(load_floor_plan(DATA / "0a1b29dba355df2ab02630133187bfab.json"))
    d = next(d for d in lm.doorways if np.linalg.norm(d.doorway.midpoint - (2.6, 1.95)) < 0.2)
    assert len(d.faces) == 2
    assert sorted(round(0.5 * (a[1] + b[1]), 2) for a, b in d.faces) == [1.9, 2.01]


# --- narrow doors --------------------------------------------------------------------------------------------

def _two_rooms(door_m: float, wall_m: float = 0.1) -> Polygon:
    """Two 4 x 3 m rooms either side of a wall at x = 4 with a door ``door_m`` wide from y = 1.0."""
    x0, x1, y0, y1 = 4.0, 4.0 + wall_m, 1.0, 1.0 + door_m
    return Polygon([(0, 0), (x0, 0), (x0, y0), (x1, y0), (x1, 0), (8, 0), (8, 3), (x1, 3), (x1, y1), (x0, y1),
                    (x0, 3), (0, 3)])


@pytest.mark.parametrize("door_m, doors, narrow", [(0.9, 1, 0), (0.7, 1, 0), (0.62, 1, 0), (0.5, 0, 1), (0.3, 0, 1),
                                                   (0.2, 0, 0)])
def test_doors_narrower_than_the_robot_can_pass_are_recorded_not_landmarks(robot, door_m, doors, narrow):
    """With the default robot (0.2 m radius) doorways go down to its diameter + 0.2 m = 0.6 m, so a 0.7 m door
    is one; a narrower opening that passes every door test is recorded as too narrow, down to min_cut_m."""
    params = ExtractionParams.for_robot(robot)
    assert params.min_door_m == pytest.approx(0.6)
    lm = extract_landmarks(FloorPlan(_two_rooms(door_m), ()), params)
    assert (len(lm.doorways), len(lm.too_narrow)) == (doors, narrow)
    for d in lm.doorways + lm.too_narrow:
        assert d.doorway.width_m == pytest.approx(door_m)
        assert len(d.faces) == 2
    assert all(d.id.startswith("narrow:N") for d in lm.too_narrow)


def test_a_wider_door_limit_makes_a_door_too_narrow():
    lm = extract_landmarks(FloorPlan(_two_rooms(0.7), ()), ExtractionParams(min_door_m=0.8))
    assert lm.doorways == [] and len(lm.too_narrow) == 1


# --- a wall drawn as two thin walls with a sliver between ----------------------------------------------------

def _double_wall(t1=0.05, sliver=0.03, t2=0.05, gap=0.0, door=(1.5, 2.4)) -> Polygon:
    """Two 4 x 3 m rooms with the wall between them, at x = 4, drawn as two thin walls ``t1`` and ``t2`` with a
    ``sliver`` of free space between, and a door through both. With ``gap`` the first wall stops short of the top
    and the second short of the bottom, so the sliver opens into both rooms (each thin wall's own cut then
    divides nothing)."""
    from shapely.geometry import box
    from shapely.ops import unary_union

    xa, xb = 4.0 + t1, 4.0 + t1 + sliver
    width = xb + t2 + 4.0
    walls = [box(4.0, 0, xa, door[0]), box(4.0, door[1], xa, 3 - gap), box(xb, gap, xb + t2, door[0]),
             box(xb, door[1], xb + t2, 3)]
    return box(0, 0, width, 3).difference(unary_union(walls))


@pytest.mark.parametrize("kw", [{}, {"gap": 0.03}, {"t1": 0.1, "sliver": 0.05, "t2": 0.1},
                                {"t1": 0.1, "sliver": 0.04, "t2": 0.1, "gap": 0.04}, {"t1": 0.02, "t2": 0.02}])
def test_a_door_through_a_double_thin_wall_is_one_doorway_with_two_faces(kw):
    poly = _double_wall(**kw)
    outer = 4.0 + kw.get("t1", 0.05) + kw.get("sliver", 0.03) + kw.get("t2", 0.05)
    lm = extract_landmarks(FloorPlan(poly, ()))
    assert len(lm.doorways) == 1 and lm.too_narrow == []
    d = lm.doorways[0]
    assert d.doorway.width_m == pytest.approx(0.9)
    assert sorted(round(a[0], 6) for a, _ in d.faces) == [4.0, round(outer, 6)]  # the double wall's outer faces


def test_slivers_are_the_thin_parts_with_a_mouth():
    from vgnav.floorplan.landmarks import slivers, without_slivers

    poly = _double_wall()
    found = slivers(poly, 0.25)
    assert len(found) == 2  # below and above the door
    assert all(g.bounds[0] >= 4.05 - 1e-9 and g.bounds[2] <= 4.08 + 1e-9 for g in found)
    closed = without_slivers(poly, 0.25)
    assert poly.area - closed.area == pytest.approx(0.03 * 2.1, rel=0.01)
    square = Polygon([(0, 0), (5, 0), (5, 4), (0, 4)])  # its corners' roundings touch no wall end: no slivers
    assert slivers(square, 0.25) == [] and without_slivers(square, 0.25) is square


def test_the_test_homes_have_no_slivers():
    """The homes in tests/data/maps (like the twenty shared ones) have no double walls: extraction on them is
    that of their own outline."""
    from vgnav.floorplan.landmarks import slivers

    params = ExtractionParams()
    for f in sorted(DATA.glob("[0-9a-f]*.json")):
        assert slivers(simplify_outline(load_floor_plan(f).free_space, params), params.min_cut_m) == [], f.name


def test_a_real_wall_redrawn_as_two_thin_walls_keeps_its_doorways():
    """0a1b29db with the 0.12 m wall between its doors at (1.0, 5.15) and (5.6, 5.15) redrawn as two 5 cm walls
    with a 2 cm sliver between (as HouseExpo draws some walls; the upper one is then a free-standing obstacle):
    the same doorways, each with both faces of the wall, as on the plan itself. Without closing the sliver the
    two doorways' posts were found inside it (a single slanted face each)."""
    from shapely.geometry import box

    plan = load_floor_plan(DATA / "0a1b29dba355df2ab02630133187bfab.json")
    redrawn = plan.free_space.union(box(1.47, 5.14, 5.27, 5.16))
    assert len(redrawn.interiors) == 1
    want = extract_landmarks(plan).doorways
    got = extract_landmarks(FloorPlan(redrawn, ())).doorways
    assert [d.faces for d in got] == [d.faces for d in want]
    for p in (1.0, 5.6):
        d = next(d for d in got if np.linalg.norm(d.doorway.midpoint - (p, 5.15)) < 0.2)
        assert len(d.faces) == 2
        assert sorted(round(0.5 * (a[1] + b[1]), 2) for a, b in d.faces)[0] < 5.14  # a face below the sliver
