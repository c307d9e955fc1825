"""The compiled and vectorized fast paths (occlusion, wall view, doors, clearance, the reduced roadmap, A*) against the definitions they replace."""

from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString

from vgnav.floorplan.loaders import load_floor_plan
from vgnav.platform import world_T_camera
from vgnav.perception.sight_kernel import visible_wall_parts
from vgnav.sim.world import World
from vgnav.vision.lines import project_segments

MAPS = ["default", str(Path(__file__).parent / "data" / "maps" / "0a1b29dba355df2ab02630133187bfab.json")]


def _eyes(plan, rng, n):
    fs = plan.free_space
    x0, y0, x1, y1 = fs.bounds
    out = []
    while len(out) < n:
        p = rng.uniform([x0, y0], [x1, y1])
        if fs.contains(shapely.Point(p)):
            out.append(p)
    return out


@pytest.mark.parametrize("path", MAPS)
def test_sight_lines_and_triangles_agree_with_shapely(path):
    world = World(load_floor_plan(path))
    fs, rng = world.plan.free_space, np.random.default_rng(7)
    x0, y0, x1, y1 = fs.bounds
    blocked_lines = blocked_triangles = 0
    for eye in _eyes(world.plan, rng, 25):
        targets = rng.uniform([x0, y0], [x1, y1], (40, 2))
        d = eye - targets
        dist = np.linalg.norm(d, axis=1)
        pulled = targets + d * (np.minimum(1e-3, 0.5 * dist) / dist)[:, None]
        lines = shapely.linestrings(np.stack([np.broadcast_to(eye, targets.shape), pulled], axis=1))
        expected = ~shapely.intersects(lines, _obstacles(world))
        np.testing.assert_array_equal(world.line_of_sight(eye, targets), expected)
        blocked_lines += int((~expected).sum())
        for a, b in zip(targets[::2], targets[1::2]):
            tri = shapely.polygons([eye, a, b, eye])
            expected_clear = not shapely.intersects(tri, _obstacles(world))
            assert world.sees_whole_segment(eye, a, b) == expected_clear
            blocked_triangles += not expected_clear
    assert 0 < blocked_lines < 25 * 40 and 0 < blocked_triangles < 25 * 20  # both answers occur


def _obstacles(world):
    """The world's obstacles as one shapely geometry: the free space's boundary and the panels."""
    return shapely.union_all([world.plan.free_space.boundary, *world.blocks])


def test_a_pillar_inside_the_sight_triangle_blocks_it():
    from shapely.geometry import Polygon

    from vgnav import FloorPlan

    room = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)], [[(4, 4.5), (4, 5.5), (5, 5.5), (5, 4.5)]])
    world = World(FloorPlan(room, ()))
    assert not world.sees_whole_segment((1.0, 5.0), (9.0, 2.0), (9.0, 8.0))  # the pillar lies inside: no side crossed
    assert world.sees_whole_segment((1.0, 5.0), (9.0, 8.0), (9.0, 9.0))


@pytest.mark.parametrize("path", MAPS)
def test_visible_wall_parts_are_the_projected_segments_within_range(path, robot):
    world = World(load_floor_plan(path))
    K, r = robot.camera.intrinsics, robot.camera.max_range_m
    rng = np.random.default_rng(11)
    seen = 0
    for eye in _eyes(world.plan, rng, 60):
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


@pytest.mark.parametrize("path", MAPS)
def test_clearance_agrees_with_shapely_inside_and_out_and_with_a_panel(path):
    world = World(load_floor_plan(path))
    x0, y0, x1, y1 = world.plan.free_space.bounds
    c = world.plan.free_space.representative_point()
    blocked = world.block_door(world.doors[0].id) if world.doors else world.with_blocks(
        [LineString([(c.x - 0.5, c.y), (c.x + 0.5, c.y)])])
    x0, y0, x1, y1 = world.plan.free_space.bounds
    rng = np.random.default_rng(5)
    outside = 0
    for w in (world, blocked):
        for p in rng.uniform([x0 - 1, y0 - 1], [x1 + 1, y1 + 1], (300, 2)):
            q = shapely.Point(p)
            d = _obstacles(w).distance(q)
            expected = (d if w.plan.free_space.covers(q) else -d) - 0.2
            assert w.clearance_m(p[0], p[1], 0.2) == pytest.approx(expected, abs=1e-12)
            outside += expected < -0.2
    assert 0 < outside < 600
    if world.doors:
        door = world.doors[0].doorway
        mid = 0.5 * (np.asarray(door.post_a) + np.asarray(door.post_b))
    else:
        mid = np.array([c.x + 0.2, c.y])
    assert blocked.clearance_m(*mid) == pytest.approx(0.0, abs=1e-9)  # on the panel
    assert world.clearance_m(*mid) > 0.3


