"""The true floor plan: the world as it differs from the map the robot was given (issue 32, "the map is not
the world").

:func:`true_floor_plan` draws, with one generator, the plan the simulated world is built from:

1. Walls displaced: every vertex of free space's rings (exterior and holes) moves by an independent 2-D
   Gaussian offset, ``walls_m`` (m) the standard deviation per axis, its length clipped to ``3 walls_m``. A
   vertex moves as a whole, so both walls meeting at it follow it and corners stay corners; vertices closer
   than ``2 * 3 walls_m`` (a staircase of 1 cm steps drawn for one wall, a chamfered corner, the two faces of
   a thin wall) are one feature and share one offset, so that no draw folds them over each other.
2. Doorway posts offset: each post then moves along its wall by ``N(0, posts_m)`` (m; clipped to 3 sigma, to a
   quarter of the doorway's width and to 0.4 of the wall piece). A post at a ring vertex moves that vertex
   (and, across a thick wall, the jamb's other end with it: the opening shifts, the jamb stays square); a
   post inside an edge slides along the edge. Every post stays on the new boundary where it was on the old.
3. Unmapped obstacles: ``Poisson(obstacles_per_100m2 * area_m2 / 100)`` pieces of furniture, each a box (a
   rectangle 0.3-0.8 m a side) or a table (four 5 cm legs at the corners of a 0.8-1.6 m x 0.6-1.0 m
   rectangle), at a uniform orientation and a centre uniform in free space, added as holes of free space
   (so the world renders them, and they occlude and obstruct like walls). A piece lies in free space
   ``OBSTACLE_GAP_M`` clear of every wall and of the others, keeps ``robot_radius_m + DOOR_CLEARANCE_M`` off
   every doorway's opening (its faces and the passage between them) and off the ``keep_free`` points, and
   leaves the free space the robot's disc can reach in as many parts as before; a draw that fails is drawn
   again, at most ``PLACE_TRIES`` times, then the piece is skipped.

:func:`true_landmarks` carries the landmarks extracted from the map (the place graph's, whose ids the world's
scene uses) onto the true plan: their walls, corners and doorways where the true plan's walls and posts are.

The result is validated as any plan is (:class:`~vgnav.floorplan.FloorPlan`), with the map's doorway names;
a displacement that makes it invalid is drawn again, at most ``DISPLACE_TRIES`` times.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree
from shapely.affinity import rotate, translate
from shapely.geometry import MultiPoint, Point, Polygon, box

from vgnav.errors import MapError
from vgnav.floorplan import Doorway, ExtractionParams, FloorPlan, extract_landmarks
from vgnav.floorplan.landmarks import Corner, ExtractedDoorway, Landmarks, Wall
from vgnav.geometry.sampling import uniform_point_in

__all__ = ["CLIP_SIGMAS", "DISPLACE_TRIES", "DOOR_CLEARANCE_M", "OBSTACLE_GAP_M", "PLACE_TRIES", "TruePlan",
           "displaced_plan", "opening_regions", "true_floor_plan", "true_landmarks", "unmapped_obstacles"]

CLIP_SIGMAS = 3.0  # every offset (a vertex's, a post's) is clipped to this many standard deviations
DOOR_CLEARANCE_M = 0.1  # obstacles keep the robot's radius plus this off doorways and the keep_free points
OBSTACLE_GAP_M = 0.05  # an obstacle's gap to the walls and to the other obstacles
DISPLACE_TRIES = 10  # displacement draws before the plan is refused
PLACE_TRIES = 20  # placement draws per piece of furniture before it is skipped
POST_AT_VERTEX_M = 1e-9  # a post this close to a ring vertex is at that vertex
JAMB_MAX_M = 0.4  # a post's jamb: the edge at the post across the wall, at most this long
BOX_SIDE_M = (0.3, 0.8)
TABLE_SIZE_M = ((0.8, 1.6), (0.6, 1.0))
TABLE_LEG_M = 0.05


@dataclass(frozen=True)
class TruePlan:
    """The true floor plan ``plan`` and what made it differ from the map's: the ``obstacles`` added (holes of
    its free space, unmapped: a box's footprint, a table's four legs), ``displacement_m`` the largest move of
    a ring vertex (posts' offsets included) and ``mean_displacement_m`` the mean, ``post_shift_m`` the largest
    move of a doorway post, ``drawn`` the pieces of furniture drawn (Poisson), of which ``boxes`` and
    ``tables`` were placed and ``skipped`` not, ``tries`` the displacement draws it took."""

    plan: FloorPlan
    obstacles: tuple[Polygon, ...] = ()
    displacement_m: float = 0.0
    mean_displacement_m: float = 0.0
    post_shift_m: float = 0.0
    drawn: int = 0
    boxes: int = 0
    tables: int = 0
    skipped: int = 0
    tries: int = 0

    def summary(self) -> dict:
        """The numbers of a report: the displacements (m), the furniture's counts and its area (m2)."""
        return {"displacement_m": self.displacement_m, "mean_displacement_m": self.mean_displacement_m,
                "post_shift_m": self.post_shift_m, "drawn": self.drawn, "boxes": self.boxes, "tables": self.tables,
                "skipped": self.skipped, "obstacle_area_m2": float(sum(o.area for o in self.obstacles)),
                "tries": self.tries}


def true_floor_plan(plan: FloorPlan, walls_m: float, posts_m: float, obstacles_per_100m2: float,
                    rng: np.random.Generator, robot_radius_m: float = 0.2, keep_free=(),
                    landmarks=None) -> TruePlan:
    """The true plan drawn from the map's ``plan`` with ``rng`` (module docstring): walls displaced by
    ``walls_m`` and posts along their walls by ``posts_m`` (m, standard deviations per axis, clipped to
    :data:`CLIP_SIGMAS`), ``obstacles_per_100m2`` unmapped pieces of furniture per 100 m2 of free space kept
    ``robot_radius_m + DOOR_CLEARANCE_M`` off the doorways' openings (those of ``landmarks``, default the
    ones :func:`~vgnav.floorplan.extract_landmarks` finds in ``plan``) and off the points ``keep_free`` ((x,
    y, ...) each, e.g. a run's start and goal). All three zero: ``plan`` itself. A ValueError when no
    displacement in :data:`DISPLACE_TRIES` draws gives a valid plan."""
    for label, value in (("walls_m", walls_m), ("posts_m", posts_m), ("obstacles_per_100m2", obstacles_per_100m2)):
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"{label} must be finite and >= 0, got {value!r}")
    if walls_m == 0 and posts_m == 0 and obstacles_per_100m2 == 0:
        return TruePlan(plan)
    moved, tries = displaced_plan(plan, walls_m, posts_m, rng)
    shifts = _vertex_shifts(plan, moved)
    post_shift = max((math.dist(p, q) for d, e in zip(plan.doorways, moved.doorways)
                      for p, q in ((d.post_a, e.post_a), (d.post_b, e.post_b))), default=0.0)
    base = TruePlan(moved, (), float(shifts.max()), float(shifts.mean()), post_shift, tries=tries)
    if obstacles_per_100m2 == 0:
        return base
    keep_out = opening_regions(plan, moved, robot_radius_m, landmarks)
    reach_m = robot_radius_m + DOOR_CLEARANCE_M
    keep_out += [Point(float(p[0]), float(p[1])).buffer(reach_m) for p in keep_free]
    expected = obstacles_per_100m2 * moved.free_space.area / 100.0
    drawn = int(rng.poisson(expected))
    pieces = unmapped_obstacles(moved.free_space, drawn, rng, robot_radius_m, keep_out)
    holes = [leg for _, legs in pieces for leg in legs]
    free = Polygon(moved.free_space.exterior, [*moved.free_space.interiors, *(h.exterior for h in holes)])
    true = FloorPlan(free, moved.doorways, plan.name, plan.source, plan.boundary_tol_m)
    tables = sum(kind == "table" for kind, _ in pieces)
    return TruePlan(true, tuple(holes), base.displacement_m, base.mean_displacement_m, post_shift, drawn,
                    len(pieces) - tables, tables, drawn - len(pieces), tries)


