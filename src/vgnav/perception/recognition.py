"""Recognition: the robot's landmarks found in its camera's frames by prediction, without ids.

:class:`Recognition` is the robot's :class:`~vgnav.interfaces.ports.Perception` for an image camera. It predicts,
from the robot's *believed* camera pose (its localization, :class:`~vgnav.interfaces.ports.Localization`: never the
world's pose) and its map (:class:`~vgnav.perception.landmark_map.LandmarkMap`: the floor plan it was given, the
doors' posts at their floor contacts), which landmarks are in view and where (:class:`~vgnav.perception.sight.Sight`
of the map from the believed pose), then associates detections with them inside gates
(:mod:`vgnav.vision.association`). The frame is rendered and its segments detected only in windows round those
gates (:mod:`vgnav.vision.attention`; a window's pixels are the whole image's there, the camera's
:class:`~vgnav.interfaces.ports.CameraFrame`), the whole frame when the windows would cover half of it. Every
doorway the prediction has in view competes for the posts found (all doors look alike); one not attended whose
posts are predicted beyond the image's edge competes by its gate alone. A landmark recognised in the last frames is
*tracked*: the prediction is moved by the last frame's innovation and the gate is the small ``track_gate``, and it is
found again by moving edges (:mod:`vgnav.vision.moving_edges`: short profiles across its predicted edges,
``track_search`` either side, only their pixels read), the windows' detector deciding in ``track_gate`` where the
tracker declines; a tracked doorway predicted at or beyond the image's edge keeps its track (it is not looked for
afresh while out of view). One not seen for ``track_frames`` frames is looked for again in the gate its pose
uncertainty gives (the localization's covariance, ``gate_sigmas`` wide); a doorway whose gate covers the image and
which the whole frame did not show is searched for again ``FULL_SEARCH_EVERY`` frames later, not every frame. A
landmark found within ``FIX_INNOVATION_PX`` of where it was predicted confirms the believed pose: an update of the
localization (a wall line confirms the heading; a doorway, or two walls at an angle, the position too). What it
looked for and could not name is listed with the reason (``not_found``, ``ambiguous``) in the measurement's
``missing``.

The door posts: a camera's doorway posts are the inner vertical edges of its frame, and their depth comes from where
they meet the floor (back-projected; a post's image alone, two bearings and the width, would leave the robot anywhere
on a horopter). So the robot's map of a camera's doorways has their posts at height 0 (its perception section) and
door servoing looks down by :func:`~vgnav.perception.camera_models.floor_contact_tilt_rad` to keep them in view down
to its setpoint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from vgnav.interfaces import (LineObservation, Localization, Measurement, PointObservation, PoseFix,
                              Sensing)
from vgnav.perception.frame_looks import FULL_FRAME_FRACTION, FrameLooks
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.perception.recognition_kernel import door_points_image, doors_near
from vgnav.perception.sight import Sight
from vgnav.places.fix_sight import WALLS_FIX_MIN_ANGLE_RAD
from vgnav.vision.association import (NOT_FOUND, Gate, associate_line, depth_gate, door_pairs, floor_point,
                                      gate_from_uncertainty, resolve_doors, tracked_pair)
from vgnav.vision.attention import MARGIN_PX, box_around, line_windows
from vgnav.vision.detection import MIN_SEGMENT_PX
from vgnav.vision.lines import line_through_image_points
from vgnav.vision.moving_edges import track_line

__all__ = ["Recognition", "FULL_FRAME_FRACTION", "FULL_SEARCH_EVERY", "FIX_INNOVATION_PX", "PREDICTION_STEP_M"]


FULL_SEARCH_EVERY = 3
"""A doorway searched for in the whole frame (its gate covering the image) and not found there is searched for
again this many frames later, not every frame: a whole frame costs as much as some 25 tracked ones, and from one
frame to the next the view moves a few pixels (``not_found`` meanwhile)."""


@dataclass
class Recognition:
    """The robot's perception for an image camera (module docstring): detections in each frame named after the
    landmarks of ``landmark_map`` they are recognised as. The believed pose comes from the run (:meth:`follow`): its
    ``localization`` (the pose's uncertainty, for the gates; the fixes the recognised landmarks confirm) and its
    ``camera_pose()`` (the believed camera pose now); ``noise_px``: Gaussian noise (sigma, px) added to the named
    features' image points, drawn from ``rng``; ``gate_sigmas``: a gate's half-width in sigmas of the pose's
    uncertainty."""

    landmark_map: LandmarkMap
    intrinsics: object
    max_range_m: float
    gate_sigmas: float = 3.0
    track_gate: Gate = Gate(8.0, 3.0)
    # the moving edges' search either side of a tracked prediction: frame-to-frame innovations on the demo's routes
    # at 320 x 240 are 1 px (lines, 99.9 %) and 2.2 px (posts, the largest); a wider one declines to the windows
    track_search: Gate = Gate(4.0, 3.0)
    track_frames: int = 5
    noise_px: float = 0.0
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    observer: object = None  # observer(t_s, image, measurement) each frame (e.g. viz.camera_view.CameraLog)
    keep_images: bool = False  # whether the measurements handed on keep their image (memory: W x H x 3 each)
    moving_edges: bool = True  # tracked wall lines and doorways followed across their edges (vgnav.vision.moving_edges)
    localization: Localization | None = field(default=None, init=False, repr=False)
    camera_pose: Callable[[], np.ndarray] | None = field(default=None, init=False, repr=False)
    _predictor: Sight = field(init=False, repr=False)
    _tracks: dict = field(default_factory=dict, init=False, repr=False)
    _frame: int = field(default=0, init=False, repr=False)
    _door_mid: np.ndarray | None = field(default=None, init=False, repr=False)
    _wall_ids: frozenset | None = field(default=None, init=False, repr=False)
    _door_reach: np.ndarray | None = field(default=None, init=False, repr=False)
    _whole_misses: dict = field(default_factory=dict, init=False, repr=False)  # doorway: frame it was last missed in

    def __post_init__(self):
        # the prediction only places the gates (the detections give the ends): occlusion to 5 cm is enough
        self._predictor = Sight(self.landmark_map, self.intrinsics, self.max_range_m,
                                occlusion_step_m=PREDICTION_STEP_M, refine_tol_m=PREDICTION_STEP_M / 4)

    def follow(self, localization: Localization, camera_pose: Callable[[], np.ndarray]) -> None:
        """Take the believed pose from the run's ``localization`` and ``camera_pose()`` from now on; tracks start
        afresh."""
        self.localization, self.camera_pose = localization, camera_pose
        self._tracks, self._whole_misses = {}, {}

    def perceive(self, sensing: Sensing, attend=None) -> Measurement | None:
        """The landmarks recognised in the frame the body sensed (None when it gave none)."""
        if sensing.frame is None:
            return None
        return self.recognise(sensing.t_s, sensing.frame, attend)

    def recognise(self, t_s: float, frame, attend=None) -> Measurement:
        """The landmarks (of ``attend``, when given) recognised in ``frame``, captured at ``t_s``."""
        if self.localization is None:
            raise RuntimeError("Recognition needs the robot's belief: call follow() first")
        self._frame += 1
        believed = self.camera_pose()
        if self._wall_ids is None:
            self._wall_ids = frozenset(w.id for w in self.landmark_map.walls)
        # the walls' lines are predicted by projection; the doorways below, each for its own association
        predicted = self._predictor.lines(believed, self._wall_ids if attend is None
                                          else self._wall_ids.intersection(attend))
        # the pose's uncertainty (one sigma), grown with the odometry driven since the last fixes
        cov = self.localization.covariance
        sigmas = (math.sqrt(cov[0, 0]), math.sqrt(cov[2, 2]))
        looks = FrameLooks(frame)
        lines, confirmed_lines, missing = self._recognise_lines(predicted, looks, believed, sigmas)
        candidates, predictions, gates = self._door_candidates(looks, believed, sigmas, attend)
        points, missing_doors, fixed = self._name_doors(candidates, predictions, gates, believed, attend)
        self._confirm(fixed, confirmed_lines)
        image = frame.image() if self.observer is not None or self.keep_images else None
        out = Measurement(t_s, tuple(points), tuple(lines), looks.all_segments(), image, tuple(missing + missing_doors))
        if self.observer is not None:
            self.observer(t_s, image, out)
        return out

    def _recognise_lines(self, predicted: list, looks: FrameLooks, believed, sigmas) -> tuple[list, list, list]:
        """``(lines, confirmed, missing)``: the wall lines ``predicted`` found in the frame (:meth:`_find_line`) as
        noisy :class:`LineObservation`; the ``(direction, normal)`` of those within ``FIX_INNOVATION_PX`` of their
        prediction (they confirm the heading); the ``(id, reason)`` of those not found. Those found are tracked."""
        lines, confirmed, missing = [], [], []
        for ln in predicted:
            found, why = self._find_line(ln, looks, believed, sigmas)
            if found is None:
                missing.append((ln.landmark_id, why))
                continue
            lines.append(self._line_observation(ln.landmark_id, found))
            self._remember(ln.landmark_id, ln.ends_uv, found.ends_uv)
            if _off_predicted_line(found.ends_uv, ln.ends_uv) <= FIX_INNOVATION_PX:
                wall = self.landmark_map.landmark(ln.landmark_id)
                confirmed.append((wall.direction, wall.normal))
        return lines, confirmed, missing

    def _find_line(self, ln, looks: FrameLooks, believed, sigmas) -> tuple:
        """``(found, why)``: the predicted wall line ``ln`` found in the frame, or None and the reason. A tracked line
        is moved by its last innovation, gated by ``track_gate`` and followed by moving edges (``track_search``
        either side); one not tracked is gated by the pose's uncertainty (``sigmas``: one sigma of position, m,
        and heading, rad), and one imaged shorter than ``MIN_SEGMENT_PX`` is not looked for. Where the tracker
        does not confirm it, the line is associated with the segments detected in its gate's windows."""
        K = self.intrinsics
        track = self._track(ln.landmark_id)
        if track is None and math.dist(*ln.ends_uv.tolist()) < MIN_SEGMENT_PX:
            return None, NOT_FOUND  # imaged too short for the detector to find
        ends = ln.ends_uv if track is None else track(ln.ends_uv)
        gate = self.track_gate if track is not None else gate_from_uncertainty(
            _floor_points(ln.ends_uv, believed, K), believed, K, *sigmas, self.gate_sigmas)
        found = (track_line(looks.frame.profiles, ends, K, self.track_search.px, gate.px)
                 if track is not None and self.moving_edges else None)
        why = None
        if found is None:  # not tracked, or the tracker could not confirm it: detected in its gate's windows
            segs = looks.segments(line_windows(ends, gate.px, gate.px, K.width_px, K.height_px))
            found, why = associate_line(segs, ends, K, gate)
        return found, why

    def _line_observation(self, landmark_id: str, found) -> LineObservation:
        """The line ``found`` as the measurement reports it: its ends with the image noise (``noise_px``) and the
        line through them (normalized ``(rho, theta)``), the line as found when no noise is added."""
        uv = self._noisy(found.ends_uv)
        if uv is found.ends_uv:  # no noise added: the line as found
            xy, rho, theta = found.ends_xy, found.rho, found.theta
        else:
            xy = _normalized(uv, self.intrinsics)
            rho, theta = line_through_image_points(xy[0], xy[1])
        return LineObservation(landmark_id, rho, theta, uv, xy)

    def _door_candidates(self, looks: FrameLooks, believed, sigmas, attend) -> tuple[dict, dict, dict]:
        """``(candidates, predictions, gates)`` of the doorways the prediction has in view: each one's post pairs
        found (:meth:`_door_pairs`), its untracked predicted floor contacts (px), and its ``(contacts, gate, depth
        gate)``. Every doorway in view competes for the detected posts (all doors look alike; an unattended one
        predicted across the image's edge by its gate alone), the attended ones are reported; while no doorway is
        attended (following a wall), none is looked for."""
        K = self.intrinsics
        candidates, predictions, gates = {}, {}, {}
        ahead = self._doors_ahead(believed)
        if attend is not None and not any(door.id in attend for door in ahead):
            ahead = []
        for door in ahead:
            posts_w = door.posts_facing(believed[:3, 3][:2])
            pred = _door_prediction(posts_w, believed, K)
            untracked = pred["contacts"]
            track = self._track(door.id)
            if track is not None:
                pred["contacts"] = track(untracked)
            gate = self.track_gate if track is not None else gate_from_uncertainty(
                posts_w, believed, K, *sigmas, self.gate_sigmas)
            if not self._door_looked_for(door, track is not None, posts_w, believed, pred["contacts"], gate):
                continue
            depth = depth_gate(posts_w, believed, K, sigmas[0], self.gate_sigmas)
            gates[door.id] = (pred["contacts"], gate, depth)
            if not (attend is None or door.id in attend or _in_image(pred["contacts"], K, self.track_gate.px)):
                continue  # an unattended doorway predicted across the image's edge: its gate alone competes
            predictions[door.id] = untracked
            candidates[door.id] = self._door_pairs(door, looks, pred, gate, depth, track is not None, believed)
        return candidates, predictions, gates

    def _door_looked_for(self, door, tracked: bool, posts_w, believed, contacts_uv, gate: Gate) -> bool:
        """Whether the doorway is looked for in this frame: in view by the prediction (:meth:`_door_in_view`) and,
        ``tracked`` to the image's edge or beyond it, inside the image grown by ``track_gate``; there it keeps its
        track (it does not age), and out of the view it is not looked for (nor acquired in the wide gate)."""
        K = self.intrinsics
        if tracked and not _in_image(contacts_uv, K, -self.track_gate.px):
            self._tracks[door.id] = (self._frame, self._tracks[door.id][1])
            if not _in_image(contacts_uv, K, self.track_gate.px):
                return False
        return self._door_in_view(door, posts_w, believed, contacts_uv, gate)

    def _door_pairs(self, door, looks: FrameLooks, pred: dict, gate: Gate, depth, tracked: bool, believed) -> list:
        """The candidate post pairs of a doorway predicted at ``pred``: a ``tracked`` one found again across its
        posts' edges by moving edges; else those of the segments detected in its posts' windows
        (:func:`~vgnav.vision.association.door_pairs`), none while a search of the whole frame (its windows
        covering it) was in vain fewer than ``FULL_SEARCH_EVERY`` frames ago."""
        K = self.intrinsics
        pair = (tracked_pair(looks.frame.profiles, pred, believed, K, door.doorway.width_m, self.track_search,
                             depth=depth)
                if tracked and self.moving_edges else None)
        if pair is not None:  # tracked, and found again across its posts' edges
            return [pair]
        windows = _post_windows(pred, gate, K)
        whole = looks.covers_frame(windows)
        if whole and self._frame - self._whole_misses.get(door.id, -FULL_SEARCH_EVERY) < FULL_SEARCH_EVERY:
            return []  # searched for in the whole frame lately, in vain: not again yet
        pairs = door_pairs(looks.grey, looks.segments(windows), pred, believed, K, door.doorway.width_m, gate,
                           depth=depth)
        if whole and not pairs:
            self._whole_misses[door.id] = self._frame
        return pairs

    def _name_doors(self, candidates: dict, predictions: dict, gates: dict, believed, attend) -> tuple:
        """``(points, missing, fixed)``: the doorways named among the ``candidates`` (:func:`resolve_doors`), the
        attended ones' posts as noisy :class:`PointObservation` and the ``(id, reason)`` of those not found; ``fixed``
        when one is within ``FIX_INNOVATION_PX`` of its untracked prediction (the whole pose confirmed). Each one
        named is tracked from now on, attended or not (its gate shrinks)."""
        K = self.intrinsics
        points, missing, fixed = [], [], False
        for door_id, (found, why) in resolve_doors(candidates, gates, believed, K).items():
            if found is not None and np.max(np.linalg.norm(found - predictions[door_id], axis=1)) <= FIX_INNOVATION_PX:
                fixed = True  # a doorway where predicted: the whole pose confirmed
            if found is not None:  # named: tracked from now on, attended or not (its gate shrinks)
                self._remember(door_id, predictions[door_id], found)
            if attend is not None and door_id not in attend:
                continue
            if found is None:
                missing.append((door_id, why))
                continue
            uv = self._noisy(found)
            xy = _normalized(uv, K)
            for i in range(2):
                points.append(PointObservation(door_id, i, uv[i], xy[i]))
        return points, missing, fixed

    def _confirm(self, fixed: bool, confirmed_lines: list) -> None:
        """The believed pose confirmed by landmarks found where they were predicted: a doorway, or two wall lines at
        ``WALLS_FIX_MIN_ANGLE_RAD`` or more, fix the position and the heading; a wall line the heading (a fix across
        it, ``normal``)."""
        if not fixed and not confirmed_lines:
            return
        full = fixed or any(abs(float(a[0] * b[1] - a[1] * b[0])) >= math.sin(WALLS_FIX_MIN_ANGLE_RAD)
                            for a, _ in confirmed_lines for b, _ in confirmed_lines)
        x, y, theta = self.localization.pose  # the belief confirmed as it is (weight 0: nothing to correct)
        self.localization.update(PoseFix(np.array([x, y]), theta, 0.0, None if full else confirmed_lines[0][1]))

    def _doors_ahead(self, wTc) -> list:
        """The map's doorways that may be in view from ``wTc``: within range (and a doorway's width) and not wholly
        behind the camera (a cheap first cut; :meth:`_door_in_view` decides)."""
        doors = self.landmark_map.doors
        if not doors:
            return []
        if self._door_mid is None:
            self._door_mid = np.array([d.doorway.midpoint for d in doors], float).reshape(-1, 2)
            self._door_reach = np.array([d.doorway.width_m for d in doors], float) + 0.5
        return [doors[k] for k in doors_near(self._door_mid, self._door_reach, float(wTc[0, 3]), float(wTc[1, 3]),
                                              float(wTc[0, 2]), float(wTc[1, 2]), float(self.max_range_m))]

    def _door_in_view(self, door, posts, wTc, contacts_uv, gate: Gate) -> bool:
        """Whether a doorway's two posts may be in the image by the prediction: in front of the camera, within
        range, in sight by the map, and inside the image grown by the gate (a post predicted just outside
        may be just inside)."""
        (u0, v0), (u1, v1) = contacts_uv.tolist()
        if not (math.isfinite(u0) and math.isfinite(v0) and math.isfinite(u1) and math.isfinite(v1)):
            return False
        ex, ey = float(wTc[0, 3]), float(wTc[1, 3])
        (ax, ay), (bx, by) = posts[0, :2].tolist(), posts[1, :2].tolist()
        if math.hypot(ax - ex, ay - ey) > self.max_range_m or math.hypot(bx - ex, by - ey) > self.max_range_m:
            return False
        K = self.intrinsics
        m = min(gate.px, max(K.width_px, K.height_px))
        if not (-m <= u0 <= K.width_px + m and -m <= u1 <= K.width_px + m
                and -m <= v0 <= K.height_px + m and -m <= v1 <= K.height_px + m):
            return False
        eye = (ex, ey)
        return bool(np.all(self.landmark_map.line_of_sight(eye, door.sight_points(eye))))

    # --- tracking ------------------------------------------------------------------------------

    def _remember(self, landmark_id, predicted_uv, found_uv) -> None:
        self._tracks[landmark_id] = (self._frame, np.asarray(found_uv, float) - np.asarray(predicted_uv, float))

    def _track(self, landmark_id):
        """A function moving a prediction by the landmark's last innovation, or None when it is not tracked.
        For a line the innovation is taken at its predicted ends' nearest points (their shift along the
        line's normal), so a line whose visible part changed is moved only across itself."""
        t = self._tracks.get(landmark_id)
        if t is None or self._frame - t[0] > self.track_frames:
            return None
        shift = t[1]

        is_line = landmark_id.startswith("wall:")
        (s0u, s0v), (s1u, s1v) = shift.tolist() if shift.shape == (2, 2) else ((0.0, 0.0), (0.0, 0.0))

        def move(uv):
            uv = np.asarray(uv, float)
            if is_line and uv.shape == (2, 2):
                (au, av), (bu, bv) = uv.tolist()
                du, dv = bu - au, bv - av
                norm = max(math.sqrt(du * du + dv * dv), 1e-12)
                nu, nv = -dv / norm, du / norm
                k = ((s0u * nu + s0v * nv) + (s1u * nu + s1v * nv)) / 2.0  # the shifts' mean along the normal
                return uv + np.array([k * nu, k * nv])
            return uv + shift
        return move

    def _noisy(self, uv: np.ndarray) -> np.ndarray:
        return uv + self.rng.normal(0.0, self.noise_px, uv.shape) if self.noise_px > 0 else uv


