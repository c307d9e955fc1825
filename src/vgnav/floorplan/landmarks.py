"""Landmark extraction from a floor plan's outline: walls, corners, doorways (MODEL.md 6, beyond the paper).

1. Simplify the outline (``simplify_m``, about 3 cm: HouseExpo's 1 cm
   staircases and chamfers go) and merge near-collinear edges.
2. Walls: the remaining boundary edges at least ``min_wall_m`` long, ids
   ``wall:W<i>``; corners: the vertices where two walls meet, ``corner:C<i>``.
3. Doorways: cuts between two wall ends (reflex vertices of free space: the
   free space turns round an obstacle there) of width ``min_door_m`` to
   ``max_door_m`` that lie in free space, are locally minimal (free space
   widens on both sides: the chords parallel to the cut ``probe_m`` away on
   either side are clearly longer, so a corridor's cross-section is not a
   door) and split free space into two parts of at least ``min_part_m2``.
   Parallel cuts closer than ``merge_m`` across one opening (the two faces
   of a thick wall) are one doorway, each face kept: ``faces``.
   Doorways given in the map are used as given.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import split

from vgnav.floorplan.model import Doorway, FloorPlan

__all__ = ["ExtractionParams", "Wall", "Corner", "ExtractedDoorway", "Landmarks", "simplify_outline", "wall_chain",
           "extract_landmarks"]


@dataclass(frozen=True)
class ExtractionParams:
    simplify_m: float = 0.03
    collinear_deg: float = 4.0
    min_wall_m: float = 0.5
    min_door_m: float = 0.6
    max_door_m: float = 1.5
    min_part_m2: float = 2.0
    merge_m: float = 0.2
    probe_m: float = 0.35
    widen_factor: float = 1.25

    @classmethod
    def for_robot(cls, robot, **overrides) -> "ExtractionParams":
        """Doorways down to the robot's diameter + 0.2 m (narrower ones it cannot pass); the rest as given here."""
        return cls(**{"min_door_m": 2.0 * robot.base.radius_m + 0.2, **overrides})


@dataclass(frozen=True)
class Wall:
    id: str
    start: tuple[float, float]
    end: tuple[float, float]

    @property
    def length_m(self) -> float:
        return math.dist(self.start, self.end)


@dataclass(frozen=True)
class Corner:
    id: str
    point: tuple[float, float]
    walls: tuple[str, str]


@dataclass(frozen=True)
class ExtractedDoorway:
    """A doorway found in (or given with) the plan; ``faces`` are its cuts, one per face of a thick wall."""

    id: str
    doorway: Doorway
    faces: tuple[tuple[tuple[float, float], tuple[float, float]], ...] = ()
    given: bool = False


@dataclass
class Landmarks:
    walls: list[Wall] = field(default_factory=list)
    corners: list[Corner] = field(default_factory=list)
    doorways: list[ExtractedDoorway] = field(default_factory=list)
    outline: Polygon | None = None


def _merge_collinear(coords: np.ndarray, max_deg: float) -> np.ndarray:
    """Drop ring vertices where the direction turns by less than ``max_deg`` (ring without repeated end)."""
    pts = list(coords)
    changed = True
    while changed and len(pts) > 3:
        changed = False
        keep = []
        n = len(pts)
        for i in range(n):
            a, b, c = np.asarray(pts[i - 1]), np.asarray(pts[i]), np.asarray(pts[(i + 1) % n])
            u, v = b - a, c - b
            turn = abs(math.degrees(math.atan2(u[0] * v[1] - u[1] * v[0], u @ v)))
            if turn < max_deg and np.linalg.norm(u) > 0 and np.linalg.norm(v) > 0 and not changed:
                changed = True  # drop one vertex per pass, then re-evaluate its neighbours
                continue
            keep.append(pts[i])
        pts = keep
    return np.asarray(pts)


def simplify_outline(poly: Polygon, params: ExtractionParams) -> Polygon:
    """Douglas-Peucker at ``simplify_m`` (topology kept), then near-collinear edges merged."""
    simple = poly.simplify(params.simplify_m, preserve_topology=True)
    rings = []
    for ring in [simple.exterior, *simple.interiors]:
        c = np.asarray(ring.coords)[:-1]
        rings.append(_merge_collinear(c, params.collinear_deg))
    out = Polygon(rings[0], rings[1:])
    return out if out.is_valid else simple