# --- 1. walls displaced, 2. posts offset ----------------------------------------------------------------------


def _rings(poly: Polygon) -> list[np.ndarray]:
    """Free space's rings (the exterior, then the holes) as ``(n, 2)`` arrays without the closing point."""
    return [np.array(r.coords, float)[:-1] for r in [poly.exterior, *poly.interiors]]


def _vertex_shifts(plan: FloorPlan, moved: FloorPlan) -> np.ndarray:
    """How far each ring vertex of ``plan`` moved in ``moved`` (the same rings, the same vertices)."""
    old, new = _rings(plan.free_space), _rings(moved.free_space)
    return np.concatenate([np.linalg.norm(b - a, axis=1) for a, b in zip(old, new)])


def _clipped_normal(rng, sigma: float, size) -> np.ndarray:
    """Draws of ``N(0, sigma)`` per axis (the last axis of ``size``), each vector's length clipped to
    ``CLIP_SIGMAS * sigma``; zeros without a draw for ``sigma == 0``."""
    if sigma == 0:
        return np.zeros(size)
    d = rng.normal(0.0, sigma, size)
    n = np.linalg.norm(d, axis=-1, keepdims=True)
    return d * np.minimum(1.0, CLIP_SIGMAS * sigma / np.maximum(n, 1e-300))


