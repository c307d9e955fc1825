"""Wall following in closed loop on the paper's Fig. 4 set-up (a coarse grid; the full one is in benchmarks/)."""

import dataclasses
import math

import numpy as np
import pytest

from vgnav.sim.experiments import wall_following_run
from vgnav.sim.faults import Blackout
from vgnav.sim.scenarios import wall_scenario
from vgnav.strategies import WallFollowing
from vgnav.strategies.wall_following import desired_wall_line


@pytest.fixture(scope="module")
def scenario():
    return wall_scenario()


def run(scenario, robot, heading_deg, offset_m, noise_px=0.0, seed=0, fault=None):
    r = wall_following_run(robot, heading_deg, offset_m, noise_px=noise_px, seed=seed, fault=fault,
                           max_time_s=120.0, scenario=scenario)
    return r.episode, r.metrics


GRID = [(h, o) for h in (-120, -90, -30, 0) for o in (-1.0, 1.0)] + [(-60, 0.0)]
NOISE_SEED = 1  # one seed for every start: the noise is not chosen per case


@pytest.mark.parametrize("noise_px", [0.0, 1.0])
@pytest.mark.parametrize("heading_deg, offset_m", GRID)
def test_converges_follows_and_stops_before_the_end(scenario, robot, heading_deg, offset_m, noise_px):
    ep, m = run(scenario, robot, heading_deg, offset_m, noise_px, seed=NOISE_SEED)
    assert ep.status == "succeeded", ep.reason
    assert m["converged_after_m"] is not None and m["converged_after_m"] <= 6.0
    assert m["max_lateral_error_after_m"] < 0.02
    assert m["max_heading_error_after_deg"] < 1.0
    assert any(i.get("wall_end_detected") for i in ep.infos)
    assert abs(m["stop_error_m"]) < 0.1  # stopped within 0.1 m of x = 12 - 1
    assert ep.contacts == 0 and ep.min_clearance_m > 0
    # never backwards
    assert ep.commands[:, 0].min() >= 0.0


@pytest.mark.parametrize("heading_deg, offset_m", [(30, 0.5), (120, -0.5), (0, 1.0)])
def test_wall_on_the_left(robot, heading_deg, offset_m):
    """The mirror image: the wall on the robot's left, headings mirrored."""
    sc = wall_scenario(side="left")
    ep, m = run(sc, robot, heading_deg, offset_m, noise_px=1.0, seed=4)
    assert ep.status == "succeeded", ep.reason
    assert m["converged_after_m"] is not None and m["converged_after_m"] <= 6.0
    assert m["max_lateral_error_after_m"] < 0.02 and m["max_heading_error_after_deg"] < 1.0
    assert abs(m["stop_error_m"]) < 0.1 and ep.contacts == 0


def test_stop_point_already_passed_is_a_failure(scenario, robot):
    """Asked to stop 5 m before the end, the robot sees the end only about 3 m ahead: it says so."""
    r = wall_following_run(robot, 0.0, 0.0, stop_before_m=5.0, scenario=scenario)
    assert r.episode.status == "failed" and r.episode.reason == "stop_point_passed"


def test_a_stop_point_just_passed_is_backed_up_to(scenario, robot):
    """Asked to stop 3.5 m before the end, the robot sees the end about 3 m ahead, already past the stop point:
    it stops and backs up along the line to it (within 0.1 m), touching nothing."""
    r = wall_following_run(robot, 0.0, 0.0, stop_before_m=3.5, scenario=scenario)
    assert r.episode.status == "succeeded", r.episode.reason
    assert abs(r.metrics["stop_error_m"]) < 0.1
    assert r.episode.commands[:, 0].min() < 0.0 and r.episode.contacts == 0


