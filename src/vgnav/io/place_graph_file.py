"""Saving and loading the place graph: node-link JSON (the default) and GraphML.

Node-link JSON keeps every attribute as it is, polygons as WKT strings,
under ``{"vgnav_place_graph": 1, ...}``. GraphML has only scalar
attributes, so there polygons are WKT, points (an edge's end pose, a
door edge's setpoint, a place's anchor) are WKT ``POINT``s, lists of ids (a gateway's ``places``, a node's ``visible``,
``approachable`` and ``landmarks``) are JSON text (``["door:D1", "wall:W3"]``),
and a missing value (a gateway's hand-over edge has no strategy) is the
empty string. The graph's ``drive_region`` (free space shrunk by the
robot's radius) is WKT in both. The floor plan the graph was built from
(``G.graph["floor_plan"]``, a :class:`~vgnav.floorplan.FloorPlan`) is kept as
its vgnav YAML mapping (JSON text in GraphML) beside its ``floor_plan_sha256``
(:attr:`FloorPlan.digest`), so a saved graph plans without its map file and a
map given with it can be checked against it (:func:`graph_floor_plan`); the
robot configuration it was built for (``G.graph["robot"]``, the file mapping of
:func:`~vgnav.robot.robot_config_to_mapping`, place flags applied) and the vgnav
version that built it are kept too (:func:`check_graph_robot`). Both formats
load back to the same graph.

A graph file is an input like any other: read within the input limits
(:mod:`vgnav.inputs`), and validated on load: every cost a finite number, a
strategy's positive; every strategy's task text parsed, naming the landmark
of its edge.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import networkx as nx
from shapely import wkt
from shapely.geometry import Point

from vgnav.errors import MapError, VgnavError, brief, clip
from vgnav.floorplan.model import FloorPlan
from vgnav.inputs import DEFAULT_LIMITS, InputLimits, parse_json, read_input_text
from vgnav.io.outputs import atomic_output

__all__ = ["save_place_graph", "load_place_graph", "graph_floor_plan", "check_graph_robot", "FORMAT_VERSION"]

FORMAT_VERSION = 1
_LISTS = ("places", "visible", "approachable", "landmarks")
_POINTS = ("end", "anchor", "along", "setpoint", "from_position")
_GEOMETRIES = ("drive_region",)  # the graph's own geometry: where the robot's centre may be


def _is_graphml(path: Path) -> bool:
    return path.suffix.lower() == ".graphml"


def _plan_fields(G: nx.DiGraph) -> dict:
    """What the graph was built from, as file fields: the floor plan's mapping and digest, the robot's
    mapping, the vgnav version (each only where the graph has it)."""
    from vgnav._version import __version__

    plan = G.graph.get("floor_plan")
    out = {} if plan is None else {"floor_plan": plan.to_mapping(), "floor_plan_sha256": plan.digest}
    if G.graph.get("robot") is not None:
        out["robot"] = G.graph["robot"]
    out["vgnav_version"] = G.graph.get("vgnav_version", __version__)
    return out


def _read_plan(G: nx.DiGraph, mapping, digest, source: str) -> None:
    """Put the recorded floor plan back on ``G`` (validated as a map is, named after ``source``), after
    checking it against its recorded digest."""
    if mapping is None:
        G.graph.pop("floor_plan", None)
        return
    from vgnav.floorplan.loaders import floor_plan_from_yaml_mapping

    plan = floor_plan_from_yaml_mapping(mapping, f"{source} (its floor_plan)")
    if digest is not None and plan.digest != digest:
        raise ValueError("its floor_plan does not match its floor_plan_sha256 (the file was altered)")
    G.graph["floor_plan"] = plan
    G.graph.pop("floor_plan_sha256", None)


def graph_floor_plan(G: nx.DiGraph, plan: FloorPlan | None = None, graph_source: str = "the place graph",
                     map_source: str | None = None) -> FloorPlan:
    """The floor plan a place graph was built from. With ``plan`` (a map given beside the graph) it is
    checked against the graph's record and returned; a :class:`~vgnav.errors.MapError` names the
    difference. A graph saved without a record (by an earlier vgnav) needs ``plan``."""
    recorded = G.graph.get("floor_plan")
    if plan is None:
        if recorded is None:
            raise MapError("this place graph does not record its floor plan (saved by an earlier vgnav): "
                           "give the MAP it was built from", graph_source)
        return recorded
    if recorded is not None and recorded.digest != plan.digest:
        raise MapError(f"is not the floor plan the place graph {graph_source} was built from ({recorded.name!r}, "
                       f"floor plan sha256 {recorded.digest[:12]}; this one {plan.digest[:12]})",
                       map_source or plan.source or plan.name)
    return plan


def save_place_graph(G: nx.DiGraph, path: str | Path, argument: str | None = None) -> None:
    """Write ``G`` to ``path``: GraphML when it ends in ``.graphml``, node-link JSON otherwise (atomically)."""
    path = Path(path)
    with atomic_output(path, argument) as tmp:
        if _is_graphml(path):
            H = nx.DiGraph(vgnav_place_graph=FORMAT_VERSION)
            H.graph.update({k: (json.dumps(v) if k in ("floor_plan", "robot") else v) for k, v in _plan_fields(G).items()})
            for key in _GEOMETRIES:
                if G.graph.get(key) is not None:
                    H.graph[key] = G.graph[key].wkt
            for n, d in G.nodes(data=True):
                attrs = {k: (v.wkt if k == "polygon" else json.dumps(list(v)) if k in _LISTS
                             else Point(*v).wkt if k in _POINTS else v) for k, v in d.items() if v is not None}
                H.add_node(n, **attrs)
            for u, v, d in G.edges(data=True):
                attrs = {k: ("" if val is None else Point(*val).wkt if k in _POINTS else val) for k, val in d.items()}
                H.add_edge(u, v, **attrs)
            nx.write_graphml(H, tmp)
        else:
            data = nx.node_link_data(G, edges="edges")
            for node in data["nodes"]:
                node["polygon"] = node["polygon"].wkt
            data["graph"] = {**{k: (v.wkt if k in _GEOMETRIES and v is not None else v)
                                for k, v in data["graph"].items() if k not in ("floor_plan", "robot")},
                             **_plan_fields(G)}
            tmp.write_text(json.dumps({"vgnav_place_graph": FORMAT_VERSION, **data}))


def load_place_graph(path: str | Path, limits: InputLimits = DEFAULT_LIMITS) -> nx.DiGraph:
    """Read a graph written by :func:`save_place_graph`, validated (:func:`check_place_graph`); a bad file
    is a :class:`~vgnav.errors.MapError` naming it."""
    path = Path(path)
    text = read_input_text(path, str(path), MapError, limits)
    try:
        G = _graph_from_graphml(text, str(path)) if _is_graphml(path) else _graph_from_json(text, str(path))
        check_place_graph(G, str(path))
        return G
    except VgnavError:
        raise
    except RecursionError:
        raise MapError("cannot read the place graph: nested too deep", str(path)) from None
    except FileNotFoundError:
        raise MapError("no such file", str(path)) from None
    except IsADirectoryError:
        raise MapError("is a folder, not a place graph file", str(path)) from None
    except (OSError, ValueError, KeyError, TypeError, AttributeError, nx.NetworkXError) as err:
        raise MapError(f"cannot read the place graph: {clip(str(err), 200)}", str(path)) from None
    except Exception as err:  # shapely's WKT reader and the XML parser raise their own types
        raise MapError(f"cannot read the place graph: {type(err).__name__}: {clip(str(err), 200)}", str(path)) from None


def _graph_from_graphml(text: str, source: str) -> nx.DiGraph:
    """The place graph of a GraphML file's ``text`` (as :func:`save_place_graph` writes it): polygons and points
    from WKT, lists of ids from JSON text, an empty value as missing; the graph's geometry, floor plan
    (:func:`_read_plan`), robot and vgnav version back on ``G.graph``. Not one vgnav wrote: a ``ValueError``."""
    if "<!DOCTYPE" in text or "<!ENTITY" in text:
        raise ValueError("a GraphML file with a DOCTYPE or entities (not one vgnav wrote)")
    H = nx.parse_graphml(text)
    if int(H.graph.get("vgnav_place_graph", 0)) != FORMAT_VERSION:
        raise ValueError("not a vgnav place graph")
    G = nx.DiGraph()
    for n, d in H.nodes(data=True):
        G.add_node(n, **{k: (wkt.loads(v) if k == "polygon" else json.loads(v) if k in _LISTS
                             else list(wkt.loads(v).coords[0]) if k in _POINTS else v) for k, v in d.items()})
    for u, v, d in H.edges(data=True):
        attrs = dict(d)
        for k in ("strategy", "landmark"):
            attrs[k] = attrs.get(k) or None
        for k in ("end", "along", "setpoint", "from_position"):
            if attrs.get(k):
                attrs[k] = list(wkt.loads(attrs[k]).coords[0])
            else:
                attrs.pop(k, None)
        attrs["cost"] = float(attrs["cost"])
        G.add_edge(u, v, **attrs)
    for key in _GEOMETRIES:
        if H.graph.get(key):
            G.graph[key] = wkt.loads(H.graph[key])
    recorded = H.graph.get("floor_plan")
    _read_plan(G, None if recorded is None else json.loads(recorded), H.graph.get("floor_plan_sha256"), source)
    if H.graph.get("robot"):
        G.graph["robot"] = json.loads(H.graph["robot"])
    if H.graph.get("vgnav_version"):
        G.graph["vgnav_version"] = str(H.graph["vgnav_version"])
    return G


def _graph_from_json(text: str, source: str) -> nx.DiGraph:
    """The place graph of a node-link JSON file's ``text`` (``{"vgnav_place_graph": 1, ...}``): polygons and the
    graph's geometry from WKT, its floor plan back on ``G.graph`` (:func:`_read_plan`). A file that is not one
    (nodes and edges not lists, a node without a WKT polygon): a ``ValueError``."""
    data = parse_json(text, source, MapError)
    if not isinstance(data, dict) or data.get("vgnav_place_graph") != FORMAT_VERSION:
        raise ValueError("not a vgnav place graph")
    if not isinstance(data.get("nodes"), list) or not isinstance(data.get("edges"), list):
        raise ValueError("nodes and edges must be lists")
    for node in data["nodes"]:
        if not isinstance(node, dict) or not isinstance(node.get("polygon"), str):
            raise ValueError(f"a node must be an object with a WKT polygon, got {brief(node)}")
        node["polygon"] = wkt.loads(node["polygon"])
    G = nx.node_link_graph(data, edges="edges")
    for key in _GEOMETRIES:
        if isinstance(G.graph.get(key), str):
            G.graph[key] = wkt.loads(G.graph[key])
    _read_plan(G, G.graph.get("floor_plan"), G.graph.get("floor_plan_sha256"), source)
    return G


def check_place_graph(G: nx.DiGraph, source: str = "the place graph") -> None:
    """A graph's consistency, as a planner relies on it: every node a place, gateway or fix with a polygon;
    every edge's cost a finite number, not negative, and positive for a strategy; every strategy edge's
    task text an expression of the task language (:func:`~vgnav.language.parse_expression`) whose landmark
    arguments are its edge's landmark (a wall's may end at a corner). A :class:`~vgnav.errors.MapError`
    names the node or edge at fault."""
    from vgnav.language import TaskSyntaxError, parse_expression
    from vgnav.language.syntax import Call, Landmark, Parallel, Sequence

    for n, d in G.nodes(data=True):
        if d.get("kind") not in ("place", "gateway", "fix") or "polygon" not in d:
            raise MapError(f"node {brief(n)} is neither a place, a gateway nor a fix with a polygon", source)

    def landmarks(node):
        if isinstance(node, Call):
            yield from (a.id for a in node.args if isinstance(a, Landmark))
        elif isinstance(node, (Parallel, Sequence)):
            for part in node.parts:
                yield from landmarks(part)
    for u, v, d in G.edges(data=True):
        where = f"edge {brief(u)} -> {brief(v)}"
        cost = d.get("cost")
        if isinstance(cost, bool) or not isinstance(cost, (int, float)) or not math.isfinite(cost) or cost < 0:
            raise MapError(f"{where}: cost must be a finite number, not negative, got {brief(cost)}", source)
        strategy = d.get("strategy")
        if not strategy:
            continue
        if strategy not in ("door", "wall", "odometry"):
            raise MapError(f"{where}: unknown strategy {brief(strategy)}", source)
        if not cost > 0:
            raise MapError(f"{where}: a strategy's cost must be a finite positive number, got {cost!r}", source)
        text = d.get("text")
        if not isinstance(text, str) or not text.strip():
            raise MapError(f"{where}: the {strategy} strategy has no task text", source)
        try:
            expr = parse_expression(text)
        except TaskSyntaxError as err:
            raise MapError(f"{where}: its task text {brief(text)} is not an expression: {err.message}", source) from None
        named = set(landmarks(expr))
        own = d.get("landmark")
        if strategy == "odometry":
            if named:
                raise MapError(f"{where}: an odometry move's task text names {', '.join(sorted(named))}", source)
            continue
        others = {x for x in named if x != own and not (strategy == "wall" and x.startswith("corner:"))}
        if own not in named or others:
            raise MapError(f"{where}: its task text {brief(text)} names {', '.join(sorted(others or named)) or 'nothing'}"
                           f", not its edge's landmark {brief(own)}", source)


def check_graph_robot(G: nx.DiGraph, robot, graph_source: str = "the place graph") -> None:
    """Refuse a place graph built for another robot configuration than ``robot`` (places, costs and task
    texts follow from the robot's radius, camera and strategy configuration) or by another vgnav; the
    :class:`~vgnav.errors.MapError` names the values that differ."""
    from vgnav._version import __version__
    from vgnav.robot import place_robot_mapping

    built_by = G.graph.get("vgnav_version")
    if built_by is not None and str(built_by) != __version__:
        raise MapError(f"was built by vgnav {brief(built_by)}; this is vgnav {__version__}: rebuild it "
                       "(vgnav places MAP --save FILE)", graph_source)
    recorded = G.graph.get("robot")
    if recorded is None:
        raise MapError("this place graph does not record the robot it was built for (saved by an earlier vgnav): "
                       "rebuild it (vgnav places MAP --save FILE)", graph_source)
    ours = place_robot_mapping(robot)
    differ = []
    for section in sorted(set(recorded) | set(ours)):
        a, b = recorded.get(section) or {}, ours.get(section) or {}
        if not isinstance(a, dict):
            a = {}
        for key in sorted(set(a) | set(b)):
            if not _same(a.get(key), b.get(key)):
                differ.append(f"{section}.{key} {brief(a.get(key))} (graph) vs {brief(b.get(key))}")
    if differ:
        more = f" and {len(differ) - 3} more" if len(differ) > 3 else ""
        raise MapError(f"was built for another robot configuration: {'; '.join(differ[:3])}{more} "
                       f"(rebuild it with this robot: vgnav places MAP --save FILE)", graph_source)


def _same(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b
