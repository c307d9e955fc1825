"""Floor plan loaders: the embedded default map, vgnav YAML, GeoJSON, HouseExpo, ROS map_server, and the error contract."""

import json
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import shapely
import yaml
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

import vgnav.floorplan.loaders as loaders
from mutations import SETTINGS, loads_or_refuses, mutated, values
from vgnav import MapError
from vgnav.floorplan import FloorPlan
from vgnav.floorplan.loaders import (floor_plan_from_geojson, floor_plan_from_houseexpo, floor_plan_from_yaml_mapping,
                                     load_floor_plan)
from vgnav.io import default_robot_config
from vgnav.places.build import build_place_model

DATA = Path(__file__).parent / "data" / "maps"


def test_default_office_map():
    plan = load_floor_plan("default")
    x0, y0, x1, y1 = plan.bounds
    assert 19 <= x1 - x0 <= 21 and 11 <= y1 - y0 <= 13
    assert len(plan.doorways) >= 4
    assert len(plan.free_space.interiors) >= 2  # the pillar and the table
    # cutting free space at every doorway leaves a corridor and at least three rooms
    cuts = shapely.union_all([LineString([d.post_a, d.post_b]).buffer(0.08, cap_style="flat") for d in plan.doorways])
    parts = plan.free_space.difference(cuts)
    assert len(parts.geoms) >= 4
    # doorways are 0.9 m, their posts on the boundary
    assert all(abs(d.width_m - 0.9) < 1e-9 for d in plan.doorways)


def write(tmp_path, name, text):
    f = tmp_path / name
    f.write_text(text)
    return f


ROOM = "free_space:\n  exterior: [[0, 0], [6, 0], [6, 4], [0, 4]]\n"


def test_vgnav_yaml(tmp_path):
    f = write(tmp_path, "p.yaml", ROOM + "  holes: [[[2, 2], [3, 2], [3, 3], [2, 3]]]\n"
              "doorways:\n  - {name: D1, posts: [[6, 1], [6, 2]]}\n")
    plan = load_floor_plan(f)
    assert plan.free_space.area == pytest.approx(23) and plan.doorway("D1").width_m == pytest.approx(1)


@pytest.mark.parametrize("text, message", [
    ("free_space: [1, 2\n", "not valid YAML"),
    ("floor: {}\n", "unknown key(s) floor"),
    ("free_space: {}\n", "needs an exterior ring"),
    ("free_space:\n  exterior: [[0, 0], [1, 1]]\n", "at least three"),
    ("free_space:\n  exterior: [[0, 0], [2, 2], [2, 0], [0, 2]]\n", "Self-intersection"),
    ("free_space:\n  exterior: [[0, 0], [1, 0], [2, 0]]\n", "not a valid polygon"),
    ("free_space:\n  exterior: [[0, 0], [.nan, 0], [1, 1]]\n", "NaN or infinite"),
    ("free_space:\n  exterior: [[0, 0], [.inf, 0], [1, 1]]\n", "NaN or infinite"),
    (ROOM + "doorways:\n  - {name: D1, posts: [[3, 1], [4, 1]]}\n", "is 1 m from the boundary"),
    (ROOM + "doorways:\n  - {name: D, posts: [[6, 1], [6, 2]]}\n  - {name: D, posts: [[0, 1], [0, 2]]}\n", "used twice"),
    (ROOM + "doorways:\n  - {name: D1}\n", "needs name and posts"),
])
def test_vgnav_yaml_errors(tmp_path, text, message):
    f = write(tmp_path, "bad.yaml", text)
    with pytest.raises(MapError) as info:
        load_floor_plan(f)
    assert str(info.value).startswith(str(f) + ": ") and message in str(info.value)
    assert "\n" not in str(info.value)


