"""BackOff: after the safety monitor's stop, getting clear of what the robot ran up against."""

from __future__ import annotations

import math

from vgnav.interfaces import Reason, Status
from vgnav.language.runtime import Process

__all__ = ["BackOff"]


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
            return self.fail(Reason.STUCK)
        if self.turning:
            return self._turn(ctx, clear)
        flat = p.travel_m - self.best_at > self.TRY_M and clear < self.min_clear_m
        if closing or flat:
            if self.turned:
                ctx.command("base", (0.0, 0.0))
                return self.fail(Reason.STUCK)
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
            return self.fail(Reason.STUCK)
        opening = ctx.values.get("clearance_ahead_m", 0.0) >= clear + self.OPENING_M
        ctx.command("base", (0.0, 0.0 if opening else self.TURN_RATE_RAD_S))
        return Status.RUNNING
