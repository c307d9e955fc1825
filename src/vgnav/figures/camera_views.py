"""Figs. 3 and 5: the rendered camera's initial and desired views (:class:`CameraPair`) of the Fig. 4 wall and of the
door set-up's doorway, the desired features ``s_d`` in pixels, and the numbers their captions and panels quote."""

from __future__ import annotations

import math
from dataclasses import dataclass

from vgnav.figures.setups import FIG3_START, FIG5_DOOR_WIDTH_M, FIG5_START, pose_of

__all__ = ["CameraView", "CameraPair", "camera_view", "figure3_pair", "figure5_pair", "floor_line_uv",
           "distance_to_line_px", "view_values", "line_values", "post_values", "panels"]


@dataclass(frozen=True)
class CameraView:
    """What the rendered camera sees from ``pose`` (``x, y, theta_rad``, pan 0) at its strategy's tilt: the robot's
    recognition of the frame (``measurement``, a :class:`~vgnav.interfaces.Measurement` keeping the whole
    ``image``) and ``segments`` (N, 4 px), the line segments the detector
    (:func:`~vgnav.vision.detection.line_segments`) finds in the whole image; ``label`` says where it is from."""

    pose: tuple
    measurement: object
    segments: object
    label: str = ""


@dataclass(frozen=True)
class CameraPair:
    """Figs. 3 and 5: the ``initial`` and ``desired`` :class:`CameraView` of ``landmark_id`` through a camera of
    ``intrinsics`` tilted ``tilt_rad``; ``s_d``, the strategy's desired features (the line's normalized
    ``(rho, theta)``, or the two posts' normalized images, 2 x 2), and ``desired_uv`` (2, 2 px), their pixels (the
    line's ends where it images the floor, or the posts')."""

    landmark_id: str
    intrinsics: object
    tilt_rad: float
    initial: CameraView
    desired: CameraView
    s_d: object
    desired_uv: object


def camera_view(world, robot, pose, tilt_rad: float, landmark_id: str, label: str, seed: int = 0) -> CameraView:
    """The rendered camera of ``robot`` in ``world`` from ``pose`` (pan 0, tilt ``tilt_rad``), recognising
    ``landmark_id`` with the belief at the true pose (:class:`~vgnav.sim.sensors.RecognitionProbe`), and the
    detector's segments on the whole image."""
    from vgnav.platform.frames import world_T_camera
    from vgnav.sim.sensors import RecognitionProbe
    from vgnav.vision.detection import line_segments

    wTc = world_T_camera(*pose, 0.0, tilt_rad, robot.camera.offset_m)
    probe = RecognitionProbe(world, robot, seed=seed)
    probe.recognition.keep_images = True
    probe.follow(wTc)
    m = probe.measure(wTc, {landmark_id})
    return CameraView(tuple(float(v) for v in pose), m, line_segments(m.image), label)


def floor_line_uv(rho: float, theta: float, intrinsics, tilt_rad: float):
    """The pixel ends (2, 2) of the image line ``x cos(theta) + y sin(theta) = rho`` (normalized) where it can
    image the floor: clipped to the image below the horizon, the row ``v = cy - fy tan(tilt)`` of a camera
    tilted down ``tilt_rad`` (pan about the vertical: the horizon stays a row); NaN where it misses that part."""
    import numpy as np

    from vgnav.vision.lines import clip_segment_to_rectangle

    K = intrinsics
    c, s = math.cos(theta), math.sin(theta)
    foot, along = np.array([rho * c, rho * s]), np.array([-s, c])
    uv = K.to_pixels(np.array([foot - 10.0 * along, foot + 10.0 * along]))
    horizon = max(0.0, K.cy_px - K.fy_px * math.tan(tilt_rad))
    a, b, _ = clip_segment_to_rectangle(uv[:1], uv[1:], (0.0, K.width_px, horizon, K.height_px))
    return np.array([a[0], b[0]])


def distance_to_line_px(points_uv, ends_uv):
    """The distances (px) of ``points_uv`` (N, 2) from the infinite line through ``ends_uv`` (2, 2)."""
    import numpy as np

    p, (a, b) = np.asarray(points_uv, float), np.asarray(ends_uv, float)
    d = (b - a) / np.linalg.norm(b - a)
    return np.abs((p[:, 0] - a[0]) * d[1] - (p[:, 1] - a[1]) * d[0])