def _features(points: np.ndarray, join_m: float) -> np.ndarray:
    """A label per point: points closer than ``join_m`` (transitively) share one (one feature, one offset)."""
    n = len(points)
    pairs = cKDTree(points).query_pairs(join_m, output_type="ndarray") if join_m > 0 else np.zeros((0, 2), int)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def _displaced_rings(rings: list[np.ndarray], walls_m: float, rng) -> list[np.ndarray]:
    """The rings with each vertex moved by its feature's offset (:func:`_features`, joined within twice the
    clip length); the vertices unchanged (to the bit) for ``walls_m == 0``."""
    if walls_m == 0:
        return [r.copy() for r in rings]
    points = np.vstack(rings)
    label = _features(points, 2.0 * CLIP_SIGMAS * walls_m)
    offset = _clipped_normal(rng, walls_m, (label.max() + 1, 2))[label]
    out, k = [], 0
    for r in rings:
        out.append(r + offset[k:k + len(r)])
        k += len(r)
    return out


@dataclass(frozen=True)
class _Anchor:
    """Where a post sits on the map's rings: ring ``ring``, at vertex ``index`` (``s`` None) or on the edge
    from vertex ``index`` to the next at fraction ``s``, ``h`` m off it to its left."""

    ring: int
    index: int
    s: float | None = None
    h: float = 0.0


def _anchor(rings: list[np.ndarray], p) -> _Anchor:
    """The vertex ``p`` is at (within :data:`POST_AT_VERTEX_M`), else the nearest edge and where along it."""
    p = np.asarray(p, float)
    for k, r in enumerate(rings):
        near = np.flatnonzero(np.linalg.norm(r - p, axis=1) <= POST_AT_VERTEX_M)
        if len(near):
            return _Anchor(k, int(near[0]))
    best = None
    for k, r in enumerate(rings):
        a, e = r, np.roll(r, -1, axis=0) - r
        s = np.clip(np.einsum("ij,ij->i", p - a, e) / np.maximum(np.einsum("ij,ij->i", e, e), 1e-300), 0.0, 1.0)
        d = np.linalg.norm(a + s[:, None] * e - p, axis=1)
        i = int(np.argmin(d))
        if best is None or d[i] < best[0]:
            L = float(np.linalg.norm(e[i]))
            h = float(e[i][0] * (p - a[i])[1] - e[i][1] * (p - a[i])[0]) / L
            best = (d[i], _Anchor(k, i, float(s[i]), h))
    return best[1]


