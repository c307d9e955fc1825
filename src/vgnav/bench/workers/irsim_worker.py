"""ir-sim stepping one differential-drive robot with a 2-D lidar, display off (run by the peer's own Python).

Usage: python irsim_worker.py JOB.json ANSWER.json. The job: ``{"scenes": [{"name", "rings": [[[x, y], ...],
...] (the free space's boundary rings, each an obstacle line string), "bounds": [x0, y0, x1, y1], "runs":
[{"start": [x, y, theta], "goal": [x, y, theta]}], "steps": N, "warmup": k, "step_time": dt, "radius": r,
"lidar": {"number": n, "range_max": m, "angle_range": rad}}]}``. Each run: a world file written for it, the
environment made headless, ``k`` steps untimed, then ``N`` ``env.step()`` timed (``time.perf_counter``). The
answer: per scene and run, the seconds per step and the steps."""

import json
import os
import sys
import tempfile
import time

import irsim
import yaml


def world(scene, run):
    x0, y0, x1, y1 = scene["bounds"]
    lidar = scene["lidar"]
    return {
        "world": {"height": y1 - y0, "width": x1 - x0, "step_time": scene["step_time"], "offset": [x0, y0]},
        "robot": [{"kinematics": {"name": "diff"}, "shape": {"name": "circle", "radius": scene["radius"]},
                   "state": run["start"], "goal": run["goal"], "behavior": {"name": "dash"},
                   "vel_max": [0.5, 1.0],
                   "sensors": [{"type": "lidar2d", "range_min": 0, "range_max": lidar["range_max"],
                                "angle_range": lidar["angle_range"], "number": lidar["number"]}]}],
        "obstacle": [{"shape": {"name": "linestring", "vertices": ring}, "state": [0, 0, 0]}
                     for ring in scene["rings"]],
    }


def main(job_file, answer_file):
    job = json.load(open(job_file))
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for scene in job["scenes"]:
            runs = []
            for k, run in enumerate(scene["runs"]):
                path = os.path.join(tmp, f"{scene['name']}_{k}.yaml")
                with open(path, "w") as f:
                    yaml.safe_dump(world(scene, run), f)
                env = irsim.make(path, display=False, headless=True, log_level="WARNING")
                for _ in range(scene["warmup"]):
                    env.step()
                t = time.perf_counter()
                for _ in range(scene["steps"]):
                    env.step()
                runs.append({"seconds_per_step": (time.perf_counter() - t) / scene["steps"], "steps": scene["steps"]})
                env.end(0) if hasattr(env, "end") else None
            out.append({"name": scene["name"], "runs": runs})
    json.dump({"scenes": out}, open(answer_file, "w"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
