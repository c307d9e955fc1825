"""Places as a cover: parts, gateways by spatial index, uncovered area, greedy landmark cover."""

from shapely.geometry import box

from vgnav.floorplan import load_floor_plan
from vgnav.places.cover import Place, find_gateways, greedy_landmark_cover, split_place, uncovered
from vgnav.places.door_place import DoorPlaceParams, door_places


def test_split_place_names_parts_by_size():
    region = box(0, 0, 1, 1).union(box(3, 0, 5, 1))
    parts = split_place("door:D1:front", "door", "door:D1", region)
    assert [p.id for p in parts] == ["door:D1:front", "door:D1:front#2"]
    assert parts[0].polygon.area == 2.0


def brute_force_gateways(places, min_area=0.01):
    out = set()
    for i, a in enumerate(places):
        for b in places[i + 1:]:
            if a.landmark != b.landmark and a.polygon.intersection(b.polygon).area >= min_area:
                out.add(frozenset((a.id, b.id)))
    return out


def test_gateways_match_all_pairs():
    import numpy as np

    rng = np.random.default_rng(0)
    places = []
    for k in range(40):
        x, y = rng.uniform(0, 20, 2)
        w, h = rng.uniform(0.5, 4, 2)
        places.append(Place(f"p{k}", "door", f"lm{k % 13}", box(x, y, x + w, y + h)))
    got = {frozenset(g.places) for g in find_gateways(places)}
    assert got == brute_force_gateways(places) and len(got) > 10
    for g in find_gateways(places):
        a, b = (next(p for p in places if p.id == i) for i in g.places)
        assert abs(g.polygon.area - a.polygon.intersection(b.polygon).area) < 1e-9


def test_uncovered_and_greedy_cover():
    free = box(0, 0, 10, 2)
    places = [Place("a", "wall", "wall:W1", box(0, 0, 6, 2)), Place("b", "wall", "wall:W2", box(5, 0, 10, 2)),
              Place("c", "wall", "wall:W3", box(4, 0, 7, 2)), Place("d", "door", "door:D1", box(9, 0, 10, 1))]
    assert uncovered(free, places).area < 1e-9
    assert uncovered(free, places[:1]).area == 8.0
    chosen = greedy_landmark_cover(free, places)
    assert chosen == ["wall:W1", "wall:W2"]  # W3 and D1 add nothing once those two are in


def test_default_map_door_places(robot):
    plan = load_floor_plan("default")
    places = door_places(plan, DoorPlaceParams.for_robot(robot))
    ids = {p.id for p in places}
    assert {f"door:D{k}:{s}" for k in range(1, 6) for s in ("front", "back")} <= ids
    gws = find_gateways(places)
    # the corridor-side places of neighbouring doors overlap
    assert any({"door:D1:front", "door:D4:back"} == set(g.places) for g in gws)
    shrunk = plan.free_space.buffer(-0.2)
    assert 0 < uncovered(shrunk, places).area < shrunk.area
