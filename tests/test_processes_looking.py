"""Search || ServoC in the simulator: the landmark found by identity from any heading, then held in view."""

import math

import numpy as np
import pytest

from vgnav.floorplan import load_floor_plan
from vgnav.floorplan.landmarks import extract_landmarks
from vgnav.language import PAPER_DEFINITIONS, parse_definitions, parse_expression
from vgnav.language.runtime import instantiate
from vgnav.processes import LandmarkGeometry, LookingParams, Search, ServoC, Track, features_of
from vgnav.sim.sensors import FIDUCIAL_ABOVE_CAMERA_M
from vgnav.sim.body import run_simulated
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.sim.world import World


@pytest.fixture(scope="module")
def office(robot):
    plan = load_floor_plan("default")
    return World.for_robot(plan, robot, extract_landmarks(plan))


def geometry(robot):
    return LandmarkGeometry(robot, lambda door: robot.camera.height_m + FIDUCIAL_ABOVE_CAMERA_M)


def registry(robot, params):
    def search(s, env):
        return Search(env["door_i"], s, params)
    search.wants_env = True
    return {"Search": search, "ServoC": lambda: ServoC(params, geometry(robot)), "Track": lambda sd, s: Track(sd, s, params)}


def run_init_servo(world, robot, start, params, max_time_s=60.0):
    root = instantiate(parse_expression("InitServo(door:D1)(s)"), registry(robot, params),
                       parse_definitions(PAPER_DEFINITIONS))
    sim = SimulatedRobot(robot, RobotState(*start), tilt_rad=robot.tilt_rad("door_servoing"))
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m)
    run = run_simulated(world, sim, sensor, root, max_time_s=max_time_s)
    return run, sim, sensor


class Hold:
    """A base at rest for ``seconds``: the process that ends a ``Track || ServoC || Hold`` run."""

    def __new__(cls, seconds):
        from vgnav.language.runtime import Process
        from vgnav.interfaces import Status

        class _Hold(Process):
            actuators = frozenset({"base"})

            def start(self, ctx):
                self.t0 = ctx.t_s

            def tick(self, ctx):
                ctx.command("base", (0.0, 0.0))
                return Status.SUCCEEDED if ctx.t_s - self.t0 >= seconds else Status.RUNNING
        return _Hold()


@pytest.mark.parametrize("heading_deg", [90.0, 0.0, -90.0, 180.0])
def test_search_finds_the_door_from_any_heading_and_servo_c_centres_it(office, robot, heading_deg):
    """InitServo finds D1 by turning the pan (and the base where the pan cannot reach); then, with the base at
    rest, ServoC brings the posts' image midpoint to the image centre (eq. 7) and holds it there, where the
    pan's range allows."""
    from vgnav.language.runtime import ParallelNode, SequenceNode

    params = LookingParams.for_robot(robot)
    start = (3.5, 2.5, math.radians(heading_deg))
    init = instantiate(parse_expression("InitServo(door:D1)(s)"), registry(robot, params),
                       parse_definitions(PAPER_DEFINITIONS))
    hold = ParallelNode([Track(None, "s", params), ServoC(params, geometry(robot)), Hold(3.0)])
    sim = SimulatedRobot(robot, RobotState(*start), tilt_rad=robot.tilt_rad("door_servoing"))
    sensor = GeometricSensor(office, robot.camera.intrinsics, robot.camera.max_range_m)
    centres = []
    run = run_simulated(office, sim, sensor, SequenceNode([init, hold]), max_time_s=60.0,
                      on_tick=lambda ctx: centres.append(getattr(features_of(ctx.measurement, "door:D1"), "centre_x",
                                                                 None)))
    assert run.status == "succeeded", run.reason
    assert run.ctx.values["s"].landmark == "door:D1"
    assert run.contacts == 0 and np.allclose(run.trajectory[:, 1:3], [3.5, 2.5])  # the base only turned
    held = centres[-int(3.0 / robot.camera.frame_period_s):]  # the 3 s of the base at rest
    assert all(c is not None for c in held)
    assert all(abs(b) <= abs(a) + 1e-6 for a, b in zip(held, held[1:]))  # the error only shrinks ...
    pan = run.trajectory[-1, 4]
    if abs(pan) > robot.pan.max_rad - 1e-6:  # found at the pan's limit (heading -90: D1 behind, 170 deg round):
        assert abs(held[-1]) > 0.05          # ServoC cannot centre past it with the base at rest
        return
    assert abs(held[-1]) < 1e-3  # ... to the centre (normalized x; half a pixel at f = 500 px)
    found = next(c for c in centres if c is not None)
    assert abs(found) > 10 * abs(held[-1])  # found off centre: ServoC did the centring, not the search's luck