def geojson(rings, doors=()):
    feats = [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": rings}}]
    feats += [{"type": "Feature", "properties": {"doorway": n}, "geometry": {"type": "LineString", "coordinates": ab}}
              for n, ab in doors]
    return json.dumps({"type": "FeatureCollection", "features": feats})


def test_geojson_matches_the_yaml_map(tmp_path):
    plan = load_floor_plan("default")
    rings = [list(map(list, plan.free_space.exterior.coords))] + [list(map(list, r.coords)) for r in plan.free_space.interiors]
    doors = [(d.name, [list(d.post_a), list(d.post_b)]) for d in plan.doorways]
    f = write(tmp_path, "office.geojson", geojson(rings, doors))
    again = load_floor_plan(f)
    assert again.free_space.symmetric_difference(plan.free_space).area < 1e-9
    assert [d.name for d in again.doorways] == [d.name for d in plan.doorways]


@pytest.mark.parametrize("body, message", [
    (geojson([[[0, 0], [4, 0], [4, 4], [0, 4]]]), "ring is not closed"),
    (json.dumps({"type": "MultiPolygon", "coordinates": [[[[0, 0], [1, 0], [1, 1], [0, 0]]],
                                                         [[[5, 5], [6, 5], [6, 6], [5, 5]]]]}), "2 separate parts"),
    (json.dumps({"type": "FeatureCollection", "features": []}), "free space is empty"),
    (json.dumps({"type": "Point", "coordinates": [0, 0]}), "is not a FeatureCollection"),
    ("{not json", "not valid JSON"),
    (json.dumps([1, 2]), "neither GeoJSON"),
])
def test_geojson_errors(tmp_path, body, message):
    f = write(tmp_path, "bad.geojson", body)
    with pytest.raises(MapError, match=message):
        load_floor_plan(f)


def test_houseexpo_homes():
    for name, area in (("0a1b29dba355df2ab02630133187bfab", 116.6), ("0004d52d1aeeb8ae6de39d6bd993e992", 57.3)):
        plan = load_floor_plan(DATA / f"{name}.json")
        assert plan.free_space.area == pytest.approx(area, abs=0.1)
        assert plan.doorways == () and plan.name == name


@pytest.mark.parametrize("name", sorted(p.name for p in DATA.glob("invalid_*.json")))
def test_broken_houseexpo_outlines_are_refused(name):
    with pytest.raises(MapError, match="Self-intersection"):
        load_floor_plan(DATA / name)


def test_map_server_sandbox():
    plan = load_floor_plan(DATA / "tb3_sandbox.yaml")
    assert len(plan.free_space.interiors) == 9  # the nine pillars
    assert 15 < plan.free_space.area < 25
    assert plan.free_space.is_valid


def write_map_server(tmp_path, poly, res=0.05, origin=(-1.0, -2.0), negate=0):
    """Rasterise ``poly`` (cell centres inside = free) into a PGM + YAML pair."""
    from PIL import Image

    x0, y0 = origin
    w = int(np.ceil((poly.bounds[2] - x0) / res)) + 4
    h = int(np.ceil((poly.bounds[3] - y0) / res)) + 4
    xs = x0 + (np.arange(w) + 0.5) * res
    ys = y0 + (h - 1 - np.arange(h) + 0.5) * res
    X, Y = np.meshgrid(xs, ys)
    inside = shapely.contains_xy(poly, X, Y)
    img = np.where(inside, 254, 0).astype(np.uint8)
    if negate:
        img = 255 - img
    Image.fromarray(img).save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text(f"image: m.pgm\nresolution: {res}\norigin: [{x0}, {y0}, 0.0]\nnegate: {negate}\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return tmp_path / "m.yaml"


@pytest.mark.parametrize("negate", [0, 1])
def test_map_server_round_trip_within_a_cell(tmp_path, negate):
    """A floor plan made into an occupancy grid loads back to the same free space within a cell."""
    truth = Polygon([(0, 0), (6, 0), (6, 3), (3.5, 3), (3.5, 5), (0, 5)], [[(1, 1), (1.6, 1), (1.6, 1.6), (1, 1.6)]])
    res = 0.05
    plan = load_floor_plan(write_map_server(tmp_path, truth, res, negate=negate))
    assert len(plan.free_space.interiors) == 1
    assert plan.free_space.hausdorff_distance(truth) <= res * 1.01
    assert plan.free_space.symmetric_difference(truth).area <= truth.length * res


@pytest.mark.parametrize("make, message", [
    (lambda d: d / "missing.yaml", "no such file"),
    (lambda d: d, "is a directory"),
    (lambda d: (d / "x.txt").write_text("hi") and d / "x.txt", "unknown floor plan format .txt"),
    (lambda d: (d / "bin.json").write_bytes(b"\xff\xfe\x00garbage") and d / "bin.json", "is not UTF-8 text"),
    (lambda d: (d / "m.yaml").write_text("image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n") and d / "m.yaml",
     "image none.pgm: no such file"),
])
def test_unreadable_files(tmp_path, make, message):
    with pytest.raises(MapError, match=message):
        load_floor_plan(make(tmp_path))


# --- occupancy grids simplified at GRID_SIMPLIFY_CELLS --------------------------------------------------------

SANDBOX = DATA / "tb3_sandbox.yaml"


@pytest.fixture(scope="module")
def sandbox_model():
    return build_place_model(load_floor_plan(SANDBOX), default_robot_config())


def test_the_sandbox_grid_gives_the_arena_walls(sandbox_model):
    assert len(sandbox_model.landmarks.walls) >= 6  # the hexagon's sides at least
    assert sum(d["kind"] == "place" for _, d in sandbox_model.graph.nodes(data=True)) >= 6


def test_the_sandbox_place_graph_is_connected(sandbox_model):
    """The hexagon's sides are short (about 2.2 m) and pillars stand 1.4 m off the bottom wall: its line is
    followed nearer (the line followed keeps the clearance from them), so it has places, and the graph is
    one part."""
    G = sandbox_model.graph
    place_nodes = {n for n, d in G.nodes(data=True) if d["kind"] == "place"}
    assert any(place_nodes <= c for c in nx.weakly_connected_components(G))


def test_at_half_a_cell_the_sandbox_grid_staircases_break_up_the_walls(sandbox_model, monkeypatch):
    monkeypatch.setattr(loaders, "GRID_SIMPLIFY_CELLS", 0.5)
    fine = build_place_model(load_floor_plan(SANDBOX), default_robot_config())
    assert len(fine.landmarks.walls) < len(sandbox_model.landmarks.walls)


def test_the_simplified_grid_outline_stays_within_its_tolerance_of_the_cells(sandbox_model, monkeypatch):
    """GRID_SIMPLIFY_CELLS' docstring: the outline stays within 1.5 cells (7.5 cm at 0.05 m) of the cells'
    boundary (Douglas-Peucker's bound)."""
    monkeypatch.setattr(loaders, "GRID_SIMPLIFY_CELLS", 0.0)
    cells = load_floor_plan(SANDBOX).free_space
    outline = sandbox_model.plan.free_space
    assert outline.boundary.hausdorff_distance(cells.boundary) <= 1.5 * 0.05 + 1e-9


# --- random and mutated inputs load or raise map errors -------------------------------------------------------

ROOM_MAPPING = {"name": "room", "free_space": {"exterior": [[0, 0], [6, 0], [6, 4], [0, 4]],
                                       "holes": [[[2, 1], [3, 1], [3, 2]]]},
        "doorways": [{"name": "D1", "posts": [[6, 1], [6, 2]]}]}


@SETTINGS
@given(st.data())
def test_vgnav_yaml_mappings_load_or_raise_map_errors(data):
    plan = loads_or_refuses(floor_plan_from_yaml_mapping, mutated(ROOM_MAPPING, data), "m.yaml", error=MapError)
    if plan is not None:
        assert isinstance(plan, FloorPlan) and plan.free_space.is_valid and plan.free_space.area > 0


@SETTINGS
@given(values)
def test_any_value_as_a_vgnav_yaml_mapping(value):
    loads_or_refuses(floor_plan_from_yaml_mapping, value, "m.yaml", error=MapError)


GEOJSON = {"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
                                                       "coordinates": [[[0, 0], [6, 0], [6, 4], [0, 4], [0, 0]]]}},
    {"type": "Feature", "properties": {"doorway": "D1"}, "geometry": {"type": "LineString",
                                                                      "coordinates": [[6, 1], [6, 2]]}}]}


