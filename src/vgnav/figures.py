"""The paper's figures, each from one call (``vgnav figure NAME``): Figs. 3-5 on the paper's set-ups, the rest on
the embedded office.

What each figure needs is computed here, once, by :class:`PaperFigures`
(the rendered camera's views of Figs. 3 and 5, the place model, the Fig. 4
runs, the Fig. 8 run, the plans of Figs. 9 and 10);
:mod:`vgnav.viz.paper_figures` draws it, and :data:`CAPTIONS` says for
each what the paper's figure shows, what vgnav's shows and what differs
(the index page of ``vgnav figure all`` prints them).

| figure | the paper | vgnav (Figs. 3-5 on the paper's set-ups, the rest on the default office) |
|---|---|---|
| ``fig3`` | initial and desired view of the wall/floor line | the rendered camera's two views of the Fig. 4 wall |
| ``fig4`` | wall following from four headings (mm) | the same headings on the Fig. 4 wall, simulated |
| ``fig5`` | initial and desired view of a doorway | the rendered camera's two views of a 0.9 m doorway |
| ``fig6`` | a doorway's visibility region | doorway D1's two places |
| ``fig7`` | a corner's approachability region | corner C2 of room R1 |
| ``fig8`` | a door, then a wall, to a corner | a run R1 -> D1 -> W34 -> corner C24 |
| ``fig9`` | the gateways (some) | the hand-over gateways of two plans |
| ``fig10`` | the place graph (part) | those plans' places and gateways |
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["FIGURE_NAMES", "FIGURE4_STARTS", "FIG3_START", "FIG5_START", "FIG5_DOOR_WIDTH_M", "DEMO_START", "DEMO_GOAL",
           "FIG6_DOOR", "FIG7_CORNER", "FIG8_START", "FIG8_GOAL", "Caption", "CAPTIONS", "CameraView", "CameraPair",
           "floor_line_uv", "distance_to_line_px", "PaperFigures"]

FIGURE_NAMES = ("fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10")
FIGURE4_STARTS = ((-30.0, 1.0), (-120.0, 0.5), (0.0, -1.0), (-90.0, 1.0))  # (heading deg, offset m), the paper's order
FIG3_START = FIGURE4_STARTS[0]  # Fig. 3's initial view: Fig. 4's first start
FIG5_START = "-2.6,0.6,0"       # Fig. 5's initial view: 2.6 m before the doorway, 0.6 m left of its axis
FIG5_DOOR_WIDTH_M = 0.9         # the door set-up's doorway (vgnav servo door's default)
DEMO_START = "3.5,2.5,0"      # room R1 of the default map, facing along the room
DEMO_GOAL = "15,2.5,90"       # room R3: through D1, along the corridor, through D3
FIG6_DOOR = "door:D1"         # between room R1 and the corridor
FIG7_CORNER = "corner:C2"     # room R1's south-west corner, between walls W2 and W3
FIG8_START = "3.5,2.5,90"     # room R1, facing doorway D1
FIG8_GOAL = "corner:C24"      # the corridor's west end: through D1, then along W34


@dataclass(frozen=True)
class Caption:
    """A figure's ``title`` and what ``paper`` (its figure), ``vgnav`` (ours) show and what ``differs``."""

    title: str
    paper: str
    vgnav: str
    differs: str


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


def _camera_view(world, robot, pose, tilt_rad: float, landmark_id: str, label: str, seed: int = 0) -> CameraView:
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


def _view_values(pair: CameraPair) -> dict:
    """What Figs. 3 and 5's captions say of the camera: its tilt (deg), image size, the image's noise and blur, the
    segments detected in each view."""
    from vgnav.sim.rendered_sensor import DEFAULT_RENDER

    K = pair.intrinsics
    return {"tilt": math.degrees(pair.tilt_rad), "width": K.width_px, "height": K.height_px,
            "noise": DEFAULT_RENDER.pixel_noise_px, "blur": DEFAULT_RENDER.blur_px,
            "n_initial": len(pair.initial.segments), "n_desired": len(pair.desired.segments)}


def _missed(view: CameraView, landmark_id: str) -> str:
    return f"it is not recognised ({view.measurement.why_missing(landmark_id) or 'not looked for'})"


