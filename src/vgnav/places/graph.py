"""The place graph (MODEL.md 6); planning on it is :mod:`vgnav.places.planning`.

Nodes are places (``kind="place"``) and gateways (``kind="gateway"``,
the overlaps of places). A strategy edge leaves a place and ends where the
strategy leaves the robot: door servoing through a door from one side
ends ``pass_m`` past the far face on the door's axis; wall following ends at
the stop point at the desired distance, ``stop_before_m`` short of the
wall's end it runs to (a wall's two places, ``wall:W<i>:right`` and
``wall:W<i>:left``, are those of following it towards its end and its
start: each offers that one strategy). The edge goes to every gateway that holds that end
pose, or, outside gateways, to the place that does; a gateway hands over
to each of its places at no cost. A strategy that leaves the robot in no
place ends in a fix node (``kind="fix"``, id ``fix:<place>``, its
``polygon`` the end point): a pose the robot knows (the strategy's
landmark fix) from which only odometry moves lead on
(:mod:`vgnav.places.odometry`). Edge attributes: ``strategy``
(``door`` / ``wall``), ``landmark``, ``text`` (the task language,
MODEL.md 7), ``cost`` (expected path length, m), ``end`` (the end pose), and
``distance_m``, ``along``, ``length_m``, ``stop_before_m`` and
``approach_rad`` (a wall edge's desired distance, travel direction, its
wall's length, how far before its end it stops, and how steeply it is
taken up: what the planner needs) or
``setpoint`` (a door edge's point on the axis that servoing makes for
first). The numbers come from the robot's strategy configuration
(:class:`GraphParams`, :meth:`GraphParams.for_robot`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import networkx as nx
import numpy as np
import shapely
from shapely.geometry import Point

from vgnav.places.door_place import door_pass
from vgnav.places.horopter import door_visual_angles
from vgnav.places.odometry import add_odometry_moves
from vgnav.places.wall_setpoints import following_distance, following_setpoints

__all__ = ["GraphParams", "build_place_graph", "places_at", "Goal", "parse_goal", "goal_nodes", "goal_edges",
           "place_samples", "door_path_length", "wall_path_length", "following_distance"]


@dataclass(frozen=True)
class GraphParams:
    """What the strategies do, as the place graph's edges record it (SI units); built from the robot's
    :class:`~vgnav.robot.StrategyConfig` by :meth:`for_robot`, so that the edges promise what the
    strategies run with.

    ``pass_m``: door servoing ends this far past the far face; ``door_setpoint_angle_rad``: its setpoint
    on the axis is where the posts are seen under this angle (:func:`~vgnav.places.horopter.door_visual_angles`);
    ``wall_distance_m``: wall following's desired distance; ``stop_before_m``: it stops this far before the
    wall's end; ``approach_rad``: it heads for its line at most this steeply (both go on the wall edges
    for the planner; where a wall is offered from is its places' business,
    :mod:`~vgnav.places.wall_place`). ``cost_samples``: points of a place
    averaged over for an edge's expected path length.
    """

    pass_m: float
    wall_distance_m: float
    stop_before_m: float
    door_setpoint_angle_rad: float
    approach_rad: float
    clearance_m: float = 0.25
    odometry_move_m: float = 2.0
    cost_samples: int = 400

    @classmethod
    def for_robot(cls, robot, cost_samples: int = 400) -> "GraphParams":
        """The parameters of ``robot``'s strategies (its ``strategies`` section and door servoing's setpoint angle)."""
        cfg = robot.strategies
        return cls(pass_m=cfg.pass_m, wall_distance_m=cfg.wall_distance_m, stop_before_m=cfg.stop_before_m,
                   door_setpoint_angle_rad=door_visual_angles(robot)[1], approach_rad=cfg.approach_rad,
                   clearance_m=robot.base.clearance_m, odometry_move_m=cfg.odometry_move_m, cost_samples=cost_samples)


def places_at(G: nx.DiGraph, xy) -> list[str]:
    """The place nodes whose region holds the point ``xy``."""
    p = Point(*xy)
    return [n for n, d in G.nodes(data=True) if d["kind"] == "place" and d["polygon"].covers(p)]


def _targets(G: nx.DiGraph, xy, source: str) -> list[str]:
    p = Point(*xy)
    gws = [n for n, d in G.nodes(data=True) if d["kind"] == "gateway" and d["polygon"].covers(p)]
    if gws:
        return gws
    return [n for n in places_at(G, xy) if n != source]


def place_samples(polygon, n: int) -> np.ndarray:
    """About ``n`` points of ``polygon`` on a square grid (deterministic), its representative point if none fall in."""
    x0, y0, x1, y1 = polygon.bounds
    step = math.sqrt(max(polygon.area, 1e-12) / max(n, 1))
    xs, ys = np.meshgrid(np.arange(x0 + step / 2, x1, step), np.arange(y0 + step / 2, y1, step))
    grid = np.column_stack([xs.ravel(), ys.ravel()])
    inside = grid[shapely.contains_xy(polygon, grid[:, 0], grid[:, 1])] if len(grid) else grid
    return inside if len(inside) else np.asarray(polygon.representative_point().coords)


def door_path_length(p: np.ndarray, setpoint: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Door servoing's path from positions p (N, 2): to the setpoint on the axis, then along the axis to the end."""
    return np.linalg.norm(p - setpoint, axis=-1) + float(np.linalg.norm(end - setpoint))


