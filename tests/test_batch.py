"""The batch of wall-following episodes is the single-episode path: equal runs, noise and occlusion included."""

from pathlib import Path

import numpy as np
import pytest

from vgnav.floorplan.loaders import load_floor_plan
from vgnav.sim.batch import episode_seed, run_wall_following_batch
from vgnav.sim.experiments import wall_following_episode
from vgnav.robot import ERROR_PRESETS
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.run_errors import NO_RUN_ERRORS, draw_run_errors
from vgnav.sim.scenarios import wall_scenario
from vgnav.sim.geometric_sensor import GeometricSensor, SensorNoise
from vgnav.perception.sight_kernel import longest_unoccluded, visible_wall_parts
from vgnav.sim.world import World
from vgnav.strategies.wall_following import WallFollowing, WallFollowingParams

HOME = Path(__file__).parent / "data" / "maps" / "0a1b29dba355df2ab02630133187bfab.json"


def single_runs(world, robot, wall_id, starts, params, noise_px, seed, max_time_s=180.0, errors=None):
    errors = errors or [NO_RUN_ERRORS] * len(starts)
    return [wall_following_episode(world, robot, wall_id, start, params,
                                   GeometricSensor.for_robot(world, robot, noise_px, episode_seed(seed, i),
                                                             errors[i].true_intrinsics(robot.camera.intrinsics)),
                                   max_time_s, errors=errors[i])
            for i, start in enumerate(starts)]


def assert_same(batch, episodes):
    for i, ep in enumerate(episodes):
        assert (batch.status[i], batch.reason[i], batch.steps[i]) == (ep.status, ep.reason, ep.steps), i
        assert batch.trajectories[i].shape == ep.trajectory.shape
        np.testing.assert_allclose(batch.trajectories[i], ep.trajectory, rtol=0, atol=1e-9)
        np.testing.assert_allclose(batch.final_pose[i], ep.trajectory[-1, 1:4], rtol=0, atol=1e-9)
        assert batch.travel_m[i] == pytest.approx(ep.travel_m, abs=1e-9)
        assert batch.contacts[i] == ep.contacts
        assert batch.min_clearance_m[i] == pytest.approx(ep.min_clearance_m, abs=1e-9)


@pytest.fixture(scope="module")
def fig4():
    return wall_scenario()


def test_a_hundred_noisy_fig4_starts_equal_their_single_runs(fig4, robot):
    rng = np.random.default_rng(15)
    starts = np.array([fig4.start_pose(o, h) for h, o in zip(rng.uniform(-120, 0, 100), rng.uniform(-1, 1, 100))])
    params = WallFollowingParams.for_robot(robot, distance_m=fig4.distance_m, side=fig4.side)
    batch = run_wall_following_batch(fig4.world, robot, fig4.wall_id, starts, params, noise_px=1.0, seed=7,
                                     record=True)
    assert_same(batch, single_runs(fig4.world, robot, fig4.wall_id, starts, params, 1.0, 7))
    assert batch.succeeded.all() and batch.robot_steps > 50_000
    # the noise is the episode's own: another seed moves the runs
    other = run_wall_following_batch(fig4.world, robot, fig4.wall_id, starts[:3], params, noise_px=1.0, seed=8,
                                     record=True)
    assert not np.allclose(other.trajectories[0][:50], batch.trajectories[0][:50], atol=1e-6)


def test_with_the_wheels_and_the_camera_erring_the_batch_equals_its_single_runs(fig4, robot):
    """Each episode with its own draw of the rough errors (wheels: scale, drift, track, travel noise, slip; the
    camera's focal length, principal point, tilt, height and pan offset), the exact proximity: the batch and the
    single runs agree to 1e-9, and the errors move the runs."""
    rng = np.random.default_rng(16)
    starts = np.array([fig4.start_pose(o, h) for h, o in zip(rng.uniform(-90, 0, 30), rng.uniform(-1, 1, 30))])
    model = ERROR_PRESETS["rough"]
    from dataclasses import replace

    errors = [draw_run_errors(replace(model, proximity="exact"), [5, i]) for i in range(len(starts))]
    params = WallFollowingParams.for_robot(robot, distance_m=fig4.distance_m, side=fig4.side)
    batch = run_wall_following_batch(fig4.world, robot, fig4.wall_id, starts, params, noise_px=1.0, seed=9,
                                     record=True, errors=errors)
    assert_same(batch, single_runs(fig4.world, robot, fig4.wall_id, starts, params, 1.0, 9, errors=errors))
    ideal = run_wall_following_batch(fig4.world, robot, fig4.wall_id, starts, params, noise_px=1.0, seed=9)
    moved = np.hypot(*(batch.final_pose[:, :2] - ideal.final_pose[:, :2]).T)
    assert np.median(moved) > 0.01