def test_room_speed_lets_the_robot_turn_parallel_before_it_nears_the_wall(scenario, robot):
    """0.45 m from a right wall (0.2 m of room beyond the 0.25 m clearance, less the 0.05 m buffer), heading
    60 deg towards it and turning at 1 rad/s, the robot closes (v / w)(1 - cos 60) = v / 2 on the wall: at most
    0.3 m/s; at the clearance it turns in place; heading away, or parallel, it is not slowed."""
    st = WallFollowing(scenario.wall_id, robot)
    d = st.params.distance_m
    toward = -math.radians(60.0)  # a right wall: negative heading errors turn towards it
    assert st.room_speed(1.0, 1.0, 0.45 - d, toward) == pytest.approx(0.15 / 0.5)
    assert st.room_speed(0.3, 1.0, robot.base.clearance_m - d, toward) == 0.0
    assert st.room_speed(0.3, 1.0, 0.3 - d, math.radians(60.0)) == 0.3
    assert st.room_speed(0.3, 0.0, 0.3 - d, 0.0) == 0.3
    # in a 0.8 m corridor, heading away from the wall towards its other side is capped too (0.3 m off it: stop)
    corridor = WallFollowing(scenario.wall_id, robot, dataclasses.replace(st.params, across_m=0.8))
    assert corridor.room_speed(0.3, 1.0, 0.5 - d, math.radians(60.0)) == pytest.approx(0.0, abs=1e-9)
    assert corridor.room_speed(1.0, 1.0, 0.3 - d, math.radians(60.0)) == pytest.approx(0.2 / 0.5)


def test_range_cut_is_not_the_end(robot):
    """Far from the wall the visible line is short because the range cuts it: the end is declared only once
    the wall's real end (x = 12) is within range."""
    sc = wall_scenario(distance_m=4.7)
    r = wall_following_run(robot, 0.0, 0.0, distance_m=4.7, scenario=sc)
    ep = r.episode
    first = next(i for i, info in enumerate(ep.infos) if info.get("wall_end_detected"))
    x, y = ep.trajectory[first, 1:3]
    assert math.hypot(12.0 - x, -4.7 - y) <= robot.camera.max_range_m
    assert ep.status == "succeeded" and abs(r.metrics["stop_error_m"]) < 0.1


def test_desired_line_is_the_projection_from_the_desired_pose(robot):
    """s_d is computed, not typed: it moves with the distance and the tilt."""
    from vgnav.strategies import WallFollowingParams

    near = desired_wall_line(robot, WallFollowingParams.for_robot(robot, distance_m=1.0))
    far = desired_wall_line(robot, WallFollowingParams.for_robot(robot, distance_m=2.0))
    assert near != far
    # the line passes through the image of the wall point straight abeam... projected by hand:
    from vgnav.platform.frames import base_R_camera

    tilt = robot.tilt_rad("wall_following")
    P = base_R_camera(0.0, tilt).T @ (np.array([4.0, -1.5, 0.0]) - robot.camera.offset_m)
    rho, theta = desired_wall_line(robot, WallFollowingParams.for_robot(robot, distance_m=1.5))
    x, y = P[:2] / P[2]
    assert x * math.cos(theta) + y * math.sin(theta) == pytest.approx(rho, abs=1e-12)


def test_speed_schedule(robot, scenario):
    st = WallFollowing(scenario.wall_id, robot)
    v = st.params.speed_m_s
    assert st.speed(math.radians(30)) == v
    assert st.speed(math.radians(67.5)) == pytest.approx(v / 2)
    assert st.speed(math.radians(90)) == 0.0 and st.speed(math.radians(150)) == 0.0


def test_never_ends_at_the_walls_start(scenario, robot):
    """Facing back towards the wall's start (x = 0), the robot turns round and stops at the far end."""
    ep, m = run(scenario, robot, -170 + 50, 0.5)  # heading -120 deg: looking back along the wall
    assert ep.status == "succeeded"
    assert m["stop_x_m"] > 10.5


def test_line_lost_for_good_is_a_failure(scenario, robot):
    ep, _ = run(scenario, robot, 0.0, 0.5, fault=lambda sensor: Blackout(sensor, 5.0))
    assert ep.status == "failed" and ep.reason == "features_lost"
    assert any(i.get("phase") == "search" for i in ep.infos)  # it searched before giving up
    assert ep.trajectory[-1, 1] < 6.0  # it stopped instead of driving on blind


def test_wall_out_of_range_is_a_failure(scenario, robot):
    myopic = dataclasses.replace(robot, camera=dataclasses.replace(robot.camera, max_range_m=1.0))
    ep, _ = run(scenario, myopic, 0.0, 1.0)
    assert ep.status == "failed" and ep.reason == "features_lost"


