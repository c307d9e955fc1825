"""Test helpers: two maps to sample on (the default office and a small HouseExpo home) and uniform points of a
floor plan's free space."""

from pathlib import Path

import shapely

MAPS = ["default", str(Path(__file__).parent / "data" / "maps" / "0a1b29dba355df2ab02630133187bfab.json")]


def free_points(plan, rng, n):
    """``n`` points drawn uniformly in ``plan``'s free space (rejection from its bounds) with ``rng``."""
    fs = plan.free_space
    x0, y0, x1, y1 = fs.bounds
    out = []
    while len(out) < n:
        p = rng.uniform([x0, y0], [x1, y1])
        if fs.contains(shapely.Point(p)):
            out.append(p)
    return out
