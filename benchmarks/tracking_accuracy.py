"""Moving edges against line segments on the same frames, both against the truth (issue 14).

The demo's route (R1 to R3 on the default office) is run with the rendered camera. At every frame where a
landmark is tracked (:class:`vgnav.perception.recognition.Recognition` hands it to :mod:`vgnav.vision.moving_edges`),
the same prediction is also detected by line segments in its gate's windows (what recognition does where the
tracker declines), and both are compared with the noiseless geometric projection from the true pose: a wall
line's end points (px) and theta (deg), a doorway's posts' floor contacts (px). The tracker's declines are
counted by reason (they are handed to the windows' detector in a run). Prints one table per feature. The
study is :mod:`vgnav.sim.evaluation.tracking`; this script watches the recognition's tracker calls (it wraps
them, as the recognition has no hook for an observer).

    python benchmarks/tracking_accuracy.py [--size 320x240] [--noise-px 0]
"""

from __future__ import annotations

import argparse

import numpy as np

import vgnav.perception.recognition as rs
from vgnav.perception.frame_looks import FrameLooks
from vgnav.sim.evaluation.tracking import (
    GOAL,
    START,
    TrackingRecord,
    end_errors,
    tracking_lines,
    tracking_setup,
)
from vgnav.sim.geometric_sensor import GeometricSensor
from vgnav.vision.association import associate_line, door_pairs
from vgnav.vision.attention import line_windows


def instrument(camera, rec: rs.Recognition, truth: GeometricSensor, out: TrackingRecord):
    """Wrap ``rec``'s tracker calls so that each tracked landmark is also detected by the windows and checked against
    the ``truth`` of each frame ``camera`` captures (from the true camera pose)."""
    state = {}
    capture, track, track_line, tracked_pair = camera.capture, rec._track, rs.track_line, rs.tracked_pair

    def track_(landmark_id):  # recognition asks for a landmark's track just before following it
        state["id"] = landmark_id
        return track(landmark_id)

    def capture_(wTc):
        state["truth"] = truth.true_measurement(0.0, wTc)
        return capture(wTc)

    def track_line_(read, ends, K, gate_px, along_px, *a, **k):
        why = []
        found = track_line(read, ends, K, gate_px, along_px, why=why)
        true = next((ln.ends_uv for ln in state["truth"].lines if ln.landmark_id == state["id"]), None)
        out.tracked["lines"] += 1
        if found is None:
            out.declined[why[0] if why else "?"] += 1
        if true is None:
            return found
        looks = FrameLooks(read.__self__)
        g = rec.track_gate  # where the tracker declines, recognition detects in the track gate's windows
        lsd, _ = associate_line(looks.segments(line_windows(ends, g.px, g.px, K.width_px, K.height_px)), ends, K, g)
        for name, got in (("tracker", found), ("windows", lsd)):
            if got is not None:
                e, dth = end_errors(got.ends_uv, true)
                out.ends[name] += e
                out.theta[name].append(dth)
        return found

    def tracked_pair_(read, pred, wTc, K, width_m, gate, depth=None):
        found = tracked_pair(read, pred, wTc, K, width_m, gate, depth=depth)
        out.tracked["doorways"] += 1
        if found is None:
            out.declined["doorway"] += 1
        uv = {p.index: p.uv for p in state["truth"].points if p.landmark_id == state["id"]}
        true = np.array([uv[0], uv[1]]) if len(uv) == 2 else None
        if true is None:
            return found
        looks = FrameLooks(read.__self__)
        segs = looks.segments(rs._post_windows(pred, rec.track_gate, K))
        lsd = door_pairs(looks.grey, segs, pred, wTc, K, width_m, rec.track_gate, depth=depth)
        for name, got in (("tracker", found), ("windows", lsd[0] if len(lsd) == 1 else None)):
            if got is not None:
                out.posts[name] += list(np.linalg.norm(np.asarray(got) - true, axis=1))
        return found

    camera.capture, rec._track = capture_, track_
    rs.track_line, rs.tracked_pair = track_line_, tracked_pair_
    return lambda: setattr(rs, "track_line", track_line) or setattr(rs, "tracked_pair", tracked_pair)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="320x240", help="the camera's image WxH (default 320x240)")
    ap.add_argument("--noise-px", type=float, default=0.0, help="the robot's feature noise (default 0)")
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.lower().split("x"))
    nav, truth = tracking_setup(w, h, args.noise_px)
    out = TrackingRecord()
    restore = instrument(nav.sensor.model, nav.sensor.perception, truth, out)
    try:
        r = nav.navigate(START, GOAL)
    finally:
        restore()
    print("\n".join(tracking_lines(r, w, h, out)))


if __name__ == "__main__":
    main()
