"""The Machine Vision Toolbox's IBVS on its book's scene (run by the peer's own Python).

Usage: python mvtb_ibvs_worker.py JOB.json ANSWER.json. The job: ``{"starts": [[x, y, z, rz], ...],
"iterations": N, "gain": g, "warmup": k}``: the default camera (``CentralCamera.Default``: f 8 mm, 10 um
pixels, 1000 x 1000), the four points ``mkgrid(2, 0.5, pose=SE3.Tz(3))``, the desired image ``200 [[-1, -1, 1,
1], [-1, 1, 1, -1]] + pp``, exact depths, each start ``SE3.Trans(x, y, z) * SE3.Rz(rz)``; ``IBVS(...).run(N)``
timed per start (``time.perf_counter``), the first ``warmup`` starts untimed. The answer: per start the steps
run, the seconds and the final pose (4 x 4), with the toolbox's version."""

import json
import sys
import time

import numpy as np
from machinevisiontoolbox import IBVS, CentralCamera, mkgrid
from spatialmath import SE3


def one(start, iterations, gain):
    x, y, z, rz = start
    camera = CentralCamera.Default(pose=SE3.Trans(x, y, z) * SE3.Rz(rz))
    P = mkgrid(2, side=0.5, pose=SE3.Tz(3))
    pd = 200 * np.array([[-1, -1, 1, 1], [-1, 1, 1, -1]]) + np.c_[camera.pp]
    ibvs = IBVS(camera, P=P, p_d=pd, lmbda=gain, graphics=False)
    t = time.perf_counter()
    ibvs.run(iterations)
    seconds = time.perf_counter() - t
    return {"steps": len(ibvs.history), "seconds": seconds, "pose": camera.pose.A.tolist()}


def main(job_file, answer_file):
    job = json.load(open(job_file))
    for s in job["starts"][: job["warmup"]]:
        one(s, job["iterations"], job["gain"])
    runs = [one(s, job["iterations"], job["gain"]) for s in job["starts"][job["warmup"]:]]
    json.dump({"runs": runs}, open(answer_file, "w"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
