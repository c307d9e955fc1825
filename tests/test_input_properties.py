"""Property-based tests of every reader of user input (issue 13): the floor plan loaders, the robot
configuration, the place graph reader and the task language's parser, fed random and mutated inputs.
Each input either loads (and then validates) or raises the project's own error; nothing else escapes."""

import copy
import json
import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vgnav.errors import ConfigError, MapError, VgnavError
from vgnav.floorplan import FloorPlan, load_floor_plan
from vgnav.floorplan.loaders import floor_plan_from_geojson, floor_plan_from_houseexpo, floor_plan_from_yaml_mapping
from vgnav.io import load_place_graph, load_robot_config
from vgnav.language import TaskSyntaxError, parse_expression
from vgnav.robot import RobotConfig, robot_config_from_mapping, robot_config_to_mapping

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                              HealthCheck.too_slow])

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=8), st.sampled_from(["m", "D1", "door", "Polygon", "exterior", ".nan"]))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=5),
                                                       st.dictionaries(st.text(max_size=6), inner, max_size=4)),
                      max_leaves=20)
ROOM = {"name": "room", "free_space": {"exterior": [[0, 0], [6, 0], [6, 4], [0, 4]],
                                       "holes": [[[2, 1], [3, 1], [3, 2]]]},
        "doorways": [{"name": "D1", "posts": [[6, 1], [6, 2]]}]}


def paths(obj, prefix=()):
    """Every (path, value) in a nested structure of dicts and lists."""
    yield prefix, obj
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from paths(v, prefix + (i,))


def mutated(base, data):
    """``base`` with one value somewhere in it replaced by a random one (or a key dropped)."""
    out = copy.deepcopy(base)
    where = data.draw(st.sampled_from(list(paths(out))[1:]), label="where")[0]
    parent = out
    for k in where[:-1]:
        parent = parent[k]
    if data.draw(st.booleans(), label="drop") and isinstance(parent, dict):
        del parent[where[-1]]
    else:
        parent[where[-1]] = data.draw(values, label="value")
    return out


def loads_or_refuses(fn, *args, error=VgnavError):
    try:
        result = fn(*args)
    except error as err:
        assert str(err) and "\n" not in str(err) and len(str(err)) <= 600
        return None
    return result


@SETTINGS
@given(st.data())
def test_vgnav_yaml_mappings_load_or_raise_map_errors(data):
    plan = loads_or_refuses(floor_plan_from_yaml_mapping, mutated(ROOM, data), "m.yaml", error=MapError)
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


DEFAULT_ROBOT = {k: v for k, v in robot_config_to_mapping(load_robot_config()).items()}


@SETTINGS
@given(st.data())
def test_robot_mappings_load_or_raise_config_errors(data):
    cfg = loads_or_refuses(robot_config_from_mapping, mutated(DEFAULT_ROBOT, data), "r.yaml", error=ConfigError)
    if cfg is not None:
        assert isinstance(cfg, RobotConfig)
        assert 0 < cfg.camera.frame_rate_hz <= 1000 and 0 < cfg.base.radius_m <= 1
        assert math.isfinite(cfg.camera.max_range_m) and cfg.camera.intrinsics.fx_px > 0


@SETTINGS
@given(st.text(max_size=200))
def test_random_text_as_a_robot_file(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("r") / "r.yaml"
    path.write_text(text)
    loads_or_refuses(load_robot_config, path, error=ConfigError)


@pytest.fixture(scope="module")
def office_graph_data(tmp_path_factory):
    from vgnav.cli import main

    path = tmp_path_factory.mktemp("og") / "office.json"
    assert main(["places", "default", "-q", "--save", str(path)]) == 0
    return json.loads(path.read_text())


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                 HealthCheck.too_slow])
@given(st.data())
def test_mutated_place_graph_files_load_or_raise_map_errors(tmp_path_factory, office_graph_data, data):
    small = {**office_graph_data, "nodes": office_graph_data["nodes"][:6], "edges": office_graph_data["edges"][:12]}
    doc = mutated(small, data)
    path = tmp_path_factory.mktemp("g") / "g.json"
    path.write_text(json.dumps(doc))
    G = loads_or_refuses(load_place_graph, path, error=MapError)
    if G is not None:  # what loads is what a planner may rely on
        for _, _, d in G.edges(data=True):
            assert math.isfinite(d["cost"]) and d["cost"] >= 0
            if d.get("strategy"):
                parse_expression(d["text"])


TOKENS = ["RelPosition", "Pass", "FollowWall", "Stop", "Search", "ServoC", "(", ")", ",", ":", "||", "door:D1",
          "wall:W3", "corner:C2", "back", "2.5", "-1", ":=", "s", " ", "\n", "#", "end", "1e999", "(s)"]


@SETTINGS
@given(st.lists(st.sampled_from(TOKENS), max_size=14).map("".join) | st.text(max_size=40))
def test_task_texts_parse_or_raise_syntax_errors(text):
    try:
        parse_expression(text)
    except TaskSyntaxError as err:
        assert "line" in str(err)
