"""The rendered camera's cost against the geometric sensor's, side by side in one run (issue 14).

Per frame, over the frames of a navigation (the demo's route, R1 to R3 on the default office, run once with
the geometric sensor for the poses), every pose seen at the wall-following tilt, at 320 x 240 and
640 x 480: the median time of rendering the whole image and of line segment detection on it (what a whole
camera frame costs), and of recognition as a run does it (:class:`~vgnav.perception.recognition.Recognition`:
the frame rendered and detected only in the windows round the predicted features' gates, then associated),
with the share of the image's pixels it rendered. Then the demo route's wall-clock time with each sensor (the
rendered one at both sizes), its time per control tick, and the ratios to the geometric run. The timings are
:mod:`vgnav.bench.rendered_speed`.

    python benchmarks/rendered_speed.py [--every 10] [--repeat 3]
"""

from __future__ import annotations

import argparse

from vgnav.bench.rendered_speed import (
    FRAME_HEAD,
    SIZES,
    best_runs,
    frame_costs,
    frame_line,
    route_lines,
    route_setups,
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every", type=int, default=10, help="every N-th frame of the route (default 10)")
    ap.add_argument("--repeat", type=int, default=3, help="runs of the route per sensor, alternating; the fastest "
                    "is reported (default 3)")
    args = ap.parse_args()
    best = best_runs(route_setups(), args.repeat)
    geo = best["geometric"][1]
    poses = [(x, y, th, pan) for _, x, y, th, pan in geo.trajectory]
    print(f"demo route: {len(poses)} frames ({geo.time_s:.1f} s simulated)\n")
    print(FRAME_HEAD)
    for size in SIZES:
        print(frame_line(size, frame_costs(poses, size, args.every)), flush=True)
    print("\n".join(route_lines(best, args.repeat)), flush=True)


if __name__ == "__main__":
    main()
