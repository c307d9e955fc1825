"""Executing a plan: each edge's task expression run in the simulator, with replanning (MODEL.md 6-7).

:func:`navigate` plans on the place graph from the start to the goal and
runs the plan's strategies one after another on one simulated robot,
handing over where each ends (the next strategy's Search finds its
landmark by identity; nobody initialises anything). When a strategy fails
(a blocked door, features lost for good, the safety monitor's
``too_close``) its edge is marked: dearer by ``failed_penalty_m`` after a
first failure (a noisy glimpse, a bad hand-over pose: another way is
preferred, but it stays for when there is none), taken out of the graph
after ``tries_per_edge`` failures; and the robot replans from where it
is, by dead reckoning from the start: the place graph's places are
regions of the floor. It gives up only when no plan is left (reason
``no_plan``, with the last failure).

Goals: a landmark id is met when its strategy completes (the plan's last
step), a place id on arriving inside it, a pose ``X,Y[,THETA_DEG]`` on
arriving within ``position_tolerance_m`` (and ``heading_tolerance_deg``
when a heading is given). The last stretch to a pose runs on odometry from
the last landmark fix (the end of the last strategy) for at most
``max_odometry_m``; farther is a failure, reason ``no_fix``.

The pieces: :class:`Planner` (plans, and the marks failures leave on its
copy of the graph), :class:`Runs` (processes run one after another on one
robot, and their record), :class:`EdgeRunner` (one plan step, marking a
failure and backing off after ``too_close``; an odometry move of the
place graph runs as :func:`go_to`), :func:`last_stretch` (GoTo to a pose
goal); :func:`navigate` composes them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import networkx as nx
import numpy as np
from shapely.geometry import Point

from vgnav.errors import ArgumentError, VgnavError
from vgnav.geometry.roadmap import VisibilityRoadmap
from vgnav.geometry.se2 import rot2, se2_apply, se2_compose
from vgnav.language import PAPER_DEFINITIONS, parse_definitions, parse_expression
from vgnav.language.runtime import Context, Process, TaskError, instantiate
from vgnav.places.fix_sight import MIN_WALL_M, FixSight, path_points, sight_lines_clear, wall_marks
from vgnav.places.graph import goal_edges, parse_goal
from vgnav.places.planning import plan_route
from vgnav.platform.perception import elevated_points_in_base, pose_from_point_pair
from vgnav.processes.registry import check_task, standard_registry
from vgnav.sim.process_loop import run_process
from vgnav.sim.episode import follow
from vgnav.sim.robot import RobotState, SimulatedRobot
from vgnav.strategies.base import Status

__all__ = ["NavigationParams", "NavigationResult", "GoTo", "BackOff", "door_fix", "walls_fix", "Planner", "Runs",
           "EdgeOutcome", "EdgeRunner", "StretchOutcome", "go_to", "last_stretch", "navigate", "fix_sight",
           "stretch_roadmap"]


@dataclass(frozen=True)
class NavigationParams:
    max_odometry_m: float = 2.0
    # the longest run on odometry while a wall line in view holds the heading and the position across it
    # (the drift along it is then the wheels' scale error alone: 5 cm over 8 m at 0.6 %); runs of both kinds
    # share one budget, max_odometry_m for the one and this for the other
    max_odometry_along_m: float = 8.0
    position_tolerance_m: float = 0.10
    heading_tolerance_deg: float = 5.0
    edge_time_s: float = 240.0       # one strategy's time budget (simulated)
    max_replans: int = 10
    tries_per_edge: int = 2          # a strategy that failed this often is taken out of the graph
    failed_penalty_m: float = 10.0   # before that, each failure makes it dearer by this much

    def __post_init__(self):
        """Every value a finite number, positive (the odometry budgets may be 0: no odometry), the counts
        whole numbers of at least 1: an :class:`~vgnav.errors.ArgumentError` names the one that is not."""
        for name in ("max_odometry_m", "max_odometry_along_m", "position_tolerance_m", "heading_tolerance_deg",
                     "edge_time_s", "failed_penalty_m"):
            value, zero_ok = getattr(self, name), name.startswith("max_odometry")
            if (isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)
                    or not (value >= 0 if zero_ok else value > 0)):
                raise ArgumentError(f"must be a {'non-negative' if zero_ok else 'positive'} number, got {value!r}",
                                    name)
        for name in ("max_replans", "tries_per_edge"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ArgumentError(f"must be a whole number of at least 1, got {value!r}", name)


@dataclass
class NavigationResult:
    status: Status
    reason: str | None
    plan: list[str]
    executed: list[dict]
    replans: int
    path_length_m: float
    collisions: int
    final_position_error_m: float | None
    odometry_m: float
    time_s: float
    trajectory: np.ndarray
    approach: str | None = None  # how the last stretch to a pose goal was made: "odometry" (or None)
    plans: list[list[str]] = field(default_factory=list)  # every plan made, the first one first
    plan_starts: list[tuple[float, float]] = field(default_factory=list)  # where each plan was made from

    def to_dict(self) -> dict:
        return {
            "status": self.status, "reason": self.reason, "plan": self.plan, "executed": self.executed,
            "replans": self.replans, "path_length_m": self.path_length_m, "collisions": self.collisions,
            "final_position_error_m": self.final_position_error_m, "odometry_m": self.odometry_m,
            "time_s": self.time_s, "approach": self.approach, "plans": self.plans,
            "plan_starts": [list(p) for p in self.plan_starts],
            "trajectory": [[r[0], r[1], r[2], math.degrees(r[3]), math.degrees(r[4])] for r in self.trajectory.tolist()],
        }


def dead_reckoned(origin, proprio) -> tuple[float, float, float]:
    """The world pose ``(x, y, theta)`` from the pose at the start of the run and the odometry since."""
    return se2_compose(origin, (proprio.odom_x_m, proprio.odom_y_m, proprio.odom_theta_rad))


def door_fix(robot_cfg, world, door_id: str, tilt_rad: float | None = None):
    """A pose fix from a doorway's posts (MODEL.md: its features fix the pose): ``fix(ctx) -> Fix`` (full)
    in the world frame, or None when the posts are not both in this frame or are farther than ``FIX_FAR_M``.

    The posts' floor positions in the base frame (bearings, and depth from their elevation) against their
    known world positions give the base's pose by the 2-D rigid transform that maps one pair onto the other.
    The fix's weight falls with the square of the posts' distance beyond ``FIX_NEAR_M`` (depth from
    elevation degrades with distance). ``tilt_rad``: the camera's tilt while the fix is used (default: door
    servoing's, the tilt the last stretch runs with).
    """
    door = world.landmark(door_id)
    dh = float(door.posts[0, 2]) - float(robot_cfg.camera.offset_m[2])  # the posts' height above the camera
    tilt = robot_cfg.tilt_rad("door_servoing") if tilt_rad is None else tilt_rad
    offset = robot_cfg.camera.offset_m

    def fix(ctx, estimate=None):
        m = ctx.measurement
        a, b = (m.point(door_id, 0), m.point(door_id, 1)) if m is not None else (None, None)
        if a is None or b is None:
            return None
        got = elevated_points_in_base(np.array([a.xy, b.xy], float), dh, ctx.proprio.pan_rad, tilt, offset)
        if got is None:
            return None
        a_b, b_b = got[0]
        faces = door.faces if door.faces is not None else door.posts[None]
        for face in faces:  # the camera sees the face on its own side: keep the face that agrees with that
            x, y, th = pose_from_point_pair(a_b, b_b, face[0, :2], face[1, :2])
            t = np.array([x, y])
            if len(faces) == 1 or np.allclose(door.posts_facing(t)[:, :2], face[:, :2]):
                reach = 0.5 * float(np.linalg.norm(a_b) + np.linalg.norm(b_b))
                return Fix(t, th, min(1.0, (FIX_NEAR_M / reach) ** 2)) if reach <= FIX_FAR_M else None
        return None
    return fix


FIX_GATE_M, FIX_GATE_PER_M = 0.1, 0.1
"""A fix farther from the estimate than ``FIX_GATE_M`` plus ``FIX_GATE_PER_M`` per metre driven since the last full
fix (the estimate's own drift), divided by the square root of the fix's weight (its landmarks' distance: 0.1 m
within FIX_NEAR_M, 0.25 m at 5 m, before any drift), is an outlier and is not blended in: a short far wall line seen
at a few pixels' precision gives a heading, and so a position, off by metres."""
FIX_NEAR_M = 2.0
FIX_FAR_M = 5.0  # fixes from a doorway's posts farther than this are not used (two points: their bearings too close)
LOOK_MIN_M = 1.0  # the last stretch looks at landmarks not so near that their features fill the image
LOOK_RETRY_M = 0.5  # a landmark looked at that gave no fix for this much travel is given up for another
LOOK_GIVE_UP_M = 2.0  # ... and not looked at again for this much travel while another is fit


class Fix(NamedTuple):
    """What one frame's landmark features say of the robot's world pose.

    ``xy`` (m) and ``theta_rad``; ``weight`` in (0, 1], falling as ``(FIX_NEAR_M / distance)^2`` with the
    landmarks' distance beyond ``FIX_NEAR_M`` (depth from elevation degrades with distance). ``normal``:
    None for a full fix; a unit world vector for a fix across one wall line only (the line fixes the
    heading and the position along its normal, ``normal @ xy``; the position along it is not fixed)."""

    xy: np.ndarray
    theta_rad: float
    weight: float
    normal: np.ndarray | None = None


def walls_fix(robot_cfg, world, wall_ids, min_angle_rad: float = math.radians(30.0), tilt_rad: float | None = None):
    """A pose fix from wall/floor lines in view (MODEL.md: a corner's two wall lines fix the pose):
    ``fix(ctx, estimate) -> Fix`` or None.

    Each line's visible ends, back-projected onto the floor, give its direction and offset in the base
    frame (the offset from the nearer end, within the camera's ``max_range_m``); against the wall's known
    world line that fixes the heading (up to a half turn, resolved by the current estimate) and the
    position across the wall. Lines whose directions differ by at least ``min_angle_rad`` fix the position
    by least squares (a full :class:`Fix`); lines all alike (one wall, or parallel ones) fix the heading and
    the position across the nearest of them (a :class:`Fix` with its ``normal``). The weight falls with the
    nearer ends' mean distance beyond ``FIX_NEAR_M``. ``tilt_rad`` as for :func:`door_fix`.
    """
    from vgnav.platform.floor import floor_points_from_image

    walls = {w: world.landmark(w) for w in wall_ids}
    tilt = robot_cfg.tilt_rad("door_servoing") if tilt_rad is None else tilt_rad
    offset = robot_cfg.camera.offset_m
    far_m = robot_cfg.camera.max_range_m

    def fix(ctx, estimate=None):
        m = ctx.measurement
        if m is None or estimate is None:
            return None
        _, th_est = estimate
        seen = []
        for wid, w in walls.items():
            line = m.line(wid)
            if line is None:
                continue
            q = floor_points_from_image(line.ends_xy, ctx.proprio.pan_rad, tilt, offset)
            if not np.all(np.isfinite(q)) or np.linalg.norm(q[1] - q[0]) < 0.5:
                continue
            if np.linalg.norm(q[1]) < np.linalg.norm(q[0]):
                q = q[::-1]  # the nearer end first: its depth is the better
            if np.linalg.norm(q[0]) > far_m:
                continue
            phi_b = math.atan2(*(q[1] - q[0])[::-1])
            phi_w = math.atan2(*(w.end - w.start)[::-1])
            th = phi_w - phi_b
            th = min((th, th + math.pi), key=lambda t: abs(math.remainder(t - th_est, math.tau)))
            seen.append((w, q, th))
        if not seen:
            return None
        dirs = [w.direction for w, _, _ in seen]
        if max(abs(float(u[0] * v[1] - u[1] * v[0])) for u in dirs for v in dirs) < math.sin(min_angle_rad):
            w, q, th = min(seen, key=lambda s: float(np.linalg.norm(s[1][0])))  # across the nearest line only
            n = np.asarray(w.normal, float)
            xy = np.asarray(estimate[0], float)
            xy = xy + n * (n @ w.start - n @ (rot2(th) @ q[0]) - n @ xy)
            return Fix(xy, th, min(1.0, (FIX_NEAR_M / float(np.linalg.norm(q[0]))) ** 2), n)
        th = th_est + float(np.mean([math.remainder(t - th_est, math.tau) for _, _, t in seen]))
        R = rot2(th)
        A = np.array([w.normal for w, _, _ in seen])
        rhs = np.array([w.normal @ w.start - w.normal @ (R @ q[0]) for w, q, _ in seen])
        t, *_ = np.linalg.lstsq(A, rhs, rcond=None)
        reach = float(np.mean([np.linalg.norm(q[0]) for _, q, _ in seen]))
        return Fix(t, th, min(1.0, (FIX_NEAR_M / reach) ** 2))
    return fix


def best_fix(*fixes):
    """Of ``fixes``, the one that fixes the pose best this frame: ``fix(ctx, estimate) -> Fix`` or None; a full
    fix before a fix across one line, then the highest weight (the nearest landmarks)."""
    fixes = [f for f in fixes if f is not None]

    def fix(ctx, estimate=None):
        got = [g for g in (f(ctx, estimate) for f in fixes) if g is not None]
        return max(got, key=lambda g: (_normal(g) is None, g[2])) if got else None
    return fix if fixes else None


def _normal(got):
    """A fix's ``normal`` (None: a full fix; a plain ``(xy, theta, weight)`` triple is one)."""
    return got[3] if len(got) > 3 else None


class GoTo(Process):
    """The last stretch to a pose: turn towards it (through the waypoints ``via``, if any), drive, then turn
    to the heading (if any).

    The robot's pose comes from ``fix(ctx, estimate)`` whenever that gives one (a :class:`Fix`: a landmark's
    features fixing it; each fix is blended into the estimate with ``fix_gain`` times its weight, a low-pass
    against pixel noise, unless it lies farther off the estimate than the outlier gate ``FIX_GATE_M``; a fix across
    one wall line only in its heading and along the line's normal), and in between from odometry since the last
    fix (the first fix: ``origin``, the robot's known pose when GoTo starts, itself the end of the last strategy). Odometry since the last full fix has one budget:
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
        self.fixes = 0  # frames with a fix (full or across a line)
        self.rejected = 0  # fixes left out as outliers (FIX_GATE_M)
        self.odometry_m = 0.0  # the longest run on odometry between full fixes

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
        """World pose: the last fix composed with the odometry since."""
        (fx, fy, ft), (ox, oy, ot) = self.anchor
        p = ctx.proprio
        # the displacement since the fix, turned from the odometry frame into the world's
        return se2_apply((fx, fy, ft - ot), (p.odom_x_m - ox, p.odom_y_m - oy)), ft + (p.odom_theta_rad - ot)

    def start(self, ctx):
        p = ctx.proprio
        self.anchor = (dead_reckoned(self.origin, p), (p.odom_x_m, p.odom_y_m, p.odom_theta_rad))
        self.travel_at_fix = p.travel_m  # the last full fix
        self.held_at = -math.inf  # the last fix across a line
        self.spent = 0.0  # of the odometry budget since the last full fix
        self._travel = p.travel_m
        self.arrived = False

    def tick(self, ctx):
        p = ctx.proprio
        got = self.fix(ctx, self.pose(ctx)) if self.fix is not None else None
        if got is not None:
            fxy, ft, weight = np.asarray(got[0], float), got[1], got[2]
            n = _normal(got)
            xy, th = self.pose(ctx)
            off = fxy - xy
            gate = (FIX_GATE_M + FIX_GATE_PER_M * max(p.travel_m - self.travel_at_fix, 0.0)) / math.sqrt(weight)
            if (abs(float(n @ off)) if n is not None else float(np.hypot(*off))) > gate:
                got = None  # far off the estimate: an outlier (FIX_GATE_M), not blended
                self.rejected += 1
        if got is not None:  # blend the fix into the estimate (a low-pass against pixel noise)
            a = self.fix_gain * weight
            est = xy + a * (fxy - xy) if n is None else xy + a * n * (n @ (fxy - xy))
            th = th + a * math.remainder(ft - th, math.tau)
            self.anchor = ((float(est[0]), float(est[1]), float(th)), (p.odom_x_m, p.odom_y_m, p.odom_theta_rad))
            self.held_at = p.travel_m
            if n is None:
                self.travel_at_fix, self.spent = p.travel_m, 0.0
            self.fixes += 1
        step, self._travel = p.travel_m - self._travel, p.travel_m
        if p.travel_m > self.travel_at_fix:  # odometry since the last full fix: along a line that holds, or free
            held = p.travel_m - self.held_at <= LOOK_RETRY_M
            self.spent += step / (self.max_along_m if held else self.max_m)
        xy, th = self.pose(ctx)
        while self.via and np.linalg.norm(self.via[0] - xy) < 0.15:
            self.via.pop(0)
        target = self.via[0] if self.via else self.goal
        d = target - xy
        dist = float(np.linalg.norm(d))
        since = p.travel_m - self.travel_at_fix
        self.odometry_m = max(self.odometry_m, since)
        if self.spent > 1.0 or (self.fix is None and since + dist > self.max_m + self.tol):
            ctx.command("base", (0.0, 0.0))
            ctx.command("pan", 0.0)
            return self.fail("no_fix")
        look = self._look_target(xy, th, p.travel_m)
        if look is not None:
            v = look - xy
            pan_target = math.remainder(math.atan2(v[1], v[0]) - th, math.tau)
            pan_target = min(max(pan_target, self.pan_limits[0]), self.pan_limits[1])
        else:
            pan_target = 0.0
        ctx.command("pan", float(np.clip(self.pan_k * (pan_target - p.pan_rad) - p.w_rad_s, -self.max_pan_rate,
                                         self.max_pan_rate)))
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


class BackOff(Process):
    """After the safety monitor stopped the robot: move straight away from the obstacle (backwards or forwards,
    whichever the proximity probe 5 cm ahead, ``clearance_ahead_m``, says opens the clearance) until the
    clearance is ``clear_m``, for at most ``max_m`` of travel. Where that much is not to be had (a corridor
    narrower than the robot plus twice ``clear_m``), it stops once the clearance is at least ``min_clear_m``
    and has not grown over the last ``settle_m`` of travel, or falls again.

    A way that does not open it (the clearance ``CLOSING_M`` below the best so far: round a corner; or not
    grown over ``TRY_M`` while still under ``min_clear_m``: alongside a wall) is given up: the robot stops,
    turns in place (the disc's clearance does not change) until the probe ahead opens the clearance by
    ``OPENING_M`` (it faces away from the wall) and goes forward; once only: a second such way, or a full
    turn without, fails ``stuck``."""

    actuators = frozenset({"base", "pan"})

    CLOSING_M = 0.005
    TRY_M = 0.15
    OPENING_M = 0.035  # of the probe's 5 cm: facing within about 45 deg of straight away from the wall
    TURN_RATE_RAD_S = 0.6

    def __init__(self, clear_m: float = 0.15, max_m: float = 0.6, speed_m_s: float = 0.1,
                 min_clear_m: float | None = None, settle_m: float = 0.05):
        super().__init__("BackOff")
        self.clear_m, self.max_m, self.speed = clear_m, max_m, speed_m_s
        self.min_clear_m = clear_m if min_clear_m is None else min_clear_m
        self.settle_m = settle_m

    def start(self, ctx):
        self.t0 = ctx.proprio.travel_m
        ahead = ctx.values.get("clearance_ahead_m", 0.0) > ctx.values.get("clearance_m", 0.0)
        self.v = self.speed if ahead else -self.speed
        self.best, self.best_at = ctx.values.get("clearance_m", 0.0), self.t0
        self.turning, self.turned, self.turn_from = False, False, 0.0
        self.stopping = False

    def tick(self, ctx):
        ctx.command("pan", 0.0)
        p = ctx.proprio
        clear = ctx.values.get("clearance_m", 0.0)
        if clear > self.best + 1e-4:
            self.best, self.best_at = clear, p.travel_m
        closing = clear < self.best - self.CLOSING_M
        settled = self.best >= self.min_clear_m and (p.travel_m - self.best_at > self.settle_m or closing)
        if self.stopping or clear >= self.clear_m or settled:
            self.stopping = True
            ctx.command("base", (0.0, 0.0))
            return Status.SUCCEEDED if abs(p.v_m_s) < 1e-3 else Status.RUNNING
        if p.travel_m - self.t0 > self.max_m:
            ctx.command("base", (0.0, 0.0))
            return self.fail("stuck")
        if self.turning:
            return self._turn(ctx, clear)
        flat = p.travel_m - self.best_at > self.TRY_M and clear < self.min_clear_m
        if closing or flat:
            if self.turned:
                ctx.command("base", (0.0, 0.0))
                return self.fail("stuck")
            self.turning, self.turn_from = True, p.odom_theta_rad
            return self._turn(ctx, clear)
        ctx.command("base", (self.v, 0.0))
        return Status.RUNNING

    def _turn(self, ctx, clear):
        """Stop, then turn in place until the probe ahead opens the clearance; then forward."""
        p = ctx.proprio
        if abs(p.v_m_s) > 1e-3:
            ctx.command("base", (0.0, 0.0))
            return Status.RUNNING
        if ctx.values.get("clearance_ahead_m", 0.0) >= clear + self.OPENING_M and abs(p.w_rad_s) < 0.05:
            self.turning, self.turned, self.v = False, True, self.speed
            self.best, self.best_at = clear, p.travel_m
            ctx.command("base", (self.v, 0.0))
            return Status.RUNNING
        if abs(p.odom_theta_rad - self.turn_from) > math.tau:
            ctx.command("base", (0.0, 0.0))
            return self.fail("stuck")
        opening = ctx.values.get("clearance_ahead_m", 0.0) >= clear + self.OPENING_M
        ctx.command("base", (0.0, 0.0 if opening else self.TURN_RATE_RAD_S))
        return Status.RUNNING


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


def _fixing_walls(world, path_xy, range_m: float, in_sight) -> list[str]:
    """The walls of at least ``MIN_WALL_M`` that some point of the path (every 0.5 m along it) faces within
    ``range_m`` and sees at one of the wall's marks (:func:`~vgnav.places.fix_sight.wall_marks`)."""
    pts = path_points(path_xy)
    out = []
    for w in world.walls:
        if w.length_m < MIN_WALL_M:
            continue
        marks = wall_marks(w)
        for p in pts:
            near = ((p - marks) @ w.normal > 0) & (np.linalg.norm(marks - p, axis=1) <= range_m)
            if near.any() and in_sight(p, marks[near]).any():
                out.append(w.id)
                break
    return out


def fix_sight(world, robot_cfg) -> FixSight:
    """The fixes ``world``'s map offers the last stretch (:class:`~vgnav.places.fix_sight.FixSight`): its walls
    within the camera's range, its doorways within ``FIX_FAR_M``."""
    return FixSight(world.plan.free_space, list(world.walls), [d.doorway.midpoint for d in world.doors],
                    range_m=robot_cfg.camera.max_range_m, door_range_m=FIX_FAR_M)


def stretch_roadmap(world, robot_cfg) -> VisibilityRoadmap:
    """The roadmap of the region the last stretch drives in: free space shrunk by the robot's radius, the
    safety margin and 0.1 m; built once per world and margin (the map's preprocessing: its vertices' visibility
    graph), then reused by every plan on that world."""
    margin_m = float(robot_cfg.base.clearance_m) + 0.1
    if margin_m not in world.roadmaps:
        world.roadmaps[margin_m] = VisibilityRoadmap(world.plan.free_space.buffer(-margin_m))
    return world.roadmaps[margin_m]


def _tilt(robot_cfg, text: str) -> float:
    return robot_cfg.tilt_rad("wall_following" if text.startswith("FollowWall") else "door_servoing")


class Planner:
    """Plans to one goal on a working copy of the place graph, and what the failures taught.

    A failed edge is dearer by ``failed_penalty_m`` per failure, and taken out of the graph after
    ``tries_per_edge`` failures (:meth:`mark_failed`); each failure is a replan (:meth:`replan`), at most
    ``max_replans``. ``plans`` and ``plan_starts``: every plan made and where from, the first one first;
    ``blocked``: where the safety monitor stopped the robot (plans keep clear of them, :func:`plan_route`).
    With ``landmarks`` every plan's steps are checked against them when the plan is made
    (:func:`~vgnav.processes.registry.check_task`: a ``Stop(corner:C)`` whose corner is not on the wall's line).
    ``fix_sight`` (:func:`fix_sight`): where the map offers the last stretch fixes (:func:`plan_route`).
    """

    def __init__(self, G: nx.DiGraph, roadmap, goal_text: str, params: NavigationParams, landmarks=None,
                 fix_sight=None):
        self.landmarks, self.fix_sight = landmarks, fix_sight
        self.graph = G.copy()
        self.roadmap, self.goal_text, self.params = roadmap, goal_text, params
        self.goal = parse_goal(goal_text)
        self.failures: dict[tuple[str, str], int] = {}  # (place, strategy text) -> how often it failed
        self.replans = 0
        self.plans: list[list[str]] = []
        self.plan_starts: list[tuple[float, float]] = []
        self.blocked: list[tuple[float, float]] = []  # where the safety monitor stopped the robot

    def plan(self, xy) -> list[dict]:
        """The steps of a shortest plan from ``xy``; a :class:`~vgnav.errors.VgnavError` when there is none."""
        _, steps = plan_route(self.graph, xy, self.goal_text, self.roadmap, self.params.max_odometry_m,
                              blocked=self.blocked, fix_sight=self.fix_sight,
                              max_along_m=self.params.max_odometry_along_m)
        if self.landmarks is not None:
            for s in steps:
                check_task(parse_expression(s["text"]), self.landmarks)
        self.plans.append([s["text"] for s in steps])
        self.plan_starts.append((float(xy[0]), float(xy[1])))
        return steps

    def mark_failed(self, step: dict) -> None:
        """``step``'s edge failed: dearer after its first failure, gone after its last try; one replan more."""
        key = (step["from"], step["text"])
        self.failures[key] = self.failures.get(key, 0) + 1
        marked = [(u, v) for u, v, d in self.graph.edges(data=True) if u == step["from"] and d.get("text") == step["text"]]
        if self.failures[key] >= self.params.tries_per_edge:
            self.graph.remove_edges_from(marked)
        else:
            for u, v in marked:
                self.graph.edges[u, v]["penalty_m"] = self.params.failed_penalty_m * self.failures[key]
        self.replans += 1

    def replan(self, xy, failure: str) -> tuple[list[dict], str | None]:
        """After ``failure`` (its edge marked): the new plan's steps from ``xy`` and None, or no steps and why
        navigation ends (too many replans, or ``no_plan``)."""
        if self.replans > self.params.max_replans:
            return [], f"too many replans; last: {failure}"
        kind, node = self.goal[0], self.goal[1]
        if kind == "node" and node not in self.graph.nodes and not goal_edges(self.graph, node):
            return [], f"no_plan: {failure}; no strategy left that completes {node}"
        try:
            return self.plan(xy), None
        except VgnavError as err:
            return [], f"no_plan: {failure}; {err}"


class Runs:
    """Processes run one after another on one simulated robot from ``start``, and the record of them all:
    the trajectory's ``rows`` ``[t, x, y, theta, pan]``, the ``executed`` entries, the ``contacts``."""

    def __init__(self, world, robot_cfg, start, sensor, params: NavigationParams, say):
        self.world, self.sensor, self.params, self.say = world, sensor, params, say
        self.start = start
        self.robot = SimulatedRobot(robot_cfg, RobotState(*start))
        follow(sensor, self.robot, start)
        s = self.robot.state
        self.rows = [[s.t_s, s.x_m, s.y_m, s.theta_rad, s.pan_rad]]
        self.executed: list[dict] = []
        self.contacts = 0

    def here(self):
        """Where the robot is by dead reckoning from the start: ``(x, y)``."""
        return dead_reckoned(self.start, self.robot.proprioception())[:2]

    def run(self, root: Process, text: str, tilt: float, margin: float | None = None, attend=None):
        """Run ``root`` (labelled ``text``) at camera tilt ``tilt`` with the safety monitor's ``margin`` (default the
        robot's ``base.safety_margin_m``), the sensor attending to ``attend``; record it and return its
        :class:`ProcessRun`."""
        robot, params = self.robot, self.params
        robot.tilt_rad = tilt
        t0 = robot.state.t_s
        self.say(f"t={t0:6.1f} s  {text}")
        r = run_process(self.world, robot, self.sensor, root, max_time_s=params.edge_time_s,
                        safety_margin_m=margin,
                        ctx=Context(values={"attend": attend} if attend is not None else {}))
        self.rows.extend(r.trajectory[1:].tolist())
        self.contacts += r.contacts
        self.executed.append({"text": text, "status": r.status, "reason": r.reason, "duration_s": robot.state.t_s - t0})
        self.say(f"t={robot.state.t_s:6.1f} s    {r.status.value}{' (' + r.reason + ')' if r.reason else ''}")
        return r


@dataclass(frozen=True)
class EdgeOutcome:
    """How one edge's run ended: ``failure`` (``"TEXT failed (REASON)"``) None when its strategy succeeded;
    ``stop``: why navigation cannot go on from there (the back-off after ``too_close`` failed), else None."""

    failure: str | None = None
    stop: str | None = None


class EdgeRunner:
    """Runs one plan step (an edge's task expression) with its strategy's tilt, attending to its landmark.

    A failure marks the edge in ``planner``; after the safety monitor's ``too_close`` the robot first backs
    off (:class:`BackOff`, the monitor watching for contact only meanwhile).
    """

    def __init__(self, runs: Runs, planner: Planner, robot_cfg, world, params: NavigationParams, roadmap=None):
        self.runs, self.planner, self.robot_cfg, self.params = runs, planner, robot_cfg, params
        self.world, self.roadmap = world, roadmap
        self.registry = standard_registry(robot_cfg, world)
        self.definitions = parse_definitions(PAPER_DEFINITIONS)

    def __call__(self, step: dict) -> EdgeOutcome:
        if step["strategy"] == "odometry":  # a move on odometry between landmark fixes (GoTo, as the last stretch)
            r, _, _ = go_to(self.runs, self.world, self.robot_cfg, self.roadmap, step["end"], None, self.params,
                            label=step["text"])
        else:
            try:
                root = instantiate(parse_expression(step["text"]), self.registry, self.definitions)
            except (TaskError, VgnavError) as err:
                raise VgnavError(f"edge {step['from']} -> {step['to']}: {err}") from None
            r = self.runs.run(root, step["text"], _tilt(self.robot_cfg, step["text"]),
                              attend=frozenset({step["landmark"]}))
        if r.status == Status.SUCCEEDED:
            return EdgeOutcome()
        self.planner.mark_failed(step)
        failure = f"{step['text']} failed ({r.reason})"
        if r.reason == "too_close":  # something the map lacks is in the way: plan round it from now on,
            self.planner.blocked.append(tuple(self.runs.here()))  # and get clear first (the monitor off meanwhile)
            margin = self.robot_cfg.base.safety_margin_m
            back = self.runs.run(BackOff(clear_m=margin + 0.25, max_m=1.0, min_clear_m=2.0 * margin), "BackOff",
                                 self.runs.robot.tilt_rad, margin=-1.0, attend=frozenset())
            if back.status != Status.SUCCEEDED:
                return EdgeOutcome(failure, f"could not back off ({back.reason})")
        return EdgeOutcome(failure)


@dataclass(frozen=True)
class StretchOutcome:
    """How the last stretch to a pose ended (the fields of :class:`NavigationResult` it sets)."""

    status: Status
    reason: str | None
    final_position_error_m: float
    odometry_m: float
    approach: str


def go_to(runs: Runs, world, robot_cfg, roadmap, goal_xy, goal_theta_rad, params: NavigationParams, label=None):
    """Run :class:`GoTo` from where the robot is to ``goal_xy`` (and the heading ``goal_theta_rad``, if not None),
    round obstacles by ``roadmap``, on odometry and whatever landmark fixes come: ``(run, go, fixed_on)``.

    Fixes: any doorway's posts in view, or the lines of the walls that the way to the goal passes in sight
    of (two at an angle: a full fix; one: a fix across it); the pan looks at the nearest doorway or corner
    (of two such walls) fit to fix the pose, else at the nearest of those walls' marks.
    """
    gxy = np.asarray(goal_xy, float)
    tilt = robot_cfg.tilt_rad("door_servoing")  # the fixes read the camera at the tilt GoTo runs with
    in_sight = map_sight(world.plan.free_space)
    here = runs.here()
    via = roadmap.path(here, gxy)[:-1]  # round obstacles in the way, through the map's free space
    doors = list(world.doors)
    far = robot_cfg.camera.max_range_m
    walls = _fixing_walls(world, [here, *via, gxy], far, in_sight)
    fix = best_fix(*(door_fix(robot_cfg, world, d.id, tilt_rad=tilt) for d in doors),
                   walls_fix(robot_cfg, world, walls, tilt_rad=tilt) if walls else None)
    corners = [c for c in getattr(world.landmarks, "corners", ()) if set(c.walls) <= set(walls)]
    marks = [(m, world.landmark(w).normal) for w in walls for m in wall_marks(world.landmark(w))]
    look = ([d.doorway.midpoint for d in doors] + [np.asarray(c.point, float) for c in corners]
            + [m for m, _ in marks])
    normals = ([()] * len(doors) + [tuple(world.landmark(w).normal for w in c.walls) for c in corners]
               + [(n,) for _, n in marks])
    look_far = [FIX_FAR_M] * len(doors) + [far] * (len(corners) + len(marks))
    look_rank = [0] * (len(doors) + len(corners)) + [1] * len(marks)
    go = GoTo(robot_cfg, runs.start, gxy, goal_theta_rad, params.max_odometry_m,
              tolerance_m=0.5 * params.position_tolerance_m, fix=fix, look_at=look or None, in_sight=in_sight,
              look_normals=normals, via=via, max_along_m=params.max_odometry_along_m, look_far_m=look_far,
              look_rank=look_rank)
    label = label or f"GoTo({gxy[0]:g}, {gxy[1]:g}{'' if goal_theta_rad is None else f', {math.degrees(goal_theta_rad):g}'})"
    fixed_on = (["doorways"] if doors else []) + (["walls"] if walls else [])
    attend = frozenset([d.id for d in doors] + list(walls))
    r = runs.run(go, label + (f" fixed on {' and '.join(fixed_on)}" if fixed_on else " on odometry"), tilt, attend=attend)
    return r, go, fixed_on


def last_stretch(runs: Runs, world, robot_cfg, roadmap, goal_xy, goal_theta_rad, params: NavigationParams) -> StretchOutcome:
    """The last stretch to a pose goal (:func:`go_to`), checked: arrived within the params' tolerances."""
    gxy = np.asarray(goal_xy, float)
    r, go, fixed_on = go_to(runs, world, robot_cfg, roadmap, gxy, goal_theta_rad, params)
    approach = (f"landmarks ({' and '.join(fixed_on)}), odometry {go.odometry_m:.2f} m between fixes" if go.fixes
                else "odometry")
    s = runs.robot.state
    error = float(np.hypot(s.x_m - gxy[0], s.y_m - gxy[1]))
    status, reason = Status.SUCCEEDED, None
    if r.status != Status.SUCCEEDED:
        status, reason = Status.FAILED, r.reason
    elif error > params.position_tolerance_m or (
            goal_theta_rad is not None and abs(math.degrees(math.remainder(s.theta_rad - goal_theta_rad, math.tau)))
            > params.heading_tolerance_deg):
        status, reason = Status.FAILED, "not_converging"
    return StretchOutcome(status, reason, error, go.odometry_m, approach)


def navigate(G: nx.DiGraph, world, robot_cfg, start, goal_text: str, sensor, params: NavigationParams | None = None,
             progress=None) -> NavigationResult:
    """Plan from ``start = (x, y, theta_rad)`` to ``goal_text`` on ``G`` and run it in ``world`` with ``sensor``.

    The plan's edges run one after another (:class:`EdgeRunner`); a failed one is marked and the robot replans
    from where it is (:class:`Planner`); a pose goal ends with the last stretch (:func:`last_stretch`).
    An unreachable goal at the start is a :class:`~vgnav.errors.VgnavError` (before anything runs).
    ``progress(message)`` is called as strategies start and end.
    """
    params = params or NavigationParams()
    say = progress or (lambda message: None)
    goal = parse_goal(goal_text)
    goal_theta = None
    if goal[0] == "pose" and len(goal_text.split(",")) == 3:
        goal_theta = math.radians(float(goal_text.split(",")[2]))
    roadmap = stretch_roadmap(world, robot_cfg)
    planner = Planner(G, roadmap, goal_text, params, landmarks=world.landmarks, fix_sight=fix_sight(world, robot_cfg))
    steps = planner.plan(start[:2])
    runs = Runs(world, robot_cfg, start, sensor, params, say)
    run_edge = EdgeRunner(runs, planner, robot_cfg, world, params, roadmap)
    status, reason, approach, final_error, odometry_m = Status.SUCCEEDED, None, None, None, 0.0
    k = 0
    while k < len(steps):
        out = run_edge(steps[k])
        if out.failure is None:
            k += 1
            continue
        if out.stop is not None:
            status, reason = Status.FAILED, f"{out.failure}; {out.stop}"
            break
        steps, why = planner.replan(runs.here(), out.failure)
        if why is not None:
            status, reason = Status.FAILED, why
            break
        say(f"replan {planner.replans}: {len(steps)} strategies")
        k = 0
    if status == Status.SUCCEEDED and goal[0] == "pose":
        last = last_stretch(runs, world, robot_cfg, roadmap, goal[1], goal_theta, params)
        status, reason, final_error = last.status, last.reason, last.final_position_error_m
        odometry_m, approach = last.odometry_m, last.approach
    elif status == Status.SUCCEEDED and goal[0] == "node" and goal[1] in G.nodes:
        final_error = float(G.nodes[goal[1]]["polygon"].distance(Point(runs.robot.state.x_m, runs.robot.state.y_m)))
        if final_error > 0:
            status, reason = Status.FAILED, "not_in_goal_place"
    traj = np.array(runs.rows)
    path = float(np.sum(np.hypot(np.diff(traj[:, 1]), np.diff(traj[:, 2])))) if len(traj) > 1 else 0.0
    return NavigationResult(status, reason, planner.plans[0], runs.executed, planner.replans, path, runs.contacts,
                            final_error, odometry_m, float(traj[-1, 0] - traj[0, 0]), traj, approach, planner.plans,
                            planner.plan_starts)