def _line_values(pair: CameraPair) -> dict:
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


def _post_values(pair: CameraPair) -> dict:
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


def _panels(pair: CameraPair, line: bool):
    """The two :class:`~vgnav.viz.camera_figures.CameraPanel` of a pair, ``s_d`` over both (``line``: Fig. 3's
    desired line, else Fig. 5's post images), a note under each with the features' numbers."""
    from vgnav.viz.camera_figures import CameraPanel

    return [CameraPanel(view.label, view.measurement.image, view.segments, view.measurement,
                        desired_line_uv=pair.desired_uv if line else None,
                        desired_points_uv=None if line else pair.desired_uv, note=_note(pair, view, line))
            for view in (pair.initial, pair.desired)]


CAPTIONS = {
    "fig3": Caption(
        "Fig. 3: initial and desired view of the wall/floor line",
        "An image pair from a possible initial and the final configuration of wall following: the straight line "
        "where the ground plane meets the vertical wall plane, the feature wall following servos on.",
        "The rendered camera (tilted down {tilt:.0f} deg, {width} x {height} px) on the Fig. 4 wall, {distance:g} m "
        "desired distance: left from Fig. 4's first start (heading {heading:g} deg, {offset:.0f} mm off the "
        "desired line, away from the wall), right from the desired pose (on the desired line, heading along the "
        "wall, pan 0). Over each: the line segments the detector finds in the whole image ({n_initial} and "
        "{n_desired}), the wall/floor line the robot's recognition names ({wall}), and the desired line "
        "s_d = (rho_d, theta_d), projected from the desired pose, dashed. Initially {initial}; in the desired "
        "view {desired}.",
        "Rendered images (flat textured floor and walls, Gaussian noise of {noise:g} grey levels, {blur:g} px "
        "blur), not camera images; the paper does not give its two poses, these are ours; the recognition "
        "predicts the line from the true pose (in a run, from odometry)."),
    "fig5": Caption(
        "Fig. 5: initial and desired view of the doorway",
        "A sample view of a doorway from an initial and the desired configuration of door servoing: the doorway "
        "is two points at the same height above the ground on the door frame.",
        "The rendered camera (tilted down {tilt:.0f} deg for door servoing, {width} x {height} px) before a "
        "{door:g} m doorway in a 0.1 m wall: left from a start {start_x:.1f} m before the doorway and "
        "{start_y:.1f} m beside its axis, facing its wall (the posts {start_angle:.1f} deg apart as seen), right "
        "from door servoing's setpoint on the axis {setpoint:.2f} m before it (the posts {setpoint_angle:.0f} deg "
        "apart), facing it, pan 0. Over each: the line segments detected ({n_initial} and {n_desired}), the "
        "two posts (the door frame's inner edges where they meet the floor) the robot's recognition names A and "
        "B, and the desired post images s_d, projected from the setpoint, as circles. Initially {initial}; in "
        "the desired view {desired}.",
        "Rendered images (Gaussian noise of {noise:g} grey levels, {blur:g} px blur), not camera images; the two "
        "points are the frame's floor contacts (both at height 0), so the camera looks down for them (the paper "
        "gives no height); the paper gives neither pose, these are ours; the recognition predicts the doorway "
        "from the true pose."),
    "fig4": Caption(
        "Fig. 4: wall following from four initial headings",
        "Trajectories of wall following from initial headings of -30, -120, 0 and -90 deg, recorded from odometry "
        "on the robot: four panels, both axes in millimetres and scaled differently, the desired line dashed; "
        "the robot aligns with it and stops at the set position.",
        "The same four headings in simulation (`vgnav servo wall`): the default robot on a 12 m wall, "
        "1.5 m desired distance, starting {offsets} off the desired line; its path in millimetres along the wall "
        "from the start and across from the desired line, one panel per heading in the paper's order. {facts}",
        "Simulated with the geometric sensor and true poses, not odometry; the paper's start offsets are not "
        "given, these are ours; the control law has a theta term besides the paper's w = -k (rho - rho_d) "
        "(without it the lateral error shrinks by e only every several metres)."),
    "fig6": Caption(
        "Fig. 6: the places of doorway D1",
        "The visibility region of a 1 m doorway: two horopters (60 deg, the field of view, and 10 deg, for the "
        "10 m range) intersected with the two posts' visibility polygons (dark), the front half-plane only; the "
        "restricted region striped.",
        "Doorway D1 of the office ({width:.2f} m): both sides' places (hatched), each between the "
        "{alpha_min:.0f} deg and {alpha_max:.0f} deg horopters (angles labelled), where both posts are in sight "
        "(grey), within the {range:g} m range and beyond the near limit round each post ({near:.2f} m); the field "
        "of view at the near horopter, the posts and door servoing's setpoints ({setpoint:.0f} deg).",
        "Both sides, one place each (the paper draws one); places keep the robot's clearance ({clearance:g} m) off "
        "the walls and need the straight way to the setpoint clear; the near limit (a post leaving the image's "
        "top edge) is vgnav's; the door is {width:.2f} m, not 1 m; the paper ties 10 deg to its 10 m range, but "
        "the {alpha_min:.0f} deg horopter lies within {far:.1f} m of this door (5.7 m of a 1 m one), so the range "
        "does not bind."),
    "fig7": Caption(
        "Fig. 7: the approachability region of corner C2",
        "The approachability region of a corner: the visibility regions (striped) of the two walls leading to "
        "it; the camera is tilted down, so a wall is seen only from near it, within the sensor's range.",
        "Corner C2 of room R1: the places of following its walls W2 and W3 towards it (hatched: where at least "
        "1 m of the wall/floor line is seen whole, within range, and wall following has room to run to its stop "
        "point 1 m before the corner), the walls' whole bands (light), the lines followed and, from a pose of "
        "each place, the way wall following takes.",
        "vgnav's bands are computed (a piece of the line seen under at least {min_angle:.1f} deg, beyond the "
        "camera's nearest floor distance {near:.2f} m) and widen with the wall's length, so in a 6.8 x 4.8 m "
        "room they reach across it rather than hugging the wall; each wall has a place per travel direction, "
        "and only the one towards the corner is drawn."),
    "fig8": Caption(
        "Fig. 8: door servoing, then wall following to a corner",
        "Landmarks of the lab's 2-D map; the gateway between a doorway's visibility region and a wall's "
        "(checkered); starting in the doorway's region the robot servos on the door, then follows the wall, "
        "aligns with it and approaches the corner.",
        "A run on the office from room R1 (at {start}) to corner C24 at the corridor's west end: {texts}; the "
        "places the strategies ran from (hatched), the gateways they handed over in (checkered, labelled as in "
        "Fig. 9), the executed path with the camera's view cones. {facts}",
        "Simulated (geometric sensor), not recorded; vgnav's door servoing passes through the doorway, so the "
        "hand-over to the wall is in a gateway beyond it (the wall's place with another landmark's), not at "
        "the door's setpoint."),
    "fig9": Caption(
        "Fig. 9: the gateways where the plans hand over",
        "The gateway regions, which are the nodes of the place graph; some gateways omitted for clarity.",
        "The hand-over gateways of two plans on the office (Fig. 8's, R1 to corner C24, and the demo's, R1 to "
        "R3), labelled G<k> in the order `vgnav places default --json` lists the gateways, with their two places, "
        "over all places (faint).",
        "The office has {n_gateways} gateways, and they overlap (a room's every point lies in several walls' "
        "places): the other {omitted} are omitted for clarity, as in the paper; "
        "`vgnav places default --gateways --plot FILE` draws them all."),
    "fig10": Caption(
        "Fig. 10: the place graph of the two plans",
        "The place graph of the lab's landmarks: nodes are gateways (G1 ...), edges servoing strategies; G2 is "
        "the gateway between the door and the wall leading to two corners, G2 to G5 a wall following (the path "
        "of Fig. 8); some nodes and edges omitted for clarity.",
        "The place graph of Fig. 9's plans: a node per start place and hand-over gateway, named by its places "
        "(G<k> as in Fig. 9), each edge labelled with the task expression of the strategy that takes the robot "
        "from one node to the next; after the door D1 the plans branch, to a corner (Fig. 8) and along the "
        "corridor.",
        "A subgraph: the office's whole graph has {n_places} places, {n_gateways} gateways and {n_edges} "
        "strategy edges (`vgnav graph default --plot FILE` draws it); the start is a place, and a pose goal is "
        "reached by a last stretch on pose fixes, drawn dashed."),
}


