"""Landmark extraction from a floor plan's outline: walls, corners, doorways (MODEL.md 6, beyond the paper).

1. Simplify the outline (``simplify_m``, about 3 cm: HouseExpo's 1 cm
   staircases and chamfers go) and merge near-collinear edges.
2. Walls: the remaining boundary edges at least ``min_wall_m`` long, ids
   ``wall:W<i>``; corners: the vertices where two walls meet, ``corner:C<i>``.
3. Slivers: free space narrower than ``min_cut_m`` (0.25 m) is no space for
   a robot. A part of it at least that long that touches two or more wall
   ends (reflex vertices) is a sliver, found by the morphological opening
   of free space by a disc of diameter ``min_cut_m`` (:func:`slivers`); for
   the doorways such slivers are wall (:func:`without_slivers`, on the plan
   itself, then simplified as in 1). HouseExpo sometimes draws one wall as
   two thin walls with a sliver between: made one thick wall, a doorway
   through it is one opening with two faces, as for any thick wall (without
   this its cuts end in the sliver, and the tests of 4 fail or find the
   faces of each thin wall). Corners and wall ends elsewhere keep their exact
   geometry; walls, corners and places stay on the plan's own free space.
4. Doorways: cuts between two wall ends (reflex vertices of free space: the
   free space turns round an obstacle there; at both ends the wall runs on
   along the cut's line) of width ``min_cut_m`` to ``max_door_m`` that lie
   in free space, are locally minimal (free space widens on both sides: the
   chords parallel to the cut ``probe_m`` away on either side are clearly
   longer, so a corridor's cross-section is not a door) and divide free
   space into two parts of at least ``min_part_m2`` (the areas of the two
   ring chains the cut closes, less their holes). Parallel cuts of one
   opening are one doorway, each face kept (``faces``): midpoints closer
   than ``merge_m`` (the two faces of a thick wall), a shared end (a
   diagonal), or bounding a passage through a wall at most ``max_wall_m``
   thick (a double wall). An opening is a doorway when one of its faces is
   at least ``min_door_m`` wide (the robot's diameter + 0.2 m with
   :meth:`ExtractionParams.for_robot`); narrower ones are recorded in
   ``Landmarks.too_narrow`` and get no places. Doorways given in the map
   are used as given.

Candidate cuts are the pairs of reflex vertices at most ``max_door_m`` apart
(a k-d tree), tested in free space together (one prepared geometry, one
vectorised predicate); the chords are found by crossing the line with the
boundary's segments, and a cut's parts by its ring chains, shapely's
intersection and split serving where the line touches a vertex or the cut
another boundary point (:mod:`vgnav.floorplan.door_cuts`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Polygon

from vgnav.floorplan import door_cuts
from vgnav.floorplan.door_cuts import DoorTests, other_face, parts, slivers, without_slivers
from vgnav.floorplan.model import Doorway, FloorPlan


__all__ = ["ExtractionParams", "Wall", "Corner", "ExtractedDoorway", "Landmarks", "simplify_outline", "slivers",
           "without_slivers", "wall_chain", "extract_landmarks"]


@dataclass(frozen=True)
class ExtractionParams:
    """Lengths in metres, areas in m2, angles in degrees (see the module's steps). ``min_cut_m``: the narrowest
    cut looked at (and the width under which free space with a mouth is a sliver); ``max_wall_m``: the thickest
    wall whose two faces make one doorway without being within ``merge_m``."""

    simplify_m: float = 0.03
    collinear_deg: float = 4.0
    min_wall_m: float = 0.5
    min_door_m: float = 0.6
    max_door_m: float = 1.5
    min_part_m2: float = 2.0
    merge_m: float = 0.2
    probe_m: float = 0.35
    widen_factor: float = 1.25
    min_cut_m: float = 0.25
    max_wall_m: float = 0.4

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
    """``too_narrow``: openings that pass every door test but whose faces are all narrower than ``min_door_m`` (ids
    ``narrow:N<i>``); they are no landmarks and get no places."""

    walls: list[Wall] = field(default_factory=list)
    corners: list[Corner] = field(default_factory=list)
    doorways: list[ExtractedDoorway] = field(default_factory=list)
    outline: Polygon | None = None
    too_narrow: list[ExtractedDoorway] = field(default_factory=list)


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
    doorways, too_narrow = [], []
    # cuts are found even when doorways are given: they supply a given doorway's other face
    min_cut = min(params.min_cut_m, params.min_door_m)
    found = []
    # slivers are looked for on the plan itself (simplification bevels thin walls' ends) where the outline shows one
    bare = without_slivers(plan.free_space, min_cut) if slivers(outline, min_cut) else plan.free_space
    door_parts = ([outline] if bare is plan.free_space
                  else [simplify_outline(g, params) for g in parts(bare, params.min_part_m2)])
    for part in door_parts:
        tests = DoorTests(part)
        found += [c for c in tests.candidate_cuts(min_cut, params.max_door_m) if tests.is_door(c, params)]
    free = shapely.union_all(door_parts).buffer(1e-7)
    shapely.prepare(free)
    openings = door_cuts.openings(sorted(found, key=lambda c: c.w), params, free)
    as_faces = [g for g in openings if max(math.dist(*f) for f in g) >= params.min_door_m]
    narrow = [g for g in openings if max(math.dist(*f) for f in g) < params.min_door_m]
    if plan.doorways:  # used as given; a detected opening at the same place adds its other face
        for d in plan.doorways:
            faces = [(d.post_a, d.post_b)]
            for g in openings:
                mids = [0.5 * (np.asarray(f[0]) + np.asarray(f[1])) for f in g]
                if min(np.linalg.norm(m - d.midpoint) for m in mids) < params.merge_m + 0.05:
                    faces += [f for f, m in zip(g, mids) if np.linalg.norm(m - d.midpoint) > 0.02]
                    break
            if len(faces) == 1:  # no opening detected there (one that does not split free space, say)
                faces += other_face(outline, d, params)
            doorways.append(ExtractedDoorway(f"door:{d.name}", d, tuple(faces), given=True))
    else:
        for k, faces in enumerate(as_faces, 1):
            (a, b) = faces[0]
            doorways.append(ExtractedDoorway(f"door:D{k}", Doorway(f"D{k}", a, b), faces))
    given = [d.doorway.midpoint for d in doorways if d.given]
    for faces in narrow:
        mids = [0.5 * (np.asarray(f[0]) + np.asarray(f[1])) for f in faces]
        if any(np.linalg.norm(m - g) < params.merge_m + 0.05 for m in mids for g in given):
            continue  # a given doorway there
        k = len(too_narrow) + 1
        too_narrow.append(ExtractedDoorway(f"narrow:N{k}", Doorway(f"N{k}", *faces[0]), faces))
    return Landmarks(walls, corners, doorways, outline, too_narrow)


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
