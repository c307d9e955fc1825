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

import io
import logging
import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.validation import explain_validity

from vgnav.errors import MapError
from vgnav.floorplan.model import Doorway, FloorPlan
from vgnav.inputs import DEFAULT_LIMITS, InputLimits, brief, clip, parse_json, parse_yaml, read_input_bytes, read_input_text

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


def load_floor_plan(path: str | Path, limits: InputLimits = DEFAULT_LIMITS) -> FloorPlan:
    """Load ``path`` (or the embedded map for ``"default"``), the format told by extension and content,
    within ``limits`` (:class:`~vgnav.inputs.InputLimits`: a regular file, its bytes, a grid's cells, the
    free space's vertices)."""
    if str(path) == "default":
        text = resources.files("vgnav.data").joinpath(DEFAULT_MAP).read_text(encoding="utf-8")
        return floor_plan_from_yaml_mapping(parse_yaml(text, "default", MapError), "default")
    source = str(path)
    p = Path(path)
    suffix = p.suffix.lower()
    if p.is_dir():
        raise MapError("is a directory, not a floor plan", source)
    if suffix not in (".yaml", ".yml", ".json", ".geojson"):
        if not p.exists():
            raise MapError("no such file", source)
        raise MapError(f"unknown floor plan format {suffix or '(no extension)'}: use .yaml, .geojson, .json "
                       "(HouseExpo) or a map_server .yaml", source)
    text = read_input_text(p, source, MapError, limits)
    if suffix in (".yaml", ".yml"):
        data = parse_yaml(text, source, MapError, limits)
        if isinstance(data, dict) and "image" in data and "resolution" in data:
            plan = floor_plan_from_map_server(data, p, source, limits)
        else:
            plan = floor_plan_from_yaml_mapping(data, source)
    else:
        data = parse_json(text, source, MapError)
        if isinstance(data, dict) and "verts" in data:
            plan = floor_plan_from_houseexpo(data, source)
        elif isinstance(data, dict) and "type" in data:
            plan = floor_plan_from_geojson(data, source)
        else:
            raise MapError("JSON that is neither GeoJSON (a 'type' key) nor HouseExpo (a 'verts' key)", source)
    fs = plan.free_space
    check_vertices(sum(len(r.coords) - 1 for r in (fs.exterior, *fs.interiors)), source, limits)
    return plan


def check_vertices(n: int, source: str, limits: InputLimits) -> None:
    """Refuse a free space of more than ``limits.max_vertices`` vertices before any geometry is built on it
    (landmarks, places and sensing grow with the vertex count)."""
    if n > limits.max_vertices:
        raise MapError(f"the free space has {n} vertices, more than --max-vertices ({limits.max_vertices})", source)


def _ring(value: Any, where: str, source: str, closed_required: bool = False,
          ) -> list[tuple[float, float]]:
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
    unknown = set(map(str, data)) - {"name", "description", "units", "free_space", "doorways"}
    if unknown:
        raise MapError(f"unknown key(s) {clip(', '.join(sorted(unknown)))}", source)
    if data.get("units", "m") != "m":
        raise MapError(f"units must be m, got {brief(data.get('units'))}", source)
    for key in ("name", "description"):
        if key in data and not isinstance(data[key], (str, int, float)):
            raise MapError(f"{key}: must be a text, got {brief(data[key])}", source)
    fs = data.get("free_space")
    if not isinstance(fs, dict) or "exterior" not in fs:
        raise MapError("free_space: needs an exterior ring (free_space: {exterior: [[x, y], ...]})", source)
    exterior = _ring(fs["exterior"], "free_space.exterior", source)
    holes_raw = fs.get("holes") or []
    if not isinstance(holes_raw, list):
        raise MapError("free_space.holes: must be a list of rings", source)
    holes = [_ring(h, f"free_space.holes[{i}]", source) for i, h in enumerate(holes_raw)]
    doorways = []
    raw_doorways = data.get("doorways") or []
    if not isinstance(raw_doorways, list):
        raise MapError(f"doorways: must be a list of {{name, posts}}, got {brief(raw_doorways)}", source)
    for i, d in enumerate(raw_doorways):
        if not isinstance(d, dict) or "name" not in d or "posts" not in d:
            raise MapError(f"doorways[{i}]: needs name and posts [[x, y], [x, y]]", source)
        if not isinstance(d["name"], (str, int)):
            raise MapError(f"doorways[{i}].name: must be a text, got {brief(d['name'])}", source)
        posts = d["posts"]
        if not isinstance(posts, list) or len(posts) != 2:
            raise MapError(f"doorways[{i}] ({brief(d['name'])}): posts must be two [x, y] points", source)
        a, b = (_point(p, f"doorways[{i}].posts", source) for p in posts)
        doorways.append(Doorway(str(d["name"]), a, b))
    return FloorPlan(_polygon(exterior, holes, source), tuple(doorways), name=_name(data.get("name"), source),
                     source=source)


