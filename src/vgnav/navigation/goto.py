"""GoTo: a move to a pose on odometry and landmark fixes (the last stretch to a pose goal, and the place graph's
odometry moves), and :func:`go_to`, which sets one up from the robot's map.
"""

from __future__ import annotations

import math

import numpy as np

from vgnav.interfaces import PoseFix, Reason, Status
from vgnav.language.runtime import Process
from vgnav.navigation.localization import OdometryLocalization
from vgnav.navigation.params import NavigationParams
from vgnav.perception.fixes import FIX_FAR_M, best_fix, door_fix, walls_fix
from vgnav.places.fix_sight import MIN_WALL_M, path_points, sight_lines_clear, wall_marks
from vgnav.platform.pan_head import pan_rate_towards

__all__ = ["LOOK_MIN_M", "LOOK_RETRY_M", "LOOK_GIVE_UP_M", "GoTo", "map_sight", "fixing_walls", "go_to"]

LOOK_MIN_M = 1.0  # the last stretch looks at landmarks not so near that their features fill the image
LOOK_RETRY_M = 0.5  # a landmark looked at that gave no fix for this much travel is given up for another
LOOK_GIVE_UP_M = 2.0  # ... and not looked at again for this much travel while another is fit


class GoTo(Process):
    """The last stretch to a pose: turn towards it (through the waypoints ``via``, if any), drive, then turn
    to the heading (if any).

    The robot's pose is its own localization's (:class:`~vgnav.navigation.localization.OdometryLocalization`, from
    where the robot believes it is when GoTo starts: ``origin``, the robot's localization, or its pose at the
    odometry's origin; itself the end of the last strategy): each fix that ``fix(ctx, estimate)`` gives (a
    :class:`~vgnav.interfaces.ports.PoseFix`: a landmark's features fixing the pose) is blended in with ``fix_gain``
    times its weight, a low-pass against pixel noise, unless it lies farther off the estimate than the outlier gate
    (:data:`~vgnav.navigation.localization.FIX_GATE_M`; a fix across one wall line only in its heading and along the
    line's normal), and in between from odometry since the last fix. Odometry since the last full fix has one budget:
    each metre driven with no fix counts ``1 / max_m`` of it, each metre driven while fixes across a wall
    line come (the last one within ``LOOK_RETRY_M`` of travel) ``1 / max_along_m``; spent, the run fails
    ``no_fix``. The pan looks at one of ``look_at`` (world points of the fixing landmarks: doorways'
    middles, corners; each fit within its ``look_far_m``) when given (see :meth:`_look_target`;
    ``in_sight(xy, points) -> mask`` tells from the map which are in sight), else straight ahead. While no fix comes and
    that landmark is not yet in the image (the pan more than half of the camera's field of view from it),
    the base waits for the pan rather than drive on odometry.

    Every limit is the robot's (``robot``, a :class:`~vgnav.robot.RobotConfig`): the forward speed
    (``speed_m_s``, at most ``base.max_speed_m_s``), the turn rate (``base.max_turn_rate_rad_s``), the pan's
    range and rate (``pan``) and the field of view (``camera.intrinsics.hfov_rad``).
    """

    actuators = frozenset({"base", "pan"})

    def __init__(self, robot, origin, goal_xy, goal_theta_rad=None, max_m: float = 2.0, tolerance_m: float = 0.03,
                 heading_tolerance_rad: float = math.radians(1.0), speed_m_s: float = 0.3, turn_gain_per_s: float = 1.5,
                 fix=None, look_at=None, fix_gain: float = 0.03, via=(), in_sight=None, look_normals=None,
                 pan_gain_per_s: float = 2.0, max_along_m: float | None = None, look_far_m=None, look_rank=None):
        super().__init__("GoTo")
        self.max_along_m = max_m if max_along_m is None else max_along_m
        self.fix_gain = fix_gain
        self.via = [np.asarray(v, float) for v in via]  # waypoints before the goal
        self.origin, self.goal = origin, np.asarray(goal_xy, float)
        self.theta, self.max_m, self.tol, self.htol = goal_theta_rad, max_m, tolerance_m, heading_tolerance_rad
        self.speed, self.k, self.pan_k = min(speed_m_s, robot.base.max_speed_m_s), turn_gain_per_s, pan_gain_per_s
        self.max_w, self.max_pan_rate = robot.base.max_turn_rate_rad_s, robot.pan.max_rate_rad_s
        self.pan_limits, self.hfov = (robot.pan.min_rad, robot.pan.max_rad), robot.camera.intrinsics.hfov_rad
        self.fix, self.in_sight = fix, in_sight
        self.localization: OdometryLocalization | None = None
        self._look_pts = None if look_at is None else np.atleast_2d(np.asarray(look_at, float))
        self._look_normals = list(look_normals) if look_normals is not None else [()] * len(self._look_pts if look_at is not None else ())
        # the corners' wall normals as arrays: the look point of each and the normal (a corner: in front of both)
        pairs = [(i, n) for i, normals in enumerate(self._look_normals) for n in normals]
        self._corner_of = np.array([i for i, _ in pairs], np.int64)
        self._corner_normal = np.array([np.asarray(n, float) for _, n in pairs], float).reshape(-1, 2)
        n_look = 0 if self._look_pts is None else len(self._look_pts)
        self._look_far = (np.full(n_look, FIX_FAR_M) if look_far_m is None
                          else np.broadcast_to(np.asarray(look_far_m, float), (n_look,)))
        self._look_rank = np.zeros(n_look, int) if look_rank is None else np.asarray(look_rank, int)
        self._given_up = np.full(n_look, -math.inf)  # the travel (m) at which each look point last gave no fix
        self._looking, self._look_since_m = None, 0.0
        self.odometry_m = 0.0  # the longest run on odometry between full fixes

    @property
    def fixes(self) -> int:
        """Frames with a fix taken (full or across a line)."""
        return 0 if self.localization is None else self.localization.fixes

    @property
    def rejected(self) -> int:
        """Fixes left out as outliers (:data:`~vgnav.navigation.localization.FIX_GATE_M`)."""
        return 0 if self.localization is None else self.localization.rejected

    def _look_target(self, xy, th, travel_m):
        """The landmark point the pan looks at: kept while it is fit (within its ``look_far_m`` and no nearer than
        ``LOOK_MIN_M``, in sight by the map, within the pan's reach) and has fixed the pose in the last
        ``LOOK_RETRY_M`` of travel; else the fit one of the lowest ``look_rank`` nearest the robot, passing
        over those that gave no fix within the last ``LOOK_GIVE_UP_M`` of travel; when none is fit, the
        one nearest the goal (of the lowest rank)."""
        if self._look_pts is None:
            return None
        pts = self._look_pts
        dist = np.linalg.norm(pts - xy, axis=1)
        bearing = np.remainder(np.arctan2(pts[:, 1] - xy[1], pts[:, 0] - xy[0]) - th + math.pi, math.tau) - math.pi
        fit = (dist <= self._look_far) & (dist >= LOOK_MIN_M) & (bearing >= self.pan_limits[0]) & (bearing <= self.pan_limits[1])
        if len(self._corner_of):  # a corner: in front of both its walls
            rel = xy - pts[self._corner_of]
            facing = rel[:, 0] * self._corner_normal[:, 0] + rel[:, 1] * self._corner_normal[:, 1]
            behind = np.zeros(len(pts), bool)
            behind[self._corner_of[facing <= 0]] = True
            fit &= ~behind
        if self.in_sight is not None and fit.any():
            idx = np.flatnonzero(fit)
            fit[idx] = self.in_sight(xy, pts[idx])
        k, rank = self._looking, self._look_rank
        stale = k is not None and travel_m - max(self.held_at, self._look_since_m) > LOOK_RETRY_M
        if stale:
            self._given_up[k] = travel_m
        fresh = fit & (travel_m - self._given_up > LOOK_GIVE_UP_M)
        better = k is not None and fresh.any() and rank[fresh].min() < rank[k]
        if k is None or not fit[k] or stale or better:
            choice = list(np.flatnonzero(fresh)) or list(np.flatnonzero(fit))
            k = (min(choice, key=lambda i: (rank[i], dist[i])) if choice
                 else int(np.argmin(np.linalg.norm(pts - self.goal, axis=1) + 1e3 * rank)))
            if k != self._looking:
                self._looking, self._look_since_m = int(k), travel_m
        return pts[self._looking]

    def pose(self, ctx):
        """The believed pose ``(xy, theta)``: the last fix composed with the odometry since."""
        self.localization.predict(ctx.proprio)
        return self.localization.estimate()

    def start(self, ctx):
        p = ctx.proprio
        if isinstance(self.origin, OdometryLocalization):  # where the robot's own localization has it now
            self.origin.predict(p)
            here = self.origin.pose
        else:  # dead-reckoned from its pose at the odometry's origin
            dead = OdometryLocalization(self.origin)
            dead.predict(p)
            here = dead.pose
        self.localization = OdometryLocalization(here, p, fix_gain=self.fix_gain)
        self.held_at = -math.inf  # the last fix across a line
        self.spent = 0.0  # of the odometry budget since the last full fix
        self._travel = p.travel_m
        self.arrived = False

    def tick(self, ctx):
        p = ctx.proprio
        got = self.fix(ctx, self.pose(ctx)) if self.fix is not None else None
        if got is not None:  # blended into the estimate unless an outlier (a low-pass against pixel noise)
            got = got if isinstance(got, PoseFix) else PoseFix(*got)
            if self.localization.update(got):
                self.held_at = p.travel_m
                if got.normal is None:
                    self.spent = 0.0
            else:
                got = None  # far off the estimate: an outlier, not blended
        step, self._travel = p.travel_m - self._travel, p.travel_m
        if p.travel_m > self.localization.travel_at_fix:  # odometry since the last full fix: along a line that holds, or free
            held = p.travel_m - self.held_at <= LOOK_RETRY_M
            self.spent += step / (self.max_along_m if held else self.max_m)
        xy, th = self.pose(ctx)
        while self.via and np.linalg.norm(self.via[0] - xy) < 0.15:
            self.via.pop(0)
        target = self.via[0] if self.via else self.goal
        d = target - xy
        dist = float(np.linalg.norm(d))
        since = p.travel_m - self.localization.travel_at_fix
        self.odometry_m = max(self.odometry_m, since)
        if self.spent > 1.0 or (self.fix is None and since + dist > self.max_m + self.tol):
            ctx.command("base", (0.0, 0.0))
            ctx.command("pan", 0.0)
            return self.fail(Reason.NO_FIX)
        look = self._look_target(xy, th, p.travel_m)
        if look is not None:
            v = look - xy
            pan_target = math.remainder(math.atan2(v[1], v[0]) - th, math.tau)
            pan_target = min(max(pan_target, self.pan_limits[0]), self.pan_limits[1])
        else:
            pan_target = 0.0
        ctx.command("pan", float(pan_rate_towards(pan_target, p.pan_rad, p.w_rad_s, self.pan_k, self.max_pan_rate)))
        if not self.arrived and (self.via or dist > self.tol):
            err = math.remainder(math.atan2(d[1], d[0]) - th, math.tau)
            slow = 0.8 * dist if not self.via else self.speed
            v = min(self.speed, slow) * max(0.0, math.cos(err)) if abs(err) < math.radians(30) else 0.0
            if look is not None and got is None and abs(pan_target - p.pan_rad) > 0.5 * self.hfov:
                v = 0.0  # no fix and the landmark not yet in the image: wait for the pan rather than drive blind
            ctx.command("base", (v, float(np.clip(self.k * err, -self.max_w, self.max_w))))
            return Status.RUNNING
        self.arrived = True
        if self.theta is not None:
            err = math.remainder(self.theta - th, math.tau)
            if abs(err) > self.htol or abs(p.w_rad_s) > 0.02:
                ctx.command("base", (0.0, float(np.clip(self.k * err, -self.max_w, self.max_w))))
                return Status.RUNNING
        ctx.command("base", (0.0, 0.0))
        return Status.SUCCEEDED if abs(p.v_m_s) < 1e-3 and abs(p.w_rad_s) < 1e-2 else Status.RUNNING