def _wall_at(ring: np.ndarray, i: int, direction: np.ndarray) -> tuple[int, np.ndarray, float]:
    """At vertex ``i`` of ``ring``, the neighbour across the edge that runs most nearly along ``direction`` (the
    wall the post lies on), that edge's unit vector from the vertex and its length."""
    n = len(ring)
    best = None
    for j in ((i - 1) % n, (i + 1) % n):
        e = ring[j] - ring[i]
        L = float(np.linalg.norm(e))
        cos = abs(float(e @ direction)) / max(L, 1e-300)
        if best is None or cos > best[0]:
            best = (cos, j, e / max(L, 1e-300), L)
    return best[1], best[2], best[3]


def _shift_vertex_post(rings, old_rings, a: _Anchor, direction, t: float, width_m: float, fixed: set) -> None:
    """Move the post at vertex ``a`` (and its jamb's other end, across an edge of at most :data:`JAMB_MAX_M`
    of the map's ring, when no post is there) by ``t`` along its wall, clipped (module docstring)."""
    r = rings[a.ring]
    wall_end, u, L = _wall_at(r, a.index, direction)
    t = float(np.clip(t, -min(0.25 * width_m, 0.4 * L), min(0.25 * width_m, 0.4 * L)))
    jamb = next(j for j in ((a.index - 1) % len(r), (a.index + 1) % len(r)) if j != wall_end)
    old = old_rings[a.ring]
    r[a.index] += t * u
    if (a.ring, jamb) not in fixed and np.linalg.norm(old[jamb] - old[a.index]) <= JAMB_MAX_M:
        r[jamb] += t * u


def _edge_post(rings, a: _Anchor, t: float, width_m: float) -> tuple[float, float]:
    """The post on edge ``a`` of the displaced rings: at its fraction along the edge, moved by ``t`` along it
    (within a quarter of the doorway's width, and the edge's ends), at its offset ``h`` off it."""
    r = rings[a.ring]
    p, e = r[a.index], r[(a.index + 1) % len(r)] - r[a.index]
    L = float(np.linalg.norm(e))
    t = float(np.clip(t, -0.25 * width_m, 0.25 * width_m))
    s = float(np.clip(a.s + t / L, 0.0, 1.0)) if t else a.s
    q = p + s * e + (a.h / L) * np.array([-e[1], e[0]]) if a.h else p + s * e
    return float(q[0]), float(q[1])


def _displaced_doorways(plan: FloorPlan, old_rings, rings, posts_m: float, rng) -> tuple[Doorway, ...]:
    """The doorways on the displaced ``rings`` (moved in place for posts at vertices), each post offset along
    its wall by ``N(0, posts_m)`` clipped to 3 sigma (no draw for ``posts_m == 0``)."""
    anchors = [[_anchor(old_rings, d.post_a), _anchor(old_rings, d.post_b)] for d in plan.doorways]
    at_vertex = {(a.ring, a.index) for pair in anchors for a in pair if a.s is None}
    t = _clipped_normal(rng, posts_m, (len(anchors), 2, 1))[..., 0] if anchors else np.zeros((0, 2))
    done: set = set()
    for d, pair, ts in zip(plan.doorways, anchors, t):
        for a, ti in zip(pair, ts):
            if a.s is None and (a.ring, a.index) not in done and ti:
                _shift_vertex_post(rings, old_rings, a, d.direction, float(ti), d.width_m, at_vertex)
            done.add((a.ring, a.index))
    out = []
    for d, pair, ts in zip(plan.doorways, anchors, t):
        posts = [(float(rings[a.ring][a.index][0]), float(rings[a.ring][a.index][1])) if a.s is None
                 else _edge_post(rings, a, float(ti), d.width_m) for a, ti in zip(pair, ts)]
        out.append(Doorway(d.name, posts[0], posts[1]))
    return tuple(out)


