"""The primitive processes by name, for :func:`vgnav.language.runtime.instantiate` (MODEL.md 7)."""

from __future__ import annotations

from vgnav.floorplan.landmarks import wall_chain
from vgnav.language.runtime import TaskError
from vgnav.language.syntax import Call, Landmark, Parallel, Sequence
from vgnav.processes.looking import LandmarkGeometry, LookingParams, Search, ServoC, Setpoint, Track
from vgnav.processes.strategies import (FollowWall, Pass, ServoM, Stop, door_servoing_factory,
                                        wall_following_factory)

__all__ = ["standard_registry", "check_task"]


def standard_registry(robot, landmark_map, looking: LookingParams | None = None, make_door=None,
                      make_wall=None) -> dict:
    """``Search(s)`` (the landmark: the enclosing ``door_i``), ``ServoC``, ``Track(s_d, s)``, ``ServoM``,
    ``Pass(door)``, ``FollowWall(wall, side)``, ``Stop(where)`` for this robot on its map (``landmark_map``, a
    :class:`~vgnav.perception.landmark_map.LandmarkMap`). The wall distance, stop-before and pass lengths are the
    robot's (``robot.strategies``), at each landmark's setpoints in the map, as the place graph's; an experiment
    may give its own strategies instead: ``make_door(door_id)`` (a
    :class:`~vgnav.strategies.door_servoing.DoorServoing`) and ``make_wall(wall_id, side)`` (a
    :class:`~vgnav.strategies.wall_following.WallFollowing`)."""
    lp = looking or LookingParams.for_robot(robot)
    geometry = LandmarkGeometry(robot, lambda door_id: float(landmark_map.landmark(door_id).posts[0, 2]))
    make_door = make_door or door_servoing_factory(robot, landmark_map)
    make_wall = make_wall or wall_following_factory(robot, landmark_map)
    landmarks = landmark_map.landmarks

    def chain_of(wall_id, side, corner_id):
        return wall_chain(landmarks, wall_id, side, corner_id) if landmarks is not None else None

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
        "Track": lambda s_d, s: Track(None, s, lp, Setpoint.parse(s_d)),
        "ServoM": servo_m,
        "Pass": lambda door: Pass(door, make_door),
        "FollowWall": lambda wall, side: FollowWall(wall, side, make_wall),
        "Stop": lambda where: Stop(where, chain_of=chain_of),
    }


def check_task(expr, landmarks) -> None:
    """Refuse, before anything runs, what the landmarks cannot do: ``FollowWall(wall, side) : Stop(corner:C)``
    where C is not on the wall's line (not at its end nor at the end of the walls in line beyond it across
    doorway gaps). Raises :class:`~vgnav.language.runtime.TaskError` naming the corner and the wall."""
    if isinstance(expr, Parallel):
        for part in expr.parts:
            check_task(part, landmarks)
        return
    if not isinstance(expr, Sequence):
        return
    parts = list(expr.parts)
    for a, b in zip(parts[:-1], parts[1:]):
        check_task(a, landmarks)
        if (isinstance(a, Call) and a.process == "FollowWall" and isinstance(b, Call) and b.process == "Stop"
                and b.args and isinstance(b.args[0], Landmark) and b.args[0].id.startswith("corner:")):
            wall, side = a.args[0].id, getattr(a.args[1], "id", None)
            corner = b.args[0].id
            if landmarks is None or wall_chain(landmarks, wall, side, corner) is None:
                raise TaskError(f"Stop({corner}): {corner} is not on {wall}'s line followed on its {side} "
                                "(not at its end, nor past doorway gaps along it)")
    if parts:
        check_task(parts[-1], landmarks)
