"""Features detected in rendered images (vgnav.vision.detection) against the geometric sensor on the same
poses: the wall/floor line of the paper's Fig. 4 runs."""

import math

import numpy as np
import pytest

from vgnav.platform.frames import world_T_camera
from vgnav.sim.experiments import wall_following_run
from vgnav.sim.render import Renderer
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.vision.detection import fit_line, line_segments, match_line


@pytest.fixture(scope="module")
def figure4_frames(robot):
    """(geometric line, detected line) on every 45th frame of the four Fig. 4 runs, rendered at 640 x 480."""
    K = robot.camera.intrinsics
    pairs = []
    for h, o in ((-30.0, 1.0), (-120.0, 0.5), (0.0, -1.0), (-90.0, 1.0)):
        run = wall_following_run(robot, h, o)
        sc = run.scenario
        renderer, sensor = Renderer(sc.world, K), GeometricSensor.for_robot(sc.world, robot)
        for _, x, y, th, pan in run.episode.trajectory[::45]:
            wTc = world_T_camera(x, y, th, pan, robot.tilt_rad("wall_following"), robot.camera.offset_m)
            truth = sensor.true_measurement(0.0, wTc).line(sc.wall_id)
            if truth is not None:
                pairs.append((truth, match_line(line_segments(renderer.render(wTc)), truth.ends_uv, K)))
    return pairs


def test_the_wall_floor_line_is_found_where_the_geometric_sensor_puts_it(figure4_frames):
    assert len(figure4_frames) > 40
    missed = [t for t, d in figure4_frames if d is None and np.linalg.norm(t.ends_uv[1] - t.ends_uv[0]) >= 120]
    assert not missed
    ends, thetas = [], []
    for truth, det in figure4_frames:
        if det is None:
            continue
        for e in truth.ends_uv:
            ends.append(min(np.linalg.norm(e - q) for q in det.ends_uv))
        thetas.append(abs(math.degrees(math.remainder(det.theta - truth.theta, math.pi))))
    ends, thetas = np.array(ends), np.array(thetas)
    assert np.median(ends) <= 0.5 and np.percentile(ends, 95) <= 2.0
    assert np.percentile(thetas, 95) <= 0.5
    assert np.mean(ends > 3.0) <= 0.02


def test_segments_are_in_vgnav_pixel_coordinates(robot):
    """A vertical step edge between pixel columns 49 and 50 is the line u = 50 (pixel i spans [i, i + 1])."""
    img = np.zeros((100, 100), np.uint8)
    img[:, 50:] = 200
    segs = line_segments(img)
    assert len(segs) == 1
    assert abs(segs[0, 0] - 50.0) < 0.2 and abs(segs[0, 2] - 50.0) < 0.2
    line = fit_line(segs, robot.camera.intrinsics)
    assert abs(line.ends_uv[0, 0] - 50.0) < 0.2 and abs(line.ends_uv[1, 0] - 50.0) < 0.2


def test_the_gate_refuses_lines_the_prediction_does_not_expect(robot):
    img = np.zeros((100, 100), np.uint8)
    img[:, 50:] = 200
    segs = line_segments(img)
    K = robot.camera.intrinsics
    assert match_line(segs, [[50.0, 0.0], [50.0, 100.0]], K) is not None
    assert match_line(segs, [[60.0, 0.0], [60.0, 100.0]], K) is None        # 10 px off
    assert match_line(segs, [[50.0, 0.0], [60.0, 100.0]], K) is None        # 5.7 deg off
