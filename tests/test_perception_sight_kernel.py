"""The wall view's compiled fast path (perception.sight_kernel.visible_wall_parts) against the projected
segments it replaces, cut to the camera's range."""


import numpy as np
import pytest
from free_points import MAPS, free_points

from vgnav.floorplan.loaders import load_floor_plan
from vgnav.perception.sight_kernel import visible_wall_parts
from vgnav.platform import world_T_camera
from vgnav.sim.world import World
from vgnav.vision.lines import project_segments


@pytest.mark.parametrize("path", MAPS)
def test_visible_wall_parts_are_the_projected_segments_within_range(path, robot):
    world = World(load_floor_plan(path))
    K, r = robot.camera.intrinsics, robot.camera.max_range_m
    rng = np.random.default_rng(11)
    seen = 0
    for eye in free_points(world.plan, rng, 60):
        th, pan, tilt = rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1), rng.uniform(0.0, 0.3)
        wTc = world_T_camera(eye[0], eye[1], th, pan, tilt, robot.camera.offset_m)
        cTw = np.linalg.inv(wTc)
        e = wTc[:3, 3]
        parts = visible_wall_parts(cTw, world.wall_starts[:, :2], world.wall_ends[:, :2], world.wall_lengths, e,
                                   np.asarray(K.normalized_bounds), 1e-3, r)
        P1 = world.wall_starts @ cTw[:3, :3].T + cTw[:3, 3]
        P2 = world.wall_ends @ cTw[:3, :3].T + cTw[:3, 3]
        seg = project_segments(P1, P2, K)
        for k, wall in enumerate(world.walls):
            expected = None
            if seg.visible[k]:
                q = seg.ends_cam[k] @ wTc[:3, :3].T + wTc[:3, 3]
                t = np.sort((q[:, :2] - wall.start) @ wall.direction)
                s, d = np.array([*wall.start, 0.0]) - e, np.array([*wall.direction, 0.0])
                b, c = s @ d, s @ s - r * r
                if b * b - c >= 0:
                    lo, hi = max(t[0], -b - np.sqrt(b * b - c)), min(t[1], -b + np.sqrt(b * b - c))
                    expected = (lo, hi) if hi - lo > 1e-6 else None
            if expected is None:
                assert np.isnan(parts[k]).all(), (wall.id, parts[k])
            else:
                seen += 1
                np.testing.assert_allclose(parts[k], expected, atol=1e-9)
    assert seen > 60