class PaperFigures:
    """The office (``vgnav`` ``default``), the default robot (or ``robot``) and what the figures need, each
    computed on first use and kept for the next figure: the navigation set-up with its place model, the Fig. 4
    runs, the Fig. 8 run, the plans. ``progress(done, total, what)`` is called while the places build."""

    def __init__(self, robot=None, progress=None):
        from vgnav.io import default_robot_config

        self.robot = robot or default_robot_config()
        self._progress = progress
        self._nav = None
        self._fig8 = None
        self._plans = None
        self._pairs = {}

    @property
    def nav(self):
        """The navigation set-up on the office (:func:`~vgnav.navigation.navigation_setup`), built once."""
        if self._nav is None:
            from vgnav.sim.setup import navigation_setup

            self._nav = navigation_setup("default", self.robot, build_progress=self._progress)
        return self._nav

    @property
    def model(self):
        return self.nav.model

    def labels(self) -> dict[str, str]:
        from vgnav.viz.landmark_plots import gateway_labels

        return gateway_labels(self.model.gateways)

    def figure4_runs(self):
        """The four wall-following runs of Fig. 4: ``(heading_deg, offset_m, episode, scenario)``."""
        import numpy as np

        from vgnav.sim.experiments import wall_following_run
        from vgnav.sim.scenarios import wall_scenario

        cfg = self.robot
        scenario = wall_scenario(distance_m=cfg.strategies.wall_distance_m, post_height_m=cfg.camera.height_m)
        out = []
        for h, o in FIGURE4_STARTS:
            with np.errstate(all="ignore"):
                run = wall_following_run(cfg, h, o, scenario=scenario)
            out.append((h, o, run.episode, scenario, run.metrics))
        return out

    @property
    def camera_robot(self):
        """The robot with the rendered camera (:func:`~vgnav.perception.camera_models.robot_for_sensor`): the camera
        of Figs. 3 and 5, door servoing tilted down to see the posts' feet."""
        from vgnav.perception.camera_models import robot_for_sensor

        return robot_for_sensor(self.robot, "rendered")

    def figure3_pair(self) -> CameraPair:
        """Fig. 3: the Fig. 4 wall seen from Fig. 4's first start (:data:`FIG3_START`) and from the desired pose (on
        the desired line, heading along the wall), at the wall-following tilt; ``s_d`` the desired line
        (:func:`~vgnav.strategies.wall_following.desired_wall_line`)."""
        if "fig3" not in self._pairs:
            import numpy as np

            from vgnav.sim.scenarios import wall_scenario
            from vgnav.strategies.wall_following import WallFollowingParams, desired_wall_line

            robot = self.camera_robot
            sc = wall_scenario(distance_m=robot.strategies.wall_distance_m, post_height_m=robot.camera.height_m)
            params = WallFollowingParams.for_robot(robot, distance_m=sc.distance_m, side=sc.side)
            s_d = np.array(desired_wall_line(robot, params))
            tilt, K = robot.tilt_rad("wall_following"), robot.camera.intrinsics
            heading, offset = FIG3_START
            initial = (f"initial view: heading {heading:g} deg, {offset:.2f} m off the desired line "
                       f"({sc.distance_m + offset:.2f} m from the wall)")
            starts = ((sc.start_pose(offset, heading), initial),
                      (sc.start_pose(0.0, 0.0), f"desired view: along the wall, {sc.distance_m:.2f} m from it"))
            views = [_camera_view(sc.world, robot, pose, tilt, sc.wall_id, label) for pose, label in starts]
            self._pairs["fig3"] = CameraPair(sc.wall_id, K, tilt, *views, s_d, floor_line_uv(*s_d, K, tilt))
        return self._pairs["fig3"]

    def figure5_pair(self) -> CameraPair:
        """Fig. 5: the door set-up's doorway (:func:`~vgnav.sim.experiments.door_world`, :data:`FIG5_DOOR_WIDTH_M`)
        seen from :data:`FIG5_START` and from door servoing's setpoint (on the axis, facing the doorway), at the
        door-servoing tilt; ``s_d`` the posts' desired images
        (:meth:`~vgnav.strategies.door_servoing.DoorServoing.desired_post_images`)."""
        if "fig5" not in self._pairs:
            from vgnav.sim.experiments import door_world
            from vgnav.strategies.door_servoing import DoorServoing

            robot = self.camera_robot
            sc = door_world(robot, FIG5_DOOR_WIDTH_M)
            strategy = DoorServoing.on_robot(sc.door_id, FIG5_DOOR_WIDTH_M, robot)
            tilt, K = strategy.tilt_rad, robot.camera.intrinsics
            x, y, th = self._pose(FIG5_START)
            d = strategy.setpoint_distance_m
            initial = (f"initial view: {-x:.2f} m before the doorway, {abs(y):.2f} m "
                       f"{'left' if y > 0 else 'right'} of its axis, heading {math.degrees(th):g} deg")
            starts = (((x, y, th), initial),
                      ((-d, 0.0, 0.0), f"desired view: door servoing's setpoint, {d:.2f} m before it, facing it"))
            views = [_camera_view(sc.world, robot, pose, tilt, sc.door_id, label) for pose, label in starts]
            s_d = strategy.desired_post_images()
            self._pairs["fig5"] = CameraPair(sc.door_id, K, tilt, *views, s_d, K.to_pixels(s_d))
        return self._pairs["fig5"]

    @staticmethod
    def _pose(text):
        x, y, th = (float(v) for v in text.split(","))
        return x, y, math.radians(th)

    def plans(self):
        """``{"fig8": steps, "demo": steps}``: the plans from Fig. 8's start to its corner and the demo's."""
        if self._plans is None:
            self._plans = {key: self.nav.plan_route(self._pose(s)[:2], g)[1]
                           for key, s, g in (("fig8", FIG8_START, FIG8_GOAL), ("demo", DEMO_START, DEMO_GOAL))}
        return self._plans

    def fig8_run(self):
        """The run of Fig. 8 (:meth:`~vgnav.navigation.NavigationSetup.navigate`) and its hand-overs, at the poses
        where each strategy really ended."""
        if self._fig8 is None:
            import numpy as np

            from vgnav.places.route_gateways import route_handovers

            result = self.nav.navigate(self._pose(FIG8_START), FIG8_GOAL)
            steps = self.plans()["fig8"]
            by_text = {s.text: s for s in steps}
            tr = result.trajectory
            t_end = np.cumsum([e["duration_s"] for e in result.executed]) + tr[0, 0]
            ran = [(by_text[e["text"]], t) for e, t in zip(result.executed, t_end)
                   if e["text"] in by_text and e["status"] == "succeeded"]
            poses = [tr[min(int(np.searchsorted(tr[:, 0], t - 1e-9)), len(tr) - 1), 1:3] for _, t in ran]
            self._fig8 = (result, route_handovers(self.nav.graph, [s for s, _ in ran], poses))
        return self._fig8

    def route_handovers(self):
        """The hand-overs of the two plans (Figs. 9 and 10): ``{"fig8": [...], "demo": [...]}``."""
        from vgnav.places.route_gateways import route_handovers

        return {k: route_handovers(self.nav.graph, steps) for k, steps in self.plans().items()}

    def caption(self, name: str, facts: dict | None = None) -> Caption:
        """The :data:`CAPTIONS` entry of ``name`` with its numbers filled in (from the model and ``facts``)."""
        c = CAPTIONS[name]
        values = self._caption_values(name)
        values.update(facts or {})
        return Caption(c.title, c.paper, c.vgnav.format(**values), c.differs.format(**values))

    def _caption_values(self, name: str) -> dict:
        import numpy as np

        from vgnav.places.horopter import setpoint_distance

        if name == "fig3":
            return {**_view_values(self.figure3_pair()), **_line_values(self.figure3_pair()),
                    "distance": self.camera_robot.strategies.wall_distance_m, "heading": FIG3_START[0],
                    "offset": FIG3_START[1] * 1000.0}
        if name == "fig5":
            return {**_view_values(self.figure5_pair()), **_post_values(self.figure5_pair())}
        if name == "fig4":
            return {"offsets": ", ".join(f"{o * 1000:+.0f} mm" for _, o in FIGURE4_STARTS), "facts": ""}
        m = self.model
        if name == "fig6":
            dp = m.door_params
            door = next(d for d in m.landmarks.doorways if d.id == FIG6_DOOR).doorway
            return {"width": door.width_m, "alpha_min": math.degrees(dp.alpha_min_rad),
                    "alpha_max": math.degrees(dp.alpha_max_rad), "range": dp.range_m, "near": dp.near_m,
                    "setpoint": math.degrees(dp.setpoint_angle_rad), "clearance": m.clearance_m,
                    "far": setpoint_distance(door.width_m, dp.alpha_min_rad)}
        if name == "fig7":
            return {"min_angle": math.degrees(m.wall_params.min_angle_rad), "near": m.wall_params.near_m}
        if name == "fig8":
            return {"start": f"{FIG8_START.replace(',', ', ')} deg",
                    "texts": "", "facts": ""}
        if name == "fig9":
            shown = {h.gateway for hs in self.route_handovers().values() for h in hs if h.gateway}
            return {"n_gateways": len(m.gateways), "omitted": len(m.gateways) - len(shown)}
        G = m.graph
        kinds = [d["kind"] for _, d in G.nodes(data=True)]
        return {"n_places": kinds.count("place"), "n_gateways": kinds.count("gateway"),
                "n_edges": int(np.sum([bool(d.get("strategy")) for *_, d in G.edges(data=True)]))}

    def draw(self, name: str, path) -> Caption:
        """Draw figure ``name`` (one of :data:`FIGURE_NAMES`) to ``path``; returns its caption."""
        from vgnav.viz import paper_figures as pf

        if name in ("fig3", "fig5"):
            pair = self.figure3_pair() if name == "fig3" else self.figure5_pair()
            draw = pf.plot_figure3 if name == "fig3" else pf.plot_figure5
            draw(_panels(pair, line=name == "fig3"), path, f"{CAPTIONS[name].title} (the rendered camera)")
            return self.caption(name)
        if name == "fig4":
            runs = self.figure4_runs()
            pf.plot_figure4([r[:4] for r in runs], path, title=CAPTIONS["fig4"].title + " (simulated; mm)")
            facts = "; ".join(f"{h:g} deg: {ep.status.value}, within 2 cm / 1 deg after "
                              + ("never" if m["converged_after_m"] is None else f"{m['converged_after_m']:.1f} m")
                              for h, _, ep, _, m in runs)
            return self.caption("fig4", {"facts": f"Converged: {facts}."})
        if name == "fig6":
            pf.plot_figure6(self.model, FIG6_DOOR, path, self._title("fig6"))
            return self.caption("fig6")
        if name == "fig7":
            pf.plot_figure7(self.model, FIG7_CORNER, path, self._title("fig7"))
            return self.caption("fig7")
        if name == "fig8":
            result, handovers = self.fig8_run()
            pf.plot_figure8(self.model, self.nav.world, result, handovers, self.labels(), path, self._title("fig8"),
                            self.robot.camera.intrinsics.hfov_rad)
            texts = ", then ".join(h.text for h in handovers)
            status = f"{result.status.value}: {result.path_length_m:.1f} m in {result.time_s:.0f} s (simulated)"
            return self.caption("fig8", {"texts": texts, "facts": f"The run {status}."})
        if name == "fig9":
            shown = [h.gateway for hs in self.route_handovers().values() for h in hs if h.gateway]
            pf.plot_figure9(self.model, shown, self.labels(), path, self._title("fig9"))
            return self.caption("fig9")
        if name == "fig10":
            from vgnav.places.route_gateways import route_graph

            routes = self.route_handovers()
            R = route_graph(self.nav.graph, [routes["demo"], routes["fig8"]])
            goals = []
            last = routes["demo"][-1] if routes["demo"] else None
            if last is not None and last.gateway in R:
                goals.append((last.gateway, f"goal ({DEMO_GOAL.replace(',', ', ')} deg)"))
            pf.plot_figure10(self.nav.graph, R, self.labels(), path, self._title("fig10"), goals)
            return self.caption("fig10")
        raise ValueError(f"no figure {name!r}; the figures are {', '.join(FIGURE_NAMES)}")

    def _title(self, name: str) -> str:
        return f"{CAPTIONS[name].title} ({self.model.plan.name})"