def _point(v, where, source) -> tuple[float, float]:
    if (not isinstance(v, (list, tuple)) or len(v) < 2
            or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in v[:2])):
        raise MapError(f"{where}: expected [x, y], got {brief(v)}", source)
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
        raise MapError(f"GeoJSON type {brief(kind)} is not a FeatureCollection, Feature, Polygon or MultiPolygon",
                       source)
    parts, doorways = [], []

    def rings_of(value, where):
        if not isinstance(value, list) or not value:
            raise MapError(f"{where}: coordinates must be a list of rings, got {brief(value)}", source)
        return value
    for i, f in enumerate(features):
        where = f"features[{i}]"
        if not isinstance(f, dict):
            raise MapError(f"{where}: must be a GeoJSON Feature object, got {brief(f)}", source)
        geom = f.get("geometry") or {}
        props = f.get("properties") or {}
        if not isinstance(geom, dict) or not isinstance(props, dict):
            raise MapError(f"{where}: geometry and properties must be objects", source)
        gtype = geom.get("type")
        if gtype == "Polygon":
            rings = rings_of(geom.get("coordinates"), where)
            parts.append(_polygon(_ring(rings[0], f"{where} exterior", source, True),
                                  [_ring(r, f"{where} hole {k}", source, True) for k, r in enumerate(rings[1:])],
                                  source, where))
        elif gtype == "MultiPolygon":
            polygons = geom.get("coordinates")
            if not isinstance(polygons, list):
                raise MapError(f"{where}: coordinates must be a list of polygons, got {brief(polygons)}", source)
            for j, rings in enumerate(polygons):
                rings = rings_of(rings, f"{where}[{j}]")
                parts.append(_polygon(_ring(rings[0], f"{where}[{j}] exterior", source, True),
                                      [_ring(r, f"{where}[{j}] hole {k}", source, True) for k, r in enumerate(rings[1:])],
                                      source, f"{where}[{j}]"))
        elif gtype == "LineString" and "doorway" in props:
            coords = geom.get("coordinates")
            if not isinstance(coords, list) or len(coords) != 2:
                raise MapError(f"{where}: a doorway LineString needs exactly two points (its posts)", source)
            if not isinstance(props["doorway"], (str, int)):
                raise MapError(f"{where}: the doorway property must be its name, got {brief(props['doorway'])}", source)
            a, b = (_point(c, f"{where}", source) for c in coords)
            doorways.append(Doorway(str(props["doorway"]), a, b))
        else:
            log.info("%s: %s ignored (%s)", source, where, brief(gtype))
    if not parts:
        raise MapError("no Polygon or MultiPolygon: the free space is empty", source)
    free = shapely.union_all(parts)
    if isinstance(free, MultiPolygon):
        raise MapError(f"the free space falls into {len(free.geoms)} separate parts; join them into one floor", source)
    return FloorPlan(free, tuple(doorways), name=_name(data.get("name"), source), source=source)


def floor_plan_from_houseexpo(data: Any, source: str) -> FloorPlan:
    """HouseExpo: ``verts`` is one ring, the free space of the home (no holes, no doors marked)."""
    ring = _ring(data.get("verts"), "verts", source)
    return FloorPlan(_polygon(ring, [], source, "verts"), (), name=_name(data.get("id"), source), source=source)


def _name(value, source: str) -> str:
    """A map's name: its own when it is a text or number, else the file's stem."""
    return str(value) if isinstance(value, (str, int)) and not isinstance(value, bool) else Path(source).stem


def _simplify_rings(poly: Polygon, tol: float) -> Polygon:
    """Douglas-Peucker at ``tol`` ring by ring, each ring as a line from its first vertex (a cell corner), so
    every simplified edge stays within ``tol`` of the cells' boundary; where that makes the rings touch or
    cross, the polygon simplified as a whole with its topology kept (GEOS may then move a ring's start)."""
    if tol <= 0:
        return poly

    def ring(r):
        coords = shapely.simplify(shapely.LineString(r.coords), tol, preserve_topology=False).coords
        return coords if len(coords) >= 4 else r.coords  # a ring smaller than the tolerance stays as it is
    out = Polygon(ring(poly.exterior), [ring(h) for h in poly.interiors])
    if out.is_valid and len(out.interiors) == len(poly.interiors):
        return out
    out = poly.simplify(tol, preserve_topology=True)
    return out if out.is_valid else out.buffer(0)


MAP_SERVER_RESOLUTION_M = (1e-4, 100.0)
"""The cell sizes (m) a map_server YAML may give: from 0.1 mm to 100 m."""


def _number_field(data: dict, key: str, source: str, default=None, lo=-math.inf, hi=math.inf) -> float:
    value = data.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise MapError(f"{key}: must be a number, got {brief(value)}", source)
    if not lo <= value <= hi:
        raise MapError(f"{key}: must be between {lo:g} and {hi:g}, got {value:g}", source)
    return float(value)


