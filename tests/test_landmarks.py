"""Landmark extraction: walls, corners and doorways from an outline."""

from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon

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