def map_sight(free_space):
    """``in_sight(eye_xy, points) -> mask``: whether each point is seen from the eye by the floor plan alone
    (the segment, its end pulled 2 cm towards the eye, stays in free space); what the robot knows, not
    the world's run-time panels."""
    import shapely

    region = free_space.buffer(1e-6)
    shapely.prepare(region)

    def in_sight(eye_xy, points) -> np.ndarray:
        return sight_lines_clear(region, eye_xy, points)
    return in_sight


def fixing_walls(landmark_map, path_xy, range_m: float, in_sight) -> list[str]:
    """The walls of at least ``MIN_WALL_M`` that some point of the path (every 0.5 m along it) faces within
    ``range_m`` and sees at one of the wall's marks (:func:`~vgnav.places.fix_sight.wall_marks`)."""
    pts = path_points(path_xy)
    out = []
    for w in landmark_map.walls:
        if w.length_m < MIN_WALL_M:
            continue
        marks = wall_marks(w)
        for p in pts:
            near = ((p - marks) @ w.normal > 0) & (np.linalg.norm(marks - p, axis=1) <= range_m)
            if near.any() and in_sight(p, marks[near]).any():
                out.append(w.id)
                break
    return out


def go_to(runs, landmark_map, robot_cfg, roadmap, goal_xy, goal_theta_rad, params: NavigationParams, label=None):
    """Run :class:`GoTo` from where the robot is to ``goal_xy`` (and the heading ``goal_theta_rad``, if not None),
    round obstacles by ``roadmap``, on odometry and whatever landmark fixes come: ``(run, go, fixed_on)``.

    Fixes: any doorway's posts in view, or the lines of the walls that the way to the goal passes in sight
    of (two at an angle: a full fix; one: a fix across it); the pan looks at the nearest doorway or corner
    (of two such walls) fit to fix the pose, else at the nearest of those walls' marks.
    """
    gxy = np.asarray(goal_xy, float)
    tilt = robot_cfg.tilt_rad("door_servoing")  # the fixes read the camera at the tilt GoTo runs with
    in_sight = map_sight(landmark_map.plan.free_space)
    here = runs.here()
    via = roadmap.path(here, gxy)[:-1]  # round obstacles in the way, through the map's free space
    doors = list(landmark_map.doors)
    far = robot_cfg.camera.max_range_m
    walls = fixing_walls(landmark_map, [here, *via, gxy], far, in_sight)
    fix = best_fix(*(door_fix(robot_cfg, landmark_map, d.id, tilt_rad=tilt) for d in doors),
                   walls_fix(robot_cfg, landmark_map, walls, tilt_rad=tilt) if walls else None)
    corners = [c for c in landmark_map.corners if set(c.walls) <= set(walls)]
    marks = [(m, landmark_map.landmark(w).normal) for w in walls for m in wall_marks(landmark_map.landmark(w))]
    look = ([d.doorway.midpoint for d in doors] + [np.asarray(c.point, float) for c in corners]
            + [m for m, _ in marks])
    normals = ([()] * len(doors) + [tuple(landmark_map.landmark(w).normal for w in c.walls) for c in corners]
               + [(n,) for _, n in marks])
    look_far = [FIX_FAR_M] * len(doors) + [far] * (len(corners) + len(marks))
    look_rank = [0] * (len(doors) + len(corners)) + [1] * len(marks)
    go = GoTo(robot_cfg, runs.localization, gxy, goal_theta_rad, params.max_odometry_m,
              tolerance_m=0.5 * params.position_tolerance_m, fix=fix, look_at=look or None, in_sight=in_sight,
              look_normals=normals, via=via, max_along_m=params.max_odometry_along_m, look_far_m=look_far,
              look_rank=look_rank)
    label = label or f"GoTo({gxy[0]:g}, {gxy[1]:g}{'' if goal_theta_rad is None else f', {math.degrees(goal_theta_rad):g}'})"
    fixed_on = (["doorways"] if doors else []) + (["walls"] if walls else [])
    attend = frozenset([d.id for d in doors] + list(walls))
    r = runs.run(go, label + (f" fixed on {' and '.join(fixed_on)}" if fixed_on else " on odometry"), tilt, attend=attend)
    return r, go, fixed_on