def view_values(pair: CameraPair) -> dict:
    """What Figs. 3 and 5's captions say of the camera: its tilt (deg), image size, the image's noise and blur, the
    segments detected in each view."""
    from vgnav.sim.rendered_sensor import DEFAULT_RENDER

    K = pair.intrinsics
    return {"tilt": math.degrees(pair.tilt_rad), "width": K.width_px, "height": K.height_px,
            "noise": DEFAULT_RENDER.pixel_noise_px, "blur": DEFAULT_RENDER.blur_px,
            "n_initial": len(pair.initial.segments), "n_desired": len(pair.desired.segments)}


def _missed(view: CameraView, landmark_id: str) -> str:
    return f"it is not recognised ({view.measurement.why_missing(landmark_id) or 'not looked for'})"


def line_values(pair: CameraPair) -> dict:
    """Fig. 3's measured numbers: the recognised line's error from ``s_d`` in each view (``f rho`` in px, theta in
    deg; in the desired view the farthest of its ends from the ``s_d`` line, px)."""
    from vgnav.vision.lines import nearest_line_representation

    rho_d, theta_d = (float(v) for v in pair.s_d)
    f = pair.intrinsics.fx_px
    out = {"wall": pair.landmark_id}
    for key, view in (("initial", pair.initial), ("desired", pair.desired)):
        ln = view.measurement.line(pair.landmark_id)
        if ln is None:
            out[key] = _missed(view, pair.landmark_id)
            continue
        rho, theta = nearest_line_representation(float(ln.rho), float(ln.theta), rho_d, theta_d)
        d_theta = math.degrees(theta - theta_d)
        if key == "initial":
            out[key] = f"s - s_d is {f * (rho - rho_d):+.0f} px in rho (times f) and {d_theta:+.1f} deg in theta"
        else:
            off = float(distance_to_line_px(ln.ends_uv, pair.desired_uv).max())
            out[key] = f"its ends lie within {off:.2f} px of s_d, its direction within {abs(d_theta):.3f} deg"
    return out


def post_values(pair: CameraPair) -> dict:
    """Fig. 5's numbers: the poses, the visual angles there, and the recognised posts' distances from ``s_d`` (px;
    initially also their midpoint's offset from the image centre)."""
    import numpy as np

    from vgnav.places.horopter import visual_angle

    a, b = np.array([0.0, -FIG5_DOOR_WIDTH_M / 2]), np.array([0.0, FIG5_DOOR_WIDTH_M / 2])
    (x, y, _), at_setpoint = pair.initial.pose, np.array(pair.desired.pose[:2])
    out = {"door": FIG5_DOOR_WIDTH_M, "start_x": -x, "start_y": abs(y), "setpoint": -at_setpoint[0],
           "start_angle": math.degrees(visual_angle(np.array([x, y]), a, b)),
           "setpoint_angle": math.degrees(visual_angle(at_setpoint, a, b))}
    for key, view in (("initial", pair.initial), ("desired", pair.desired)):
        posts = [view.measurement.point(pair.landmark_id, i) for i in range(2)]
        if None in posts:
            out[key] = _missed(view, pair.landmark_id)
            continue
        uv = np.array([p.uv for p in posts])
        off = float(np.linalg.norm(uv - pair.desired_uv, axis=1).max())
        if key == "initial":
            mid = float(uv[:, 0].mean() - pair.intrinsics.cx_px)
            out[key] = f"the posts are up to {off:.0f} px from s_d, their midpoint {mid:+.0f} px off the image centre"
        else:
            out[key] = f"both lie within {off:.2f} px of s_d"
    return out


def _note(pair: CameraPair, view: CameraView, line: bool) -> str:
    """The line under a view: the recognised features' numbers beside ``s_d``'s (Fig. 3: ``(rho, theta)``, Fig. 5:
    the posts' pixels)."""
    import numpy as np

    m = view.measurement
    if line:
        rho_d, theta_d = (float(v) for v in pair.s_d)
        ln = m.line(pair.landmark_id)
        seen = ("not recognised" if ln is None
                else f"s = (rho, theta) = ({ln.rho:.3f}, {math.degrees(ln.theta):.1f} deg)")
        return f"{seen};  s_d = ({rho_d:.3f}, {math.degrees(theta_d):.1f} deg)"
    posts = [m.point(pair.landmark_id, i) for i in range(2)]
    seen = "posts not recognised" if None in posts else ", ".join(
        f"{'AB'[i]} ({p.uv[0]:.0f}, {p.uv[1]:.0f})" for i, p in enumerate(posts))
    want = ", ".join(f"{'AB'[i]} ({u:.0f}, {v:.0f})" for i, (u, v) in enumerate(np.asarray(pair.desired_uv)))
    return f"{seen} px;  s_d: {want} px"


