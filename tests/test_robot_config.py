import math

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from mutations import SETTINGS, loads_or_refuses, mutated
from vgnav import ConfigError
from vgnav.io import default_robot_config, dump_robot_config, load_robot_config
from vgnav.robot import RobotConfig, robot_config_from_mapping, robot_config_to_mapping


def test_default_is_the_documented_one(robot):
    assert robot.source == "default"
    assert robot.base.radius_m == 0.2
    assert robot.base.max_speed_m_s == 0.4
    assert robot.base.max_turn_rate_rad_s == 1.0
    K = robot.camera.intrinsics
    assert (K.width_px, K.height_px) == (640, 480)
    assert math.degrees(K.hfov_rad) == pytest.approx(60)
    assert robot.camera.frame_rate_hz == 30
    assert robot.camera.offset_m == (0.0, 0.0, 0.5)
    assert math.degrees(robot.pan.min_rad) == pytest.approx(-170)
    assert math.degrees(robot.pan.max_rad) == pytest.approx(170)
    assert robot.pan.max_rate_rad_s == 2.0
    assert math.degrees(robot.tilt_rad("wall_following")) == pytest.approx(20)
    assert robot.tilt_rad("door_servoing") == 0.0


def test_load_none_is_the_default():
    assert load_robot_config(None) == default_robot_config()


def test_partial_file_keeps_the_other_defaults(tmp_path):
    f = tmp_path / "r.yaml"
    f.write_text("base:\n  radius_m: 0.25\npan:\n  max_rate_deg_s: 90\ntilt:\n  wall_following_rad: 0.3\n")
    cfg = load_robot_config(f)
    assert cfg.base.radius_m == 0.25 and cfg.base.max_speed_m_s == 0.4
    assert cfg.pan.max_rate_rad_s == pytest.approx(math.pi / 2)
    assert cfg.tilt_rad("wall_following") == 0.3
    assert cfg.source == str(f)


def test_explicit_intrinsics_replace_the_default_fov(tmp_path):
    f = tmp_path / "r.yaml"
    f.write_text("camera:\n  width_px: 1280\n  height_px: 720\n  fx_px: 900\n  cy_px: 350\n")
    K = load_robot_config(f).camera.intrinsics
    assert (K.fx_px, K.fy_px, K.cx_px, K.cy_px) == (900, 900, 640, 350)


def test_width_alone_keeps_the_fov(tmp_path):
    f = tmp_path / "r.yaml"
    f.write_text("camera:\n  width_px: 1280\n  height_px: 960\n")
    K = load_robot_config(f).camera.intrinsics
    assert math.degrees(K.hfov_rad) == pytest.approx(60) and K.cx_px == 640


def test_dump_round_trips(tmp_path):
    cfg = default_robot_config()
    f = tmp_path / "dumped.yaml"
    f.write_text(dump_robot_config(cfg))
    again = load_robot_config(f)
    assert again.base == cfg.base and again.pan.max_rate_rad_s == cfg.pan.max_rate_rad_s
    assert again.camera.intrinsics == cfg.camera.intrinsics
    assert again.tilt.wall_following_rad == pytest.approx(cfg.tilt.wall_following_rad)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("base: [radius_m: 0.2\n", "not valid YAML at line"),
        ("base:\n  radius_m: 0.2\n   max_speed_m_s: 1\n", "not valid YAML"),
        ("- 1\n- 2\n", "must be a mapping"),
        ("bases:\n  radius_m: 0.2\n", "bases: unknown section"),
        ("base:\n  radius: 0.2\n", "base.radius: unknown key"),
        ("base:\n  radius_m: -0.2\n", "base.radius_m: must be between 0.05 and 1 m, got -0.2"),
        ("base:\n  radius_m: abc\n", "base.radius_m: must be a number"),
        ("base:\n  radius_m: .nan\n", "must be finite"),
        ("base:\n  radius_m: true\n", "must be a number"),
        ("camera:\n  width_px: 64.5\n", "whole number of pixels"),
        ("camera:\n  offset_m: [0, 0]\n", "three numbers"),
        ("camera:\n  hfov_deg: 200\n", "camera.hfov_deg: must be between 1 and 179 deg"),
        ("camera:\n  hfov_deg: 60\n  fx_px: 500\n", "either hfov or fx_px"),
        ("pan:\n  min_deg: 10\n  max_deg: -10\n", "must be below max"),
        ("pan:\n  max_rate_rad_s: 1\n  max_rate_deg_s: 50\n", "in another unit"),
        ("tilt:\n  wall_following_deg: 95\n", "between -89 and 89 deg"),
        ("base: 3\n", "base: must be a mapping"),
        ("base:\n  radius_m: 0.2\n  radius_m: 0.3\n", "duplicate key 'radius_m'"),
        ("camera:\n  offset_m: [0, 0, -1]\n", "above the floor"),
    ],
)
def test_broken_files_get_the_error_contract(tmp_path, text, expected):
    f = tmp_path / "broken.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_robot_config(f)
    message = str(info.value)
    assert message.startswith(str(f) + ": ")
    assert expected in message
    assert "\n" not in message


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        load_robot_config(tmp_path / "nope.yaml")
    with pytest.raises(ConfigError, match="is a directory"):
        load_robot_config(tmp_path)