def test_latency_and_dropped_frames(scenario, robot):
    """Three frames of latency and 30 % dropped frames: frames are read with their capture-time pan."""
    from vgnav.sim.geometric_sensor import GeometricSensor, SensorNoise

    def faulty(_):
        return GeometricSensor(scenario.world, robot.camera.intrinsics, robot.camera.max_range_m,
                               SensorNoise(pixel_sigma_px=1.0, latency_frames=3, drop_probability=0.3),
                               np.random.default_rng(11))

    ep, m = run(scenario, robot, -90.0, 1.0, fault=faulty)
    assert ep.status == "succeeded", ep.reason
    assert m["max_lateral_error_after_m"] < 0.02 and m["max_heading_error_after_deg"] < 1.0
    assert abs(m["stop_error_m"]) < 0.1 and ep.contacts == 0


@pytest.mark.parametrize("heading_deg", [0.0, 150.0, -150.0])
def test_from_far_off_the_line_it_heads_for_it_at_most_50_deg(robot, heading_deg):
    """2.5 m farther from the wall than desired, even facing away: the lateral law saturates, so the robot
    turns to head for the line no steeper than the approach angle (plus the turn's transient), rather
    than facing the wall, and it converges and stops as usual."""
    sc = wall_scenario(length_m=16.0)
    ep, m = run(sc, robot, heading_deg, 2.5, noise_px=1.0, seed=7)
    assert ep.status == "succeeded", ep.reason
    assert m["converged_after_m"] is not None and m["max_lateral_error_after_m"] < 0.03
    assert abs(m["stop_error_m"]) < 0.1 and ep.contacts == 0
    # the heading (from the travel direction, +x) while it drives at a third of its speed or more: the speed
    # falls to 0 at 45 deg from the approach heading (-50 deg), so it never drives facing the wall (-90)
    moving = ep.commands[1:, 0] >= 0.1
    heading = np.degrees(np.remainder(ep.trajectory[1:len(ep.commands)][moving, 3] + np.pi, 2 * np.pi) - np.pi)
    assert heading.min() > -85.0 and heading.max() < 30.0  # (its pose estimate is a few degrees off with noise)
    assert np.percentile(heading, 5) < -40.0  # and it did head for the line, not creep along


def _line_from_pose(st, y_e, psi_e):
    """The virtual-camera line (rho, theta) of the wall seen from lateral / heading errors (y_e, psi_e)."""
    from vgnav.platform.floor import image_line_of_floor_line
    from vgnav.strategies.wall_following import wall_line_in_base
    from vgnav.vision.lines import nearest_line_representation

    a, b = wall_line_in_base(y_e, psi_e, st.params.distance_m, st.params.side)
    return np.array(nearest_line_representation(*image_line_of_floor_line(a, b, 0.0, st.tilt_rad, st.offset_m), *st.s_d))


@pytest.mark.parametrize("side", ["right", "left"])
def test_error_jacobian_is_the_finite_difference_of_the_projection(robot, side):
    """M = L(s_d) [T_lat, J_w] (analytic, from the line's interaction matrix) against central differences."""
    from vgnav.strategies import WallFollowingParams

    st = WallFollowing("w", robot, WallFollowingParams.for_robot(robot, side=side))
    h = 1e-6
    M_fd = np.column_stack([(_line_from_pose(st, h, 0) - _line_from_pose(st, -h, 0)) / (2 * h),
                            (_line_from_pose(st, 0, h) - _line_from_pose(st, 0, -h)) / (2 * h)])
    np.testing.assert_allclose(st.error_jacobian(), M_fd, atol=1e-7)


@pytest.mark.parametrize("side", ["right", "left"])
def test_task_law_is_the_designed_feedback_near_the_goal(robot, side):
    """w(y_e, psi_e) from the task function, differentiated at the goal: -k_y and -k_psi, the critically damped
    design (k_y = sigma a^2 v, k_psi = 2 a v); the law is 0 at the goal."""
    from vgnav.strategies import WallFollowingParams

    st = WallFollowing("w", robot, WallFollowingParams.for_robot(robot, side=side))
    a, v = st.params.spatial_rate_per_m, st.params.speed_m_s
    sigma = 1.0 if side == "right" else -1.0

    def w(y, psi):
        return float(st.image_law(_line_from_pose(st, y, psi), v).u[0])

    h = 1e-4
    assert abs(w(0, 0)) < 1e-12
    assert (w(h, 0) - w(-h, 0)) / (2 * h) == pytest.approx(-sigma * a**2 * v, rel=1e-5)
    assert (w(0, h) - w(0, -h)) / (2 * h) == pytest.approx(-2 * a * v, rel=1e-5)
    # a gentler rate a gives a gentler law: the design follows the configuration
    slow = WallFollowing("w", robot, WallFollowingParams.for_robot(robot, side=side, spatial_rate_per_m=a / 2))
    assert (float(slow.image_law(_line_from_pose(slow, h, 0), v).u[0]) - float(slow.image_law(_line_from_pose(slow, -h, 0), v).u[0])) / (2 * h) == pytest.approx(-sigma * a**2 * v / 4, rel=1e-5)


