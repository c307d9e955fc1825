"""The rendered camera (vgnav.sim.render): what each pixel shows is where the pinhole model puts it."""

import math

import numpy as np
import pytest

from vgnav.floorplan import Doorway, FloorPlan
from vgnav.geometry.se3 import se3_inverse
from vgnav.platform.frames import world_T_camera
from vgnav.sim.render import FLOOR, Renderer, RenderOptions
from vgnav.sim.world import World
from vgnav.vision.camera import CameraIntrinsics, project_points

ROOM = FloorPlan.from_rings([(0, 0), (8, 0), (8, 6), (0, 6)], name="room")


def project(wTc, K, P):
    proj = project_points((se3_inverse(wTc) @ np.append(P, 1.0))[:3], K)
    return proj.uv[0]


def boundary_samples(labels, a, b, axis):
    """Where label ``a`` gives way to label ``b``: along rows (axis 1: the column boundary u at each row's
    centre v) or along columns (axis 0: the row boundary v at each column's centre u), as (v, u) pairs."""
    out = []
    if axis == 1:
        for r in range(labels.shape[0]):
            row = labels[r]
            k = np.flatnonzero((row[:-1] == a) & (row[1:] == b))
            out += [(r + 0.5, float(c + 1)) for c in k]
    else:
        for c in range(labels.shape[1]):
            col = labels[:, c]
            k = np.flatnonzero((col[:-1] == a) & (col[1:] == b))
            out += [(float(r + 1), c + 0.5) for r in k]
    return np.array(out)


@pytest.mark.parametrize("size", [(320, 240), (640, 480)])
@pytest.mark.parametrize("pan_deg, tilt_deg", [(0.0, 0.0), (25.0, 20.0), (-15.0, 10.0)])
def test_room_corner_edges_and_floor_lines_lie_on_their_projections(robot, size, pan_deg, tilt_deg):
    """The far corner (8, 6) of a room, seen from (3, 2) facing it: the vertical edge between the two walls
    and each wall's line on the floor lie within half a pixel of their pinhole projections at every sample
    (pixel centres are exact), and the corner fitted from them within 0.1 px of the corner's projection."""
    K = CameraIntrinsics.from_fov(*size, math.radians(60))
    world = World(ROOM)
    renderer = Renderer(world, K, RenderOptions(texture=0.0))
    heading = math.atan2(6 - 2, 8 - 3)
    wTc = world_T_camera(3.0, 2.0, heading - math.radians(pan_deg), math.radians(pan_deg), math.radians(tilt_deg),
                         (0.0, 0.0, 0.5))
    _, labels = renderer.render(wTc, labels=True)
    east = int(np.flatnonzero((renderer.a == [8, 0]).all(axis=1) & (renderer.b == [8, 6]).all(axis=1))[0])
    north = int(np.flatnonzero((renderer.a == [8, 6]).all(axis=1) & (renderer.b == [0, 6]).all(axis=1))[0])
    corner = project(wTc, K, np.array([8.0, 6.0, 0.0]))
    top = project(wTc, K, np.array([8.0, 6.0, 2.5]))
    # the vertical edge: the north wall on the image's left of the east wall (facing the corner from inside)
    edge = boundary_samples(labels, north, east, axis=1)
    assert len(edge) > 20
    direction = (top - corner) / np.linalg.norm(top - corner)
    normal = np.array([-direction[1], direction[0]])
    dist = (edge[:, ::-1] - corner) @ normal  # (u, v) samples' distances to the projected edge, px
    assert np.abs(dist).max() <= 0.5 + 1e-6 * np.hypot(*size)
    fits = []
    for wall, far in ((east, np.array([8.0, 0.0, 0.0])), (north, np.array([0.0, 6.0, 0.0]))):
        line = boundary_samples(labels, wall, FLOOR, axis=0)
        assert len(line) > 20
        end = project(wTc, K, far)
        d = (end - corner) / np.linalg.norm(end - corner)
        n = np.array([-d[1], d[0]])
        assert np.abs((line[:, ::-1] - corner) @ n).max() <= 0.5 + 1e-9
        uv = line[:, ::-1]
        fits.append(np.polyfit(uv[:, 0], uv[:, 1], 1))  # v = c u + e
    a, b = np.polyfit(edge[:, 0], edge[:, 1], 1)  # u = a v + b
    for c, e in fits:  # the fitted edge meets each fitted floor line at the projected corner
        v = (c * b + e) / (1 - c * a)
        u = a * v + b
        assert math.hypot(u - corner[0], v - corner[1]) < 0.1


