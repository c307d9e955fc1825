"""Many episodes of wall following at once: the starts in arrays, the closed loop compiled (issue 15, item 4).

A batch is a Monte Carlo study's inner loop: N starts ``(x, y, theta)`` against one wall of one world, each run
to its end as a single run runs ``FollowWall(wall, side) : Stop(end)`` (:func:`~vgnav.sim.episode.run_task`:
:class:`~vgnav.strategies.wall_following.WallFollowing` in the process loop on a
:class:`~vgnav.sim.body.SimulatedBody` with a :class:`~vgnav.sim.geometric_sensor.GeometricSensor`, the safety
monitor on). It is the same computation, not a second model of it: each tick calls the functions those call,

- the contact log's clearance and the safety monitor's stop and hold (:mod:`vgnav.sim.safety`);
- the sensor's frame for the attended wall: :func:`~vgnav.perception.sight_kernel.visible_wall_part`, its longest run
  clear of the obstacles (:func:`~vgnav.perception.sight_kernel.longest_unoccluded`), its image
  (:func:`~vgnav.perception.sight_kernel.floor_stretch_image`), pixel noise drawn from the episode's own generator and
  the line through the noisy ends (:func:`~vgnav.perception.sight_kernel.line_of_pixels`);
- the strategy's tick, :func:`~vgnav.strategies.wall_following_kernel.wall_following_tick`, on fresh copies of
  the strategy's records;
- the robot's limited step :func:`~vgnav.sim.robot.base_step` and its odometry,

so one episode of a batch equals one single run (``tests/test_batch.py``: 100 starts, noise on, to 1e-9).
Episode ``i`` draws its noise from ``numpy.random.default_rng(episode_seed(seed, i))``; the single run made with
that seed (:func:`~vgnav.sim.sensors.make_sensor`) draws the same numbers in the same order. The batch
takes a sensor without latency or dropped frames (those are the single path's).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.interfaces import Reason, Status
from vgnav.sim.batch_kernel import OUTCOME, SCENE, TIMEOUT, TOO_CLOSE, episode
from vgnav.sim.robot import limits_of
from vgnav.sim.run_errors import NO_RUN_ERRORS
from vgnav.sim.wheels import encoders_at
from vgnav.sim.world import sills_of
from vgnav.interfaces.motion import PROPRIOCEPTION
from vgnav.strategies import wall_records
from vgnav.strategies.wall_records import LINE, REASON_OF, STATUS_OF, STEP, new_state

__all__ = ["BatchResult", "episode_seed", "run_wall_following_batch"]

def episode_seed(seed: int, episode: int) -> list[int]:
    """The seed of episode ``episode``'s noise generator in a batch seeded ``seed``."""
    return [int(seed), int(episode)]


@dataclass
class BatchResult:
    """Per episode (N,): ``status`` (``succeeded``/``failed``), ``reason`` (None or the failure's), ``steps``
    (control ticks that commanded the robot), the final pose ``(x, y, theta)``, ``travel_m``, the disc's smallest
    clearance and its contacts; ``trajectories`` (with ``record``) the rows ``[t, x, y, theta, pan]`` of each,
    as :class:`~vgnav.sim.episode.Episode` records them."""

    status: list
    reason: list
    steps: np.ndarray
    final_pose: np.ndarray
    travel_m: np.ndarray
    min_clearance_m: np.ndarray
    contacts: np.ndarray
    trajectories: list | None = None

    @property
    def robot_steps(self) -> int:
        """Robot-steps simulated: ticks over all episodes (each a sensor frame, a strategy tick and a move)."""
        return int(np.sum(self.steps))

    @property
    def succeeded(self) -> np.ndarray:
        return np.array([s is Status.SUCCEEDED for s in self.status])


