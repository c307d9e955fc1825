"""Closed-loop IBVS of a free-flying 6-DOF camera (the paper's section 2 core).

The camera looks at static 3-D points; each control period it measures
their images (true depths), asks a :class:`~vgnav.servo.ServoTask` for the
screw ``T`` and moves with it held constant for ``dt`` (zero-order hold,
integrated exactly: ``wTc <- wTc exp(dt [T]^)``). The run ends in success
when ``|e| <= tol_ratio |e_0|``, or in a failure with a reason: a point
left the image (``features_lost``), the error stopped decreasing
(``not_converging``), the task became singular (``singular``) or the step
budget ran out (``timeout``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vgnav.errors import UnderconstrainedTaskError
from vgnav.geometry.se3 import rot_x, rot_y, rot_z, se3_inverse, transform_points
from vgnav.servo.gain import AdaptiveGain
from vgnav.servo.task import ServoTask
from vgnav.interfaces import Status
from vgnav.vision.camera import CameraIntrinsics, project_points
from vgnav.vision.features import PointFeature, PointFeatures

__all__ = [
    "check_ibvs_setup",
    "square_target",
    "desired_pose_facing",
    "perturbed_pose",
    "StartOffset",
    "sample_start_offsets",
    "point_features",
    "FreeCameraRun",
    "run_free_camera_ibvs",
    "largest_gain",
    "free_camera_summary",
]


def square_target(side_m: float = 0.3) -> np.ndarray:
    """Four coplanar points (4, 3): a square of side ``side_m`` in the plane z = 0, centred on the origin."""
    h = side_m / 2.0
    return np.array([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]])


def desired_pose_facing(depth_m: float = 1.0) -> np.ndarray:
    """``wTc``: the camera on the target's z axis at ``depth_m``, optical axis along +z (parallel views)."""
    T = np.eye(4)
    T[2, 3] = -depth_m
    return T


@dataclass(frozen=True)
class StartOffset:
    """A start pose relative to the desired one, in the desired camera frame.

    ``tx_m, ty_m``: sideways; ``dz_m``: change of depth (positive: farther
    from the target); ``rx, ry, rz``: rotation of the camera about its own
    centre, ``R = Rz(rz) Ry(ry) Rx(rx)`` (rz about the optical axis).
    """

    tx_m: float
    ty_m: float
    dz_m: float
    rx_rad: float
    ry_rad: float
    rz_rad: float

    def as_list(self) -> list[float]:
        """``[tx, ty, dz (m), rx, ry, rz (deg)]``."""
        return [self.tx_m, self.ty_m, self.dz_m, *(math.degrees(a) for a in (self.rx_rad, self.ry_rad, self.rz_rad))]


def perturbed_pose(wTc_desired: np.ndarray, offset: StartOffset) -> np.ndarray:
    """``wTc = wTc_d [[Rz Ry Rx, (tx, ty, -dz)], [0, 1]]``."""
    d = np.eye(4)
    d[:3, :3] = rot_z(offset.rz_rad) @ rot_y(offset.ry_rad) @ rot_x(offset.rx_rad)
    d[:3, 3] = [offset.tx_m, offset.ty_m, -offset.dz_m]
    return wTc_desired @ d


def point_features(wTc: np.ndarray, points_world: np.ndarray, intrinsics: CameraIntrinsics):
    """The projection of the points seen from ``wTc`` and their features (true depths): a list of one
    :class:`~vgnav.vision.features.PointFeatures`, the N points as a task takes them."""
    P = transform_points(se3_inverse(wTc), points_world)
    proj = project_points(P, intrinsics)
    return proj, [PointFeatures(proj.xy, proj.depth_m)]


def sample_start_offsets(
    rng: np.random.Generator,
    n: int,
    intrinsics: CameraIntrinsics,
    points_world: np.ndarray,
    wTc_desired: np.ndarray,
    translation_m: float = 0.25,
    depth_m: tuple[float, float] = (-0.5, 0.3),
    tilt_deg: float = 20.0,
    roll_deg: float = 90.0,
    margin_px: float = 20.0,
    max_draws: int = 100000,
) -> list[StartOffset]:
    """Draw ``n`` start offsets uniformly in the ranges, keeping those with every point in the image.

    Ranges: ``tx, ty`` in ``+-translation_m``, ``dz`` in ``depth_m``, ``rx, ry``
    in ``+-tilt_deg``, ``rz`` (about the optical axis) in ``+-roll_deg``.
    Draws whose points do not all start at least ``margin_px`` inside the
    image are rejected (a servo task needs its features in view). The
    rejection biases the accepted starts: close starts (large negative
    ``dz``) combined with large sideways or tilt offsets put the target out
    of view, so they are rarer than the uniform ranges suggest (with the
    defaults about 2 in 3 draws are rejected).
    """
    out: list[StartOffset] = []
    for _ in range(max_draws):
        if len(out) == n:
            break
        tx, ty = rng.uniform(-translation_m, translation_m, 2)
        dz = rng.uniform(*depth_m)
        rx, ry = np.radians(rng.uniform(-tilt_deg, tilt_deg, 2))
        rz = math.radians(rng.uniform(-roll_deg, roll_deg))
        off = StartOffset(float(tx), float(ty), float(dz), float(rx), float(ry), float(rz))
        proj, _ = point_features(perturbed_pose(wTc_desired, off), points_world, intrinsics)
        if np.all(intrinsics.in_image(proj.xy, margin_px) & proj.in_front):
            out.append(off)
    return out