def test_door_frame_posts_stand_where_the_posts_project(robot):
    """A doorway in a 0.1 m wall: the frame's dark stripes stand at the posts' projections, the opening
    between them shows what lies beyond, and the lintel closes it above the door's height."""
    plan = FloorPlan.from_rings([(0, 0), (4, 0), (4, 2.5), (4.1, 2.5), (4.1, 0), (8, 0), (8, 6), (4.1, 6), (4.1, 3.4),
                                 (4, 3.4), (4, 6), (0, 6)],
                                doorways=[Doorway("D1", (4.0, 2.5), (4.0, 3.4))], name="two rooms")
    world = World(plan)
    K = CameraIntrinsics.from_fov(640, 480, math.radians(60))
    renderer = Renderer(world, K, RenderOptions(texture=0.0))
    wTc = world_T_camera(0.5, 2.95, 0.0, 0.0, math.radians(-10), (0.0, 0.0, 0.5))  # looking up at the door
    img, labels = renderer.render(wTc, labels=True)
    row = 240
    dark = np.flatnonzero(img[row, :, 0] < 100)  # the frame's brown (R ~ 0.3 * 255)
    for post_y in (2.5, 3.4):
        u = project(wTc, K, np.array([4.0, post_y, 1.12]))[0]
        assert np.min(np.abs(dark + 0.5 - u)) <= 1.0, (post_y, u)
    u_mid = int(project(wTc, K, np.array([4.0, 2.95, 1.12]))[0])
    assert labels[row, u_mid] >= 0 and not renderer.is_lintel[labels[row, u_mid]]  # through: the far wall
    v_head = project(wTc, K, np.array([4.0, 2.95, 2.0]))[1]
    above = int(v_head) - 3
    assert 0 <= above and renderer.is_lintel[labels[above, u_mid]]  # the lintel above the opening


def test_options_change_the_image_not_the_geometry(robot):
    K = CameraIntrinsics.from_fov(320, 240, math.radians(60))
    world = World(ROOM)
    wTc = world_T_camera(3.0, 2.0, 0.6, 0.0, math.radians(15), (0.0, 0.0, 0.5))
    base, labels = Renderer(world, K).render(wTc, labels=True)
    noisy = Renderer(world, K, RenderOptions(pixel_noise_px=3.0)).render(wTc, np.random.default_rng(1))
    again = Renderer(world, K, RenderOptions(pixel_noise_px=3.0)).render(wTc, np.random.default_rng(1))
    assert np.array_equal(noisy, again)  # seeded
    assert 2.0 < np.std(noisy.astype(float) - base) < 4.0
    dark = Renderer(world, K, RenderOptions(exposure=0.5)).render(wTc)
    assert abs(dark.mean() / base.mean() - 0.5) < 0.02
    blurred = Renderer(world, K, RenderOptions(blur_px=1.5)).render(wTc)
    assert np.abs(np.diff(blurred.astype(float), axis=0)).max() < np.abs(np.diff(base.astype(float), axis=0)).max()
    _, bent = Renderer(world, K, RenderOptions(k1=-0.2)).render(wTc, labels=True)
    assert (bent != labels).mean() > 0.001  # barrel distortion moves the edges ...
    assert (bent[120, 160] == labels[120, 160])  # ... but not the principal point's ray


def test_a_window_of_a_frame_is_the_full_image_there(robot):
    """A frame rendered only where it is looked at: each window (blurred, noisy, touching the image's edge or
    not) equals the full image's pixels there, and pixels shared by windows are shaded once."""
    K = CameraIntrinsics.from_fov(320, 240, math.radians(60))
    plan = FloorPlan.from_rings([(0, 0), (8, 0), (8, 6), (0, 6)], name="room")
    renderer = Renderer(World(plan), K, RenderOptions(pixel_noise_px=3.0, blur_px=0.8))
    wTc = world_T_camera(3.0, 2.0, 0.6, 0.1, math.radians(12), np.array([0.1, 0.0, 0.5]))
    full = renderer.render(wTc, np.random.default_rng(7))
    frame = renderer.frame(wTc, np.random.default_rng(7))
    for x0, y0, x1, y1 in ((37, 50, 150, 121), (0, 200, 40, 240), (140, 100, 320, 200), (300, 0, 330, 10)):
        np.testing.assert_array_equal(frame.window(x0, y0, x1, y1), full[y0:min(y1, 240), x0:min(x1, 320)])
    shaded = frame.pixels_shaded
    frame.window(40, 60, 100, 100)  # inside the first window (and its blur margin): nothing new to shade
    assert frame.pixels_shaded == shaded
    assert shaded < 320 * 240
    np.testing.assert_array_equal(frame.image(), full)


