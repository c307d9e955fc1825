"""The servoing processes: ``ServoM`` and ``Pass`` for a doorway, ``FollowWall`` and ``Stop`` for a wall.

They run the strategies of :mod:`vgnav.strategies` in pieces that the
task language composes (MODEL.md 7):

- ``RelPosition(door, side) : Pass(door)`` expands to
  ``(Search(s) || ServoC) : (Track(side, s) || ServoM || ServoC) : Pass(door)``.
  ServoM runs door servoing's approach and commands the base only (ServoC
  keeps the posts centred); it succeeds at the setpoint on the door's
  axis. Pass takes over the same door servoing (its door estimate in the
  odometry frame) to align and drive through, commanding base and pan, and
  succeeds ``pass_m`` past the far face.
- ``FollowWall(wall, side) : Stop(end)``: FollowWall runs wall following
  (base and pan) until it sees the wall's end ahead; Stop finishes on
  odometry, ``stop_before_m`` before the end.

The strategy a door's (or wall's) processes share lives on ``ctx.values``
under ``("door", id)`` / ``("wall", id)``, so that the pieces continue one
another. Each is ticked once per control period.
"""

from __future__ import annotations

import math

from vgnav.language.runtime import Context, Process
from vgnav.processes.looking import Features, features_of, note_step
from vgnav.interfaces import Reason, Status
from vgnav.strategies.door_servoing import DoorServoing, DoorServoingParams
from vgnav.strategies.wall_following import WallFollowing, WallFollowingParams

__all__ = ["ServoM", "Pass", "FollowWall", "Stop", "door_session", "wall_session"]


def door_session(ctx: Context, door_id: str, make) -> DoorServoing:
    key = ("door", door_id)
    if key not in ctx.values:
        ctx.values[key] = make()
    return ctx.values[key]


def wall_session(ctx: Context, wall_id: str, make) -> WallFollowing:
    key = ("wall", wall_id)
    if key not in ctx.values:
        ctx.values[key] = make()
    return ctx.values[key]


ON_ESTIMATE = "on_estimate"  # ctx.values[ON_ESTIMATE, landmark]: its servo drives on its estimate, not the features


class _StrategyPiece(Process):
    def _step(self, ctx: Context, strategy):
        step = strategy.update(ctx.measurement, ctx.proprio)
        c = step.command
        if "base" in self.actuators:
            ctx.command("base", (c.v_m_s, c.w_rad_s))
        if "pan" in self.actuators:
            ctx.command("pan", c.pan_rate_rad_s)
        note_step(ctx, step.info)
        return step


class ServoM(Process):
    """Door servoing's approach, the base alone (:meth:`DoorServoing.approach
    <vgnav.strategies.door_servoing.DoorServoing.approach>`) to the setpoint on the door's axis (the door: what
    ``s`` found; the setpoint: the ``s_d`` that Track holds, a side's setpoint or one at a given distance); the
    pan is ServoC's.

    While the approach to a near setpoint runs on the door estimate (the posts out of view), it says so
    under ``ctx.values[ON_ESTIMATE, door]`` (Track does not fail on the features' loss then).

    Search may leave the door far to the side (the pan turned, the base did not); then the base first
    turns on the spot towards it (``face_rad`` of bearing at most; ServoC keeps the posts centred), so
    that the approach starts with the door ahead, as door servoing expects.
    """

    actuators = frozenset({"base"})

    def __init__(self, features: str, make_door, face_rad: float = math.radians(30.0), turn_gain_per_s: float = 1.5):
        super().__init__()
        self.features, self.make_door = features, make_door  # make_door(door_id) -> DoorServoing
        self.face_rad, self.k = face_rad, turn_gain_per_s

    def start(self, ctx):
        found = ctx.values.get(self.features)
        if not isinstance(found, Features) or not found.landmark.startswith("door:"):
            raise ValueError(f"ServoM: no doorway found under {self.features!r}")
        self.door = found.landmark
        self.strategy = door_session(ctx, self.door, lambda: self.make_door(self.door))
        desired = ctx.values.get(("s_d", self.features))  # what Track(s_d, s) holds: a side, or a distance
        if desired is not None:
            self.strategy.set_desired(side=desired.side, distance_m=desired.distance_m)
        self.facing = False

    def tick(self, ctx):
        if not self.facing:
            seen = features_of(ctx.measurement, self.door)
            bearing = ctx.proprio.pan_rad - math.atan(seen.centre_x) if seen is not None else ctx.proprio.pan_rad
            if abs(bearing) > self.face_rad:
                ctx.command("base", (0.0, max(-1.0, min(1.0, self.k * bearing))))
                note_step(ctx, {"phase": "approach", "mode": "facing"})
                return Status.RUNNING
            self.facing = True
        step = self.strategy.approach(self.strategy.observe(ctx.measurement, ctx.proprio), ctx.proprio)
        ctx.command("base", (step.command.v_m_s, step.command.w_rad_s))
        note_step(ctx, step.info)
        # a near setpoint's approach goes on on the door estimate without the posts: Track is not to fail then
        ctx.values[ON_ESTIMATE, self.door] = bool(step.info and step.info.get("near_setpoint"))
        if step.status is Status.FAILED:
            return self.fail(step.reason)
        return Status.SUCCEEDED if self.strategy.phase in ("align", "pass") else Status.RUNNING