@pytest.mark.parametrize("side", ["right", "left"])
def test_the_paper_law_is_eq6_on_rho_alone(robot, side):
    """law="paper": w = -k_p (rho - rho_d), whatever theta is, k_p the designed law's rho gain unless given;
    the compiled tick's law gives the same numbers."""
    from vgnav.strategies import wall_following_kernel as kernel
    from vgnav.strategies.wall_following import WallFollowingParams

    designed = WallFollowing("w", robot, WallFollowingParams.for_robot(robot, side=side))
    lam, C = designed.task.gain(0.0), designed.C[0]
    k_p = lam * C[0] / float(C @ designed.desired_interaction_matrix() @ designed.J_vw[:, 1])
    rng = np.random.default_rng(5)
    for gain, want_k in ((None, k_p), (0.25, math.copysign(0.25, k_p))):
        st = WallFollowing("w", robot, WallFollowingParams.for_robot(robot, side=side, law="paper",
                                                                     paper_gain_per_s=gain))
        for _ in range(50):
            s = st.s_d + rng.normal(0, [0.05, 0.3])
            w = float(st.image_law(s, 0.0).u[0])
            assert w == pytest.approx(-want_k * (s[0] - st.s_d[0]), rel=1e-9, abs=1e-12)
            assert kernel.image_law(st.constants, float(s[0]), float(s[1]), 0.0)[0] == pytest.approx(w, rel=1e-12)
    with pytest.raises(ValueError, match="law must be"):
        WallFollowingParams.for_robot(robot, law="ideal")


def test_the_paper_law_converges_slower_than_the_designed_one(robot):
    """From the Fig. 4 start at heading 0, 1 m inside the line: the designed law settles within 2 cm / 1 deg in
    under 6 m; the paper's rho-only law is still far off at the stop point (its slow mode decays by e every
    13 m or so, the module's docstring)."""
    designed = wall_following_run(robot, 0.0, -1.0).metrics
    paper = wall_following_run(robot, 0.0, -1.0, law="paper").metrics
    assert designed["converged_after_m"] is not None and designed["converged_after_m"] < 6.0
    assert paper["converged_after_m"] is None and abs(paper["final_lateral_error_m"]) > 0.2


def test_positivity_holds_on_every_image_law_tick_of_the_figure4_runs(robot):
    """C L(s) J_w > 0 (L at the current line) on every tick driven by the image law, along the four Fig. 4 runs;
    each run drives most of its way on the image law and reports its metres per mode."""
    from vgnav.cli import FIGURE4_STARTS

    for h, o in FIGURE4_STARTS:
        r = wall_following_run(robot, h, o)
        image = [i for i in r.episode.infos if i.get("mode") == "image"]
        assert len(image) > 300
        assert all(i["positive"] and i["CLJ"] > 0 for i in image)
        modes = r.metrics["mode_distance_m"]
        assert modes["image"] > 5.5 and sum(modes.values()) == pytest.approx(r.metrics["travel_m"], rel=1e-9)


