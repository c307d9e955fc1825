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