@dataclass
class FreeCameraRun:
    """The record of one closed-loop run.

    ``error_norms`` (K+1,): ``|s - s_d|`` at each measurement (NaN once a
    point is behind the camera); ``image_xy``
    (K+1, N, 2): normalized image points; ``screws`` (K, 6): commands;
    ``poses`` (K+1, 4, 4): ``wTc``; ``gains`` (K,).
    """

    status: Status
    reason: str | None
    dt_s: float
    error_norms: np.ndarray
    image_xy: np.ndarray
    screws: np.ndarray
    poses: np.ndarray
    gains: np.ndarray
    desired_xy: np.ndarray
    min_margin_px: float = field(default=float("nan"))  # closest approach of a point to the border

    @property
    def steps(self) -> int:
        return len(self.screws)

    @property
    def time_s(self) -> float:
        return self.steps * self.dt_s

    @property
    def succeeded(self) -> bool:
        return self.status == Status.SUCCEEDED

    def error_ratios(self) -> np.ndarray:
        """Per-step ratios ``|e_{k+1}| / |e_k|``."""
        return self.error_norms[1:] / self.error_norms[:-1]


MAX_STEPS = 1_000_000  # a run's step budget at most: a diverging task stops within minutes, not never


def check_ibvs_setup(side_m: float, depth_m: float, intrinsics: CameraIntrinsics, max_steps: int = 3000,
                     dt_s: float | None = None, lambda_max_per_s: float | None = None) -> None:
    """The 4-point IBVS set-up's values: the square's side and the desired depth 0 to 100 m with the square
    in the image from the desired pose, at least one step, and (given the control period ``dt_s`` and the
    largest gain) ``lambda dt < 1``, beyond which the discrete loop overshoots. An
    :class:`~vgnav.errors.ArgumentError` names the value at fault (``side_m``, ``depth_m``, ``max_steps``,
    ``gain``)."""
    from vgnav.errors import ArgumentError

    for name, value in (("side_m", side_m), ("depth_m", depth_m)):
        if not 0 < value <= 100:
            raise ArgumentError(f"must be between 0 and 100 m, got {value:g}", name)
    if not 1 <= max_steps <= MAX_STEPS:
        raise ArgumentError(f"must be between 1 and {MAX_STEPS}, got {max_steps}", "max_steps")
    proj, _ = point_features(desired_pose_facing(depth_m), square_target(side_m), intrinsics)
    if not proj.in_image.all():
        raise ArgumentError(f"a {side_m:g} m square at {depth_m:g} m does not fit the image", "side_m")
    if dt_s is not None and lambda_max_per_s is not None and lambda_max_per_s * dt_s >= 1.0:
        raise ArgumentError(f"lambda {lambda_max_per_s:g}/s times the control period {dt_s:g} s must stay below 1 "
                            f"(the discrete loop overshoots beyond), so lambda < {1 / dt_s:g}/s", "gain")


def run_free_camera_ibvs(
    task: ServoTask,
    points_world: np.ndarray,
    wTc_start: np.ndarray,
    intrinsics: CameraIntrinsics,
    dt_s: float,
    max_steps: int = 5000,
    tol_ratio: float = 1e-6,
    patience_s: float = 10.0,
) -> FreeCameraRun:
    """Servo the camera from ``wTc_start`` with ``task`` until it converges or fails.

    Each control period sees the points (:func:`_camera_view`: the projection :func:`point_features` gives,
    compiled), asks the task for the command on their features and moves
    (:func:`~vgnav.sim.free_camera_kernel.moved`, compiled)."""
    from vgnav.sim.free_camera_kernel import moved

    wTc, dt = np.array(wTc_start, dtype=float, order="C"), float(dt_s)
    see = _camera_view(task, points_world, intrinsics)
    errors, images, screws, poses, gains = [], [], [], [wTc], []
    status, reason = Status.FAILED, "timeout"
    best, best_step = math.inf, 0
    for k in range(max_steps + 1):
        xy, current, all_in_image = see(wTc)
        images.append(xy)
        if not all_in_image:
            errors.append(_norm(task.error(current)) if not np.isnan(xy).any() else math.nan)
            status, reason = Status.FAILED, "features_lost"
            break
        try:  # (the command carries the error; a singular task is reported once the checks before it pass)
            cmd = task.command(current)
        except UnderconstrainedTaskError:
            cmd = None
        e_norm = _norm(task.error(current) if cmd is None else cmd.error)
        errors.append(e_norm)
        if e_norm <= tol_ratio * errors[0]:
            status, reason = Status.SUCCEEDED, None
            break
        if e_norm < 0.99 * best:
            best, best_step = e_norm, k
        elif (k - best_step) * dt_s > patience_s:
            status, reason = Status.FAILED, "not_converging"
            break
        if k == max_steps:
            break
        if cmd is None:
            status, reason = Status.FAILED, "singular"
            break
        screws.append(cmd.u)
        gains.append(cmd.gain)
        wTc = moved(wTc, cmd.u, dt)
        poses.append(wTc)
    images = np.array(images)
    return FreeCameraRun(status=status, reason=reason, dt_s=dt_s, error_norms=np.array(errors), image_xy=images,
                         screws=np.array(screws).reshape(-1, 6), poses=np.array(poses), gains=np.array(gains),
                         desired_xy=np.array(task.s_d).reshape(-1, 2),
                         min_margin_px=float(np.min(intrinsics.margin_px(images))))