class Pass(Process):
    """Align with the door's axis and drive through it (:meth:`DoorServoing.align_and_pass
    <vgnav.strategies.door_servoing.DoorServoing.align_and_pass>`, the same door servoing as ServoM's), base and
    pan."""

    actuators = frozenset({"base", "pan"})

    def __init__(self, door: str, make_door):
        super().__init__()
        self.door, self.make_door = door, make_door

    def start(self, ctx):
        self.strategy = door_session(ctx, self.door, lambda: self.make_door(self.door))
        if self.strategy.phase not in ("align", "pass"):
            self.strategy.phase = "align"  # Pass without RelPosition: align on what it last estimated

    def tick(self, ctx):
        step = self.strategy.align_and_pass(self.strategy.observe(ctx.measurement, ctx.proprio), ctx.proprio)
        ctx.command("base", (step.command.v_m_s, step.command.w_rad_s))
        ctx.command("pan", step.command.pan_rate_rad_s)
        note_step(ctx, step.info)
        if step.status is Status.FAILED:
            return self.fail(step.reason)
        if step.status is Status.SUCCEEDED:
            ctx.values.pop(("door", self.door), None)
            return Status.SUCCEEDED
        return Status.RUNNING


class FollowWall(_StrategyPiece):
    """Wall following on ``side`` until the wall's end is seen ahead."""

    actuators = frozenset({"base", "pan"})

    def __init__(self, wall: str, side: str, make_wall):
        super().__init__()
        self.wall, self.side, self.make_wall = wall, side, make_wall  # make_wall(wall_id, side) -> WallFollowing

    def start(self, ctx):
        ctx.values.pop(("wall", self.wall), None)
        self.strategy = wall_session(ctx, self.wall, lambda: self.make_wall(self.wall, self.side))

    def tick(self, ctx):
        step = self._step(ctx, self.strategy)
        if step.status is Status.FAILED:
            return self.fail(step.reason)
        if step.status is Status.SUCCEEDED or self.strategy.phase == "finishing":
            return Status.SUCCEEDED
        return Status.RUNNING


