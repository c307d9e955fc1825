"""The primitive processes by name, for :func:`vgnav.language.runtime.instantiate` (MODEL.md 7)."""

from __future__ import annotations

from vgnav.processes.looking import LandmarkGeometry, LookingParams, Search, ServoC, Track
from vgnav.processes.strategies import (FollowWall, Pass, ServoM, Stop, door_servoing_factory,
                                        wall_following_factory)

__all__ = ["standard_registry"]


def standard_registry(robot, world, looking: LookingParams | None = None) -> dict:
    """``Search(s)`` (the landmark: the enclosing ``door_i``), ``ServoC``, ``Track(s_d, s)``, ``ServoM``,
    ``Pass(door)``, ``FollowWall(wall, side)``, ``Stop(where)`` for this robot in this world. The wall
    distance, stop-before and pass lengths are the robot's (``robot.strategies``), as the place graph's."""
    lp = looking or LookingParams.for_robot(robot)
    geometry = LandmarkGeometry(robot, lambda door_id: float(world.landmark(door_id).posts[0, 2]))
    make_door = door_servoing_factory(robot, world)
    make_wall = wall_following_factory(robot, world)

    def search(s, env):
        landmark = env.get("door_i")
        if landmark is None:
            raise TypeError("Search needs the landmark (door_i) of the InitServo it runs in")
        return Search(landmark, s, lp)
    search.wants_env = True

    def servo_m(env):
        return ServoM(env.get("s", "s"), make_door)
    servo_m.wants_env = True

    return {
        "Search": search,
        "ServoC": lambda: ServoC(lp, geometry),
        "Track": lambda s_d, s: Track(None, s, lp),
        "ServoM": servo_m,
        "Pass": lambda door: Pass(door, make_door),
        "FollowWall": lambda wall, side: FollowWall(wall, side, make_wall),
        "Stop": lambda where: Stop(where),
    }
