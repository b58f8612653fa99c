"""The navigation skill: fly to a point with the pipeline's motion planner, replanning on what the
vehicle sees; in ltm, along a route through water already seen when the way is walled off."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from oceanchat.core.frames import FloatArray
from oceanchat.executive.context import MissionContext
from oceanchat.executive.pilots.skills import Skill
from oceanchat.executive.pipelines import LMPilot, LTMPilot
from oceanchat.motion.route import Route, plan_route
from oceanchat.vehicle import AutopilotSetpoint

if TYPE_CHECKING:
    from oceanchat.executive.pilots.goal_pilot import GoalPilot

#: Belief routes (ltm): re-planned this often (s); the navigator aims this far along the route (m), and
#: only when the target is farther than that.
ROUTE_PERIOD_S = 10.0
ROUTE_LOOKAHEAD_M = 60.0


class Navigate(Skill):
    """Reach a point (computed from the belief when the skill starts) with the pipeline's navigator.

    For ``ltm``, when a route through water already seen reaches the point (the way back through a
    canyon flown before, round a reef mapped on the way out), the short-horizon navigator aims at a
    carrot ``ROUTE_LOOKAHEAD_M`` along that route instead of at the point itself: a short horizon aimed
    at a far point makes "best progress" along whatever wall is in the way (at a canyon's exit, turning
    back, it used to wander off into the basin beside the mouth). The route is re-planned every
    ``ROUTE_PERIOD_S`` as the map grows; with none (the point lies in unmapped water) the navigator aims
    at the point. Arrival is judged on the point."""

    def __init__(self, owner: GoalPilot, target_fn: Any, arrive_m: float, legs: Sequence[Any] = ()) -> None:
        super().__init__()
        self.owner, self.target_fn, self.arrive_m, self.legs = owner, target_fn, arrive_m, list(legs)
        self.engine: LTMPilot | LMPilot | None = None
        self.target: FloatArray | None = None
        self.route: Route | None = None
        self.route_at_s = -math.inf
        self.replan_why: str | None = None  # a reason to re-plan at once (the estimate jumped at a fix)
        self.final_fix = False  # aided navigation: the final approach has had its fix

    def _aim(self, ctx: MissionContext) -> bool:
        """Set the navigator's goal: the target, or a carrot on the belief route to it (True)."""
        assert self.target is not None and self.engine is not None
        if not isinstance(self.engine, LTMPilot):
            return False
        if ctx.time_s - self.route_at_s >= ROUTE_PERIOD_S:
            self.route_at_s = ctx.time_s
            pos = ctx.position_ne_m
            straight = float(np.hypot(*(self.target - pos)))
            route = None
            if straight > ROUTE_LOOKAHEAD_M:
                r = plan_route(ctx.mapper.grid, pos, self.target, margin_m=self.engine.cfg.margin_m,
                               prefer_m=self.engine.cfg.clearance_preference_m)
                if r.found:
                    route = r
            if (route is None) != (self.route is None):
                ctx.log.decision(ctx.time_s, "route", status="following" if route is not None else "direct",
                                 length_m=None if route is None else round(route.length_m, 1),
                                 straight_m=round(straight, 1))
            self.route = route
        if self.route is None:
            ctx.goal_ne_m = self.target
            self.engine.arrive_m = self.arrive_m
            return False
        carrot = self.route.carrot(ctx.position_ne_m, ROUTE_LOOKAHEAD_M)
        at_end = bool(np.hypot(*(carrot - self.target)) < 1e-6)
        ctx.goal_ne_m = self.target if at_end else carrot
        self.engine.arrive_m = self.arrive_m if at_end else -1.0  # arrival is judged on the target only
        return not at_end

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.engine is None:
            self.target = np.asarray(self.target_fn(ctx), float)[:2]
            ctx.goal_ne_m = self.target
            self.engine = self.owner.navigator()
            self.engine.finish_on_arrival = False
            self.engine.arrive_m = self.arrive_m
            self.evidence["target_ne_m"] = [round(float(x), 2) for x in self.target]
            following = self._aim(ctx)
            if isinstance(self.engine, LTMPilot) and self.legs:
                self.engine.queue = deque(self.legs)
            else:
                self.engine.start(ctx)
        else:
            following = self._aim(ctx)
            if self.replan_why is not None and isinstance(self.engine, LTMPilot) and self.engine.tracker is not None:
                self.engine._replan(ctx, self.replan_why)
            self.replan_why = None
        assert self.target is not None
        sp = self.engine.step(ctx)
        ctx.goal_ne_m = self.target
        if self.engine.arrived or (following and ctx.distance_to_go_m() <= self.arrive_m):
            self.end("done", None, believed_distance_m=round(ctx.distance_to_go_m(), 2))
            return None
        if ctx.done:
            self.end("failed", ctx.reason, believed_distance_m=round(ctx.distance_to_go_m(), 2))
            return None
        return sp
