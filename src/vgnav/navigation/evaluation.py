"""Room-to-room navigation trials: seeded random starts and goals in the rooms of a floor plan.

The rooms are the free space cut at every doorway
(:func:`~vgnav.floorplan.rooms.rooms`), ordered by their centroids (y,
then x) so that room indices are stable. Trial ``(s, g)`` from room ``i``
to room ``j`` starts at start ``s`` and ends at goal ``g`` of that pair:
start ``s`` is the first pose drawn from a generator seeded ``(i, j, s)``
(in room ``i``), goal ``g`` the second pose drawn from one seeded
``(i, j, g)`` (in room ``j``), both at least ``clearance_m`` from every
obstacle; so a sweep over an ``n x n`` grid of starts and goals holds the
``n`` trials ``(k, k)`` of smaller sweeps, and the same trial is the same
run everywhere. It runs
:func:`~vgnav.navigation.executor.navigate` with the simulated world and
sensor (``noise_px`` of pixel noise, its own seed) and returns a plain
record. Used by the suite's every-pair test and by
``benchmarks/navigation_sweep.py``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point

__all__ = ["TrialSetup", "trial_setup", "draw_pose", "trial_poses", "run_trial"]


@dataclass
class TrialSetup:
    robot: object       # RobotConfig
    plan: object        # FloorPlan
    model: object       # PlaceModel
    rooms: list         # shapely Polygons, in the stable order


def trial_setup(map_name: str = "default", robot=None) -> TrialSetup:
    """Load the map, build its places, cut its rooms."""
    from vgnav.floorplan import load_floor_plan
    from vgnav.floorplan.rooms import rooms
    from vgnav.io import default_robot_config
    from vgnav.places.build import build_place_model

    robot = robot or default_robot_config()
    plan = load_floor_plan(map_name)
    model = build_place_model(plan, robot)
    cut = sorted(rooms(plan.free_space, model.landmarks.doorways), key=lambda r: (r.centroid.y, r.centroid.x))
    return TrialSetup(robot, plan, model, cut)


def draw_pose(rng, room, free_space, clearance_m: float = 0.5) -> tuple[float, float, float]:
    """``(x, y, theta_deg)``: a point of ``room`` at least ``clearance_m`` from ``free_space``'s boundary, heading uniform."""
    x0, y0, x1, y1 = room.bounds
    boundary = free_space.boundary
    while True:
        p = rng.uniform([x0, y0], [x1, y1])
        if room.covers(Point(p)) and boundary.distance(Point(p)) >= clearance_m:
            return float(p[0]), float(p[1]), float(rng.uniform(-180, 180))


def trial_poses(setup: TrialSetup, i: int, j: int, s: int, g: int, clearance_m: float = 0.5):
    """``(start, goal)`` of trial ``(s, g)`` from room ``i`` to room ``j`` (poses ``(x, y, theta_deg)``)."""
    free = setup.plan.free_space
    start = draw_pose(np.random.default_rng([i, j, s]), setup.rooms[i], free, clearance_m)
    rng = np.random.default_rng([i, j, g])
    draw_pose(rng, setup.rooms[i], free, clearance_m)  # (that generator's first pose is start g)
    goal = draw_pose(rng, setup.rooms[j], free, clearance_m)
    return start, goal


def run_trial(setup: TrialSetup, i: int, j: int, s: int, g: int, noise_px: float, clearance_m: float = 0.5) -> dict:
    """Trial ``(s, g)`` from room ``i`` to room ``j`` with ``noise_px`` of pixel noise (the sensor's generator
    seeded ``(i, j, s, g, 1)``): ``{pair, start_index, goal_index, noise, start, goal, status, reason,
    contacts, replans, error, path, sim, steps, wall, failed_steps}`` (``error`` the final position error,
    m; ``sim`` simulated and ``wall`` wall-clock seconds; ``failed_steps`` each failed strategy's text and
    reason)."""
    from vgnav.navigation import navigate
    from vgnav.sim.experiments import DOOR_POST_ABOVE_CAMERA_M
    from vgnav.sim.sensor import GeometricSensor, SensorNoise
    from vgnav.sim.world import World

    robot, plan, model = setup.robot, setup.plan, setup.model
    start, goal = trial_poses(setup, i, j, s, g, clearance_m)
    world = World(plan, post_height_m=robot.camera.height_m + DOOR_POST_ABOVE_CAMERA_M, landmarks=model.landmarks)
    sensor = GeometricSensor(world, robot.camera.intrinsics, robot.camera.max_range_m,
                             SensorNoise(pixel_sigma_px=noise_px), np.random.default_rng([i, j, s, g, 1]))
    t = time.perf_counter()
    r = navigate(model.graph, world, robot, (start[0], start[1], math.radians(start[2])),
                 f"{goal[0]:.3f},{goal[1]:.3f},{goal[2]:.1f}", sensor)
    return dict(pair=(i, j), start_index=s, goal_index=g, noise=noise_px, start=start, goal=goal, status=r.status,
                reason=r.reason, contacts=r.collisions, replans=r.replans, error=r.final_position_error_m,
                path=r.path_length_m, sim=r.time_s, steps=len(r.executed), wall=time.perf_counter() - t,
                failed_steps=[[e["text"], e["reason"]] for e in r.executed if e["status"] != "succeeded"])
