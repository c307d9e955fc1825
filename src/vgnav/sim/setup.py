"""What a simulated navigation run needs, in one call: the robot, the floor plan, its landmarks, the place graph,
the robot's map, the simulated world and the camera in it.

:func:`navigation_setup` is what ``vgnav run`` and ``vgnav plan`` do before they plan: the place graph is
built from the floor plan (:func:`~vgnav.places.build.build_place_model`) or loaded from a file saved by
``vgnav places --save``, whose recorded floor plan serves when no map is given and is checked against the
map when one is (:func:`~vgnav.io.place_graph_file.graph_floor_plan`). Every bad value is a
:class:`~vgnav.errors.VgnavError` naming the parameter or the file, raised before anything runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

import networkx as nx

from vgnav.errors import ArgumentError
from vgnav.floorplan import FloorPlan, load_floor_plan
from vgnav.floorplan.landmarks import ExtractionParams, Landmarks, extract_landmarks
from vgnav.io import default_robot_config
from vgnav.io.place_graph_file import check_graph_robot, graph_floor_plan, load_place_graph
from vgnav.navigation.params import NavigationParams
from vgnav.navigation.planner import fix_sight, stretch_roadmap
from vgnav.perception.camera_models import robot_for_sensor
from vgnav.perception.landmark_map import LandmarkMap
from vgnav.places.build import PlaceModel, build_place_model
from vgnav.places.planning import plan_route
from vgnav.robot import ErrorModel, RobotConfig
from vgnav.sim.geometric_sensor import check_noise
from vgnav.sim.navigation import NavigationResult, navigate
from vgnav.sim.run_errors import NO_RUN_ERRORS, RunErrors, draw_run_errors, error_seed
from vgnav.sim.sensors import SimulatedCamera, make_sensor
from vgnav.sim.world import World

__all__ = ["NavigationSetup", "navigation_setup", "true_world", "run_world_and_camera"]


@dataclass
class NavigationSetup:
    """A robot in a world with its place graph: plan on ``graph`` by the robot's map ``robot_map`` (its floor plan
    ``plan`` and ``landmarks``), run with ``sensor`` in ``world`` (the simulated truth, today of the same plan).

    ``model`` is the place model when the graph was built here (None when it was loaded from
    ``graph_source``); ``errors`` the run's drawn errors (:class:`~vgnav.sim.run_errors.RunErrors`: the world built
    from the true floor plan they give, the camera imaging through the true camera, the robot's wheels)."""

    robot: RobotConfig
    plan: FloorPlan
    landmarks: Landmarks
    graph: nx.DiGraph
    world: World
    sensor: SimulatedCamera
    robot_map: LandmarkMap
    model: PlaceModel | None = None
    graph_source: str | None = None
    errors: RunErrors = NO_RUN_ERRORS

    def navigate(self, start, goal: str, params: NavigationParams | None = None, progress=None) -> NavigationResult:
        """Plan from ``start = (x_m, y_m, theta_rad)`` to ``goal`` (a landmark id, a place id, ``X,Y`` or
        ``X,Y,THETA_DEG``) and run it (:func:`~vgnav.sim.navigation.navigate`)."""
        return navigate(self.graph, self.world, self.robot, _start_pose(start), goal, self.sensor, params,
                        progress=progress, robot_map=self.robot_map, errors=self.errors)

    def plot(self, result: NavigationResult, path, goal_xy=None, title: str | None = None) -> None:
        """Draw the floor, the places, the plans and the executed path with view cones to ``path`` (.png, .pdf,
        .svg; :func:`~vgnav.viz.plot_navigation`); ``goal_xy`` marks a pose goal."""
        from vgnav.viz import plot_navigation

        plot_navigation(self.graph, self.world, result, tuple(result.trajectory[0, 1:3]), goal_xy, path,
                        self.robot.camera.intrinsics.hfov_rad, title)

    def animate(self, result: NavigationResult, path) -> None:
        """The run animated as a GIF (:func:`~vgnav.viz.animate_navigation`)."""
        from vgnav.viz import animate_navigation

        animate_navigation(self.world, result, path, self.robot.camera.intrinsics.hfov_rad, self.robot.base.radius_m)

    def plan_route(self, start_xy, goal: str, params: NavigationParams | None = None):
        """``(cost_m, steps)``: the plan ``navigate`` starts with, from ``start_xy`` (the last stretch
        planned on the fixes the map offers, :func:`~vgnav.navigation.planner.fix_sight`)."""
        params = params or NavigationParams()
        x, y, _ = _start_pose((*start_xy[:2], 0.0))
        return plan_route(self.graph, (x, y), goal, stretch_roadmap(self.robot_map, self.robot), params.max_odometry_m,
                          strategies=self.robot.strategies, fix_sight=fix_sight(self.robot_map, self.robot),
                          max_along_m=params.max_odometry_along_m)


def _start_pose(start) -> tuple[float, float, float]:
    try:
        x, y, th = (float(v) for v in start)
    except (TypeError, ValueError):
        raise ArgumentError(f"must be (x_m, y_m, theta_rad), got {start!r}", "start") from None
    if not all(math.isfinite(v) for v in (x, y, th)):
        raise ArgumentError(f"must be finite numbers, got {start!r}", "start")
    return x, y, th