def run_wall_following_batch(world, robot, wall_id: str, starts, params=None, noise_px: float = 0.0, seed: int = 0,
                             max_time_s: float = 180.0, record: bool = False, sensor=None,
                             first_episode: int = 0, errors=None) -> BatchResult:
    """Follow ``wall_id`` of ``world`` from each start ``(x, y, theta_rad)`` (N, 3), as N single runs would
    (module docstring). ``params``: the strategy's (default the robot's); ``noise_px``: the pixel noise's sigma;
    ``sensor``: a :class:`~vgnav.sim.geometric_sensor.GeometricSensor` whose geometry to use (default the robot's, as
    :func:`~vgnav.sim.sensors.make_sensor` makes it); ``record``: keep each trajectory; ``first_episode``: the
    index of the first start among a study's episodes (its noise seed, :func:`episode_seed`), for a study run in
    chunks; ``errors``: the episodes' :class:`~vgnav.sim.run_errors.RunErrors`, one per start (default none): their
    wheels and the true camera's offsets and intrinsics (the batch takes the exact proximity: no sonar)."""
    from vgnav.sim.geometric_sensor import GeometricSensor, check_noise
    from vgnav.strategies.wall_following import WallFollowing, WallFollowingParams

    check_noise(noise_px, seed)
    starts = np.asarray(starts, float).reshape(-1, 3)
    sensor = sensor or GeometricSensor.for_robot(world, robot, noise_px, seed)
    if sensor.noise.latency_frames or sensor.noise.drop_probability:
        raise ValueError("the batch takes a sensor without latency or dropped frames")
    strategy = WallFollowing(wall_id, robot, params or WallFollowingParams.for_robot(robot))
    scene = _scene(world, robot, wall_id, sensor, strategy.tilt_rad, max_time_s)
    scratch = (wall_records.record(LINE), wall_records.record(PROPRIOCEPTION), wall_records.record(STEP))
    n = len(starts)
    outcomes = np.zeros(n, OUTCOME).view(np.recarray)
    trajectories = [] if record else None
    plan = strategy.search_plan
    errors = [NO_RUN_ERRORS] * n if errors is None else list(errors)
    sills = sills_of(world)
    if len(errors) != n or any(e.model.proximity != "exact" for e in errors):
        raise ValueError("the batch takes one RunErrors per start, with the exact proximity")
    for i, start in enumerate(starts):
        rows = np.empty((scene.max_ticks + 2, 5)) if record else np.empty((0, 5))
        rng = np.random.default_rng(episode_seed(seed, first_episode + i))
        records = (strategy.constants, new_state(), plan.state.copy(), plan.params_record)
        episode(records, _true_camera(scene, errors[i], sensor.intrinsics), world.obstacle_edges,
                world.boundary_edges, tuple(float(v) for v in start), float(noise_px), rng, rows, scratch,
                outcomes[i], _wheels(errors[i], robot, start, sills))
        if record:
            trajectories.append(rows[:outcomes[i].rows].copy())
    status = [STATUS_OF[c] for c in outcomes.status]
    extra = {TIMEOUT: Reason.TIMEOUT, TOO_CLOSE: Reason.TOO_CLOSE}
    reasons = [extra[c] if c in extra else REASON_OF[c] for c in outcomes.reason]
    final = np.column_stack([outcomes.x_m, outcomes.y_m, outcomes.theta_rad])
    return BatchResult(status, reasons, outcomes.steps.copy(), final, outcomes.travel_m.copy(),
                       outcomes.min_clearance_m.copy(), outcomes.contacts.copy(), trajectories)


def _wheels(errors, robot, start, sills) -> tuple:
    """An episode's wheels as :func:`~vgnav.sim.robot_kernel.base_step` takes them (the single run's,
    :class:`~vgnav.sim.robot.SimulatedRobot`): the motion record, the encoders at ``start``, the world's ``sills``,
    the generators."""
    enc = encoders_at(start)
    if errors.is_none:  # the ideal wheels draw nothing: one record and one set of generators serve every episode
        if _IDEAL.get("base") != robot.base:
            _IDEAL.update(base=robot.base, record=errors.motion_record(robot.base),
                          generators=tuple(errors.generator(s) for s in ("wheel_right", "wheel_left", "sills")))
        return (_IDEAL["record"], enc, sills, *_IDEAL["generators"])
    return (errors.motion_record(robot.base), enc, sills,
            *(errors.generator(s) for s in ("wheel_right", "wheel_left", "sills")))


_IDEAL: dict = {}  # the ideal wheels' record and (never drawn from) generators, for the last base asked


def _true_camera(scene, errors, K):
    """``scene`` with the true camera of an episode whose calibration errs by ``errors`` (its tilt, height and pan
    zero, its intrinsics ``K`` erring: :meth:`~vgnav.sim.run_errors.RunErrors.true_intrinsics`)."""
    if errors.is_none:
        return scene
    sc = scene.copy()
    T = errors.true_intrinsics(K)
    sc.bounds, sc.fx_px, sc.fy_px, sc.cx_px, sc.cy_px = T.normalized_bounds, T.fx_px, T.fy_px, T.cx_px, T.cy_px
    sc.tilt_rad = float(scene.tilt_rad) + errors.tilt_rad
    sc.offset_m = [scene.offset_m[0], scene.offset_m[1], scene.offset_m[2] + errors.height_m]
    sc.pan_offset_rad = errors.pan_rad
    return sc


def _scene(world, robot, wall_id: str, sensor, tilt_rad: float, max_time_s: float):
    """The :data:`~vgnav.sim.batch_kernel.SCENE` record of ``wall_id`` in ``world`` seen by ``sensor`` at
    ``tilt_rad``, for ``robot`` and ``max_time_s``."""
    k = next((i for i, wall in enumerate(world.walls) if wall.id == wall_id), None)
    if k is None:
        raise ValueError(f"no wall {wall_id!r} in the world")
    wall, K, sc = world.walls[k], sensor.intrinsics, wall_records.record(SCENE)
    sc.wall_start, sc.wall_end, sc.wall_length_m = world.wall_starts[k, :2], world.wall_ends[k, :2], \
        world.wall_lengths[k]
    sc.wall_direction, sc.wall_inset = wall.direction, sensor.wall_inset_m * wall.normal
    sc.bounds, sc.fx_px, sc.fy_px, sc.cx_px, sc.cy_px = K.normalized_bounds, K.fx_px, K.fy_px, K.cx_px, K.cy_px
    sc.max_range_m, sc.occlusion_step_m, sc.refine_tol_m = sensor.max_range_m, sensor.occlusion_step_m, \
        sensor.refine_tol_m
    sc.tilt_rad, sc.offset_m, sc.radius_m = tilt_rad, [float(v) for v in robot.camera.offset_m], robot.base.radius_m
    sc.limits, sc.frame_period_s = limits_of(robot), robot.camera.frame_period_s
    sc.max_ticks = int(round(max_time_s / sc.frame_period_s))
    sc.safety_margin_m = robot.base.safety_margin_m
    return sc