def test_a_home_with_occlusion_and_failures_equals_its_single_runs(robot):
    """A HouseExpo home's longest wall, starts beside it at 0.4-1.6 m heading along it +-40 deg: sight lines cut
    by the rest of the plan, some runs that fail; the batch agrees on every one."""
    world = World(load_floor_plan(HOME))
    wall = max(world.walls, key=lambda w: w.length_m)
    left_normal = np.array([-wall.direction[1], wall.direction[0]])
    side = "right" if left_normal @ wall.normal > 0 else "left"
    rng = np.random.default_rng(3)
    starts = []
    while len(starts) < 16:
        p = wall.start + rng.uniform(0.3, 2.0) * wall.direction + rng.uniform(0.4, 1.6) * wall.normal
        th = np.arctan2(wall.direction[1], wall.direction[0]) + np.radians(rng.uniform(-40, 40))
        if world.clearance_m(*p, robot.base.radius_m) > 0.05:
            starts.append((*p, th))
    params = WallFollowingParams.for_robot(robot, side=side)
    batch = run_wall_following_batch(world, robot, wall.id, starts, params, noise_px=1.0, seed=2, max_time_s=60.0,
                                     record=True)
    episodes = single_runs(world, robot, wall.id, starts, params, 1.0, 2, max_time_s=60.0)
    assert_same(batch, episodes)
    assert len(set(map(str, batch.status))) == 2  # successes and failures alike
    # the wall was partly hidden on some frames: its visible run shorter than the stretch imaged
    k = world.walls.index(wall)
    off = 0.04 * wall.normal
    cut = 0
    for ep in episodes:
        for t, x, y, th, pan in ep.trajectory[::10]:
            wTc = SimulatedRobot(robot, RobotState(x, y, th, pan), params_tilt(robot)).camera_pose()
            cTw = np.linalg.inv(wTc)
            eye = wTc[:3, 3]
            t0, t1 = visible_wall_parts(cTw, world.wall_starts[k:k + 1, :2], world.wall_ends[k:k + 1, :2],
                                        world.wall_lengths[k:k + 1], eye,
                                        np.asarray(robot.camera.intrinsics.normalized_bounds), 1e-3,
                                        robot.camera.max_range_m)[0]
            if np.isnan(t0):
                continue
            ok, lo, hi = longest_unoccluded(eye[0], eye[1], *wall.start, *wall.direction, *off, t0, t1,
                                            world.obstacle_edges, 0.05, 1e-3)
            cut += (not ok) or hi - lo < t1 - t0 - 0.01
    assert cut > 0


def params_tilt(robot):
    return robot.tilt_rad("wall_following")


def test_the_stop_point_passed_failure_and_timeouts_come_out_the_same(fig4, robot):
    late = WallFollowingParams.for_robot(robot, distance_m=fig4.distance_m, side=fig4.side, stop_before_m=5.0)
    starts = [fig4.start_pose(0.0, 0.0), fig4.start_pose(0.5, -60.0)]
    batch = run_wall_following_batch(fig4.world, robot, fig4.wall_id, starts, late, record=True)
    assert batch.reason[0] == "stop_point_passed"
    assert_same(batch, single_runs(fig4.world, robot, fig4.wall_id, starts, late, 0.0, 0))
    short = run_wall_following_batch(fig4.world, robot, fig4.wall_id, starts, late, max_time_s=3.0, record=True)
    assert short.reason == ["timeout", "timeout"] and short.trajectories[0].shape == (92, 5)
    assert_same(short, single_runs(fig4.world, robot, fig4.wall_id, starts, late, 0.0, 0, max_time_s=3.0))


def test_what_the_batch_does_not_take_is_refused(fig4, robot):
    lagging = GeometricSensor(fig4.world, robot.camera.intrinsics, robot.camera.max_range_m, SensorNoise(latency_frames=1))
    with pytest.raises(ValueError, match="latency"):
        run_wall_following_batch(fig4.world, robot, fig4.wall_id, [fig4.start_pose(0, 0)], sensor=lagging)
    with pytest.raises(ValueError, match="no wall"):
        run_wall_following_batch(fig4.world, robot, "wall:W999", [fig4.start_pose(0, 0)])
