"""Rooms: free space cut at every doorway (each cut a thin band across the opening, or the opening between
a thick wall's two faces)."""

from __future__ import annotations

import shapely
from shapely.geometry import LineString, Point, Polygon

__all__ = ["door_cuts", "rooms", "room_of"]


def door_cuts(doorways, band_m: float = 0.02):
    """The region removed at each doorway: the hull of its faces, widened by ``band_m``."""
    cuts = []
    for item in doorways:
        door = getattr(item, "doorway", item)
        faces = getattr(item, "faces", ()) or ((door.post_a, door.post_b),)
        pts = [p for f in faces for p in f]
        cuts.append(shapely.MultiPoint(pts).convex_hull.buffer(band_m) if len(faces) > 1
                    else LineString([door.post_a, door.post_b]).buffer(band_m, cap_style="flat"))
    return shapely.union_all(cuts) if cuts else Polygon()


def rooms(free_space: Polygon, doorways, band_m: float = 0.02) -> list[Polygon]:
    """The connected parts of free space once every doorway is cut, largest first."""
    rest = free_space.difference(door_cuts(doorways, band_m))
    parts = [g for g in getattr(rest, "geoms", [rest]) if g.geom_type == "Polygon" and g.area > 1e-6]
    return sorted(parts, key=lambda g: g.area, reverse=True)


def room_of(room_list: list[Polygon], xy) -> Polygon | None:
    """The room holding (or nearest to) ``xy``."""
    p = Point(*xy)
    if not room_list:
        return None
    return min(room_list, key=lambda r: r.distance(p))