def test_with_a_narrow_pan_the_base_turns_for_the_rest(office, robot):
    params = LookingParams.for_robot(robot)
    import dataclasses
    narrow = dataclasses.replace(params, pan_min_rad=math.radians(-30), pan_max_rad=math.radians(30))
    # pan limits of the simulated head too
    r = dataclasses.replace(robot, pan=dataclasses.replace(robot.pan, min_rad=math.radians(-30), max_rad=math.radians(30)))
    run, sim, _ = run_init_servo(office, r, (3.5, 2.5, math.radians(-90)), narrow)
    assert run.status == "succeeded", run.reason
    assert abs(math.remainder(run.trajectory[-1, 3] - run.trajectory[0, 3], math.tau)) > math.radians(60)


def test_search_gives_up_when_the_door_cannot_be_seen(office, robot):
    params = LookingParams.for_robot(robot, timeout_s=8.0)
    blocked = office.block_door("door:D1")
    # from the corridor's far end, behind the pillar-free wall: D1's posts are out of sight from inside R3
    run, _, _ = run_init_servo(blocked, robot, (17.0, 2.5, 0.0), params, max_time_s=30.0)
    assert run.status == "failed" and run.reason == "features_lost"
    assert 8.0 <= run.time_s <= 9.0


def test_servo_c_holds_the_door_while_the_base_turns(office, robot):
    """ServoC with the features Track refreshes: the base turns on the spot, the door stays centred."""
    from vgnav.language.runtime import ParallelNode, Process
    from vgnav.interfaces import Status

    params = LookingParams.for_robot(robot)

    class Spin(Process):
        actuators = frozenset({"base"})

        def tick(self, ctx):
            ctx.command("base", (0.0, 0.4))
            return Status.SUCCEEDED if ctx.t_s > 4.0 else Status.RUNNING
    root = ParallelNode([Track("door:D1", "s", params), Spin(), ServoC(params, geometry(robot))])
    sim = SimulatedRobot(robot, RobotState(3.5, 2.5, math.radians(90)), tilt_rad=robot.tilt_rad("door_servoing"))
    sensor = GeometricSensor(office, robot.camera.intrinsics, robot.camera.max_range_m)
    centres = []
    run = run_simulated(office, sim, sensor, root, max_time_s=10.0,
                      on_tick=lambda ctx: centres.append(getattr(features_of(ctx.measurement, "door:D1"), "centre_x", None)))
    assert run.status == "succeeded", run.reason
    assert all(c is not None for c in centres) and max(abs(c) for c in centres[30:]) < 0.05
    assert abs(math.remainder(run.trajectory[-1, 3] - run.trajectory[0, 3], math.tau)) > 1.0  # it did turn


def test_servo_c_is_door_servoings_pan_law(robot):
    """On 200 random states (post images, pan, the base's rates and its command this tick) ServoC commands the
    same pan rate as door servoing's Pass while it sees the posts, to 1e-12: one law (eq. 7 through the task
    function)."""
    from vgnav.language.runtime import Context
    from vgnav.interfaces import Proprioception
    from vgnav.strategies.door_servoing import DoorServoing

    params = LookingParams.for_robot(robot)
    post_h = robot.camera.height_m + FIDUCIAL_ABOVE_CAMERA_M
    door = DoorServoing("door:D1", 0.9, post_h, robot)
    servo_c = ServoC(params, geometry(robot))
    rng = np.random.default_rng(7)
    worst, moving = 0.0, 0
    for _ in range(200):
        # posts 1-6 m ahead within the view, 0.25 m above the camera; any pan; base rates within the limits
        Z = rng.uniform(1.0, 6.0, 2)
        x = rng.uniform(-0.5, 0.5, 2)
        y = -FIDUCIAL_ABOVE_CAMERA_M / Z
        xy = np.column_stack([x, y])
        pan = rng.uniform(-1.5, 1.5)
        prop = Proprioception(0.0, 0.0, 0.0, 0.0, pan, rng.uniform(-0.3, 0.3), rng.uniform(-0.8, 0.8), 0.0)
        v_cmd, w_cmd = rng.uniform(-0.4, 0.4), rng.uniform(-1.0, 1.0)
        class Obs:
            def __init__(self, p):
                self.xy = p
        from vgnav.processes.looking import Features
        from vgnav.strategies.door_servoing import DoorSighting

        # Pass's pan while it sees the posts (the base's command this tick fed forward as it will be applied)
        door_rate = door._pass_pan_rate(DoorSighting(Obs(xy[0]), Obs(xy[1]), posts=[xy[0], xy[1]]), prop, v_cmd, w_cmd,
                                        {})

        ctx = Context(t_s=0.0, proprio=prop, values={"s": Features("door:D1", 0.0, float(x.mean()), (Obs(xy[0]), Obs(xy[1])))})
        ctx.commands["base"] = (v_cmd, w_cmd)
        ctx.writer = servo_c
        servo_c.tick(ctx)
        worst = max(worst, abs(ctx.commands["pan"] - door_rate))
        moving += abs(door_rate) > 1e-3
    assert worst < 1e-12 and moving > 150
