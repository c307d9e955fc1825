"""VisiLibity1's visibility polygons on a job's maps and observers (run by the peer's own Python).

Usage: python visilibity_worker.py JOB.json ANSWER.json. The job: ``{"epsilon": e, "maps": [{"name",
"outer": [[x, y], ...] (counter-clockwise), "holes": [[[x, y], ...] (clockwise)], "warmup": [[x, y], ...],
"observers": [[x, y], ...]}]}``. The answer, per map: the environment's build time and validity, and per
observer its polygon's vertices and the query's seconds (``time.perf_counter``), each observer snapped to the
environment's boundary and vertices within epsilon first, as VisiLibity1's own examples do."""

import json
import sys
import time

import visilibity as vis


def polygon(ring):
    return vis.Polygon([vis.Point(float(x), float(y)) for x, y in ring])


def query(env, xy, eps):
    p = vis.Point(float(xy[0]), float(xy[1]))
    p.snap_to_boundary_of(env, eps)
    p.snap_to_vertices_of(env, eps)
    v = vis.Visibility_Polygon(p, env, eps)
    return [[v[i].x(), v[i].y()] for i in range(v.n())]


def main(job_file, answer_file):
    job = json.load(open(job_file))
    eps = float(job["epsilon"])
    out = []
    for m in job["maps"]:
        t = time.perf_counter()
        env = vis.Environment([polygon(m["outer"])] + [polygon(h) for h in m["holes"]])
        build_s = time.perf_counter() - t
        valid = bool(env.is_valid(eps))
        for xy in m["warmup"]:
            query(env, xy, eps)
        polys, seconds = [], []
        for xy in m["observers"]:
            t = time.perf_counter()
            polys.append(query(env, xy, eps))
            seconds.append(time.perf_counter() - t)
        out.append({"name": m["name"], "build_s": build_s, "valid": valid, "polygons": polys, "seconds": seconds})
    json.dump({"maps": out}, open(answer_file, "w"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