def test_scientific_notation_is_a_number(tmp_path):
    f = tmp_path / "sci.yaml"
    f.write_text("camera:\n  frame_rate_hz: 3e1\nbase:\n  max_accel_m_s2: 5E-1\n")
    cfg = load_robot_config(f)
    assert cfg.camera.frame_rate_hz == 30.0 and cfg.base.max_accel_m_s2 == 0.5


def test_empty_file_name():
    with pytest.raises(ConfigError, match="--robot: the robot file name is empty"):
        load_robot_config("")


def test_empty_file_is_the_default(tmp_path):
    f = tmp_path / "empty.yaml"
    f.write_text("")
    assert load_robot_config(f).base == default_robot_config().base


def test_unknown_strategy(robot):
    with pytest.raises(ConfigError, match="unknown strategy"):
        robot.tilt_rad("flying")


def test_packaged_default_file_is_valid_yaml():
    from importlib import resources

    data = yaml.safe_load(resources.files("vgnav.data").joinpath("robot_default.yaml").read_text())
    assert set(data) == {"base", "camera", "pan", "tilt", "strategies", "perception", "errors"}
    assert data["errors"] == "none"  # the ideal robot unless a file or --errors says otherwise


def test_the_perception_section_says_where_the_robot_sees_a_doorways_posts(tmp_path):
    """The geometric camera's fiducials sit ``fiducial_above_camera_m`` above the optical centre (so they follow the
    camera's height); a camera's posts are their frame's feet at ``post_foot_height_m``; a file names only what
    differs from the packaged robot, and writes back only that."""
    from vgnav.robot import robot_config_to_mapping

    base = load_robot_config(None)
    assert base.sensor == "geometric" and base.door_post_height_m == pytest.approx(0.75)
    f = tmp_path / "r.yaml"
    f.write_text("camera:\n  offset_m: [0.0, 0.0, 0.6]\nperception:\n  fiducial_above_camera_m: 0.3\n")
    high = load_robot_config(f)
    assert high.door_post_height_m == pytest.approx(0.9) and not high.perception.posts_framed
    assert robot_config_to_mapping(high)["perception"] == {"fiducial_above_camera_m": 0.3}
    f.write_text("perception:\n  sensor: rendered\n  post_foot_height_m: 0.02\n")
    cam = load_robot_config(f)
    assert cam.door_post_height_m == pytest.approx(0.02) and cam.perception.posts_framed and cam.perception.images
    for bad in ("perception:\n  fiducial_above_camera_m: -1\n", "perception:\n  colour: red\n", "perception: 3\n"):
        f.write_text(bad)
        with pytest.raises(ConfigError, match="perception"):
            load_robot_config(f)


def test_strategies_section_read_and_checked(tmp_path):
    f = tmp_path / "r.yaml"
    f.write_text("strategies:\n  wall_distance_m: 1.2\n  approach_deg: 40\n")
    s = load_robot_config(f).strategies
    assert s.wall_distance_m == 1.2 and s.approach_rad == pytest.approx(math.radians(40))
    assert s.stop_before_m == default_robot_config().strategies.stop_before_m  # the rest from the default
    f.write_text("strategies:\n  approach_deg: 95\n")
    with pytest.raises(ConfigError, match="approach"):
        load_robot_config(f)
    f.write_text("strategies:\n  min_line_fraction: 1.5\n")
    with pytest.raises(ConfigError, match="min_line_fraction"):
        load_robot_config(f)
    f.write_text("strategies:\n  wall_distance: 1.2\n")
    with pytest.raises(ConfigError, match="unknown key"):
        load_robot_config(f)


# --- random and mutated inputs load or raise config errors ----------------------------------------------------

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