def navigation_setup(floor_plan: FloorPlan | str | Path | None = None, robot: RobotConfig | None = None, *,
                     graph: nx.DiGraph | str | Path | None = None, blocked_doors: Iterable[str] = (),
                     noise_px: float = 0.0, seed=0, build_progress=None, graph_source: str | None = None,
                     sensor: str | None = None, errors: ErrorModel | None = None, keep_free=()) -> NavigationSetup:
    """Everything a navigation needs for ``robot`` (default: the packaged robot) on ``floor_plan`` (a
    :class:`~vgnav.floorplan.FloorPlan`, a map file or ``"default"``).

    ``graph``: a place graph (or the file of one) to plan on instead of building it; its recorded floor
    plan is used when ``floor_plan`` is None, and must match ``floor_plan`` when both are given; it must
    have been built for ``robot`` (:func:`~vgnav.io.place_graph_file.check_graph_robot`).
    ``blocked_doors``: doorways (``door:D1``) with a panel across at run time (the graph does not know).
    ``noise_px``, ``seed``: the sensor's Gaussian pixel noise and its generator's seed.
    ``build_progress(done, total, what)``: called while the places build.
    ``graph_source``: the file ``graph`` was read from, when it is given as a graph (for messages).
    ``sensor``: the camera model, ``geometric`` (features projected, the fast oracle) or ``rendered`` (images
    rendered and detected, landmarks recognised without ids); default the robot's own. A rendered robot
    tilts its camera for door servoing (:func:`~vgnav.perception.camera_models.robot_for_sensor`), so its places
    and graph are its own.
    ``errors``: how the real robot and world differ from the robot's model (default the robot's own ``errors``,
    :class:`~vgnav.robot.errors.ErrorModel`), drawn for the run from ``seed`` (:func:`error_seed`); ``keep_free``:
    points ``(x, y)`` no unmapped obstacle of the true world covers (the run's start and goal).
    """
    check_noise(noise_px, seed)  # before the places build
    robot = robot or default_robot_config()
    if sensor is not None:
        robot = robot_for_sensor(robot, sensor)
    plan = load_floor_plan(floor_plan) if isinstance(floor_plan, (str, Path)) else floor_plan
    model = None
    if graph is None:
        if plan is None:
            raise ArgumentError("give a floor plan or a place graph", "floor_plan")
        model = build_place_model(plan, robot, build_progress)
        G, landmarks = model.graph, model.landmarks
    else:
        if isinstance(graph, (str, Path)):
            graph_source, G = str(graph), load_place_graph(graph)
        else:
            G = graph
        check_graph_robot(G, robot, graph_source or "the place graph")
        plan = graph_floor_plan(G, plan, graph_source or "the place graph",
                                None if plan is None else (plan.source or str(floor_plan)))
        landmarks = extract_landmarks(plan, ExtractionParams.for_robot(robot))
    robot_map = LandmarkMap.for_robot(plan, robot, landmarks)
    drawn = draw_run_errors(robot.errors if errors is None else errors, error_seed(seed))
    world, camera = run_world_and_camera(plan, landmarks, robot, drawn, noise_px, seed, keep_free, robot_map,
                                         blocked_doors)
    return NavigationSetup(robot, plan, landmarks, G, world, camera, robot_map, model, graph_source, drawn)


def true_world(plan: FloorPlan, landmarks: Landmarks, robot: RobotConfig, errors: RunErrors,
               blocked_doors: Iterable[str] = (), keep_free=()) -> World:
    """The world a run's robot truly moves in: the map's floor plan, or with the run's map errors the true floor
    plan drawn from it (:func:`~vgnav.sim.true_plan.true_floor_plan`: walls displaced, posts offset, obstacles the
    map does not have, never on the ``keep_free`` points), the map's landmarks moved onto it (their ids kept:
    :func:`~vgnav.sim.true_plan.true_landmarks`)."""
    m = errors.model
    if m.walls_m == 0.0 and m.posts_m == 0.0 and m.obstacles_per_100m2 == 0.0:
        return World.for_robot(plan, robot, landmarks, blocked_doors)
    from vgnav.sim.true_plan import true_floor_plan, true_landmarks

    truth = true_floor_plan(plan, m.walls_m, m.posts_m, m.obstacles_per_100m2, errors.generator("world"),
                            robot.base.radius_m, keep_free, landmarks)
    return World.for_robot(truth.plan, robot, true_landmarks(plan, truth.plan, landmarks), blocked_doors)


def run_world_and_camera(plan: FloorPlan, landmarks: Landmarks, robot: RobotConfig, errors: RunErrors, noise_px, seed,
                         keep_free=(), robot_map: LandmarkMap | None = None, blocked_doors: Iterable[str] = ()):
    """``(world, camera)`` of one run on the map ``plan`` (its ``landmarks``) whose errors are ``errors``: the true
    world (:func:`true_world`) and the robot's camera in it, imaging through the true camera
    (:func:`~vgnav.sim.sensors.make_sensor`, its noise ``noise_px`` seeded ``seed``), the robot's recognition on
    ``robot_map``."""
    world = true_world(plan, landmarks, robot, errors, blocked_doors, keep_free)
    camera = make_sensor(world, robot, noise_px, seed, robot_map=robot_map,
                         true_intrinsics=errors.true_intrinsics(robot.camera.intrinsics))
    return world, camera
