"""Test helpers: two maps to sample on (the default office and a small HouseExpo home) and uniform points of a
floor plan's free space."""

from pathlib import Path

from vgnav.geometry.sampling import uniform_points_in

MAPS = ["default", str(Path(__file__).parent / "data" / "maps" / "0a1b29dba355df2ab02630133187bfab.json")]


def free_points(plan, rng, n):
    """``n`` points drawn uniformly in ``plan``'s free space with ``rng``."""
    return uniform_points_in(plan.free_space, n, rng)
