"""Moving edges (vgnav.vision.moving_edges): a tracked wall/floor line found again by profiles across it."""

import math

import numpy as np
import pytest

from vgnav.vision.camera import CameraIntrinsics
from vgnav.vision.moving_edges import track_line

K = CameraIntrinsics.from_fov(320, 240, math.radians(60))
WALL, FLOOR, FRAME = 170, 110, 60


def reader(img):
    def read(axis, index, start, length):
        return np.array([img[s:s + length, i] if axis == 0 else img[i, s:s + length] for i, s in zip(index, start)],
                        np.uint8)
    return read


def wall_image(a, b, beyond=None, noise=2.0, seed=0):
    """A grey image: floor everywhere, the wall on one side of the line a-b (pixel centres sampled, no
    anti-aliasing) over the line's extent along its dominant image axis; ``beyond``: (grey, until) a strip of
    another grey on the same side past b, to ``until`` along that axis."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ax = 0 if abs(b[0] - a[0]) >= abs(b[1] - a[1]) else 1
    img = np.full((240, 320), FLOOR, float)
    uu, vv = np.meshgrid(np.arange(320) + 0.5, np.arange(240) + 0.5)
    pos = (uu, vv)
    d = b - a
    side = (uu - a[0]) * d[1] - (vv - a[1]) * d[0]
    side = side if d[ax] > 0 else -side
    along = pos[ax]
    lo, hi = sorted((a[ax], b[ax]))
    img[(side > 0) & (along >= lo) & (along <= hi)] = WALL
    if beyond is not None:
        grey, until = beyond
        img[(side > 0) & (along > hi) & (along <= until)] = grey
    img += np.random.default_rng(seed).normal(0, noise, img.shape)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def shifted(ends, across_px, along_px):
    ends = np.asarray(ends, float)
    d = (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0])
    n = np.array([-d[1], d[0]])
    return ends + across_px * n + np.array([-along_px * d, along_px * d])


@pytest.mark.parametrize("a,b", [((40.3, 120.2), (280.7, 150.9)), ((60.0, 200.5), (250.0, 60.2)),
                                 ((150.2, 230.0), (180.6, 30.3))])
def test_the_line_and_its_ends_are_found_across_the_prediction(a, b):
    """Predicted 3 px off across and its ends 4 px off along: the line comes back on the image's edge (within half a
    pixel of it at the ends, the heading within 0.2 deg) and its ends within a pixel and a half."""
    img = wall_image(a, b)
    true = np.array([a, b])
    for across, along in ((3.0, 4.0), (-3.0, -4.0)):
        found = track_line(reader(img), shifted(true, across, along), K, 8.0, 8.0)
        assert found is not None
        d = (true[1] - true[0]) / np.linalg.norm(true[1] - true[0])
        n = np.array([-d[1], d[0]])
        assert np.max(np.abs((found.ends_uv - true[0]) @ n)) <= 0.5
        assert np.max(np.linalg.norm(found.ends_uv - true, axis=1)) <= 1.5
        ang = math.degrees(math.atan2(*(found.ends_uv[1] - found.ends_uv[0])[::-1]) - math.atan2(*(b[1] - a[1], b[0] - a[0])))
        assert abs((ang + 90) % 180 - 90) <= 0.2


def test_a_line_to_the_image_border_ends_on_it():
    img = wall_image((100.0, 100.0), (330.0, 160.0))
    found = track_line(reader(img), [(102.0, 101.0), (320.0, 157.4)], K, 8.0, 8.0)
    assert found is not None and found.ends_uv[1][0] == 320.0
    assert abs(found.ends_uv[0][0] - 100.0) <= 1.5


def test_no_edge_in_the_gate_declines():
    """The prediction 20 px off the line, with an 8 px gate: nothing there, so the tracker declines (the caller
    then detects afresh) rather than return something else."""
    img = wall_image((40.0, 120.0), (280.0, 150.0))
    why = []
    assert track_line(reader(img), shifted([(40.0, 120.0), (280.0, 150.0)], 20.0, 0.0), K, 8.0, 8.0, why=why) is None
    assert why


def test_a_line_ending_between_sparse_sites_is_found_to_a_pixel_there():
    """The wall ends 40 px before its predicted end (the door frame's strip seen from near, an occluder the map
    lacks): the run of sites stops between two sparse ones, which are looked at again with a site at every pixel
    between them, so the end comes back within a pixel and a half (not at the sparse site, up to 16 px short)."""
    for end_u in (240.0, 233.0):
        b = (end_u, 120.0 + (end_u - 40.0) * 0.125)
        img = wall_image((40.0, 120.0), b)
        found = track_line(reader(img), [(40.0, 120.0), (280.0, 150.0)], K, 8.0, 8.0)
        assert found is not None
        assert np.linalg.norm(found.ends_uv[1] - b) <= 1.5 and np.linalg.norm(found.ends_uv[0] - (40.0, 120.0)) <= 1.5


def test_a_line_far_shorter_than_predicted_declines():
    """The wall ends after a third of its predicted extent: too little of the prediction is on the line, so the
    tracker declines (the caller then detects afresh) rather than report a line the prediction does not fit."""
    img = wall_image((40.0, 120.0), (120.0, 130.0))
    why = []
    assert track_line(reader(img), [(40.0, 120.0), (280.0, 150.0)], K, 8.0, 8.0, why=why) is None
    assert why == ["inlier fraction"]


def test_a_line_running_on_past_twice_the_reach_ends_at_the_last_site():
    """The edge runs on 60 px past the predicted end (a corner too shallow to see, the next wall collinear): looked
    for again twice as far, it still runs on, so the line is kept with that end at the last site looked at (the
    prediction's end plus twice the reach), the line itself on the edge."""
    a, b = np.array([40.0, 120.0]), np.array([300.0, 152.5])
    img = wall_image(a, b)
    found = track_line(reader(img), [a, (240.0, 145.0)], K, 8.0, 8.0)
    assert found is not None
    assert abs(found.ends_uv[1][0] - (240.0 + 2 * 8.0 + 1.0)) <= 1.0
    n = np.array([-(b - a)[1], (b - a)[0]]) / np.linalg.norm(b - a)
    assert np.max(np.abs((found.ends_uv - a) @ n)) <= 0.5


def test_the_door_frames_dark_strip_past_the_end_is_not_the_line():
    """Past the wall's end a dark strip (a door frame, darker than the floor) lies above the same line: the step
    turns round there, so the line ends at the wall's end."""
    a, b = (40.0, 120.0), (250.0, 150.0)
    img = wall_image(a, b, beyond=(FRAME, 256.0))
    found = track_line(reader(img), [a, (253.0, 150.4)], K, 8.0, 8.0)
    assert found is not None
    assert abs(found.ends_uv[1][0] - 250.0) <= 1.0


def test_a_corner_past_the_end_is_cut_off():
    """Past the wall's end the next wall's floor line turns off by 12 deg (a wall beside it, just as bright): the
    end is cut back to the corner (to the 2-3 px in which the turn stays within the half pixel a sampled edge is
    placed to), not run on along the other line for the 8 px the tracker looks beyond the predicted end."""
    a, b = np.array([40.0, 150.0]), np.array([250.0, 120.0])
    img = np.full((240, 320), FLOOR, float)
    u = np.arange(320) + 0.5
    v = np.arange(240)[:, None] + 0.5
    slope = (b[1] - a[1]) / (b[0] - a[0])
    turn = math.tan(math.atan(slope) - math.radians(12.0))
    line_v = np.where(u <= b[0], a[1] + (u - a[0]) * slope, b[1] + (u - b[0]) * turn)
    img[(v < line_v) & (u >= a[0]) & (u <= 300)] = WALL
    img = np.clip(np.rint(img + np.random.default_rng(1).normal(0, 2.0, img.shape)), 0, 255).astype(np.uint8)
    found = track_line(reader(img), [a, b + np.array([2.0, -0.3])], K, 8.0, 8.0)
    assert found is not None
    assert abs(found.ends_uv[1][0] - b[0]) <= 3.5  # the turn's first pixels are within the edge's half-pixel step


def test_rendered_frames_tracked_lines_agree_with_their_projection(robot):
    """On rendered frames of a plain room, every wall line in view predicted 2 px off comes back on its pinhole
    projection (all but two of them: a corner's end the tracker cannot place it declines): within 1 px across at its
    ends and 0.3 deg in direction, its ends within 6 px along it (the room's
    corners, where the next wall's floor line turns off by a few degrees in the image, are the hard ends)."""
    from vgnav.floorplan import FloorPlan
    from vgnav.platform.frames import world_T_camera
    from vgnav.sim.render import Renderer, RenderOptions
    from vgnav.sim.geometric_sensor import GeometricSensor
    from vgnav.sim.world import World

    world = World(FloorPlan.from_rings([(0, 0), (8, 0), (8, 6), (0, 6)], name="room"))
    renderer = Renderer(world, K, RenderOptions(pixel_noise_px=2.0, blur_px=0.5))
    geo = GeometricSensor(world, K, 10.0)
    checked = declined = 0
    for k, (x, y, th) in enumerate([(2.0, 2.0, 0.3), (4.0, 3.0, 1.2), (6.0, 1.5, 2.6), (3.0, 4.5, -0.8)]):
        wTc = world_T_camera(x, y, th, 0.0, math.radians(20), np.array([0.1, 0.0, 0.5]))
        frame = renderer.frame(wTc, np.random.default_rng(k))
        for ln in geo.true_measurement(0.0, wTc).lines:
            true = ln.ends_uv
            if np.linalg.norm(true[1] - true[0]) < 60:
                continue
            found = track_line(frame.profiles, shifted(true, 2.0, 0.0), K, 8.0, 8.0)
            if found is None:  # declined: the caller detects it afresh
                declined += 1
                continue
            d = (true[1] - true[0]) / np.linalg.norm(true[1] - true[0])
            n = np.array([-d[1], d[0]])
            assert np.max(np.abs((found.ends_uv - true[0]) @ n)) <= 1.0
            assert np.max(np.abs((found.ends_uv - true) @ d)) <= 6.0  # corners at a shallow image angle: a few px
            ang = math.degrees(math.atan2(*(found.ends_uv[1] - found.ends_uv[0])[::-1]) - math.atan2(d[1], d[0]))
            assert abs((ang + 90) % 180 - 90) <= 0.3
            checked += 1
    assert checked >= 5 and declined <= 2