def test_profiles_of_a_frame_are_the_grey_image_there(robot):
    """Short pixel profiles (columns and rows, touching the image's edge or not) read from a frame that renders only
    them equal OpenCV's grey of the full image there, and shade far fewer pixels than a window would."""
    import cv2

    K = CameraIntrinsics.from_fov(320, 240, math.radians(60))
    renderer = Renderer(World(ROOM), K, RenderOptions(pixel_noise_px=3.0, blur_px=0.8))
    rng = np.random.default_rng(3)
    for pose in ((3.0, 2.0, 0.6, 0.1, math.radians(12)), (6.5, 4.5, 2.5, -0.3, math.radians(5))):
        wTc = world_T_camera(*pose, np.array([0.1, 0.0, 0.5]))
        grey = cv2.cvtColor(renderer.render(wTc, np.random.default_rng(11)), cv2.COLOR_RGB2GRAY)
        frame = renderer.frame(wTc, np.random.default_rng(11))
        for axis, (along, across) in ((0, (320, 240)), (1, (240, 320))):
            index = np.concatenate([[0, along - 1], rng.integers(0, along, 30)])
            start = np.concatenate([[0, across - 20], rng.integers(0, across - 20 + 1, 30)])
            got = frame.profiles(axis, index, start, 20)
            want = np.array([grey[s:s + 20, i] if axis == 0 else grey[i, s:s + 20] for i, s in zip(index, start)])
            np.testing.assert_array_equal(got, want)
        assert frame.pixels_shaded < 0.25 * 320 * 240


def test_each_segment_cast_over_its_azimuths_is_every_segment_at_every_azimuth(robot):
    """The azimuth samples cast per segment over the azimuths between its ends give the same nearest wall and
    lintel at every sample as testing every segment at every azimuth (random poses in the office, the camera
    turned every way)."""
    from vgnav.floorplan import load_floor_plan
    from vgnav.sim.raycast_kernel import cast_samples

    plan = load_floor_plan("default")
    r = Renderer(World(plan), CameraIntrinsics(160, 120, 140.0, 140.0, 80.0, 60.0))
    rng = np.random.default_rng(4)
    x0, y0, x1, y1 = plan.free_space.bounds
    checked = 0
    while checked < 12:
        x, y = rng.uniform([x0, y0], [x1, y1])
        if not plan.contains(x, y):
            continue
        wTc = world_T_camera(x, y, rng.uniform(-math.pi, math.pi), 0.0, math.radians(-10), robot.camera.offset_m)
        (_, _, _, lo, hi, step, n), heading = r._rays(wTc)
        e = wTc[:3, 3]
        wall, lintel = cast_samples(e[0], e[1], heading, lo, hi, step, n, r.a, r.b, r.n_walls)
        az = heading + lo + step * np.arange(n)
        q = np.column_stack([np.cos(az), np.sin(az)])  # every azimuth against every segment, in numpy
        ab = r.b - r.a
        den = q[:, None, 0] * ab[None, :, 1] - q[:, None, 1] * ab[None, :, 0]
        ap = r.a[None] - e[None, None, :2]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ap[..., 0] * ab[None, :, 1] - ap[..., 1] * ab[None, :, 0]) / den
            s = (ap[..., 0] * q[:, None, 1] - ap[..., 1] * q[:, None, 0]) / den
        t = np.where((np.abs(den) >= 1e-12) & (t > 1e-9) & (s >= -1e-9) & (s <= 1 + 1e-9), t, np.inf)
        walls_t, lintels_t = t[:, :r.n_walls], t[:, r.n_walls:]
        want_wall = np.where(np.isfinite(walls_t.min(axis=1)), walls_t.argmin(axis=1), -1)
        near_lintel = lintels_t.min(axis=1) < walls_t.min(axis=1) if lintels_t.shape[1] else np.zeros(n, bool)
        want_lintel = np.where(near_lintel, lintels_t.argmin(axis=1) + r.n_walls, -1) if lintels_t.shape[1] \
            else np.full(n, -1)
        assert np.array_equal(wall, want_wall) and np.array_equal(lintel, want_lintel)
        checked += 1