def map_server_image_path(data: dict, yaml_path: Path, source: str, limits: InputLimits = DEFAULT_LIMITS) -> Path:
    """The image a map_server YAML names, relative to the YAML's folder; outside that folder (an absolute
    path elsewhere, ``..``) only with ``limits.allow_image_outside``, refused before the path is looked at."""
    name = data.get("image")
    if not isinstance(name, str) or not name.strip():
        raise MapError(f"image: must be the image file's name, got {brief(name)}", source)
    folder = yaml_path.parent.resolve()
    image = (folder / name).resolve()
    if not limits.allow_image_outside and not image.is_relative_to(folder):
        raise MapError(f"image: {brief(name)} lies outside the YAML's folder (--allow-image-outside to read it)",
                       source)
    return image


def _largest_free_region(free: np.ndarray, source: str, res_m: float) -> np.ndarray:
    """The cells of the largest 4-connected free region (cells sharing an edge; the free space's polygon is
    their union), found by labelling before any geometry is built (a checkerboard's million one-cell
    regions cost one labelling pass, not a million-box union)."""
    from scipy import ndimage

    labels, n = ndimage.label(free)
    if n == 0:
        raise MapError("the map has no free cells: the free space is empty", source)
    counts = np.bincount(labels.ravel())[1:]
    keep = int(np.argmax(counts)) + 1
    if n > 1:
        log.info("%s: kept the largest of %d free regions (%.2f m2; dropped %.2f m2)", source, n,
                 counts[keep - 1] * res_m * res_m, (counts.sum() - counts[keep - 1]) * res_m * res_m)
    return labels == keep


def floor_plan_from_map_server(data: dict, yaml_path: Path, source: str,
                               limits: InputLimits = DEFAULT_LIMITS) -> FloorPlan:
    """ROS map_server occupancy grid -> free space polygon (the largest connected free region), within
    ``limits`` (the image a regular file in the YAML's folder, of at most ``max_cells`` cells)."""
    from PIL import Image

    res = _number_field(data, "resolution", source, lo=MAP_SERVER_RESOLUTION_M[0], hi=MAP_SERVER_RESOLUTION_M[1])
    origin = data.get("origin")
    if (not isinstance(origin, list) or len(origin) not in (2, 3)
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in origin)):
        raise MapError(f"origin: must be [x, y, yaw], three numbers, got {brief(origin)}", source)
    ox, oy = float(origin[0]), float(origin[1])
    if max(abs(ox), abs(oy)) > 1e6:
        raise MapError(f"origin: must lie within 1000 km of (0, 0), got {brief(origin)}", source)
    if len(origin) > 2 and float(origin[2]) != 0.0:
        raise MapError("origin: a rotated origin (yaw != 0) is not supported", source)
    negate = data.get("negate", 0)
    if negate not in (0, 1) or isinstance(negate, float):
        raise MapError(f"negate: must be 0 or 1, got {brief(negate)}", source)
    occ_t = _number_field(data, "occupied_thresh", source, 0.65, 0.0, 1.0)
    free_t = _number_field(data, "free_thresh", source, 0.196, 0.0, 1.0)
    if not free_t < occ_t:
        raise MapError(f"thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1, got {free_t:g}, {occ_t:g}",
                       source)
    image = map_server_image_path(data, yaml_path, source, limits)
    raw = read_input_bytes(image, f"{source}: image {Path(str(data['image'])).name}", MapError, limits)
    bomb_limit = Image.MAX_IMAGE_PIXELS
    try:
        Image.MAX_IMAGE_PIXELS = None  # the cell limit below is ours, checked on the header before decoding
        with Image.open(io.BytesIO(raw)) as im:
            w, h = im.size
            if w * h > limits.max_cells:
                raise MapError(f"the image {image.name} has {w} x {h} = {w * h} cells, more than --max-cells "
                               f"({limits.max_cells})", source)
            pix = np.asarray(im.convert("L"), dtype=np.uint8)
    except MapError:
        raise
    except (OSError, ValueError, SyntaxError, Image.DecompressionBombError) as err:
        raise MapError(f"cannot read the map image {image.name}: {clip(str(err), 200)}", source) from None
    finally:
        Image.MAX_IMAGE_PIXELS = bomb_limit
    pix = pix.astype(float)
    occ = pix / 255.0 if negate else (255.0 - pix) / 255.0
    free = occ < free_t
    region = _largest_free_region(free, source, res)
    h, w = region.shape
    boxes = []  # in whole cells (exact unions), scaled to metres afterwards
    for r in range(h):
        row = region[r]
        if not row.any():
            continue
        edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(np.int8), [0]])))
        for c0, c1 in zip(edges[::2], edges[1::2]):
            boxes.append(box(int(c0), h - 1 - r, int(c1), h - r))
    merged = shapely.union_all(boxes)
    polys = list(merged.geoms) if isinstance(merged, MultiPolygon) else [merged]  # (one, but for safety)
    polys.sort(key=lambda g: g.area, reverse=True)
    main = shapely.affinity.affine_transform(polys[0], [res, 0.0, 0.0, res, ox, oy])
    main = _simplify_rings(main, GRID_SIMPLIFY_CELLS * res)
    return FloorPlan(main, (), name=str(yaml_path.stem), source=source, boundary_tol_m=max(0.01, res))
