"""What a hand-over pose is like, for reading the hand-over runs' failures
(:mod:`~vgnav.sim.evaluation.handover`): its distances to the landmark and to the place's edge, the landmark's
bearing, its clearance, what a door's posts or a wall's travel look like from it (:func:`pose_features`); and
success by kind of pose (``POSE_KINDS``, :func:`pose_kind_lines`)."""

from __future__ import annotations

import math
from collections import Counter
from typing import TYPE_CHECKING

import numpy as np
from shapely.geometry import Point

from vgnav.sim.evaluation.records import counts_text

if TYPE_CHECKING:  # (the set-up and the run set are made where the runs are)
    from vgnav.sim.evaluation.handover import EdgeRunSet, HandoverSetup

__all__ = ["pose_features", "POSE_KINDS", "pose_kind_lines"]


def _landmark_point(setup: HandoverSetup, edge: EdgeRunSet, xy) -> np.ndarray:
    """The landmark's point the robot relates to from ``xy``: a doorway's midpoint, a wall's nearest point."""
    lm = setup.world.landmark(edge.landmark)
    if edge.strategy == "door":
        return np.asarray(lm.doorway.midpoint, float)
    t = float(np.clip((np.asarray(xy) - lm.start) @ lm.direction, 0.0, lm.length_m))
    return lm.start + t * lm.direction


def pose_features(setup: HandoverSetup, edge: EdgeRunSet, pose) -> dict:
    """What a hand-over pose is like, for reading failures: ``landmark_m`` (to the doorway's midpoint, or the
    wall's nearest point), ``bearing_deg`` (of that point from the heading, in [-180, 180)), ``place_edge_m``
    (to the place's boundary), ``clearance_m`` (robot disc to the nearest wall: below the safety margin the
    monitor stops the robot at once); for a door also ``post_m`` (to the nearer post of the face on the
    robot's side) and ``post_elevation_deg`` (that post's angle above the optical axis at door servoing's
    tilt: beyond ``half_vfov_deg``, half the vertical field of view, it is above the image) and
    ``posts_in_sight`` (how many of the two posts the simulator's occlusion lets it see), for a wall
    ``ahead_m`` (from the pose to the stop point along the travel direction), ``along_deg`` (the heading
    from the travel direction) and ``offset_m`` (the distance to the wall less the desired one)."""
    xy = np.asarray(pose[:2], float)
    q = _landmark_point(setup, edge, xy)
    bearing = math.degrees(math.remainder(math.atan2(q[1] - xy[1], q[0] - xy[0]) - float(pose[2]), math.tau))
    poly = setup.model.graph.nodes[edge.place]["polygon"]
    out = dict(landmark_m=float(np.linalg.norm(q - xy)), bearing_deg=bearing,
               place_edge_m=float(poly.boundary.distance(Point(xy))),
               clearance_m=float(setup.world.clearance_m(xy[0], xy[1], setup.robot.base.radius_m)))
    if edge.strategy == "door":  # the nearer post of the face on the robot's side, and how high it is in the image
        posts = setup.world.landmark(edge.landmark).posts_facing(xy)
        d = np.linalg.norm(posts[:, :2] - xy, axis=1)
        cam = setup.robot.camera
        above = float(posts[int(np.argmin(d)), 2]) - float(cam.offset_m[2])
        out["post_m"] = float(d.min())
        out["post_elevation_deg"] = math.degrees(math.atan2(above, float(d.min()))
                                                 + setup.robot.tilt_rad("door_servoing"))
        out["half_vfov_deg"] = math.degrees(math.atan2(0.5 * cam.intrinsics.height_px, cam.intrinsics.fy_px))
        out["posts_in_sight"] = int(np.sum(setup.world.line_of_sight(xy, posts[:, :2])))
    if edge.strategy == "wall":
        d = setup.model.graph.edges[edge.place, edge.step.to]
        if d.get("along") is not None:
            along = np.asarray(d["along"], float)
            out["ahead_m"] = float((np.asarray(edge.step.end) - xy) @ along)
            out["along_deg"] = math.degrees(math.remainder(float(pose[2]) - math.atan2(along[1], along[0]), math.tau))
        if d.get("distance_m") is not None:
            out["offset_m"] = out["landmark_m"] - float(d["distance_m"])
    return out


POSE_KINDS = (  # (label, predicate on a record): the kinds of hand-over pose the failures are read by
    ("facing the landmark (|bearing| <= 90 deg)", lambda r: abs(r["bearing_deg"]) <= 90.0),
    ("facing away (|bearing| > 90 deg)", lambda r: abs(r["bearing_deg"]) > 90.0),
    ("clearance < 0.05 m (inside the safety margin)", lambda r: r["clearance_m"] < 0.05),
    ("clearance 0.05-0.15 m", lambda r: 0.05 <= r["clearance_m"] < 0.15),
    ("clearance >= 0.15 m", lambda r: r["clearance_m"] >= 0.15),
    ("within 0.1 m of the place's edge", lambda r: r["place_edge_m"] < 0.1),
    ("0.1 m or more inside the place", lambda r: r["place_edge_m"] >= 0.1),
    ("landmark < 1 m", lambda r: r["landmark_m"] < 1.0),
    ("landmark 1-3 m", lambda r: 1.0 <= r["landmark_m"] < 3.0),
    ("landmark >= 3 m", lambda r: r["landmark_m"] >= 3.0),
    ("door: nearer post above the image", lambda r: "post_m" in r and r["post_elevation_deg"] > r["half_vfov_deg"]),
    ("door: posts within the vertical FOV", lambda r: "post_m" in r and r["post_elevation_deg"] <= r["half_vfov_deg"]),
    ("door: a post occluded at the start", lambda r: r.get("posts_in_sight", 2) < 2),
    ("door: both posts in sight at the start", lambda r: r.get("posts_in_sight", 0) == 2),
    ("wall: heading within 90 deg of the travel direction", lambda r: abs(r.get("along_deg", 180.0)) <= 90.0),
    ("wall: heading against the travel direction", lambda r: abs(r.get("along_deg", 0.0)) > 90.0),
    ("wall: nearer than the desired distance", lambda r: r.get("offset_m", 0.0) < 0.0),
    ("wall: farther than the desired distance", lambda r: r.get("offset_m", 0.0) > 0.0),
    ("wall: stop point < 2 m ahead", lambda r: r.get("ahead_m") is not None and r["ahead_m"] < 2.0),
    ("wall: stop point >= 2 m ahead", lambda r: r.get("ahead_m") is not None and r["ahead_m"] >= 2.0),
)


def pose_kind_lines(records: list[dict]) -> list[str]:
    """Success by kind of hand-over pose (``POSE_KINDS``), per strategy: ``succeeded/runs`` and the failure
    reasons of each kind."""
    lines = []
    for strategy in sorted({r["strategy"] for r in records}):
        rs = [r for r in records if r["strategy"] == strategy]
        lines.append(f"{strategy}:")
        for label, pred in POSE_KINDS:
            got = [r for r in rs if pred(r)]
            if not got:
                continue
            ok = sum(r["success"] for r in got)
            why = Counter(r["reason"] for r in got if not r["success"])
            lines.append(f"  {label:<46} {ok:>5}/{len(got):<5} {100 * ok / len(got):5.1f} %"
                         + ("  " + counts_text(why.most_common()) if why else ""))
    return lines