@pytest.mark.parametrize("side", ["right", "left"])
def test_the_compiled_tick_law_is_the_servo_task(robot, side):
    """The tick's law (wall_following_tick.image_law, compiled) gives ServoTask's command: ``w``, the task
    error, ``C L(s) J_w`` and the positivity, on lines far from and near the desired one, both sides; and the
    compiled relative pose agrees with the back-projection of the platform's floor functions."""
    from vgnav.platform.floor import floor_line_from_image_line, floor_points_from_image
    from vgnav.strategies import wall_following_kernel as kernel
    from vgnav.strategies.wall_following import WallFollowingParams

    st = WallFollowing("w", robot, WallFollowingParams.for_robot(robot, side=side))
    rng = np.random.default_rng(11)
    seen_negative = False
    for _ in range(300):
        s = st.s_d + rng.normal(0, [0.2, 0.6])
        v = float(rng.uniform(0.0, 0.3))
        want = st.image_law(s, v)
        w, e, clj, positive = kernel.image_law(st.constants, float(s[0]), float(s[1]), v)
        assert w == pytest.approx(float(want.u[0]), rel=1e-12, abs=1e-12)
        assert e == pytest.approx(float(want.task_error[0]), rel=1e-12, abs=1e-12)
        assert clj == pytest.approx(float(want.CLJ[0, 0]), rel=1e-12, abs=1e-12) and positive == want.positive
        seen_negative |= not positive
    assert seen_negative  # the positivity test is exercised both ways
    for _ in range(100):
        y, psi = rng.uniform(-0.2, 1.0), rng.uniform(-0.6, 0.6)
        pan = -psi + rng.uniform(-0.3, 0.3)  # looking along the wall, as the strategy does
        a, b = wall_line_in_base_pts(st, y, psi)
        xy = np.array([_project(st, a, pan), _project(st, b, pan)])
        rho, theta = _line_through(xy)
        got = st.relative_pose(_Obs(rho, theta, xy), pan)
        assert got is not None, (y, psi, pan, xy)
        n, c = floor_line_from_image_line(rho, theta, pan, st.tilt_rad, st.offset_m)
        q = floor_points_from_image(xy, pan, st.tilt_rad, st.offset_m)
        assert abs(abs(c) - (st.params.distance_m + got[0])) < 1e-9 and got[0] == pytest.approx(y, abs=1e-9)
        assert got[1] == pytest.approx(psi, abs=1e-9)
        assert {tuple(np.round(p, 9)) for p in got[2]} == {tuple(np.round(p, 9)) for p in q}


class _Obs:
    def __init__(self, rho, theta, xy):
        self.rho, self.theta, self.ends_xy = rho, theta, xy


def wall_line_in_base_pts(st, y, psi):
    from vgnav.strategies.wall_following import wall_line_in_base

    a, b = wall_line_in_base(y, psi, st.params.distance_m, st.params.side)
    return a + 0.5 * (b - a), a + 0.9 * (b - a)


def _project(st, p, pan):
    from vgnav.platform.floor import image_of_floor_points

    P = image_of_floor_points([p], pan, st.tilt_rad, st.offset_m)[0]
    return P[:2] / P[2]


def _line_through(xy):
    from vgnav.vision.lines import line_through_image_points

    return line_through_image_points(xy[0], xy[1])


def test_the_compiled_tick_is_the_plain_tick(robot, monkeypatch):
    """The compiled tick (wall_following_kernel) and the plain one (wall_following_tick, run from Python on the same
    records) give the same state, search plan and step, tick by tick, over a Fig. 4 run with pixel noise through
    every mode (search, image, pose, odometry, the finish)."""
    from vgnav.sim.experiments import wall_following_run
    from vgnav.sim.faults import Blackout
    from vgnav.strategies import wall_following as wf
    from vgnav.strategies import wall_following_tick as plain

    compiled_tick, compared, kinds = wf.kernel.wall_following_tick, [], set()

    def both(P, S, plan, search, pro, cap, line, pending, out):
        S2, plan2, out2 = S.copy(), plan.copy(), out.copy()
        compiled_tick(P, S, plan, search, pro, cap, line, pending, out)
        plain.wall_following_tick(P, S2, plan2, search, pro, cap, line, pending, out2)
        for name in S.dtype.names:
            assert S2[name] == pytest.approx(S[name], rel=1e-12, abs=1e-12, nan_ok=True), name
        for name in out.dtype.names:
            assert out2[name] == pytest.approx(out[name], rel=1e-12, abs=1e-12, nan_ok=True), name
        assert np.allclose(plan2.setpoints, plan.setpoints) and plan2.k == plan.k
        compared.append(1)
        kinds.add(int(out.kind))

    monkeypatch.setattr(wf.kernel, "wall_following_tick", both)
    r = wall_following_run(robot, -120.0, 0.5, noise_px=1.0, seed=3)
    # every tick once, and the one in which FollowWall hands over to Stop twice (the sequence starts Stop in it)
    assert r.episode.status == "succeeded" and len(compared) == r.episode.steps + 2
    dark = wall_following_run(robot, -30.0, 1.0, fault=lambda camera: Blackout(camera, 10.0))  # coast, then search
    assert dark.episode.status == "failed" and dark.episode.reason == "features_lost"
    assert kinds == {0, 1, 2, 3}  # following, finishing, coasting and search ticks compared
