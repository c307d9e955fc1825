"""Floor plan files into :class:`~vgnav.floorplan.FloorPlan`: vgnav YAML, GeoJSON, HouseExpo JSON, ROS map_server.

Every problem a file can have is a :class:`~vgnav.errors.MapError` naming
the file: unreadable, not the format it claims, rings that are unclosed
(GeoJSON) or cross themselves, empty or zero-area free space, NaN or
infinite coordinates, doorways off the boundary, duplicate names.

Formats
- vgnav YAML: ``free_space: {exterior: [[x, y], ...], holes: [[[x, y], ...], ...]}``
  and ``doorways: [{name: D1, posts: [[x, y], [x, y]]}, ...]`` (metres;
  rings are closed implicitly), optional ``name`` and ``description``.
- GeoJSON: a FeatureCollection (or one Feature / geometry); Polygon and
  MultiPolygon features are free space (united: it must be one polygon),
  LineString features with a ``doorway`` property (its name) are doorways.
- HouseExpo JSON: ``verts``, one ring, the free space of a home; no doors.
- ROS map_server: the YAML (``image``, ``resolution``, ``origin``,
  ``negate``, ``occupied_thresh``, ``free_thresh``) and its PGM/PNG image;
  free cells become a polygon with holes (cells united, then simplified by
  ``GRID_SIMPLIFY_CELLS``); the largest connected free region is kept.
"""

from __future__ import annotations

import json
import logging
import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import shapely
import shapely.affinity
import yaml
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.validation import explain_validity

from vgnav.errors import MapError
from vgnav.floorplan.model import Doorway, FloorPlan

log = logging.getLogger(__name__)

__all__ = ["DEFAULT_MAP", "load_floor_plan", "floor_plan_from_yaml_mapping", "floor_plan_from_geojson",
           "floor_plan_from_houseexpo", "floor_plan_from_map_server"]

DEFAULT_MAP = "default_office.yaml"

GRID_SIMPLIFY_CELLS = 1.5
"""Douglas-Peucker tolerance of an occupancy grid's outline, in cells. A SLAM map draws a straight wall as
a staircase one or two cells deep (rasterisation and scan noise); at half a cell the steps stay and each
becomes a wall too short to follow (TurtleBot3 sandbox: 2 walls); at 1.5 cells the hexagon's sides are
walls and the place graph is connected, and the outline stays within 1.5 cells (7.5 cm at 0.05 m) of
the cells' boundary (each ring simplified from a cell corner, :func:`_simplify_rings`)."""


def load_floor_plan(path: str | Path) -> FloorPlan:
    """Load ``path`` (or the embedded map for ``"default"``), the format told by extension and content."""
    if str(path) == "default":
        text = resources.files("vgnav.data").joinpath(DEFAULT_MAP).read_text(encoding="utf-8")
        return floor_plan_from_yaml_mapping(_yaml(text, "default"), "default")
    source = str(path)
    p = Path(path)
    if not p.exists():
        raise MapError("no such file", source)
    if p.is_dir():
        raise MapError("is a directory, not a floor plan", source)
    suffix = p.suffix.lower()
    if suffix in (".yaml", ".yml"):
        data = _yaml(_read_text(p, source), source)
        if isinstance(data, dict) and "image" in data and "resolution" in data:
            return floor_plan_from_map_server(data, p, source)
        return floor_plan_from_yaml_mapping(data, source)
    if suffix in (".json", ".geojson"):
        try:
            data = json.loads(_read_text(p, source))
        except json.JSONDecodeError as err:
            raise MapError(f"not valid JSON at line {err.lineno}, column {err.colno}: {err.msg}", source) from None
        if isinstance(data, dict) and "verts" in data:
            return floor_plan_from_houseexpo(data, source)
        if isinstance(data, dict) and "type" in data:
            return floor_plan_from_geojson(data, source)
        raise MapError("JSON that is neither GeoJSON (a 'type' key) nor HouseExpo (a 'verts' key)", source)
    raise MapError(f"unknown floor plan format {suffix or '(no extension)'}: use .yaml, .geojson, .json "
                   "(HouseExpo) or a map_server .yaml", source)


def _read_text(p: Path, source: str) -> str:
    try:
        return p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise MapError(f"cannot read: {getattr(err, 'strerror', None) or err}", source) from None


def _yaml(text: str, source: str):
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise MapError(f"not valid YAML{where}: {getattr(err, 'problem', None) or err}", source) from None


