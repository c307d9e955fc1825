"""The paper's figures from one command each (vgnav figure), one landmark's places and the gateways (vgnav places
--landmark / --gateways), and what they are drawn from (vgnav.places.landmark_places, route_gateways)."""

import math
import re

import numpy as np
import pytest
from shapely.geometry import Point

from vgnav.cli import main
from vgnav.figures import FIG5_DOOR_WIDTH_M, FIGURE_NAMES, PaperFigures, distance_to_line_px, floor_line_uv
from vgnav.places.horopter import visual_angle
from vgnav.places.landmark_places import corner_view, door_view, horopter_arc, resolve_landmark, wall_view
from vgnav.places.route_gateways import route_graph
from vgnav.viz.landmark_plots import DPI, GATEWAYS_FIGSIZE, LANDMARK_FIGSIZE
from vgnav.viz.paper_figures import DPI as FIGURE_DPI
from vgnav.viz.paper_figures import FIGURE_SIZES


def picture(path, figsize, dpi):
    """The PNG at ``path`` is ``figsize`` inches at ``dpi`` and not blank: its pixels vary, in several colours."""
    import matplotlib.image as mpimg

    assert path.read_bytes()[:4] == b"\x89PNG"
    image = mpimg.imread(path)[:, :, :3]
    assert image.shape[:2] == (round(figsize[1] * dpi), round(figsize[0] * dpi))
    assert image.std() > 0.05
    colours = np.unique((image.reshape(-1, 3) * 255).astype(np.uint8), axis=0)
    assert len(colours) > 50
    return image


@pytest.fixture(scope="module")
def figures(tmp_path_factory):
    out = tmp_path_factory.mktemp("figs") / "new"  # made by the command
    assert main(["figure", "all", "--out", str(out), "-q"]) == 0
    return out


@pytest.fixture(scope="module")
def paper():
    """The office's figures' data: the place model, the plans (built once)."""
    return PaperFigures()


@pytest.mark.parametrize("name", FIGURE_NAMES)
def test_figure_all_writes_each_picture_at_its_size(figures, name):
    picture(figures / f"{name}.png", FIGURE_SIZES[name], FIGURE_DPI)


def test_figure_all_writes_an_index_with_relative_links_and_three_captions_each(figures, paper):
    text = (figures / "index.html").read_text()
    sources = re.findall(r'<img src="([^"]+)"', text)
    assert sources == [f"{n}.png" for n in FIGURE_NAMES]  # relative, in order, each there
    assert all((figures / s).is_file() for s in sources)
    for heading in ("The paper's figure", "vgnav's", "What differs"):
        assert text.count(f"<dt>{heading}</dt>") == len(FIGURE_NAMES)
    body = text.split("</style>", 1)[1]
    assert "{" not in body  # every number in the captions filled in
    # the numbers are the model's: the office's gateways, and the distance within which D1's far horopter lies
    # (on the door's axis at that distance the posts are seen under the smallest visual angle)
    m = paper.model
    assert f"The office has {len(m.gateways)} gateways" in text
    door = next(d for d in m.landmarks.doorways if d.id == "door:D1").doorway
    far = float(re.search(r"horopter lies within ([0-9.]+) m of this door", text).group(1))
    eye = np.asarray(door.midpoint) + far * np.asarray(door.normal)
    assert visual_angle(eye, door.post_a, door.post_b) == pytest.approx(m.door_params.alpha_min_rad, abs=0.005)