def _reflex_vertices(poly: Polygon) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Vertices where free space turns round an obstacle (interior angle > 180 deg), with their two neighbours."""
    out = []
    oriented = shapely.geometry.polygon.orient(poly, 1.0)  # exterior CCW, holes CW: free space on the left
    for ring in [oriented.exterior, *oriented.interiors]:
        c = np.asarray(ring.coords)[:-1]
        n = len(c)
        for i in range(n):
            a, b, d = c[i - 1], c[i], c[(i + 1) % n]
            u, v = b - a, d - b
            if u[0] * v[1] - u[1] * v[0] < -1e-12:  # a right turn with free space on the left: reflex
                out.append((b, a, d))
    return out


def _wall_continues(vertex, neighbours, outward, max_deg: float = 20.0) -> bool:
    """Whether one of the vertex's edges runs on along the cut's line, away from the opening (a wall's face)."""
    for q in neighbours:
        e = q - vertex
        n = np.linalg.norm(e)
        if n > 0 and (e @ outward) / n > math.cos(math.radians(max_deg)):
            return True
    return False


def _chord(poly: Polygon, centre, direction, half_len: float) -> float:
    """Length of the free-space chord through ``centre`` along ``direction`` (the piece containing centre)."""
    line = LineString([centre - half_len * direction, centre + half_len * direction])
    inter = poly.intersection(line)
    pieces = list(getattr(inter, "geoms", [inter]))
    here = Point(centre)
    best = [g for g in pieces if g.geom_type == "LineString" and g.distance(here) < 1e-9]
    return best[0].length if best else 0.0


def _split_areas(poly: Polygon, a, b) -> list[float]:
    d = (b - a) / np.linalg.norm(b - a)
    cut = LineString([a - 1e-6 * d, b + 1e-6 * d])
    try:
        parts = split(poly, cut)
    except (ValueError, shapely.errors.GEOSException):
        return []
    return sorted(g.area for g in parts.geoms)


def _candidate_cuts(poly: Polygon, params: ExtractionParams):
    verts = _reflex_vertices(poly)
    cuts = []
    for i in range(len(verts)):
        for j in range(i + 1, len(verts)):
            (a, *na), (b, *nb) = verts[i], verts[j]
            w = float(np.linalg.norm(b - a))
            if not params.min_door_m <= w <= params.max_door_m:
                continue
            d = (b - a) / w
            # a doorway is a gap in a wall: at both ends the wall runs on along the cut's line
            if not (_wall_continues(a, na, -d) and _wall_continues(b, nb, d)):
                continue
            seg = LineString([a, b])
            if not poly.buffer(1e-7).covers(seg):
                continue
            cuts.append((w, a, b))
    return cuts


def _is_door(poly: Polygon, a, b, w: float, params: ExtractionParams) -> bool:
    d = (b - a) / w
    n = np.array([-d[1], d[0]])
    m = 0.5 * (a + b)
    for s in (1.0, -1.0):  # free space must widen on both sides of the cut
        c = m + s * params.probe_m * n
        if not poly.covers(Point(c)):
            return False
        if _chord(poly, c, d, 10.0 * w) < params.widen_factor * w:
            return False
    areas = _split_areas(poly, a, b)
    return len(areas) >= 2 and areas[-2] >= params.min_part_m2


def _other_face(outline: Polygon, door: Doorway, params: ExtractionParams) -> list:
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


def extract_landmarks(plan: FloorPlan, params: ExtractionParams | None = None) -> Landmarks:
    """Walls, corners and doorways of ``plan`` (given doorways kept as they are)."""
    params = params or ExtractionParams()
    outline = simplify_outline(plan.free_space, params)
    oriented = shapely.geometry.polygon.orient(outline, 1.0)
    walls, corners = [], []
    for ring in [oriented.exterior, *oriented.interiors]:
        c = np.asarray(ring.coords)[:-1]
        ring_walls = []
        for i in range(len(c)):
            a, b = c[i], c[(i + 1) % len(c)]
            if np.linalg.norm(b - a) >= params.min_wall_m:
                wall = Wall(f"wall:W{len(walls) + 1}", (float(a[0]), float(a[1])), (float(b[0]), float(b[1])))
                walls.append(wall)
                ring_walls.append((i, wall))
            else:
                ring_walls.append((i, None))
        for (i, w0), (_, w1) in zip(ring_walls, ring_walls[1:] + ring_walls[:1]):
            if w0 is not None and w1 is not None:
                corners.append(Corner(f"corner:C{len(corners) + 1}", w0.end, (w0.id, w1.id)))
    doorways = []
    # cuts are found even when doorways are given: they supply a given doorway's other face
    found = []
    for w, a, b in sorted(_candidate_cuts(outline, params), key=lambda t: t[0]):
        if _is_door(outline, a, b, w, params):
            found.append((a, b))
    groups: list[list] = []
    for a, b in found:  # one opening: cuts sharing an end or with midpoints within merge_m (thick-wall faces)
        m = 0.5 * (a + b)
        for g in groups:
            if any(np.linalg.norm(m - 0.5 * (ga + gb)) < params.merge_m + 1e-9
                   or min(np.linalg.norm(p - q) for p in (a, b) for q in (ga, gb)) < 1e-9 for ga, gb in g):
                g.append((a, b))
                break
        else:
            groups.append([(a, b)])
    # within an opening keep the shortest cuts that share no end (its faces; diagonals go)
    for g in groups:
        used, faces = [], []
        for a, b in sorted(g, key=lambda ab: np.linalg.norm(ab[1] - ab[0])):
            if any(np.linalg.norm(a - u) < 1e-9 or np.linalg.norm(b - u) < 1e-9 for u in used):
                continue
            faces.append((a, b))
            used += [a, b]
        g[:] = _uncross(faces)
    as_faces = [tuple(((float(p[0]), float(p[1])), (float(q[0]), float(q[1]))) for p, q in g) for g in groups]
    if plan.doorways:  # used as given; a detected opening at the same place adds its other face
        for d in plan.doorways:
            faces = [(d.post_a, d.post_b)]
            for g in as_faces:
                mids = [0.5 * (np.asarray(f[0]) + np.asarray(f[1])) for f in g]
                if min(np.linalg.norm(m - d.midpoint) for m in mids) < params.merge_m + 0.05:
                    faces += [f for f, m in zip(g, mids) if np.linalg.norm(m - d.midpoint) > 0.02]
                    break
            if len(faces) == 1:  # no opening detected there (one that does not split free space, say)
                faces += _other_face(outline, d, params)
            doorways.append(ExtractedDoorway(f"door:{d.name}", d, tuple(faces), given=True))
    else:
        for k, faces in enumerate(as_faces, 1):
            (a, b) = faces[0]
            doorways.append(ExtractedDoorway(f"door:D{k}", Doorway(f"D{k}", a, b), faces))
    return Landmarks(walls, corners, doorways, outline)


def wall_chain(landmarks: Landmarks, wall_id: str, side: str, corner_id: str, post_tol_m: float = 0.05,
               line_tol_m: float = 0.05, max_turn_deg: float = 5.0) -> tuple[str, ...] | None:
    """The walls that wall following on ``side`` of ``wall_id`` passes, in order, up to the one that runs into
    ``corner_id``; None when the corner is not on the wall's line.

    Free space is on a wall's left, so with the wall on the right the robot travels from its start to its end
    (a corner of ``(W, W')`` lies at W's end), on the left from its end to its start. The line goes on across
    a doorway: the wall ends at one post of a doorway's face and the next wall, in line (direction within
    ``max_turn_deg``, off the line by at most ``line_tol_m``), begins at the other post.
    """
    walls = {w.id: w for w in landmarks.walls}
    if wall_id not in walls:
        return None
    forward = side == "right"

    def ends(w):  # where the robot meets the wall, where it leaves it (travel order)
        a, b = np.asarray(w.start, float), np.asarray(w.end, float)
        return (a, b) if forward else (b, a)

    def at_corner(w):
        c = next((c for c in landmarks.corners if c.id == corner_id), None)
        if c is None:
            return False
        return w.id == (c.walls[0] if forward else c.walls[1]) and np.allclose(ends(w)[1], c.point, atol=post_tol_m)

    posts = [tuple(np.asarray(p, float) for p in face) for d in landmarks.doorways
             for face in (d.faces or ((d.doorway.post_a, d.doorway.post_b),))]
    chain, w = [wall_id], walls[wall_id]
    while not at_corner(w):
        _, leave = ends(w)
        a0, a1 = ends(w)
        u = (a1 - a0) / np.linalg.norm(a1 - a0)
        across = [q for p, q in ((p, q) for f in posts for p, q in (f, f[::-1])) if np.linalg.norm(p - leave) <= post_tol_m]
        nxt = None
        for q in across:
            for cand in walls.values():
                b0, b1 = ends(cand)
                v = (b1 - b0) / np.linalg.norm(b1 - b0)
                off = abs(float(u[0] * (b0 - a1)[1] - u[1] * (b0 - a1)[0]))  # distance off the line
                if (cand.id not in chain and np.linalg.norm(b0 - q) <= post_tol_m and off <= line_tol_m
                        and float(u @ v) >= np.cos(np.radians(max_turn_deg))):
                    nxt = cand
        if nxt is None:
            return None
        chain.append(nxt.id)
        w = nxt
    return tuple(chain)