def _ring(value: Any, where: str, source: str, closed_required: bool = False) -> list[tuple[float, float]]:
    """A list of at least 3 distinct finite (x, y) points; ``closed_required`` for GeoJSON's explicit closure."""
    if not isinstance(value, (list, tuple)) or len(value) < 3:
        raise MapError(f"{where}: a ring needs at least three [x, y] points", source)
    pts = [_point(v, f"{where}[{i}]", source) for i, v in enumerate(value)]
    if closed_required and pts[0] != pts[-1]:
        raise MapError(f"{where}: ring is not closed (its first and last points differ)", source)
    if pts[0] == pts[-1]:
        pts = pts[:-1]
    if len(set(pts)) < 3:
        raise MapError(f"{where}: a ring needs at least three distinct points", source)
    return pts


def _polygon(exterior, holes, source: str, where: str = "free_space") -> Polygon:
    poly = Polygon(exterior, holes)
    if not poly.is_valid:
        raise MapError(f"{where}: not a valid polygon: {explain_validity(poly)} (rings must not cross or touch "
                       "themselves, holes must lie inside)", source)
    if not poly.area > 0:
        raise MapError(f"{where}: zero area", source)
    return poly


def floor_plan_from_yaml_mapping(data: Any, source: str) -> FloorPlan:
    """The vgnav YAML format (see the module docstring)."""
    if not isinstance(data, dict):
        raise MapError("must be a mapping with free_space and doorways", source)
    unknown = set(data) - {"name", "description", "units", "free_space", "doorways"}
    if unknown:
        raise MapError(f"unknown key(s) {', '.join(sorted(map(str, unknown)))}", source)
    if data.get("units", "m") != "m":
        raise MapError(f"units must be m, got {data.get('units')!r}", source)
    fs = data.get("free_space")
    if not isinstance(fs, dict) or "exterior" not in fs:
        raise MapError("free_space: needs an exterior ring (free_space: {exterior: [[x, y], ...]})", source)
    exterior = _ring(fs["exterior"], "free_space.exterior", source)
    holes_raw = fs.get("holes") or []
    if not isinstance(holes_raw, list):
        raise MapError("free_space.holes: must be a list of rings", source)
    holes = [_ring(h, f"free_space.holes[{i}]", source) for i, h in enumerate(holes_raw)]
    doorways = []
    for i, d in enumerate(data.get("doorways") or []):
        if not isinstance(d, dict) or "name" not in d or "posts" not in d:
            raise MapError(f"doorways[{i}]: needs name and posts [[x, y], [x, y]]", source)
        posts = d["posts"]
        if not isinstance(posts, list) or len(posts) != 2:
            raise MapError(f"doorways[{i}] ({d['name']}): posts must be two [x, y] points", source)
        a, b = (_point(p, f"doorways[{i}].posts", source) for p in posts)
        doorways.append(Doorway(str(d["name"]), a, b))
    return FloorPlan(_polygon(exterior, holes, source), tuple(doorways), name=str(data.get("name", Path(source).stem)),
                     source=source)


def _point(v, where, source) -> tuple[float, float]:
    if (not isinstance(v, (list, tuple)) or len(v) < 2
            or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in v[:2])):
        raise MapError(f"{where}: expected [x, y], got {v!r}", source)
    x, y = float(v[0]), float(v[1])
    if not (math.isfinite(x) and math.isfinite(y)):
        raise MapError(f"{where}: NaN or infinite coordinate", source)
    return x, y


def floor_plan_from_geojson(data: Any, source: str) -> FloorPlan:
    """GeoJSON: Polygon / MultiPolygon free space, LineString doorways with a ``doorway`` property."""
    kind = data.get("type")
    if kind == "FeatureCollection":
        features = data.get("features")
        if not isinstance(features, list):
            raise MapError("FeatureCollection without a features list", source)
    elif kind == "Feature":
        features = [data]
    elif kind in ("Polygon", "MultiPolygon"):
        features = [{"type": "Feature", "geometry": data, "properties": {}}]
    else:
        raise MapError(f"GeoJSON type {kind!r} is not a FeatureCollection, Feature, Polygon or MultiPolygon", source)
    parts, doorways = [], []
    for i, f in enumerate(features):
        geom = (f or {}).get("geometry") or {}
        props = (f or {}).get("properties") or {}
        gtype = geom.get("type")
        where = f"features[{i}]"
        if gtype == "Polygon":
            rings = geom.get("coordinates") or []
            if not rings:
                raise MapError(f"{where}: Polygon without coordinates", source)
            parts.append(_polygon(_ring(rings[0], f"{where} exterior", source, True),
                                  [_ring(r, f"{where} hole {k}", source, True) for k, r in enumerate(rings[1:])],
                                  source, where))
        elif gtype == "MultiPolygon":
            for j, rings in enumerate(geom.get("coordinates") or []):
                parts.append(_polygon(_ring(rings[0], f"{where}[{j}] exterior", source, True),
                                      [_ring(r, f"{where}[{j}] hole {k}", source, True) for k, r in enumerate(rings[1:])],
                                      source, f"{where}[{j}]"))
        elif gtype == "LineString" and "doorway" in props:
            coords = geom.get("coordinates") or []
            if len(coords) != 2:
                raise MapError(f"{where}: a doorway LineString needs exactly two points (its posts)", source)
            a, b = (_point(c, f"{where}", source) for c in coords)
            doorways.append(Doorway(str(props["doorway"]), a, b))
        else:
            log.info("%s: %s ignored (%s)", source, where, gtype)
    if not parts:
        raise MapError("no Polygon or MultiPolygon: the free space is empty", source)
    free = shapely.union_all(parts)
    if isinstance(free, MultiPolygon):
        raise MapError(f"the free space falls into {len(free.geoms)} separate parts; join them into one floor", source)
    return FloorPlan(free, tuple(doorways), name=str(data.get("name", Path(source).stem)), source=source)