def test_help_lists_the_figure_command(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    assert re.search(r"^    figure\s+the paper's figures", capsys.readouterr().out, flags=re.M)


@pytest.mark.parametrize("name", ["fig4", "fig5"])
def test_figure_one_name_writes_that_picture_only(tmp_path, capsys, name):
    assert main(["figure", name, "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{name}.png"]
    assert f"{name}.png" in capsys.readouterr().out
    picture(tmp_path / f"{name}.png", FIGURE_SIZES[name], FIGURE_DPI)


@pytest.mark.parametrize("argv, message", [
    (["figure", "fig2"], "invalid choice: 'fig2'"),
    (["figure", "all", "--out", "{file}"], "is a file, not a folder"),
    (["places", "default", "--landmark", "D1"], "--landmark: needs --plot FILE"),
    (["places", "default", "--gateways"], "--gateways: needs --plot FILE"),
    (["places", "default", "--landmark", "D1", "--gateways", "--plot", "{png}"], "not allowed with argument"),
])
def test_errors(capsys, tmp_path, argv, message):
    (tmp_path / "a_file").write_text("x")
    argv = [a.format(file=tmp_path / "a_file", png=tmp_path / "p.png") for a in argv]
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err
    assert not (tmp_path / "p.png").exists()


def test_unknown_landmark_is_one_line_naming_it_and_the_map_and_no_picture(capsys, tmp_path):
    png = tmp_path / "p.png"
    assert main(["places", "default", "--landmark", "door:D9", "--plot", str(png)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("vgnav: error: --landmark: no landmark 'door:D9' on the map 'default office'")
    assert "door:D1" in err and "wall:W1" in err and "corner:C1" in err  # a few valid ids
    assert not png.exists() and list(tmp_path.iterdir()) == []


def test_places_landmark_draws_one_doorway(capsys, tmp_path, paper):
    png = tmp_path / "d1.png"
    assert main(["places", "default", "--landmark", "D1", "--plot", str(png), "-q"]) == 0  # the bare name
    out = capsys.readouterr().out
    places = {p.id: p.polygon.area for p in paper.model.places if p.landmark == "door:D1"}
    assert sorted(places) == ["door:D1:back", "door:D1:front"]  # one place a side, each in one piece
    listed = re.search(r"^\s*door:D1: (.*)$", out, flags=re.M).group(1)
    assert dict(re.findall(r"(\S+) \(([0-9.]+) m2\)", listed)) == {k: f"{a:.2f}" for k, a in places.items()}
    picture(png, LANDMARK_FIGSIZE, DPI)


def test_places_gateways_draws_and_lists_them(capsys, tmp_path, paper):
    png = tmp_path / "gw.png"
    assert main(["places", "default", "--gateways", "--plot", str(png), "-q"]) == 0
    out = capsys.readouterr().out
    listed = re.findall(r"^\s+G(\d+)\s+(gw:\S+)", out, flags=re.M)
    gateways = [g.id for g in paper.model.gateways]  # in --json's order
    assert [int(k) for k, _ in listed] == list(range(1, len(gateways) + 1))  # G1 ... G<n>
    assert [g for _, g in listed] == gateways
    picture(png, GATEWAYS_FIGSIZE, DPI)


def test_resolve_landmark(paper):
    lm, name = paper.model.landmarks, paper.model.plan.name
    assert resolve_landmark(lm, "door:D1", name) == "door:D1"
    assert resolve_landmark(lm, "d1", name) == "door:D1"
    assert resolve_landmark(lm, "W12", name) == "wall:W12"
    assert resolve_landmark(lm, "C3", name) == "corner:C3"
    from vgnav.errors import ArgumentError

    with pytest.raises(ArgumentError, match="no landmark 'D1:front'"):
        resolve_landmark(lm, "D1:front", name)


def test_a_bare_name_two_landmarks_share_is_ambiguous(paper):
    from dataclasses import replace

    from vgnav.errors import ArgumentError
    from vgnav.floorplan.landmarks import Landmarks

    lm = paper.model.landmarks
    door = lm.doorways[0]
    clash = Landmarks(walls=lm.walls, corners=lm.corners, doorways=[replace(door, id="door:W1")])
    with pytest.raises(ArgumentError, match="ambiguous.*door:W1 or wall:W1"):
        resolve_landmark(clash, "W1", "m")
    assert resolve_landmark(clash, "wall:W1", "m") == "wall:W1"


@pytest.mark.parametrize("angle_deg", [10.0, 60.0, 120.0])
def test_horopter_arc_sees_the_posts_under_its_angle_on_its_side(angle_deg):
    a, b, n = np.array([1.0, 2.0]), np.array([1.9, 2.3]), np.array([-0.3, 0.9])
    n /= np.linalg.norm(n)
    h = horopter_arc(a, b, math.radians(angle_deg), n)
    np.testing.assert_allclose(h.arc[0], a, atol=1e-9)
    np.testing.assert_allclose(h.arc[-1], b, atol=1e-9)
    inner = h.arc[5:-5]
    assert np.all((inner - 0.5 * (a + b)) @ n > 0)
    np.testing.assert_allclose([math.degrees(visual_angle(p, a, b)) for p in inner], angle_deg, atol=1e-6)
    assert math.degrees(visual_angle(h.apex, a, b)) == pytest.approx(angle_deg)


def test_door_view_places_lie_between_its_horopters_on_their_side(paper):
    from vgnav.places.graph import place_samples

    view = door_view(paper.model, "door:D1")
    assert [s.side for s in view.sides] == ["front", "back"]
    for s in view.sides:
        assert s.places and s.setpoint is not None
        lo, hi = s.far.angle_rad, s.near.angle_rad
        for p in s.places:
            pts = place_samples(p.polygon, 200)
            assert np.all((pts - 0.5 * (s.post_a + s.post_b)) @ s.normal > 0)
            angles = np.array([visual_angle(q, s.post_a, s.post_b) for q in pts])
            assert np.all((angles >= lo - 1e-3) & (angles <= hi + 1e-3))
            assert s.seen.buffer(1e-6).covers(p.polygon)  # where both posts are in sight
        # the setpoint on the axis sees the posts under the setpoint's angle
        assert visual_angle(s.setpoint, s.post_a, s.post_b) == pytest.approx(view.setpoint_angle_rad, abs=1e-6)


def test_wall_view_band_holds_its_places_and_runs_go_opposite_ways(paper):
    view = wall_view(paper.model, "wall:W6")
    right, left = view.runs
    assert (right.side, left.side) == ("right", "left")
    np.testing.assert_allclose(right.along, -left.along)
    for run in view.runs:
        assert run.places and all(view.band.buffer(1e-6).covers(p.polygon) for p in run.places)
        assert (run.line[1] - run.line[0]) @ run.along > 0  # the line runs towards its stop point


def test_corner_view_runs_its_two_walls_towards_it(paper):
    view = corner_view(paper.model, "corner:C2")
    (w_in, w_out) = view.approaches
    assert (w_in.wall, w_in.side, w_out.wall, w_out.side) == ("wall:W2", "right", "wall:W3", "left")
    assert {p.id for p in w_in.places} == {"wall:W2:right"} and {p.id for p in w_out.places} == {"wall:W3:left"}
    for run in view.approaches:  # each line ends nearer the corner than it starts, 1 m before it along the wall
        start, stop = run.line
        assert np.linalg.norm(stop - view.point) < np.linalg.norm(start - view.point)
        assert (view.point - stop) @ run.along == pytest.approx(1.0, abs=1e-6)


def test_route_handovers_are_gateways_of_the_next_place_holding_the_pose(paper):
    G = paper.model.graph
    for steps, hands in zip(paper.plans().values(), paper.route_handovers().values()):
        assert [h.place for h in hands] == [s.source for s in steps]
        for h in hands[:-1]:
            assert h.gateway is not None
            d = G.nodes[h.gateway]
            assert d["kind"] == "gateway" and h.next_place in d["places"]
            assert d["polygon"].covers(Point(h.pose))


def test_route_graph_joins_the_plans_at_their_start_and_labels_each_edge(paper):
    routes = paper.route_handovers()
    R = route_graph(paper.model.graph, [routes["demo"], routes["fig8"]])
    start = routes["demo"][0].place
    assert start == routes["fig8"][0].place == "door:D1:back"
    assert R.in_degree(start) == 0 and R.out_degree(start) == 2  # the plans branch after D1
    for u, v, d in R.edges(data=True):
        assert d["text"] and d["strategy"] in ("door", "wall")
        assert d["place"] in R.nodes[u]["places"]  # the strategy leaves one of the node's places
    texts = [d["text"] for *_, d in R.edges(data=True)]
    assert "FollowWall(wall:W34, left) : Stop(corner:C24)" in texts


def true_view(world, robot, pair, view):
    """The geometric camera's exact projection of the world from the view's pose (pan 0, the pair's tilt)."""
    from vgnav.platform.frames import world_T_camera
    from vgnav.sim.geometric_sensor import GeometricSensor

    wTc = world_T_camera(*view.pose, 0.0, pair.tilt_rad, robot.camera.offset_m)
    return GeometricSensor(world, pair.intrinsics, 10.0).true_measurement(0.0, wTc)


def test_fig3_the_line_recognised_in_the_desired_view_lies_on_s_d_and_initially_off_it(paper):
    from vgnav.sim.scenarios import wall_scenario

    robot, pair = paper.camera_robot, paper.figure3_pair()
    sc = wall_scenario(distance_m=robot.strategies.wall_distance_m, post_height_m=robot.camera.height_m)
    assert pair.landmark_id == sc.wall_id
    # s_d drawn where the wall/floor line is imaged from the desired pose
    exact = true_view(sc.world, robot, pair, pair.desired).line(sc.wall_id)
    assert distance_to_line_px(exact.ends_uv, pair.desired_uv).max() < 0.01
    initial, desired = (v.measurement.line(sc.wall_id) for v in (pair.initial, pair.desired))
    assert initial is not None and desired is not None
    assert distance_to_line_px(desired.ends_uv, pair.desired_uv).max() < 1.5
    assert distance_to_line_px(initial.ends_uv, pair.desired_uv).max() > 30.0  # the initial view differs
    exact0 = true_view(sc.world, robot, pair, pair.initial).line(sc.wall_id)
    assert distance_to_line_px(initial.ends_uv, exact0.ends_uv).max() < 1.5  # and is recognised right
    for view, ln in ((pair.initial, initial), (pair.desired, desired)):
        # the detector's whole-image segments hold one along the recognised line
        along = [distance_to_line_px(seg.reshape(2, 2), ln.ends_uv).max() for seg in view.segments]
        assert min(along) < 1.5
        assert view.measurement.image.shape == (pair.intrinsics.height_px, pair.intrinsics.width_px, 3)
    d = distance_to_line_px(desired.ends_uv, pair.desired_uv).max()
    assert f"within {d:.2f} px of s_d" in paper.caption("fig3").vgnav


def test_fig5_both_posts_are_recognised_in_both_views_and_on_s_d_at_the_setpoint(paper):
    from vgnav.places.horopter import door_visual_angles
    from vgnav.sim.experiments import door_world
    from vgnav.sim.scenarios import in_door_place
    from vgnav.strategies.door_servoing import DoorServoing

    robot, pair = paper.camera_robot, paper.figure5_pair()
    sc = door_world(robot, FIG5_DOOR_WIDTH_M)
    x, y, _ = pair.initial.pose
    assert in_door_place(sc, x, y, robot.strategies.min_visual_angle_rad, door_visual_angles(robot)[0])
    for view in (pair.initial, pair.desired):
        posts = [view.measurement.point(sc.door_id, i) for i in range(2)]
        assert None not in posts
        found = np.array([p.uv for p in posts])
        exact = true_view(sc.world, robot, pair, view)
        want = np.array([exact.point(sc.door_id, i).uv for i in range(2)])
        assert np.linalg.norm(found - want, axis=1).max() < 1.5
        off = np.linalg.norm(found - pair.desired_uv, axis=1)
        assert off.max() < 1.5 if view is pair.desired else off.min() > 50.0
    setpoint = DoorServoing.on_robot(sc.door_id, FIG5_DOOR_WIDTH_M, robot).setpoint_distance_m
    assert pair.desired.pose == (-setpoint, 0.0, 0.0)
    d = np.linalg.norm(np.array([p.uv for p in pair.desired.measurement.points]) - pair.desired_uv, axis=1).max()
    assert f"within {d:.2f} px of s_d" in paper.caption("fig5").vgnav


def test_floor_line_uv_clips_the_line_to_the_image_below_the_horizon():
    from vgnav.vision.camera import CameraIntrinsics

    K = CameraIntrinsics(640, 480, 500.0, 500.0, 320.0, 240.0)
    tilt = math.atan(0.2)  # the horizon at v = 240 - 500 * 0.2 = 140
    c, s = math.cos(math.radians(-60.0)), math.sin(math.radians(-60.0))
    ends = floor_line_uv(0.1, math.radians(-60.0), K, tilt)
    np.testing.assert_allclose(K.to_normalized(ends) @ [c, s], 0.1, atol=1e-12)  # on the line
    # it meets the horizon at x = (0.1 + 0.2 s) / c and the right edge (x = 0.64) at y = (0.1 - 0.64 c) / s
    want = K.to_pixels(np.array([[(0.1 + 0.2 * s) / c, -0.2], [0.64, (0.1 - 0.64 * c) / s]]))
    np.testing.assert_allclose(ends[np.argsort(ends[:, 0])], want, atol=1e-9)
    assert np.isnan(floor_line_uv(-0.5, math.pi / 2, K, tilt)).all()  # a row above the horizon: no floor
