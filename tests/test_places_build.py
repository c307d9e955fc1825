"""Building the place model (places.build): places and gateways kept radius + safety margin off the walls;
the robot file's base.safety_margin_m read and shrinking the places."""

from pathlib import Path

import pytest

from vgnav.floorplan import load_floor_plan
from vgnav.io import default_robot_config, load_robot_config
from vgnav.places.build import build_place_model

HOME = Path(__file__).parent / "data" / "maps" / "9ce9ab501a92ac343ab5f176545881c5.json"


@pytest.fixture(scope="module")
def home_model():
    return build_place_model(load_floor_plan(HOME), default_robot_config())


def _place_area(model) -> float:
    return sum(p.polygon.area for p in model.places)


def test_places_keep_radius_plus_safety_margin_off_walls(home_model):
    robot = default_robot_config()
    assert robot.base.safety_margin_m > 0  # else clearance and radius are the same and this shows nothing
    clearance = robot.base.clearance_m
    assert clearance == pytest.approx(robot.base.radius_m + robot.base.safety_margin_m)
    shrunk = home_model.plan.free_space.buffer(-clearance)
    tolerant = shrunk.buffer(1e-6)
    for p in home_model.places:
        assert tolerant.covers(p.polygon), (p.id, p.polygon.difference(shrunk).area)
    for g in home_model.gateways:
        assert tolerant.covers(g.polygon), g.id
    assert home_model.graph.graph["drive_region"].symmetric_difference(shrunk).area < 1e-6


def test_the_robot_files_safety_margin_is_read_and_shrinks_the_places(home_model, tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("base:\n  safety_margin_m: 0.15\n", encoding="utf-8")
    robot = load_robot_config(path)
    default = default_robot_config()
    assert robot.base.safety_margin_m == pytest.approx(0.15)
    assert robot.base.radius_m == default.base.radius_m  # the other keys keep their defaults
    model = build_place_model(load_floor_plan(HOME), robot)
    assert model.clearance_m == pytest.approx(default.base.radius_m + 0.15)
    tolerant = model.plan.free_space.buffer(-(default.base.radius_m + 0.15)).buffer(1e-6)
    assert all(tolerant.covers(p.polygon) for p in model.places)
    assert _place_area(model) < _place_area(home_model)