def _camera_view(task: ServoTask, points_world: np.ndarray, intrinsics: CameraIntrinsics):
    """``wTc -> (xy, features, all in the image)``: the points seen from ``wTc``
    (:func:`~vgnav.sim.free_camera_kernel.view`, compiled) and their features as ``task`` takes them, one
    :class:`~vgnav.vision.features.PointFeatures` (as :func:`point_features` gives them) or one
    :class:`~vgnav.vision.features.PointFeature` a point."""
    from vgnav.sim.free_camera_kernel import view

    P = np.ascontiguousarray(points_world, dtype=float)
    K = (float(intrinsics.fx_px), float(intrinsics.fy_px), float(intrinsics.cx_px), float(intrinsics.cy_px),
         float(intrinsics.width_px), float(intrinsics.height_px))
    as_one = len(task.desired) == 1 and isinstance(task.desired[0], PointFeatures)

    def see(wTc):
        xy, Z, n_in_image = view(wTc, P, *K)
        if as_one:
            features = [PointFeatures(xy, Z)]
        else:
            features = [PointFeature(x, y, z) for (x, y), z in zip(xy.tolist(), Z.tolist())]
        return xy, features, n_in_image == len(P)

    return see


def _norm(e: np.ndarray) -> float:
    """``|e|``, as ``numpy.linalg.norm`` computes it (``sqrt(e . e)``)."""
    return math.sqrt(float(e @ e))


def largest_gain(gain) -> float:
    """The largest lambda (1/s) a gain gives, at zero error: a constant gain's ``lambda_``, an adaptive
    one's ``lambda_0``; ``lambda dt`` must stay below 1 (:func:`check_ibvs_setup`)."""
    return gain.lambda_0 if isinstance(gain, AdaptiveGain) else gain.lambda_


def _gain_record(gain):
    """A constant gain as its lambda, an adaptive one as its three parameters."""
    if isinstance(gain, AdaptiveGain):
        return {"lambda_0": gain.lambda_0, "lambda_inf": gain.lambda_inf, "slope_0": gain.slope_0}
    return gain.lambda_


def _rotation_angle_deg(R: np.ndarray) -> float:
    """The angle of the rotation ``R`` (deg): ``cos(angle) = (trace R - 1) / 2``."""
    return math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))))


def free_camera_summary(run: FreeCameraRun, task: ServoTask, offset: StartOffset, wTc_desired: np.ndarray) -> dict:
    """What ``vgnav servo ibvs`` reports of ``run`` (servoed with ``task`` from ``offset`` off ``wTc_desired``):
    status and reason, the task's set-up, the error's first and last norm, the median per-step error ratio
    once the error is below 1e-3 of its start (None unless the run succeeded) beside the ``1 - lambda dt``
    the discrete law predicts there, and the final pose's error in the desired camera frame."""
    dcTc = se3_inverse(wTc_desired) @ run.poses[-1]  # the final camera pose in the desired camera frame
    ratios = run.error_ratios()
    near_goal = ratios[run.error_norms[1:] < 1e-3 * run.error_norms[0]] if run.succeeded else ratios[:0]
    return {
        "status": run.status,
        "reason": run.reason,
        "interaction": task.interaction.value,
        "gain": _gain_record(task.gain),
        "start": dict(zip(["tx_m", "ty_m", "dz_m", "rx_deg", "ry_deg", "rz_deg"], offset.as_list())),
        "steps": run.steps,
        "time_s": run.time_s,
        "dt_s": run.dt_s,
        "initial_error": float(run.error_norms[0]),
        "final_error": float(run.error_norms[-1]),
        "error_ratio_near_goal": float(np.median(near_goal)) if near_goal.size else None,
        "expected_ratio": 1.0 - largest_gain(task.gain) * run.dt_s,
        "min_margin_px": run.min_margin_px,
        "final_position_error_m": float(np.linalg.norm(dcTc[:3, 3])),
        "final_rotation_error_deg": _rotation_angle_deg(dcTc[:3, :3]),
    }
