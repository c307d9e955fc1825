"""Recognition in rendered images against the geometric sensor on the same poses (issue 14).

Poses: every STEP-th frame of the paper's Fig. 4 runs (wall following) and of door servoing from the door
sweep's starts (N starts for each of the widths 0.7, 0.9, 1.2 m), all run with the geometric sensor. At each
pose the rendered camera's image is recognised (:class:`vgnav.perception.recognition.Recognition`, from scratch:
no tracking) from a believed pose that is

- ``exact``: the true pose (the gate of the default pose uncertainty), or
- ``off``: the true pose moved 0.3 m in a random direction and turned 5 deg either way, with a pose
  uncertainty whose 3-sigma gate covers that (0.1 m, 1.67 deg);

and compared with the noiseless geometric projection from the true pose: the wall line's end points and
theta, the posts' floor contacts. A misdetection is an error over 3 px, or nothing found while the feature
is in view (120 px or more of line; both posts 10 px or more inside the image). Then two identical doorways
side by side, seen together from the off belief: each must come out right or ``ambiguous``, never as the
other. Prints one table (``--markdown`` for the issue's note). The study is
:mod:`vgnav.sim.evaluation.detection`.

    python benchmarks/detection_accuracy.py [--step 15] [--door-starts 20] [--width 640 --height 480]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from vgnav.io import default_robot_config
from vgnav.perception.camera_models import rendered_camera, robot_for_sensor
from vgnav.sim.evaluation.detection import (
    MODES,
    TABLE_HEAD,
    door_frames,
    two_doors,
    two_doors_line,
    wall_frames,
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step", type=int, default=15, help="every STEP-th frame of each run (default 15)")
    ap.add_argument("--door-starts", type=int, default=20, help="door sweep starts per width (default 20)")
    ap.add_argument("--two-doors", type=int, default=100, help="poses seeing two identical doors (default 100)")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--markdown", action="store_true", help="(the table is markdown either way)")
    args = ap.parse_args()
    robot = rendered_camera(robot_for_sensor(default_robot_config(), "rendered"), args.width, args.height)
    t0 = time.perf_counter()
    print(f"{args.width}x{args.height}, every {args.step}th frame; rendered with the sensor's default image noise "
          "and blur; errors in px against the geometric projection from the true pose\n")
    print(TABLE_HEAD)
    for mode in MODES:
        rng = np.random.default_rng(7)
        print(wall_frames(robot, args.step, mode, rng).row(f"wall line ends, {mode}"), flush=True)
        print(door_frames(robot, args.step, args.door_starts, mode, rng).row(f"door posts, {mode}"), flush=True)
    counts = two_doors(robot, args.two_doors, np.random.default_rng(11))
    print("\n" + two_doors_line(args.two_doors, counts))
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