def wall_path_length(p: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Wall following's path from positions p (N, 2) to its stop point (the converging path is near straight)."""
    return np.linalg.norm(p - end, axis=-1)


def build_place_graph(places, gateways, doorways, walls, params: GraphParams,
                      corners=(), free_space=None, drive_region=None) -> nx.DiGraph:
    """``places``/``gateways`` from :mod:`vgnav.places.cover`; ``doorways`` ExtractedDoorway items (or
    Doorways); ``walls`` :class:`~vgnav.floorplan.landmarks.Wall` items (free space on their left);
    ``corners`` :class:`~vgnav.floorplan.landmarks.Corner` items (a wall-following edge that runs to a
    corner reaches it: ``corner`` on the edge, ``Stop(corner:C<i>)`` in its text). With ``free_space``
    a wall is followed at :func:`following_distance` (half a narrow corridor's width), else at
    ``params.wall_distance_m``; wall edges carry it as ``distance_m``; and odometry moves bridge what no
    strategy does (:func:`~vgnav.places.odometry.add_odometry_moves`). ``params``: the robot's
    (:meth:`GraphParams.for_robot`). ``drive_region``: ``free_space`` shrunk by
    ``params.clearance_m``, when the caller has it already (it is computed otherwise).

    Each edge's ``cost`` is its expected path length (m) over start positions spread evenly over the
    place it leaves. A place node's ``anchor`` is a point beside its landmark (for drawing). Each node carries ``visible`` (the landmarks whose places hold it), ``approachable``
    (the doors and corners a strategy from it reaches) and ``landmarks`` (both).
    """
    G = nx.DiGraph()
    # where the robot's centre may be: radius + safety margin off walls
    if drive_region is None and free_space is not None:
        drive_region = free_space.buffer(-params.clearance_m)
    _add_places_and_gateways(G, places, gateways)
    doors = {f"door:{getattr(d, 'doorway', d).name}": d for d in doorways}
    wall_by_id = {w.id: w for w in walls}
    corner_at = _corners_by_wall_end(corners)
    for p in places:
        samples = place_samples(p.polygon, params.cost_samples)
        if p.kind == "door":
            edge = _door_edge(G, p, doors[p.landmark], samples, params, drive_region)
        elif p.kind == "wall":
            edge = _wall_edge(G, p, wall_by_id[p.landmark], samples, params, free_space, corner_at)
        else:
            continue
        if edge is not None:
            _add_strategy_edges(G, p, *edge)
    if free_space is not None:
        G.graph["drive_region"] = drive_region
        if params.odometry_move_m > 0:
            add_odometry_moves(G, G.graph["drive_region"], params.odometry_move_m)
    _landmark_sets(G)
    return G


def _add_places_and_gateways(G: nx.DiGraph, places, gateways) -> None:
    """The place nodes (``kind="place"``) and gateway nodes (``kind="gateway"``) of :mod:`vgnav.places.cover`'s
    ``places`` and ``gateways``, each gateway handing over to each of its places at no cost (an edge without a
    strategy)."""
    for p in places:
        G.add_node(p.id, kind="place", place_kind=p.kind, landmark=p.landmark, polygon=p.polygon)
    for g in gateways:
        G.add_node(g.id, kind="gateway", places=list(g.places), polygon=g.polygon)
        for pid in g.places:
            G.add_edge(g.id, pid, strategy=None, landmark=None, text="", cost=0.0)


def _corners_by_wall_end(corners) -> dict:
    """``{(wall id, "end" or "start"): corner id}``: the corner each wall end runs into (a corner's first wall at its
    end, its second at its start)."""
    corner_at = {}
    for c in corners:
        corner_at[(c.walls[0], "end")] = c.id    # the first wall runs into the corner at its end
        corner_at[(c.walls[1], "start")] = c.id  # the second leaves it at its start
    return corner_at


def _door_edge(G: nx.DiGraph, p, item, samples: np.ndarray, params: GraphParams, drive_region):
    """Door servoing from the door place ``p`` through its doorway ``item``: ``(strategy, end, text, cost, corner,
    extra)`` for :func:`_add_strategy_edges`, its cost the mean path length (m, :func:`door_path_length`) from
    the place's ``samples`` and ``extra`` its setpoint on the axis (the path goes there first); None where no
    setpoint has the way through clear (:func:`~vgnav.places.door_place.door_pass`). Sets the place's
    ``anchor``."""
    side_name = p.id.split(":")[2].split("#")[0]
    way = door_pass(item, 1.0 if side_name == "front" else -1.0, params.door_setpoint_angle_rad, params.pass_m,
                    drive_region)
    if way is None:
        return None  # no setpoint from which the way through is clear
    end, setpoint, near_mid, through = way.end, way.setpoint, way.near_mid, way.through
    cost = float(door_path_length(samples, setpoint, end).mean())
    text = f"RelPosition({p.landmark}, {side_name}) : Pass({p.landmark})"
    G.nodes[p.id]["anchor"] = [float(v) for v in near_mid - 0.6 * through]
    return "door", end, text, cost, "", {"setpoint": [float(setpoint[0]), float(setpoint[1])]}


def _wall_edge(G: nx.DiGraph, p, w, samples: np.ndarray, params: GraphParams, free_space, corner_at: dict):
    """Wall following from the wall place ``p`` along its wall ``w`` (towards its end for ``right``, its start for
    ``left``) to the stop point, at the desired distance, ``stop_before_m`` short of that end (with ``free_space``
    :func:`~vgnav.places.wall_setpoints.following_setpoints`' clear line and stop point, None where there is
    none): ``(strategy, end, text, cost, corner, extra)`` for :func:`_add_strategy_edges`, its cost the mean
    path length (m, :func:`wall_path_length`) from the place's ``samples``, ``extra`` what the planner needs.
    Sets the place's ``anchor``."""
    a, b = np.asarray(w.start, float), np.asarray(w.end, float)
    d = (b - a) / np.linalg.norm(b - a)
    n = np.array([-d[1], d[0]])  # into free space
    G.nodes[p.id]["anchor"] = [float(v) for v in 0.5 * (a + b) + 0.5 * n]
    side = p.id.split(":")[2].split("#")[0]
    dist, stop = params.wall_distance_m, params.stop_before_m
    if free_space is not None:  # a clear line and stop point (a place is built only where there is one)
        dist, stop = following_setpoints(free_space, a, b, side, params.wall_distance_m,
                                         params.stop_before_m, params.clearance_m)
        if stop is None:
            return None
    tip, direction, which = (b, d, "end") if side == "right" else (a, -d, "start")
    end = tip - stop * direction + dist * n
    corner = corner_at.get((p.landmark, which), "")
    text = f"FollowWall({p.landmark}, {side}) : Stop({corner or which})"
    extra = {"distance_m": dist, "along": [float(direction[0]), float(direction[1])],
             "length_m": float(np.linalg.norm(b - a)), "stop_before_m": stop, "approach_rad": params.approach_rad}
    return "wall", end, text, float(wall_path_length(samples, end).mean()), corner, extra


def _add_strategy_edges(G: nx.DiGraph, p, strategy: str, end, text: str, cost: float, corner: str, extra: dict) -> None:
    """The strategy's edges from place ``p``: to every gateway that holds its ``end`` pose (m), or outside gateways
    to the place that does; a strategy that leaves the robot in no place ends in a fix node ``fix:<place>``
    (``kind="fix"``, from which odometry moves go on)."""
    targets = _targets(G, end, p.id)
    if not targets:  # the strategy leaves the robot in no place: at a fix, odometry moves go on
        targets = [f"fix:{p.id}"]
        G.add_node(targets[0], kind="fix", polygon=Point(float(end[0]), float(end[1])), places=[])
    for target in targets:
        G.add_edge(p.id, target, strategy=strategy, landmark=p.landmark, text=text, cost=cost,
                   end=[float(end[0]), float(end[1])], corner=corner, **extra)


def _landmark_sets(G: nx.DiGraph) -> None:
    for n, d in G.nodes(data=True):
        own = [n] if d["kind"] == "place" else list(d["places"])  # a fix has none
        visible = sorted({G.nodes[q]["landmark"] for q in own if q in G.nodes})
        reach = set()
        for q in own:
            for _, _, e in G.out_edges(q, data=True):
                if e["strategy"] == "door":
                    reach.add(e["landmark"])
                elif e["strategy"] == "wall" and e.get("corner"):
                    reach.add(e["corner"])
        d["visible"] = visible
        d["approachable"] = sorted(reach)
        d["landmarks"] = sorted(set(visible) | reach)


@dataclass(frozen=True)
class Goal:
    """A navigation goal, parsed once (:func:`parse_goal`): ``text`` as written; a landmark or place id ``node``,
    met by completing its strategy or arriving in the place; or a pose ``xy`` (m), with ``theta_rad`` when a
    heading is given."""

    text: str
    node: str | None = None
    xy: tuple[float, float] | None = None
    theta_rad: float | None = None

    @property
    def kind(self) -> str:
        """``node`` or ``pose``."""
        return "pose" if self.xy is not None else "node"


def parse_goal(text) -> Goal:
    """A goal as written on the command line: a landmark id (``door:D1``, ``wall:W3``), a place id
    (``door:D1:front``), or a pose ``X,Y`` / ``X,Y,THETA_DEG`` (a :class:`Goal` is returned as it is). Anything else
    is an :class:`~vgnav.errors.ArgumentError` naming ``goal``."""
    from vgnav.errors import ArgumentError

    if isinstance(text, Goal):
        return text
    parts = text.split(",")
    if len(parts) in (2, 3):
        try:
            values = [float(v) for v in parts]
        except ValueError:
            values = None
        if values is not None:
            if not all(np.isfinite(values)):
                raise ArgumentError(f"goal pose must be finite, got {text!r}", "goal")
            return Goal(text, xy=(values[0], values[1]), theta_rad=math.radians(values[2]) if len(values) == 3 else None)
    if ":" in text and not any(c.isspace() for c in text):
        return Goal(text, node=text)
    raise ArgumentError(f"expected a landmark id (door:D1), a place id (door:D1:front) or X,Y[,THETA_DEG], got {text!r}",
                        "goal")


def goal_nodes(G: nx.DiGraph, goal: Goal) -> list[str]:
    """The place nodes that satisfy a parsed goal: the place itself, or the places at a pose.

    A landmark goal is met by completing its strategy, not by arriving somewhere: see
    :func:`goal_edges`; here it gives the landmark's places (where that strategy starts).
    """
    from vgnav.errors import ArgumentError

    if goal.kind == "pose":
        nodes = places_at(G, goal.xy)
        if not nodes:
            raise ArgumentError(f"no place holds the goal ({goal.xy[0]:g}, {goal.xy[1]:g})", "goal")
        return nodes
    value = goal.node
    if value in G.nodes and G.nodes[value]["kind"] == "place":
        return [value]
    nodes = sorted({u for u, _, e in goal_edges(G, value)})
    if not nodes:
        raise ArgumentError(f"no landmark or place {value!r} in the place graph", "goal")
    return nodes


def goal_edges(G: nx.DiGraph, landmark: str) -> list[tuple[str, str, dict]]:
    """The strategy edges that complete a landmark goal: passing the door (either way), following the wall
    (to either end), or following a wall that runs to the corner."""
    return [(u, v, e) for u, v, e in G.edges(data=True)
            if e["strategy"] and (e["landmark"] == landmark or e.get("corner") == landmark)]