def panels(pair: CameraPair, line: bool):
    """The two :class:`~vgnav.viz.camera_figures.CameraPanel` of a pair, ``s_d`` over both (``line``: Fig. 3's
    desired line, else Fig. 5's post images), a note under each with the features' numbers."""
    from vgnav.viz.camera_figures import CameraPanel

    return [CameraPanel(view.label, view.measurement.image, view.segments, view.measurement,
                        desired_line_uv=pair.desired_uv if line else None,
                        desired_points_uv=None if line else pair.desired_uv, note=_note(pair, view, line))
            for view in (pair.initial, pair.desired)]


def figure3_pair(robot) -> CameraPair:
    """Fig. 3: the Fig. 4 wall seen by ``robot``'s (rendered) camera from Fig. 4's first start (:data:`FIG3_START`)
    and from the desired pose (on the desired line, heading along the wall), at the wall-following tilt; ``s_d`` the
    desired line (:func:`~vgnav.strategies.wall_following.desired_wall_line`)."""
    import numpy as np

    from vgnav.sim.scenarios import wall_scenario
    from vgnav.strategies.wall_following import WallFollowingParams, desired_wall_line

    sc = wall_scenario(distance_m=robot.strategies.wall_distance_m, post_height_m=robot.camera.height_m)
    params = WallFollowingParams.for_robot(robot, distance_m=sc.distance_m, side=sc.side)
    s_d = np.array(desired_wall_line(robot, params))
    tilt, K = robot.tilt_rad("wall_following"), robot.camera.intrinsics
    heading, offset = FIG3_START
    initial = (f"initial view: heading {heading:g} deg, {offset:.2f} m off the desired line "
               f"({sc.distance_m + offset:.2f} m from the wall)")
    starts = ((sc.start_pose(offset, heading), initial),
              (sc.start_pose(0.0, 0.0), f"desired view: along the wall, {sc.distance_m:.2f} m from it"))
    views = [camera_view(sc.world, robot, pose, tilt, sc.wall_id, label) for pose, label in starts]
    return CameraPair(sc.wall_id, K, tilt, *views, s_d, floor_line_uv(*s_d, K, tilt))

def figure5_pair(robot) -> CameraPair:
    """Fig. 5: the door set-up's doorway (:func:`~vgnav.sim.experiments.door_world`, :data:`FIG5_DOOR_WIDTH_M`) seen
    by ``robot``'s (rendered) camera from :data:`FIG5_START` and from door servoing's setpoint (on the axis, facing
    the doorway), at the door-servoing tilt; ``s_d`` the posts' desired images
    (:meth:`~vgnav.strategies.door_servoing.DoorServoing.desired_post_images`)."""
    from vgnav.sim.experiments import door_world
    from vgnav.strategies.door_servoing import DoorServoing

    sc = door_world(robot, FIG5_DOOR_WIDTH_M)
    strategy = DoorServoing.on_robot(sc.door_id, FIG5_DOOR_WIDTH_M, robot)
    tilt, K = strategy.tilt_rad, robot.camera.intrinsics
    x, y, th = pose_of(FIG5_START)
    d = strategy.setpoint_distance_m
    initial = (f"initial view: {-x:.2f} m before the doorway, {abs(y):.2f} m "
               f"{'left' if y > 0 else 'right'} of its axis, heading {math.degrees(th):g} deg")
    starts = (((x, y, th), initial),
              ((-d, 0.0, 0.0), f"desired view: door servoing's setpoint, {d:.2f} m before it, facing it"))
    views = [camera_view(sc.world, robot, pose, tilt, sc.door_id, label) for pose, label in starts]
    s_d = strategy.desired_post_images()
    return CameraPair(sc.door_id, K, tilt, *views, s_d, K.to_pixels(s_d))