@pytest.mark.parametrize("path", MAPS)
def test_the_doors_posts_projected_together_are_each_doors_own(path, robot):
    """The sensor's door posts (all doors at once, :meth:`World.door_sides`) against each door projected alone
    from its face on the eye's side, seen within range and in sight (thick walls' faces included)."""
    from vgnav.floorplan.landmarks import extract_landmarks
    from vgnav.sim.geometric_sensor import GeometricSensor
    from vgnav.vision.camera import project_points

    plan = load_floor_plan(path)
    world = World.for_robot(plan, robot, extract_landmarks(plan))
    sensor = GeometricSensor.for_robot(world, robot)
    rng, compared = np.random.default_rng(2), 0
    for eye in _eyes(plan, rng, 150):
        wTc = world_T_camera(eye[0], eye[1], rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1), rng.uniform(0, 0.3),
                             robot.camera.offset_m)
        cTw, e = np.linalg.inv(wTc), wTc[:3, 3]
        expected = []
        for door in world.doors:
            posts = door.posts_facing(e[:2])
            proj = project_points(posts @ cTw[:3, :3].T + cTw[:3, 3], sensor.intrinsics)
            ok = proj.in_image & (np.linalg.norm(posts - e, axis=1) <= sensor.max_range_m)
            ok &= world.line_of_sight(e[:2], door.sight_points(e[:2]))
            expected += [(door.id, int(i), proj.uv[i]) for i in np.flatnonzero(ok)]
        got = sensor.true_measurement(0.0, wTc).points
        assert [(p.landmark_id, p.index) for p in got] == [x[:2] for x in expected]
        for p, x in zip(got, expected):
            np.testing.assert_allclose(p.uv, x[2], atol=1e-9)
        compared += len(got)
    assert compared > 20


@pytest.mark.parametrize("path", MAPS)
def test_the_reduced_roadmap_gives_the_shortest_paths_of_the_full_visibility_graph(path):
    """Reflex vertices and the segments tangent at both ends only (the reduced visibility graph) against every
    vertex pair in sight: the same path lengths between random points (and the same unreachable ones)."""
    import networkx as nx

    from vgnav.geometry.roadmap import VisibilityRoadmap

    region = load_floor_plan(path).free_space.buffer(-0.35)
    rm = VisibilityRoadmap(region)
    parts = getattr(rm._poly, "geoms", [rm._poly])
    verts = np.array([c for g in parts for r in [g.exterior, *g.interiors] for c in list(r.coords)[:-1]], float)
    assert len(rm.vertices) < len(verts)
    full = nx.Graph()
    i, j = np.triu_indices(len(verts), 1)
    ok = rm.in_sight(verts[i], verts[j])
    full.add_weighted_edges_from((a, b, float(np.linalg.norm(verts[a] - verts[b]))) for a, b in zip(i[ok], j[ok]))
    rng = np.random.default_rng(3)
    x0, y0, x1, y1 = region.bounds
    pts = [p for p in rng.uniform([x0, y0], [x1, y1], (400, 2)) if region.contains(shapely.Point(p))][:24]
    via_vertex = 0
    for g in pts[:4]:
        lengths = rm.lengths_to(g, np.array(pts))
        for p, got in zip(pts, lengths):
            if rm.in_sight(p, g)[0]:
                assert got == pytest.approx(np.linalg.norm(p - g), abs=1e-9)
                continue
            H = full.copy()
            for name, q in (("p", p), ("g", g)):
                H.add_weighted_edges_from((name, int(k), float(np.linalg.norm(verts[k] - q)))
                                          for k in np.flatnonzero(rm.in_sight(q, verts)))
            try:
                expected = nx.dijkstra_path_length(H, "p", "g")
            except (nx.NetworkXNoPath, nx.NodeNotFound):
                expected = np.inf
            assert got == pytest.approx(expected, abs=1e-9)
            via_vertex += np.isfinite(expected)
    assert via_vertex > 5