def displaced_plan(plan: FloorPlan, walls_m: float, posts_m: float, rng) -> tuple[FloorPlan, int]:
    """``plan`` with its walls displaced by ``walls_m`` and its posts offset by ``posts_m`` (steps 1 and 2 of the
    module docstring; m, standard deviations per axis), and the draws it took: a draw that gives an invalid
    plan is drawn again, at most :data:`DISPLACE_TRIES` times, then a ValueError."""
    old = _rings(plan.free_space)
    for tries in range(1, DISPLACE_TRIES + 1):
        rings = _displaced_rings(old, walls_m, rng)
        doorways = _displaced_doorways(plan, old, rings, posts_m, rng)
        try:
            return FloorPlan(Polygon(rings[0], rings[1:]), doorways, plan.name, plan.source, plan.boundary_tol_m), tries
        except MapError as error:
            last = error
    raise ValueError(f"{plan.name}: no valid displacement of its walls by {walls_m:g} m and posts by {posts_m:g} m "
                     f"in {DISPLACE_TRIES} draws (last: {last})")


# --- 3. unmapped obstacles ------------------------------------------------------------------------------------


def opening_regions(plan: FloorPlan, moved: FloorPlan, robot_radius_m: float, landmarks=None) -> list:
    """The regions obstacles keep out of: ``robot_radius_m + DOOR_CLEARANCE_M`` round each doorway's opening
    (the hull of its faces: the cut between its posts and the passage through the wall to its other face) of
    ``landmarks`` (default: extracted from the map's ``plan`` for doorways the robot passes), and round each
    true doorway's posts in ``moved``."""
    if landmarks is None:
        landmarks = extract_landmarks(plan, ExtractionParams(min_door_m=2.0 * robot_radius_m + 0.2))
    reach_m = robot_radius_m + DOOR_CLEARANCE_M
    out = []
    for d in landmarks.doorways:
        faces = d.faces or ((d.doorway.post_a, d.doorway.post_b),)
        out.append(MultiPoint([p for f in faces for p in f]).convex_hull.buffer(reach_m))
    out += [shapely.LineString([d.post_a, d.post_b]).buffer(reach_m) for d in moved.doorways]
    return out


def _piece(centre, rng) -> tuple[str, Polygon, list[Polygon]]:
    """A piece of furniture at ``centre``, uniform orientation: ``("box", footprint, [footprint])`` or
    ``("table", top, four legs)`` (sizes in the module's constants, m)."""
    table = bool(rng.random() < 0.5)
    angle = float(rng.uniform(0.0, 180.0))
    if table:
        w, h = rng.uniform(TABLE_SIZE_M[0][0], TABLE_SIZE_M[0][1]), rng.uniform(TABLE_SIZE_M[1][0], TABLE_SIZE_M[1][1])
        s = TABLE_LEG_M
        legs = [box(x, y, x + s, y + s) for x in (-w / 2, w / 2 - s) for y in (-h / 2, h / 2 - s)]
        parts, top = legs, box(-w / 2, -h / 2, w / 2, h / 2)
    else:
        w, h = rng.uniform(BOX_SIDE_M[0], BOX_SIDE_M[1], 2)
        top = box(-w / 2, -h / 2, w / 2, h / 2)
        parts = [top]

    def place(g):
        return translate(rotate(g, angle, origin=(0, 0)), float(centre[0]), float(centre[1]))

    return ("table" if table else "box"), place(top), [place(g) for g in parts]


def _reachable(free: Polygon, robot_radius_m: float) -> list[Polygon]:
    """The parts of free space the robot's centre can be in (free space shrunk by its radius)."""
    shrunk = free.buffer(-robot_radius_m)
    return [g for g in getattr(shrunk, "geoms", [shrunk]) if g.geom_type == "Polygon" and not g.is_empty]


def _same_parts(before: list[Polygon], after: list[Polygon]) -> bool:
    """Whether ``after`` (within ``before``) has one part in each part of ``before``: none split, none gone."""
    if len(after) != len(before):
        return False
    owners = {next((k for k, b in enumerate(before) if b.covers(a.representative_point())), -1) for a in after}
    return len(owners) == len(before) and -1 not in owners