PREDICTION_STEP_M = 0.2  # the predictor's occlusion sampling along a wall (its ends bisected to a quarter of it)

FIX_INNOVATION_PX = 4.0
"""A landmark found this near (px) its untracked prediction confirms the believed pose: the uncertainty's growth
with odometry starts again from there (a wall line: the heading; a doorway, or two walls at
``WALLS_FIX_MIN_ANGLE_RAD`` or more: the position too)."""


def _off_predicted_line(found_uv, predicted_uv) -> float:
    """The largest distance (px) of the found line's ends from the predicted line (infinite)."""
    (px, py), (qx, qy) = np.asarray(predicted_uv, float).tolist()
    dx, dy = qx - px, qy - py
    n = max(math.hypot(dx, dy), 1e-12)
    return max(abs((u - px) * -dy + (v - py) * dx) / n for u, v in np.asarray(found_uv, float).tolist())


def _floor_points(ends_uv, wTc, K) -> np.ndarray:
    """The floor points (N, 3) imaged at ``ends_uv`` from ``wTc``."""
    pts = [floor_point(uv, wTc, K) for uv in ends_uv]
    return np.array([[*p, 0.0] for p in pts if p is not None]).reshape(-1, 3)


POST_LOOK_PX = 40.0
"""How far (px) up a post and along the floor line beside it the detector looks from the predicted floor contact
(the post's edge needs 15 px, the floor line's piece starts within 20 px of the corner)."""