@SETTINGS
@given(st.data())
def test_geojson_loads_or_raises_map_errors(data):
    doc = mutated(GEOJSON, data)
    if isinstance(doc, dict) and "type" in doc:
        plan = loads_or_refuses(floor_plan_from_geojson, doc, "m.geojson", error=MapError)
        assert plan is None or plan.free_space.is_valid


@SETTINGS
@given(st.data())
def test_houseexpo_loads_or_raises_map_errors(data):
    doc = mutated({"id": "h", "verts": [[0, 0], [5, 0], [5, 3], [2, 3], [2, 5], [0, 5]]}, data)
    if isinstance(doc, dict):
        loads_or_refuses(floor_plan_from_houseexpo, doc, "h.json", error=MapError)


@SETTINGS
@given(st.binary(max_size=300), st.sampled_from([".yaml", ".json", ".geojson"]))
def test_random_bytes_as_a_map_file(tmp_path_factory, raw, suffix):
    path = tmp_path_factory.mktemp("m") / f"m{suffix}"
    path.write_bytes(raw)
    loads_or_refuses(load_floor_plan, path, error=MapError)


@SETTINGS
@given(st.data())
def test_map_server_yaml_fields_load_or_raise(tmp_path_factory, data):
    folder = tmp_path_factory.mktemp("g")
    rows = [bytes([0] * 20)] + [bytes([0] + [254] * 18 + [0])] * 13 + [bytes([0] * 20)]
    (folder / "m.pgm").write_bytes(b"P5\n20 15\n255\n" + b"".join(rows))
    fields = mutated({"image": "m.pgm", "resolution": 0.05, "origin": [0.0, 0.0, 0.0], "negate": 0,
                      "occupied_thresh": 0.65, "free_thresh": 0.196}, data)
    if not isinstance(fields, dict) or "image" not in fields or "resolution" not in fields:
        return
    (folder / "m.yaml").write_text(yaml.safe_dump(fields))
    loads_or_refuses(load_floor_plan, folder / "m.yaml", error=MapError)
