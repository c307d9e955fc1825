"""Door servoing in closed loop: starts across the doorway's place, widths 0.7 to 1.2 m, with and without noise."""

import math

import numpy as np
import pytest

from vgnav.sim.sensors import FIDUCIAL_ABOVE_CAMERA_M as POST_ABOVE_M
from vgnav.sim.experiments import door_servoing_run
from vgnav.sim.faults import Blackout
from vgnav.sim.scenarios import door_scenario, in_door_place, sample_door_starts
from vgnav.places.horopter import horopter, largest_visual_angle, setpoint_distance, visual_angle
from vgnav.strategies.door_servoing import DoorServoing

def run(robot, width, start, noise_px=0.0, seed=0, fault=None):
    r = door_servoing_run(robot, start, width, noise_px=noise_px, seed=seed, fault=fault, max_time_s=120.0)
    return r.episode, r.metrics, r.strategy, r.scenario


def starts_for(robot, width, n, seed):
    sc = door_scenario(width, post_height_m=robot.camera.height_m + POST_ABOVE_M)
    return sample_door_starts(sc, robot, np.random.default_rng(seed), n)


SEED = 1  # one seed for every case, for the start draws and the noise alike


@pytest.mark.parametrize("noise_px", [0.0, 1.0])
@pytest.mark.parametrize("width", [0.7, 0.9, 1.2])
def test_reaches_the_setpoint_and_passes(robot, width, noise_px):
    """From two starts drawn in the doorway's place (the same draw, with and without noise)."""
    for start in starts_for(robot, width, 2, seed=SEED):
        ep, m, strategy, sc = run(robot, width, start, noise_px, seed=SEED)
        assert ep.status == "succeeded", (start, ep.reason)
        assert m["final_position_error_m"] < 0.05
        assert m["passed"]
        assert ep.contacts == 0 and ep.min_clearance_m > 0
        assert m["max_visual_angle_deg"] < math.degrees(strategy.alpha_max)


@pytest.mark.parametrize("start", [(-1.35, 0.3, 0.0), (-4.5, 0.0, math.radians(80)), (-1.2, -1.0, math.radians(-30)),
                                   (-3.0, 1.6, math.radians(-110))])
def test_named_starts_near_far_and_aside(robot, start):
    """Close in, far out, well off the axis, and facing almost away: all in the place of a 0.9 m door."""
    sc = door_scenario(0.9, post_height_m=robot.camera.height_m + POST_ABOVE_M)
    alpha_max = largest_visual_angle(robot.camera.intrinsics.hfov_rad)
    assert in_door_place(sc, start[0], start[1], math.radians(10), alpha_max)
    ep, m, _, _ = run(robot, 0.9, start, noise_px=1.0, seed=3)
    assert ep.status == "succeeded" and m["final_position_error_m"] < 0.05 and m["passed"] and ep.contacts == 0


def test_start_sampler_respects_the_place(robot):
    sc = door_scenario(1.0, post_height_m=0.75)
    a, b = sc.posts_xy
    alpha_max = largest_visual_angle(robot.camera.intrinsics.hfov_rad)
    starts = sample_door_starts(sc, robot, np.random.default_rng(0), 200)
    assert len(starts) == 200
    for x, y, th in starts:
        alpha = visual_angle(np.array([x, y]), a, b)
        assert math.radians(10) <= alpha <= alpha_max and x < 0 and math.hypot(x, y) >= 1.3
        bearing = math.atan2(-y, -x)
        assert abs(math.remainder(th - bearing, 2 * math.pi)) <= math.pi / 2
    xs = np.array([s[0] for s in starts])
    assert xs.min() < -4.0 and xs.max() > -1.4  # spread across the place


def test_setpoint_geometry():
    # 60 deg fits for a level camera with a 60 deg field of view; 50 deg at (w/2) / tan(25 deg)
    assert math.degrees(largest_visual_angle(math.radians(60))) == pytest.approx(60)
    assert math.degrees(largest_visual_angle(math.radians(60), math.radians(20))) < 60
    assert setpoint_distance(1.0, math.radians(50)) == pytest.approx(0.5 / math.tan(math.radians(25)))
    # inscribed angle: every point of the horopter sees the door under the same angle
    alpha = math.radians(30)
    centre, r = horopter((0, -0.5), (0, 0.5), alpha, (-1, 0))
    assert centre[1] == 0 and centre[0] < 0 and r == pytest.approx(1.0)
    for t in np.linspace(2.2, 4.0, 7):
        p = centre + r * np.array([math.cos(t), math.sin(t)])
        assert visual_angle(p, (0, -0.5), (0, 0.5)) == pytest.approx(alpha)


def test_desired_images_are_the_projection_from_the_setpoint(robot):
    post_h = robot.camera.height_m + POST_ABOVE_M
    st = DoorServoing("door:D1", 1.0, post_h, robot)
    s_d = st.desired_post_images()
    d = st.setpoint_distance_m
    np.testing.assert_allclose(s_d[:, 0], [0.5 / d, -0.5 / d])  # A on the right (x > 0)
    np.testing.assert_allclose(s_d[:, 1], [-POST_ABOVE_M / d] * 2)  # above the centre (y < 0)
    # their visual angle is the setpoint's
    assert 2 * math.atan(0.5 / d) == pytest.approx(st.alpha_setpoint)


def test_posts_lost_for_good_is_a_failure(robot):
    ep, m, _, _ = run(robot, 0.9, (-4.0, 0.5, 0.0), fault=lambda sensor: Blackout(sensor, 3.0))
    assert ep.status == "failed" and ep.reason == "features_lost"
    assert not m["passed"]


def test_latency_and_dropped_frames(robot):
    from vgnav.sim.geometric_sensor import GeometricSensor, SensorNoise

    def faulty(sensor):
        return GeometricSensor(sensor.world, robot.camera.intrinsics, robot.camera.max_range_m,
                               SensorNoise(pixel_sigma_px=1.0, latency_frames=3, drop_probability=0.3),
                               np.random.default_rng(12))

    ep, m, _, _ = run(robot, 0.8, (-3.0, 1.2, math.radians(60)), fault=faulty)
    assert ep.status == "succeeded", ep.reason
    assert m["final_position_error_m"] < 0.05 and m["passed"] and ep.contacts == 0
