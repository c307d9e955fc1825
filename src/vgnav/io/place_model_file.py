"""A place model as JSON: what ``vgnav places --json`` prints.

:func:`place_model_to_mapping` turns a :class:`~vgnav.places.build.PlaceModel` into plain lists and dicts:
the map's areas, the landmarks (doorways with their posts and faces, walls, corners with the places a corner
is approached from), the doorways too narrow to pass, the places and the gateways, each region as GeoJSON
coordinates. The keys and their order are a file format: scripts read them.
"""

from __future__ import annotations

from vgnav.places.door_place import face_for_side, side_of_place

__all__ = ["place_model_to_mapping"]


def place_model_to_mapping(model) -> dict:
    """The place model ``model`` (a :class:`~vgnav.places.build.PlaceModel`) as a JSON-able dict."""
    lm = model.landmarks
    doors = {d.id: d for d in lm.doorways}
    return {
        "map": model.plan.name,
        "free_area_m2": model.free_area_m2,
        "uncovered_area_m2": model.uncovered_area_m2,
        "robot_radius_m": model.robot_radius_m,
        "clearance_m": model.clearance_m,
        "landmarks": _landmarks(model),
        "too_narrow_doors": len(lm.too_narrow),
        "too_narrow": [{**_door(d), "width_m": d.doorway.width_m} for d in lm.too_narrow],
        "places": [_place(p, doors) for p in model.places],
        "gateways": [{"id": g.id, "places": list(g.places), "polygon": geojson_coordinates(g.polygon)}
                     for g in model.gateways],
    }


def geojson_coordinates(region):
    """GeoJSON coordinates of a Polygon (or of the largest part of a MultiPolygon); ``[]`` when empty."""
    from shapely.geometry import mapping

    if region.geom_type != "Polygon":
        parts = [g for g in getattr(region, "geoms", []) if g.geom_type == "Polygon"]
        region = max(parts, key=lambda g: g.area) if parts else region
    return mapping(region)["coordinates"] if not region.is_empty else []


def _posts(a, b) -> list[list[float]]:
    return [list(map(float, a)), list(map(float, b))]


def _door(d) -> dict:
    """A doorway: its posts, and the faces of the wall it is cut in (the posts alone for a thin wall)."""
    return {"id": d.id, "kind": "door", "posts": _posts(d.doorway.post_a, d.doorway.post_b),
            "faces": [_posts(a, b) for a, b in (d.faces or ((d.doorway.post_a, d.doorway.post_b),))]}


def _landmarks(model) -> list[dict]:
    """The doorways, then the walls, then the corners (with the places of their walls)."""
    lm = model.landmarks
    return ([_door(d) for d in lm.doorways]
            + [{"id": w.id, "kind": "wall", "segment": [list(w.start), list(w.end)]} for w in lm.walls]
            + [{"id": c.id, "kind": "corner", "point": list(c.point), "walls": list(c.walls),
                "approachable_from": [p.id for p in model.places if p.landmark in c.walls]} for c in lm.corners])


def _place(p, doors: dict) -> dict:
    """A place; a door's place with the posts of the wall's face its side is built on."""
    out = {"id": p.id, "kind": p.kind, "landmark": p.landmark}
    if p.kind == "door" and p.landmark in doors:
        face = face_for_side(doors[p.landmark], side_of_place(p.id))
        out["posts"] = _posts(face.post_a, face.post_b)
    return {**out, "area_m2": p.polygon.area, "polygon": geojson_coordinates(p.polygon)}
