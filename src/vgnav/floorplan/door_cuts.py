"""Doorways as cuts between wall ends, and the slivers a doorway's tests ignore (items 3 and 4 of
:mod:`vgnav.floorplan.landmarks`).

A candidate cut joins two reflex vertices of free space (the wall ends where free space turns round an obstacle) at
most ``max_door_m`` apart (a k-d tree); :class:`DoorTests` keeps a cut that lies in free space, runs along the walls
at both ends, is locally minimal (the chords parallel to it ``probe_m`` away on either side clearly longer) and
divides free space into two parts of at least ``min_part_m2``; :func:`openings` groups the parallel cuts of one
opening into its faces. :func:`slivers` and :func:`without_slivers`: free space too narrow for a robot that touches
two or more wall ends, made wall for the doorways' tests. ``params`` are the extraction's
(:class:`~vgnav.floorplan.landmarks.ExtractionParams`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
import numpy as np
import shapely
from scipy.spatial import cKDTree
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import split

from vgnav.floorplan.model import Doorway

__all__ = ["DoorTests", "openings", "other_face", "slivers", "without_slivers", "parts"]

_PARALLEL_DEG = 30.0  # the faces and diagonals of one opening run within this of each other


_QUAD_SEGS = 8  # without_slivers: the disc of the opening is a polygon of 4 * _QUAD_SEGS sides


_STUB_M = 1e-3  # without_slivers: a sliver touches a reflex vertex at least this close (more where the disc is coarse)


_WALL_ON_DEG = 20.0  # at a door cut's ends the wall runs on within this of the cut's line


def _reflex_vertices(poly: Polygon):
    """Vertices where free space turns round an obstacle (interior angle > 180 deg): their points ``(k, 2)``, their
    two ring neighbours ``(k, 2, 2)`` and where they sit, ring and vertex index ``(k, 2)`` (ring 0 the exterior,
    rings oriented with free space on the left)."""
    oriented = shapely.geometry.polygon.orient(poly, 1.0)  # exterior CCW, holes CW: free space on the left
    xy, nbrs, where = [], [], []
    for k, ring in enumerate([oriented.exterior, *oriented.interiors]):
        c = np.asarray(ring.coords)[:-1]
        prev, nxt = np.roll(c, 1, axis=0), np.roll(c, -1, axis=0)
        u, v = c - prev, nxt - c
        reflex = np.flatnonzero(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] < -1e-12)  # a right turn: reflex
        xy.append(c[reflex])
        nbrs.append(np.stack([prev[reflex], nxt[reflex]], axis=1))
        where.append(np.column_stack([np.full(len(reflex), k), reflex]))
    return np.vstack(xy), np.vstack(nbrs), np.vstack(where)


def _wall_cos(vertex: np.ndarray, neighbours: np.ndarray, outward: np.ndarray) -> np.ndarray:
    """Per cut end (rows): the cosine of the angle between ``outward`` (along the cut's line, away from the
    opening) and the nearer of the vertex's two edges; 1 where a wall's face runs on exactly along the cut."""
    e = neighbours - vertex[:, None, :]
    n = np.linalg.norm(e, axis=2)
    along = np.einsum("kij,kj->ki", e, outward)
    return np.max(np.where(n > 0, along / np.where(n > 0, n, 1.0), -np.inf), axis=1)


def _chord_geos(poly: Polygon, centre, direction, half_len: float) -> float:
    line = LineString([centre - half_len * direction, centre + half_len * direction])
    inter = poly.intersection(line)
    pieces = list(getattr(inter, "geoms", [inter]))
    here = Point(centre)
    best = [g for g in pieces if g.geom_type == "LineString" and g.distance(here) < 1e-9]
    return best[0].length if best else 0.0


def _chord(edges: np.ndarray, poly: Polygon, centre, direction, half_len: float) -> float:
    """Length of the free-space chord through ``centre`` (inside free space) along ``direction``, at most
    ``half_len`` each way: from the nearest boundary crossing behind to the nearest ahead, ``edges`` ``(m, 2, 2)``
    being the boundary's segments. Where the line meets a vertex or runs along an edge the chord is the piece
    of ``poly & line`` that holds the centre (shapely's; it ends at such contacts in its own way)."""
    p, q = edges[:, 0] - centre, edges[:, 1] - centre
    e = q - p
    denom = direction[0] * e[:, 1] - direction[1] * e[:, 0]
    p_x_d = p[:, 0] * direction[1] - p[:, 1] * direction[0]
    scale = np.linalg.norm(e, axis=1)
    crossing = np.abs(denom) > 1e-12 * scale
    if not np.all(crossing | (np.abs(p_x_d) > 1e-9)):  # an edge along the line
        return _chord_geos(poly, centre, direction, half_len)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = (p[:, 0] * e[:, 1] - p[:, 1] * e[:, 0]) / denom
        s = p_x_d / denom
    hit = crossing & (s >= -1e-9) & (s <= 1 + 1e-9) & (np.abs(t) <= half_len)
    if np.any(hit & ((s <= 1e-9) | (s >= 1 - 1e-9))) or np.any(np.abs(t[hit]) <= 1e-9):  # a vertex on the line
        return _chord_geos(poly, centre, direction, half_len)
    t = t[hit]
    ahead, behind = t[t > 0], -t[t < 0]
    return min(ahead.min(initial=half_len), half_len) + min(behind.min(initial=half_len), half_len)


def _split_areas(poly: Polygon, a, b) -> list[float]:
    """The areas (ascending) of the parts the segment ``a``-``b`` splits ``poly`` into. The segment ends at the
    polygon's vertices exactly: lengthened past them (into the wall) it can miss them by rounding and split
    nothing."""
    try:
        parts = split(poly, LineString([a, b]))
    except (ValueError, shapely.errors.GEOSException):
        return []
    return sorted(g.area for g in parts.geoms)


def _cut_areas(poly: Polygon, rings: list[np.ndarray], boundary, a, b, where_a, where_b) -> list[float]:
    """The areas (ascending) of the parts a cut from vertex ``a`` to vertex ``b`` (``where_a``, ``where_b``: ring,
    index) divides free space into. A cut touching the boundary only at its ends divides nothing if they lie on
    two rings (one part); if both lie on the exterior it divides free space into the polygons of the two ring
    chains closed by the cut, each less the holes inside it. Other cuts (through another boundary point, or
    across a hole's pocket) are split by shapely."""
    (ka, ia), (kb, ib) = where_a, where_b
    d = (b - a) / np.linalg.norm(b - a)
    if shapely.intersects(boundary, LineString([a + 1e-7 * d, b - 1e-7 * d])):
        return _split_areas(poly, a, b)
    if ka != kb:
        return [float(poly.area)]
    if ka != 0:
        return _split_areas(poly, a, b)
    ring = rings[0]
    i, j = sorted((int(ia), int(ib)))
    parts = [Polygon(ring[i:j + 1]), Polygon(np.vstack([ring[j:], ring[:i + 1]]))]
    areas = [g.area for g in parts]
    for h in rings[1:]:
        k = 0 if shapely.contains_xy(parts[0], h[0, 0], h[0, 1]) else 1
        areas[k] -= abs(Polygon(h).area)
    return sorted(areas)


@dataclass(frozen=True)
class _Cut:
    """A cut of width ``w`` from reflex vertex ``a`` (index ``i``) to ``b`` (``j``); ``off_deg``: how far the walls
    at its ends turn off its line (the larger of the two; 0 for a face of a wall, about atan(thickness / width)
    for a diagonal across a thick wall's end)."""

    w: float
    a: np.ndarray
    b: np.ndarray
    i: int
    j: int
    off_deg: float


class DoorTests:
    """The door tests of one outline, its geometry prepared once: the reflex vertices, the boundary's
    segments, the outline grown by 1e-7 m (a cut along the boundary lies in it)."""

    def __init__(self, poly: Polygon):
        self.poly = poly
        oriented = shapely.geometry.polygon.orient(poly, 1.0)
        self.rings = [np.asarray(r.coords)[:-1] for r in [oriented.exterior, *oriented.interiors]]
        self.edges = np.vstack([np.stack([r, np.roll(r, -1, axis=0)], axis=1) for r in self.rings])
        self.boundary = poly.boundary
        self.grown = poly.buffer(1e-7)
        for g in (poly, self.boundary, self.grown):
            shapely.prepare(g)
        self.xy, self.nbrs, self.where = _reflex_vertices(poly)

    def candidate_cuts(self, min_w: float, max_w: float):
        """Cuts between reflex vertices ``i < j``, ``min_w <= w <= max_w``, at whose both ends the wall runs on
        along the cut's line, lying in free space; in the order of ``(i, j)``."""
        if len(self.xy) < 2:
            return []
        pairs = cKDTree(self.xy).query_pairs(max_w * (1 + 1e-9) + 1e-12, output_type="ndarray")
        if len(pairs) == 0:
            return []
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
        a, b = self.xy[pairs[:, 0]], self.xy[pairs[:, 1]]
        w = np.linalg.norm(b - a, axis=1)
        keep = (min_w <= w) & (w <= max_w)
        pairs, a, b, w = pairs[keep], a[keep], b[keep], w[keep]
        d = (b - a) / w[:, None]
        # a doorway is a gap in a wall: at both ends the wall runs on along the cut's line (within _WALL_ON_DEG)
        cos = np.minimum(_wall_cos(a, self.nbrs[pairs[:, 0]], -d), _wall_cos(b, self.nbrs[pairs[:, 1]], d))
        keep = cos > math.cos(math.radians(_WALL_ON_DEG))
        pairs, a, b, w, cos = pairs[keep], a[keep], b[keep], w[keep], cos[keep]
        if len(pairs) == 0:
            return []
        keep = shapely.covers(self.grown, shapely.linestrings(np.stack([a, b], axis=1)))
        # each width as np.linalg.norm gives it for one vector (the rows' norm can differ in the last bit, and
        # equal widths keep their order)
        off = np.degrees(np.arccos(np.minimum(cos[keep], 1.0)))
        return [_Cut(float(np.linalg.norm(bk - ak)), ak, bk, int(i), int(j), float(o))
                for ak, bk, (i, j), o in zip(a[keep], b[keep], pairs[keep], off)]

    def is_door(self, cut: _Cut, params) -> bool:
        """Free space widens on both sides of the cut (the point ``probe_m`` off its midpoint is in free space,
        the chord there along the cut ``widen_factor`` times as long), and the cut divides free space into two
        parts of at least ``min_part_m2``."""
        a, b, w = cut.a, cut.b, cut.w
        d = (b - a) / w
        n = np.array([-d[1], d[0]])
        m = 0.5 * (a + b)
        for s in (1.0, -1.0):  # free space must widen on both sides of the cut
            c = m + s * params.probe_m * n
            if not self.poly.covers(Point(c)):
                return False
            if _chord(self.edges, self.poly, c, d, 10.0 * w) < params.widen_factor * w:
                return False
        areas = _cut_areas(self.poly, self.rings, self.boundary, a, b, self.where[cut.i], self.where[cut.j])
        return len(areas) >= 2 and areas[-2] >= params.min_part_m2


def other_face(outline: Polygon, door: Doorway, params) -> list:
    """The face across the wall from a given doorway's posts: outline vertices reached from both posts by the
    same step along the doorway's normal (the wall's thickness, at most ``merge_m``), within 3 cm."""
    verts = np.vstack([np.asarray(r.coords)[:-1] for r in [outline.exterior, *outline.interiors]])
    a, b, n = np.asarray(door.post_a, float), np.asarray(door.post_b, float), door.normal
    for sign in (1.0, -1.0):
        best = None
        for va in verts:
            t = (va - a) @ (sign * n)
            if not 0.02 < t <= params.merge_m or np.linalg.norm(va - a - t * sign * n) > 0.03:
                continue
            near_b = [vb for vb in verts if np.linalg.norm(vb - (b + t * sign * n)) <= 0.03]
            if near_b and (best is None or t < best[0]):
                best = (t, va, near_b[0])
        if best is not None:
            _, va, vb = best
            return [((float(va[0]), float(va[1])), (float(vb[0]), float(vb[1])))]
    return []


def _uncross(faces):
    """Two cuts across one opening that cross each other are its diagonals (the simplification bevelled the
    wall ends): re-pair their ends into the two faces, which do not cross."""
    faces = list(faces)
    for i in range(len(faces)):
        for j in range(i + 1, len(faces)):
            (a, b), (c, d) = faces[i], faces[j]
            if LineString([a, b]).crosses(LineString([c, d])) and not LineString([a, d]).crosses(LineString([c, b])):
                faces[i], faces[j] = (a, d), (c, b)
    return sorted(faces, key=lambda ab: np.linalg.norm(ab[1] - ab[0]))


def _tolerance(width_m: float) -> float:
    """How far the opening's boundary may pass a reflex vertex it touches: the polygonal disc of radius r
    falls short of the circle by up to r (1 - cos(pi / (4 q))), twice that, and at least ``_STUB_M``."""
    return max(_STUB_M, width_m * (1.0 - math.cos(math.pi / (4 * _QUAD_SEGS))))


def slivers(free: Polygon, width_m: float) -> list[Polygon]:
    """The slivers of free space: its parts narrower than ``width_m``, at least ``width_m`` long, with a mouth.

    The morphological opening of free space by a disc of diameter ``width_m`` (the union of the discs that fit
    in it) leaves out every part narrower than that. Of those parts the ones at least ``width_m`` long that
    touch two or more reflex vertices are slivers: a sliver between two thin walls drawn for one wall meets the
    rest of free space between the two walls' ends (and a hairline gap between two walls has a wall end on
    each side). The other parts stay free: a convex corner's rounding touches no reflex vertex, or one; a
    notch of a centimetre where two walls meet is shorter than ``width_m``.
    """
    r = 0.5 * width_m
    left_out = free.difference(free.buffer(-r, quad_segs=_QUAD_SEGS).buffer(r, quad_segs=_QUAD_SEGS))
    parts = np.asarray([g for g in getattr(left_out, "geoms", [left_out]) if g.geom_type == "Polygon"])
    if len(parts) == 0:
        return []
    _, touched = shapely.STRtree(parts).query(shapely.points(_reflex_vertices(free)[0]), predicate="dwithin",
                                              distance=_tolerance(width_m))
    mouths = np.bincount(touched, minlength=len(parts))
    return [g for g, k in zip(parts, mouths) if k >= 2 and _length(g) >= width_m]


def without_slivers(free: Polygon, width_m: float):
    """``free`` with its :func:`slivers` made wall, so that two thin walls with a sliver between are one thick
    wall, the sliver's mouth closed by the opening's arc (it bulges into the sliver by at most ``width_m / 2``);
    elsewhere the outline keeps its exact vertices. ``free`` itself where there are none; a MultiPolygon where a
    sliver was the only way between two parts."""
    found = slivers(free, width_m)
    if not found:
        return free
    tol = _tolerance(width_m)
    # grown by a micrometre, a sliver also takes the zero-width spikes that differencing leaves along its sides
    closed = free.difference(shapely.union_all(found).buffer(1e-6, join_style="mitre"))
    # the arcs end next to the outline's vertices: drop the new vertices within tol of one (their stub edges
    # would pass for a wall running on along a cut)
    tree = cKDTree(np.vstack([np.asarray(ring.coords) for ring in [free.exterior, *free.interiors]]))
    out = []
    for g in getattr(closed, "geoms", [closed]):
        if g.geom_type != "Polygon" or g.is_empty:
            continue
        rings = []
        for ring in [g.exterior, *g.interiors]:
            c = np.asarray(ring.coords)[:-1]
            near = tree.query(c)[0]
            c = c[(near == 0.0) | (near > tol)]
            if len(c) >= 3:
                rings.append(c)
        clean = Polygon(rings[0], rings[1:]) if rings else g
        out.append(clean if clean.is_valid and abs(clean.area - g.area) < 1e-6 * max(g.area, 1.0) else g)
    return out[0] if len(out) == 1 else shapely.geometry.MultiPolygon(out)


def _length(g) -> float:
    """The longer side of ``g``'s smallest enclosing rectangle."""
    c = np.asarray(g.minimum_rotated_rectangle.exterior.coords)
    return float(np.linalg.norm(np.diff(c, axis=0), axis=1).max()) if len(c) >= 3 else 0.0


def parts(geom, min_area_m2: float) -> list[Polygon]:
    return [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon" and g.area >= min_area_m2]


def openings(cuts, params, free=None) -> list[tuple]:
    """Door cuts (by width) gathered into openings, each its faces (one per face of a thick wall), narrowest
    first. Two cuts are of one opening when they run within ``_PARALLEL_DEG`` of each other and share an end (a
    diagonal and a face), have midpoints within ``merge_m`` (the faces of a thick wall), or, with midpoints
    within ``max_wall_m``, bound a passage in ``free`` (prepared free space, grown a little): the quadrilateral
    between them, its sides at most ``max_wall_m`` long (the faces of a double wall). Within an opening the
    shortest cuts that share no end are its faces (diagonals go; :func:`_uncross`, :func:`_straighten`)."""
    cos_par = math.cos(math.radians(_PARALLEL_DEG))

    def passage(c, h) -> bool:
        for pa, pb in ((h.a, h.b), (h.b, h.a)):
            if max(np.linalg.norm(c.a - pa), np.linalg.norm(c.b - pb)) > params.max_wall_m:
                continue
            quad = Polygon([c.a, c.b, pb, pa])
            if quad.is_valid and quad.area > 0 and free.covers(quad):
                return True
        return False

    def one_opening(c, h) -> bool:
        gap = math.dist(0.5 * (c.a + c.b), 0.5 * (h.a + h.b))
        if gap > 0.5 * (c.w + h.w) + params.max_wall_m:  # too far apart to share an end or a wall
            return False
        if abs((c.b - c.a) @ (h.b - h.a)) < cos_par * c.w * h.w:
            return False
        if gap < params.merge_m + 1e-9:
            return True
        if min(math.dist(p, q) for p in (c.a, c.b) for q in (h.a, h.b)) < 1e-9:
            return True
        return free is not None and gap <= params.max_wall_m and passage(c, h)

    groups: list[list] = []
    for cut in cuts:
        for g in groups:
            if any(one_opening(cut, h) for h in g):
                g.append(cut)
                break
        else:
            groups.append([cut])
    out = []
    for g in groups:
        used, faces = [], []
        for a, b in ((c.a, c.b) for c in sorted(g, key=lambda c: c.w)):
            if any(_same(a, u) or _same(b, u) for u in used):
                continue
            faces.append((a, b))
            used += [a, b]
        faces = _straighten(_uncross(faces), g)
        out.append(tuple(((float(p[0]), float(p[1])), (float(q[0]), float(q[1]))) for p, q in faces))
    return out


def _same(p, q) -> bool:
    return bool(np.linalg.norm(np.asarray(p) - np.asarray(q)) < 1e-9)


def _straighten(faces, cuts, max_dw_m: float = 0.02, min_gain_deg: float = 3.0):
    """Where simplification bevels a wall's end a diagonal can be an opening's shortest cut: a face is swapped for
    a cut of the opening from one of its posts, at most ``max_dw_m`` wider, along which the walls run on by at
    least ``min_gain_deg`` more closely, whose other post no face uses."""
    off = {(tuple(c.a), tuple(c.b)): c for c in cuts}
    off.update({(tuple(c.b), tuple(c.a)): c for c in cuts})
    faces = list(faces)
    for k, (a, b) in enumerate(faces):
        mine = off.get((tuple(a), tuple(b)))
        if mine is None:  # re-paired by _uncross: no cut of its own
            continue
        posts = [p for i, f in enumerate(faces) if i != k for p in f]
        better = [c for c in cuts if c.w <= mine.w + max_dw_m and c.off_deg <= mine.off_deg - min_gain_deg
                  and (_same(c.a, a) or _same(c.a, b) or _same(c.b, a) or _same(c.b, b))
                  and not any(_same(p, q) for p in (c.a, c.b) for q in posts)]
        if better:
            c = min(better, key=lambda c: (c.off_deg, c.w))
            faces[k] = (c.a, c.b)
    return sorted(faces, key=lambda ab: np.linalg.norm(np.asarray(ab[1]) - np.asarray(ab[0])))