class Stop(_StrategyPiece):
    """Finish the wall following that FollowWall started: on odometry to the stop point, then stand still.

    ``Stop(end)`` stops ``stop_before_m`` before the end of the followed wall's visible line (where FollowWall
    saw it end, a doorway gap included). ``Stop(corner:C)`` follows on past doorway gaps, along the walls in
    line, to the wall that runs into corner C, and stops ``stop_before_m`` before the corner; ``chain_of(wall,
    side, corner)`` gives those walls (:func:`~vgnav.floorplan.landmarks.wall_chain`), and a corner not on the
    wall's line fails (``corner_not_on_wall``; :func:`~vgnav.processes.registry.check_task` refuses it before
    anything runs).
    """

    actuators = frozenset({"base", "pan"})

    def __init__(self, where: str, wall: str | None = None, chain_of=None):
        super().__init__()
        self.where, self.wall, self.chain_of = where, wall, chain_of

    def start(self, ctx):
        keys = [k for k in ctx.values if isinstance(k, tuple) and k[0] == "wall" and (self.wall is None or k[1] == self.wall)]
        if not keys:
            raise ValueError(f"Stop({self.where}): no wall following to finish")
        self.key = keys[-1]
        self.strategy = ctx.values[self.key]
        self.done = False
        self.refused = False
        if self.where.startswith("corner:"):
            chain = (self.chain_of(self.strategy.wall_id, self.strategy.params.side, self.where)
                     if self.chain_of is not None else None)
            if chain is None:
                self.refused = True
            else:
                self.strategy.continue_along(chain[1:], ctx.proprio)

    def tick(self, ctx):
        if self.done:
            return Status.SUCCEEDED
        if self.refused:
            return self.fail(Reason.CORNER_NOT_ON_WALL)
        step = self._step(ctx, self.strategy)
        if step.status is Status.FAILED:
            return self.fail(step.reason)
        if step.status is Status.SUCCEEDED:
            ctx.values.pop(self.key, None)
            return Status.SUCCEEDED
        return Status.RUNNING


def door_servoing_factory(robot, landmark_map):
    """``make_door(door_id)``: door servoing for a doorway of the robot's map (its width and post height: the
    landmark model, a :class:`~vgnav.perception.landmark_map.LandmarkMap`), passing ``robot.strategies.pass_m`` beyond the far face of a thick wall, to the setpoint
    :func:`~vgnav.places.door_place.door_pass` finds room for on each side in the map (as the place graph's
    door edges assume)."""
    from vgnav.places.door_place import door_pass
    from vgnav.places.horopter import door_visual_angles

    pass_m = robot.strategies.pass_m
    angle = door_visual_angles(robot)[1]
    extracted = {item.id: item for item in getattr(landmark_map.landmarks, "doorways", ())}
    drive = {}

    def make(door_id: str) -> DoorServoing:
        d = landmark_map.landmark(door_id)
        posts = d.posts
        width = float(((posts[1, :2] - posts[0, :2]) ** 2).sum() ** 0.5)
        params = DoorServoingParams.for_robot(robot, pass_m=pass_m + d.thickness_m)
        setpoint_for_side = None
        if door_id in extracted:
            def setpoint_for_side(side: str) -> float | None:
                if "region" not in drive:  # free space shrunk by the clearance, once per map
                    drive["region"] = landmark_map.plan.free_space.buffer(-robot.base.clearance_m)
                way = door_pass(extracted[door_id], 1.0 if side == "front" else -1.0, angle, pass_m, drive["region"])
                return None if way is None else way.setpoint_distance_m
        return DoorServoing(door_id, width, float(posts[0, 2]), robot, params, setpoint_for_side)
    return make


def wall_following_factory(robot, landmark_map=None):
    """``make_wall(wall_id, side)``: wall following at ``robot.strategies.wall_distance_m``, stopping
    ``robot.strategies.stop_before_m`` before the end; with ``landmark_map`` (the robot's) each wall is followed at its
    :func:`~vgnav.places.wall_place.following_setpoints`: its distance and stop (as the place graph's edges
    assume), and knows a corridor's width (:func:`~vgnav.places.wall_place.corridor_width`)."""
    from vgnav.places.wall_setpoints import corridor_width, following_setpoints

    distance_m, stop_before_m = robot.strategies.wall_distance_m, robot.strategies.stop_before_m

    def make(wall_id: str, side: str) -> WallFollowing:
        d, stop, across = distance_m, stop_before_m, math.inf
        if landmark_map is not None:
            w = landmark_map.landmark(wall_id)
            free = landmark_map.plan.free_space
            d, stop = following_setpoints(free, w.start, w.end, side, distance_m, stop_before_m, robot.base.clearance_m)
            stop = stop_before_m if stop is None else stop
            across = corridor_width(free, w.start, w.end, 2.0 * distance_m + 1.0)
        return WallFollowing(wall_id, robot, WallFollowingParams.for_robot(robot, distance_m=d, side=side,
                                                                             stop_before_m=stop, across_m=across))
    return make


__all__ += ["door_servoing_factory", "wall_following_factory", "Reason"]
