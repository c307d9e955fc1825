"""Places on ten HouseExpo homes against their point-wise definitions (issue 4).

Each home: a doorway's place on each side (when doorways are found) and two walls' places (the longest and
one drawn by seed), each checked with 2000 samples in the bounding box of the place united with the
landmark's range disc clipped to free space, leaving out a 1 cm band around the place's boundary: the
points where the polygon and the definition disagree cover at most 1 % of the place's area. The full
sweep over every place of these homes is benchmarks/houseexpo_places.py.
"""

from pathlib import Path

import numpy as np
import pytest

from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.floorplan.rooms import room_of, rooms
from vgnav.places.build import place_params
from vgnav.places.check import disagreement, door_definition, wall_definition

MAPS = Path(__file__).parent / "data" / "maps"
TEN = ["0004d52d", "0786ca70", "0a1b29db", "1ee1491a", "49a664d9", "51891573", "604846b5", "616b8b90",
       "9ce9ab50", "a13f74d4"]


@pytest.fixture(scope="module")
def params(robot):
    return place_params(robot)


def test_the_ten_homes_are_here():
    assert len({next(MAPS.glob(f"{m}*.json")).name for m in TEN}) == 10


@pytest.mark.parametrize("home", TEN)
def test_places_agree_with_their_definitions(home, params):
    dp, wp = params
    plan = load_floor_plan(next(MAPS.glob(f"{home}*.json")))
    lm = extract_landmarks(plan)
    cut = rooms(plan.free_space, lm.doorways)
    rng = np.random.default_rng(int(home, 16))
    checks = []
    if lm.doorways:
        item = lm.doorways[int(rng.integers(len(lm.doorways)))]
        for side in (1.0, -1.0):
            checks.append((f"{item.id}:{side:+.0f}", *door_definition(plan, item, side, dp)))
    walls = sorted(lm.walls, key=lambda w: -w.length_m)
    chosen = {walls[0].id: walls[0], **{walls[k].id: walls[k] for k in [int(rng.integers(len(walls)))]}}
    for w, side in zip(chosen.values(), ("right", "left")):  # the longest wall one way, another the other
        room = room_of(cut, 0.5 * (np.asarray(w.start) + np.asarray(w.end)))
        checks.append((f"{w.id}:{side}", *wall_definition(plan, w, wp, room, side=side)))
    assert any(not region.is_empty for _, region, _, _ in checks)
    for k, (pid, region, test, window) in enumerate(checks):
        a = disagreement(pid, region, test, window, samples=2000, band_m=0.01, seed=k)
        assert a.samples == 2000
        assert a.fraction_of_place <= 0.01, (home, pid, a)
