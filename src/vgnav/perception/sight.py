"""What a camera sees of a landmark map by projection: the visible part of each wall/floor line, the doorways'
posts in view (MODEL.md 2).

Visible means: in front of the camera, inside the image, within range and not occluded by walls. A wall/floor
line may be partly visible: its visible part is the longest run of it seen whole, with its two end points in the
image. The robot's recognition predicts its landmarks this way from its believed pose and its map
(:class:`~vgnav.perception.recognition.Recognition`); the simulator's geometric camera measures the true scene the
same way from the true pose (:class:`~vgnav.sim.geometric_sensor.GeometricSensor`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vgnav.geometry.se3 import se3_inverse
from vgnav.interfaces import LineObservation, PointObservation
from vgnav.perception.landmark_map import LandmarkMap, WallLandmark
from vgnav.perception.sight_kernel import floor_stretch_image, longest_unoccluded, visible_posts, visible_wall_parts
from vgnav.vision.camera import CameraIntrinsics

__all__ = ["Sight"]


@dataclass
class Sight:
    """The landmarks of ``scene`` a camera of ``intrinsics`` sees within ``max_range_m``, without noise.

    A wall's visible part is found by sight lines to points ``wall_inset_m``
    off its line into the room: the landmark walls are the floor plan's
    outline simplified at 3 cm (:mod:`~vgnav.floorplan.landmarks`), which may
    pass up to that far outside the plan's own free space (a slanted or
    stepped wall), so points just off the line can lie inside the real wall
    and every sight line to them would be cut. 4 cm is the inset the wall
    places are built with (:class:`~vgnav.places.wall_place.WallPlaceParams`).
    Occlusion is sampled every ``occlusion_step_m`` along a wall, a partly occluded wall's visible ends bisected
    to ``refine_tol_m``.
    """

    scene: LandmarkMap
    intrinsics: CameraIntrinsics
    max_range_m: float
    occlusion_step_m: float = 0.05
    wall_inset_m: float = 0.04
    refine_tol_m: float = 1e-3

    def posts(self, wTc: np.ndarray, attend=None, cTw: np.ndarray | None = None) -> tuple[PointObservation, ...]:
        """The doorways' posts in view from ``wTc`` (of the doorways in ``attend``, when given), each in sight."""
        cTw = se3_inverse(wTc) if cTw is None else cTw
        eye = wTc[:3, 3]
        points = []
        doors = self.scene.door_sides()
        if len(doors.ids):
            K = self.intrinsics
            index, side, xy, uv = visible_posts(cTw, eye, doors.midpoints, doors.normals, doors.posts, K.fx_px, K.fy_px,
                                                K.cx_px, K.cy_px, float(K.width_px), float(K.height_px),
                                                float(self.max_range_m))
            if attend is not None:
                keep = [doors.ids[j // 2] in attend for j in index]
                index, xy, uv = index[keep], xy[keep], uv[keep]
            if len(index):
                seen = self.scene.line_of_sight(eye[:2], doors.sight[index // 2, side[index // 2], index % 2])
                for j, x, u in zip(index[seen], xy[seen], uv[seen]):
                    points.append(PointObservation(doors.ids[j // 2], int(j % 2), u, x))
        return tuple(points)

    def lines(self, wTc: np.ndarray, attend=None, cTw: np.ndarray | None = None) -> tuple[LineObservation, ...]:
        """The wall/floor lines seen from ``wTc`` (of the walls in ``attend``, when given)."""
        cTw = se3_inverse(wTc) if cTw is None else cTw
        eye = wTc[:3, 3]
        lines = []
        scene = self.scene
        walls = scene.walls
        parts = visible_wall_parts(cTw, scene.wall_starts[:, :2], scene.wall_ends[:, :2], scene.wall_lengths, eye,
                                   np.asarray(self.intrinsics.normalized_bounds), 1e-3, float(self.max_range_m))
        for k in np.flatnonzero(~np.isnan(parts[:, 0])):
            if attend is not None and walls[k].id not in attend:
                continue
            obs = self._wall_observation(walls[k], (parts[k, 0], parts[k, 1]), cTw, eye)
            if obs is not None:
                lines.append(obs)
        return tuple(lines)

    def _wall_observation(self, wall: WallLandmark, t, cTw, eye) -> LineObservation | None:
        """The line of a wall's stretch ``t = (t0, t1)`` (m along it: the part imaged and within range,
        :func:`~vgnav.perception.sight_kernel.visible_wall_parts`), cut to its longest unoccluded run (sight lines
        to points ``wall_inset_m`` off it into the room, its ends bisected to ``refine_tol_m``:
        :func:`~vgnav.perception.sight_kernel.longest_unoccluded`)."""
        (sx, sy), (dx, dy) = wall.start, wall.direction
        off = self.wall_inset_m * wall.normal
        ok, t0, t1 = longest_unoccluded(float(eye[0]), float(eye[1]), float(sx), float(sy), float(dx), float(dy),
                                        float(off[0]), float(off[1]), float(t[0]), float(t[1]),
                                        self.scene.obstacle_edges, float(self.occlusion_step_m),
                                        float(self.refine_tol_m))
        if not ok:
            return None
        K = self.intrinsics
        uv, xy = np.empty((2, 2)), np.empty((2, 2))
        rho, theta = floor_stretch_image(cTw, float(sx), float(sy), float(dx), float(dy), t0, t1, K.fx_px, K.fy_px,
                                         K.cx_px, K.cy_px, uv, xy)
        return LineObservation(wall.id, rho, theta, uv, xy)