def floor_plan_from_houseexpo(data: Any, source: str) -> FloorPlan:
    """HouseExpo: ``verts`` is one ring, the free space of the home (no holes, no doors marked)."""
    ring = _ring(data.get("verts"), "verts", source)
    return FloorPlan(_polygon(ring, [], source, "verts"), (), name=str(data.get("id", Path(source).stem)), source=source)


def _simplify_rings(poly: Polygon, tol: float) -> Polygon:
    """Douglas-Peucker at ``tol`` ring by ring, each ring as a line from its first vertex (a cell corner), so
    every simplified edge stays within ``tol`` of the cells' boundary; where that makes the rings touch or
    cross, the polygon simplified as a whole with its topology kept (GEOS may then move a ring's start)."""
    if tol <= 0:
        return poly

    def ring(r):
        return shapely.simplify(shapely.LineString(r.coords), tol, preserve_topology=False).coords
    out = Polygon(ring(poly.exterior), [ring(h) for h in poly.interiors])
    if out.is_valid and len(out.interiors) == len(poly.interiors):
        return out
    out = poly.simplify(tol, preserve_topology=True)
    return out if out.is_valid else out.buffer(0)


def floor_plan_from_map_server(data: dict, yaml_path: Path, source: str) -> FloorPlan:
    """ROS map_server occupancy grid -> free space polygon (the largest connected free region)."""
    from PIL import Image

    try:
        res = float(data["resolution"])
        ox, oy = float(data["origin"][0]), float(data["origin"][1])
        negate = int(data.get("negate", 0))
        occ_t = float(data.get("occupied_thresh", 0.65))
        free_t = float(data.get("free_thresh", 0.196))
    except (KeyError, TypeError, ValueError, IndexError) as err:
        raise MapError(f"map_server YAML needs resolution, origin [x, y, yaw], negate, thresholds: {err}", source) from None
    if not 0.0 <= free_t < occ_t <= 1.0:
        raise MapError(f"thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1, got {free_t:g}, {occ_t:g}",
                       source)
    if not (res > 0 and math.isfinite(res) and math.isfinite(ox) and math.isfinite(oy)):
        raise MapError("resolution must be positive and origin finite", source)
    if float(data["origin"][2] if len(data["origin"]) > 2 else 0.0) != 0.0:
        raise MapError("a rotated origin (yaw != 0) is not supported", source)
    image = yaml_path.parent / str(data["image"])
    try:
        with Image.open(image) as im:
            pix = np.asarray(im.convert("L"), dtype=float)
    except (OSError, ValueError) as err:
        raise MapError(f"cannot read the map image {image.name}: {err}", source) from None
    occ = pix / 255.0 if negate else (255.0 - pix) / 255.0
    free = occ < free_t
    h, w = free.shape
    boxes = []  # in whole cells (exact unions), scaled to metres afterwards
    for r in range(h):
        row = free[r]
        if not row.any():
            continue
        edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(np.int8), [0]])))
        for c0, c1 in zip(edges[::2], edges[1::2]):
            boxes.append(box(int(c0), h - 1 - r, int(c1), h - r))
    if not boxes:
        raise MapError("the map has no free cells: the free space is empty", source)
    merged = shapely.union_all(boxes)
    polys = list(merged.geoms) if isinstance(merged, MultiPolygon) else [merged]
    polys.sort(key=lambda g: g.area, reverse=True)
    if len(polys) > 1:
        log.info("%s: kept the largest of %d free regions (%.2f m2; dropped %.2f m2)", source, len(polys),
                 polys[0].area * res * res, sum(g.area for g in polys[1:]) * res * res)
    main = shapely.affinity.affine_transform(polys[0], [res, 0.0, 0.0, res, ox, oy])
    main = _simplify_rings(main, GRID_SIMPLIFY_CELLS * res)
    return FloorPlan(main, (), name=str(yaml_path.stem), source=source, boundary_tol_m=max(0.01, res))