def test_a_star_to_a_pose_goal_plans_what_dijkstra_plans(robot, monkeypatch):
    """Plans to pose goals by A* (the straight-distance heuristic) against Dijkstra on the same hand-over graph:
    the same cost and the same steps, on seeded queries across the office."""
    import networkx as nx

    import vgnav.places.planning as planning
    from vgnav.sim.setup import navigation_setup

    from vgnav.bench.builds import planning_queries

    nav = navigation_setup("default", robot)
    queries = planning_queries(nav.graph, 12, seed=1)

    def plans():
        out = []
        for s, g in queries:
            cost, steps = nav.plan_route(s, f"{g[0]:.3f},{g[1]:.3f}")
            out.append((cost, [x.text for x in steps]))
        return out
    with_a_star = plans()

    def dijkstra(H, source, target, heuristic=None, weight=None):
        return nx.single_source_dijkstra(H, source, target, weight=weight)[1]
    monkeypatch.setattr(planning.nx, "astar_path", dijkstra)
    assert plans() == with_a_star
    assert sum(len(steps) >= 2 for _, steps in with_a_star) >= 4  # plans through several strategies


def test_the_centring_law_written_out_is_the_servo_tasks():
    """ServoC's pan law in closed form against the task-function machinery it restates (C = 1, L at the current
    points, one input), on random points, depths, pans, tilts and fed-forward base rates: the same command."""
    from vgnav.platform.kinematics import platform_jacobian
    from vgnav.servo import ConstantGain, ServoTask
    from vgnav.strategies.centring import centring_command
    from vgnav.vision.features import MeanAbscissaFeature, PointFeature

    rng = np.random.default_rng(0)
    for _ in range(300):
        n = int(rng.integers(1, 4))
        xy, Z = rng.normal(0, 0.4, (n, 2)), rng.uniform(0.5, 8, n)
        pan, tilt, off = rng.uniform(-1.5, 1.5), rng.uniform(0, 0.4), [rng.normal() * 0.1, rng.normal() * 0.1, 0.5]
        v, w, gain = rng.uniform(0, 0.5), rng.uniform(-1, 1), rng.uniform(0.2, 3)
        got = centring_command(xy, Z, pan, tilt, off, v, w, gain)
        current = MeanAbscissaFeature(tuple(PointFeature(float(x), float(y), float(z)) for (x, y), z in zip(xy, Z)))
        x_m = float(current.s[0])
        desired = MeanAbscissaFeature(tuple(PointFeature(float(x) - x_m, float(y), float(z))
                                            for (x, y), z in zip(xy, Z)))
        J = platform_jacobian(pan, tilt, off)
        task = ServoTask([desired], gain=ConstantGain(gain), interaction="current", jacobian=J[:, [2]],
                         input_names=("pan_rate",), combination=[[1.0]])
        want = task.command([current], feedforward_screw=J[:, :2] @ np.array([v, w]))
        assert got.u[0] == pytest.approx(want.u[0], abs=1e-12)
        assert got.CLJ[0, 0] == pytest.approx(want.CLJ[0, 0], abs=1e-12) and got.positive == want.positive
        assert got.error[0] == pytest.approx(want.error[0], abs=1e-15) and got.rank.full_rank


def test_a_desired_interaction_task_reuses_its_matrix_and_commands_the_same(robot):
    """With ``interaction="desired"`` and the task's own Jacobian, ``C L J`` is the construction's: the command
    is the one computed afresh (the Jacobian passed in, which takes the general path)."""
    from vgnav.strategies.wall_following import WallFollowing
    from vgnav.vision.features import LineFeature

    wf = WallFollowing("wall:W1", robot)
    rng = np.random.default_rng(4)
    for _ in range(200):
        s = wf.s_d + rng.normal(0, [0.05, 0.1])
        f = [LineFeature(float(s[0]), float(s[1]), wf.floor_plane)]
        ff = wf.J_vw[:, 0] * rng.uniform(0, 0.5)
        a = wf.task.command(f, feedforward_screw=ff)
        b = wf.task.command(f, jacobian=wf.task.jacobian, feedforward_screw=ff)
        np.testing.assert_array_equal(a.u, b.u)
        np.testing.assert_array_equal(a.CLJ, b.CLJ)
        assert a.positive == b.positive and a.rank.rank == b.rank.rank and a.gain == b.gain


def test_the_roadmaps_vertex_pairs_come_in_blocks_of_rows_each_pair_once():
    from vgnav.geometry.roadmap import _pairs_from

    for n, step in ((1, 1), (2, 1), (7, 3), (40, 512), (40, 6)):
        got = [p for i0 in range(0, n, step) for p in zip(*(a.tolist() for a in _pairs_from(i0, min(n, i0 + step), n)))]
        assert got == [(i, j) for i in range(n) for j in range(i + 1, n)]