def _normalized(uv, K) -> np.ndarray:
    """Pixels (2, 2) to normalized coordinates, ``x = (u - cx) / fx``, ``y = (v - cy) / fy``."""
    (u0, v0), (u1, v1) = np.asarray(uv, float).tolist()
    return np.array([[(u0 - K.cx_px) / K.fx_px, (v0 - K.cy_px) / K.fy_px],
                     [(u1 - K.cx_px) / K.fx_px, (v1 - K.cy_px) / K.fy_px]])


def _in_image(uv, K, margin_px: float) -> bool:
    """Whether every image point ``uv`` (N, 2) lies inside the image grown by ``margin_px``."""
    w, h = K.width_px + margin_px, K.height_px + margin_px
    return all(-margin_px <= u <= w and -margin_px <= v <= h for u, v in np.asarray(uv, float).tolist())


def _post_windows(pred: dict, gate, K) -> list:
    """A window round each of a doorway's predicted posts: from the floor contact up the post and along the floor
    line beyond it, ``POST_LOOK_PX`` at most, grown by the gate."""
    out = []
    for i in range(2):
        c = pred["contacts"][i]
        pts = [c]
        for q in (pred["tops"][i], pred["floor_out"][i]):
            v = q - c
            n = float(np.hypot(*v))
            pts.append(c + v * min(1.0, POST_LOOK_PX / n) if n > 0 else c)
        box = box_around(np.array(pts), gate.px + MARGIN_PX, K.width_px, K.height_px)
        if box is not None:
            out.append(box)
    return out


def _door_prediction(posts_w, wTc, K) -> dict:
    """The image of a doorway's posts (``posts_w``: those of the face towards the eye) from ``wTc`` as
    :func:`~vgnav.vision.association.associate_door` takes it: the floor contacts, a point 0.5 m up each post, the
    floor 0.05 m beyond each post (``outward``, from the contact) and 0.6 m beyond (``floor_out``), A's frame lying
    beyond A away from B and B's beyond B."""
    uv = door_points_image(np.asarray(posts_w, float), np.ascontiguousarray(wTc, float), K.fx_px, K.fy_px, K.cx_px,
                            K.cy_px)
    c = uv[0:2]
    return {"contacts": c, "tops": uv[2:4], "outward": uv[4:6] - c, "floor_out": uv[6:8]}