def unmapped_obstacles(free: Polygon, count: int, rng, robot_radius_m: float, keep_out=()) -> list:
    """``count`` pieces of furniture (:func:`_piece`, centres uniform in ``free``) placed one after the other in
    ``free`` (step 3 of the module docstring): each ``OBSTACLE_GAP_M`` clear of the walls and the pieces before
    it, its top off the regions ``keep_out``, the robot's reachable parts of free space kept; at most
    :data:`PLACE_TRIES` draws each, then it is skipped. The placed ``(kind, legs)``, ``legs`` the holes."""
    blocked = shapely.union_all(list(keep_out)) if len(keep_out) else None
    if blocked is not None:
        shapely.prepare(blocked)
    before = _reachable(free, robot_radius_m)
    walls, legs_so_far, tops, placed = list(free.interiors), [], [], []
    taken = free  # free space less the tops placed so far
    for _ in range(count):
        for _ in range(PLACE_TRIES):
            kind, top, legs = _piece(uniform_point_in(free, rng), rng)
            if not taken.contains(top.buffer(OBSTACLE_GAP_M)) or (blocked is not None and blocked.intersects(top)):
                continue
            trial = Polygon(free.exterior, [*walls, *legs_so_far, *(g.exterior for g in legs)])
            if _same_parts(before, _reachable(trial, robot_radius_m)):
                legs_so_far += [g.exterior for g in legs]
                tops.append(top.exterior)
                taken = Polygon(free.exterior, [*walls, *tops])
                placed.append((kind, legs))
                break
    return placed


# --- the map's landmarks on the true plan ---------------------------------------------------------------------


def _mover(plan: FloorPlan, true: FloorPlan):
    """The map of points of ``plan``'s rings onto ``true``'s (the same rings first, vertex for vertex): a ring
    vertex to its moved self, another point to the same fraction along its edge (and the same offset off it)."""
    old = _rings(plan.free_space)
    new = _rings(true.free_space)[:len(old)]

    def move(p) -> tuple[float, float]:
        a = _anchor(old, p)
        if a.s is None:
            q = new[a.ring][a.index]
            return float(q[0]), float(q[1])
        return _edge_post(new, a, 0.0, 1.0)

    return move


def true_landmarks(plan: FloorPlan, true: FloorPlan, landmarks: Landmarks) -> Landmarks:
    """``landmarks`` extracted from the map's ``plan``, under the same ids, moved onto the ``true`` plan drawn
    from it (:func:`true_floor_plan`): every wall's ends, corner and doorway face where the true rings put the
    map's points (:func:`_mover`), a doorway given with the map at the true plan's doorway of its name (its posts
    offset along their walls). The outline is moved vertex by vertex and not validated."""
    move = _mover(plan, true)
    given = {d.name: d for d in true.doorways}

    def door(x: ExtractedDoorway) -> ExtractedDoorway:
        d = given[x.doorway.name] if x.given and x.doorway.name in given else None
        posts = (x.doorway.post_a, x.doorway.post_b)
        faces = tuple((d.post_a, d.post_b) if d is not None and tuple(f) == posts else (move(f[0]), move(f[1]))
                      for f in x.faces)
        moved = d if d is not None else Doorway(x.doorway.name, move(posts[0]), move(posts[1]))
        return ExtractedDoorway(x.id, moved, faces, x.given)

    outline = landmarks.outline
    if outline is not None:
        moved_rings = [[move(p) for p in c] for c in _rings(outline)]
        outline = Polygon(moved_rings[0], moved_rings[1:])
    return Landmarks([Wall(w.id, move(w.start), move(w.end)) for w in landmarks.walls],
                     [Corner(c.id, move(c.point), c.walls) for c in landmarks.corners],
                     [door(x) for x in landmarks.doorways], outline, [door(x) for x in landmarks.too_narrow])
