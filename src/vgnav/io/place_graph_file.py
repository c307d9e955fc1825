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
map given with it can be checked against it (:func:`graph_floor_plan`). Both
formats load back to the same graph.
"""

from __future__ import annotations

import json
from pathlib import Path

import networkx as nx
from shapely import wkt
from shapely.geometry import Point

from vgnav.errors import MapError
from vgnav.floorplan.model import FloorPlan
from vgnav.io.outputs import atomic_output

__all__ = ["save_place_graph", "load_place_graph", "graph_floor_plan", "FORMAT_VERSION"]

FORMAT_VERSION = 1
_LISTS = ("places", "visible", "approachable", "landmarks")
_POINTS = ("end", "anchor", "along", "setpoint", "from_position")
_GEOMETRIES = ("drive_region",)  # the graph's own geometry: where the robot's centre may be


def _is_graphml(path: Path) -> bool:
    return path.suffix.lower() == ".graphml"


def _plan_fields(G: nx.DiGraph) -> dict:
    """The graph's floor plan as file fields: its mapping and digest (nothing for a graph without one)."""
    plan = G.graph.get("floor_plan")
    return {} if plan is None else {"floor_plan": plan.to_mapping(), "floor_plan_sha256": plan.digest}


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
            H.graph.update({k: (json.dumps(v) if k == "floor_plan" else v) for k, v in _plan_fields(G).items()})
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
                                for k, v in data["graph"].items() if k != "floor_plan"}, **_plan_fields(G)}
            tmp.write_text(json.dumps({"vgnav_place_graph": FORMAT_VERSION, **data}))


def load_place_graph(path: str | Path) -> nx.DiGraph:
    """Read a graph written by :func:`save_place_graph`; a bad file is a :class:`~vgnav.errors.MapError`."""
    path = Path(path)
    try:
        if _is_graphml(path):
            H = nx.read_graphml(path)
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
            _read_plan(G, None if recorded is None else json.loads(recorded), H.graph.get("floor_plan_sha256"),
                       str(path))
        else:
            data = json.loads(path.read_text(encoding="utf-8"))
            if not isinstance(data, dict) or data.get("vgnav_place_graph") != FORMAT_VERSION:
                raise ValueError("not a vgnav place graph")
            for node in data["nodes"]:
                node["polygon"] = wkt.loads(node["polygon"])
            G = nx.node_link_graph(data, edges="edges")
            for key in _GEOMETRIES:
                if isinstance(G.graph.get(key), str):
                    G.graph[key] = wkt.loads(G.graph[key])
            _read_plan(G, G.graph.get("floor_plan"), G.graph.get("floor_plan_sha256"), str(path))
        for n, d in G.nodes(data=True):
            if d.get("kind") not in ("place", "gateway", "fix") or "polygon" not in d:
                raise ValueError(f"node {n!r} is neither a place, a gateway nor a fix with a polygon")
        return G
    except MapError:
        raise
    except FileNotFoundError:
        raise MapError("no such file", str(path)) from None
    except IsADirectoryError:
        raise MapError("is a folder, not a place graph file", str(path)) from None
    except (OSError, ValueError, KeyError, TypeError, AttributeError, nx.NetworkXError) as err:
        raise MapError(f"cannot read the place graph: {err}", str(path)) from None
    except Exception as err:  # shapely's WKT reader and the XML parser raise their own types
        raise MapError(f"cannot read the place graph: {type(err).__name__}: {err}", str(path)) from None
