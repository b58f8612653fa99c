"""Fly any goal, task by task: the ``ltm`` and ``lm`` executives.

:class:`GoalPilot` takes the goal's tasks in order. For ``ltm`` each task comes with its share of the HTN
plan (:func:`oceanchat.tasks.missions.plan_goal`) and the executive dispatches those primitives: the
navigation legs (perception, turn_left, turn_right, move_forward, check) go to the short-horizon
navigator (:class:`~oceanchat.executive.pipelines.LTMPilot`), ``take_photo`` to the camera, ``orbit_arc``
to the orbit tracker, ``change_depth`` / ``surface`` / ``get_fix`` to the depth autopilot and the GPS.
For ``lm`` there is no task planner: each goal task goes straight to the long-horizon motion planner
(:class:`~oceanchat.executive.pipelines.LMPilot`) and the same payload and tracking skills.

Each task ends with a status judged from the vehicle's own belief (its navigation estimate, the map, the
photos the camera acknowledged), recorded in ``ctx.tasks``; the harness verifies every claim against
truth independently. A task that fails is logged and the next task is tried; a safety abort ends the
mission (the open tasks are then ``failed`` / ``skipped``).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import Any

import numpy as np

from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.core.requests import PhotoRequest
from oceanchat.executive.context import MissionContext, PathTracker, TaskRecord
from oceanchat.executive.pilots.geometry import lawnmower, orbit_path, run_in_course, standoff_point
from oceanchat.executive.pipelines import ExecutiveConfig, LMPilot, LTMPilot
from oceanchat.motion import UnicycleModel
from oceanchat.motion.route import Route, plan_route
from oceanchat.perception.occupancy import CellState
from oceanchat.sensors.swath import SurveySwath
from oceanchat.vehicle import AutopilotSetpoint

#: Distance kept from an object's charted extent when approaching it (m).
STANDOFF_M = 10.0
#: Orbit radius: at least this multiple of the vehicle's minimum turning radius.
ORBIT_RADIUS_FACTOR = 1.5
#: A depth is reached when held within this (m) for this long (s): half the verification's tolerance, so
#: that the vehicle's own claim has room for its pressure sensor's error.
DEPTH_TOLERANCE_M = 0.5
DEPTH_HOLD_S = 10.0
#: Altitude (m) above the safety envelope's minimum below which the depth setpoint rises with the floor.
ALTITUDE_FLOOR_M = 4.0
#: The surface: depth at most this (m).
SURFACE_DEPTH_M = 0.5
#: Photos of an inspection, one per quarter of the orbit.
INSPECT_PHOTOS = 4
#: A photo pass shoots within this horizontal distance of the object's centre (m), or on the way out
#: when it came this close; a pass that came no closer is flown again, at most PASS_TRIES times.
PASS_HIT_M = 4.0
PASS_CLOSE_M = 6.0
PASS_TRIES = 3
#: A photo pass runs in at its photo depth: the run-in may change depth by at most this much per metre
#: flown before ``PASS_HOLD_OFF_M`` from the object's extent (conservative: the depth autopilot's pitch
#: limit gives about 0.15 m per m at 1 m/s); a larger change is made first, circling at the run-in
#: point, well clear of the object, rather than close to it, where a turn to hold off could sweep into it.
PASS_DEPTH_PER_M = 0.1
PASS_HOLD_OFF_M = 25.0
#: Depth within this (m) of the photo depth counts as at it, for running in.
PASS_DEPTH_TOLERANCE_M = 1.5
#: A pass from a set bearing (an inspection's cloverleaf) steers onto the line in from that bearing,
#: aiming this far (m) along it.
PASS_LOS_LOOKAHEAD_M = 15.0
#: ... and, at its run-in point, circles round first when heading more than this off the line's course.
PASS_ALIGN_RAD = math.radians(45.0)
#: Belief routes (ltm): re-planned this often (s); the navigator aims this far along the route (m), and
#: only when the target is farther than that.
ROUTE_PERIOD_S = 10.0
ROUTE_LOOKAHEAD_M = 60.0


def _bearing(a: FloatArray, b: FloatArray) -> float:
    d = np.asarray(b, float)[:2] - np.asarray(a, float)[:2]
    return math.atan2(float(d[1]), float(d[0]))


def orbit_radius_m(min_turn_radius_m: float, landmark: Any) -> float:
    """The radius of an orbit around ``landmark``: clear of its charted extent by the standoff, and wide
    enough for the vehicle to turn."""
    return max(ORBIT_RADIUS_FACTOR * min_turn_radius_m, float(landmark.radius_m) + STANDOFF_M)


def point_camera(nav_position_ned_m: FloatArray, nav_yaw_rad: float, target_ned_m: FloatArray) -> tuple[float, float]:
    """(pan_rad, tilt_rad) that point the camera from the believed pose at ``target_ned_m``."""
    p, t = np.asarray(nav_position_ned_m, float), np.asarray(target_ned_m, float)
    pan = float(wrap_to_pi(_bearing(p, t) - nav_yaw_rad))
    h = float(np.hypot(*(t[:2] - p[:2])))
    tilt = -math.atan2(float(t[2] - p[2]), max(h, 1e-6))
    return pan, tilt


class _Skill:
    """One goal task's behaviour. :meth:`step` returns a setpoint while it runs and None once it has
    ended, with ``status`` (``done`` / ``failed``), ``reason`` and ``evidence`` set."""

    status = "active"
    reason: str | None = None

    def __init__(self) -> None:
        self.evidence: dict[str, Any] = {}

    def end(self, status: str, reason: str | None = None, **evidence: Any) -> None:
        self.status, self.reason = status, reason
        self.evidence.update(evidence)

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        raise NotImplementedError

    @staticmethod
    def hold(ctx: MissionContext, heading_rad: float | None = None, depth_m: float | None = None,
             speed: float | None = None) -> AutopilotSetpoint:
        return AutopilotSetpoint(heading_rad=ctx.nav.yaw_rad if heading_rad is None else heading_rad,
                                 depth_m=ctx.operating_depth_m if depth_m is None else depth_m,
                                 speed_m_s=ctx.speed_m_s if speed is None else speed)


class _Navigate(_Skill):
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


class _Photo(_Skill):
    def __init__(self, index: int, target_id: str | None, target_ned_m: FloatArray | None,
                 label: str | None = None) -> None:
        super().__init__()
        self.index, self.target_id, self.target_ned_m = index, target_id, target_ned_m
        self.label = label or target_id or "ahead"
        self.asked = -1

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.asked < 0:
            pan, tilt = (0.0, 0.0) if self.target_ned_m is None else point_camera(
                ctx.nav.position_ned_m, ctx.nav.yaw_rad, self.target_ned_m)
            self.asked = len(ctx.photos)
            ctx.photo_requests.append(PhotoRequest(self.index, self.target_id, pan, tilt, ctx.time_s, self.label))
            self.evidence |= {"pan_deg": round(math.degrees(pan), 1), "tilt_deg": round(math.degrees(tilt), 1)}
            return self.hold(ctx)
        if len(ctx.photos) > self.asked:
            self.end("done", None, photo=ctx.photos[self.asked])
            return None
        return self.hold(ctx)


class _PhotoPass(_Skill):
    """Photograph a landmark from within the camera's visibility range: approach a run-in point, then
    fly over the object's centre a few metres above its top (the depth autopilot brings the vehicle
    down on the run-in) and take the photo, the camera pointed at the centre, where the vehicle
    believes it passes closest. With no visibility figure, or already close enough, it shoots at once."""

    def __init__(self, owner: GoalPilot, index: int, landmark: Any, visibility_m: float | None,
                 legs: Sequence[Any], from_bearing_rad: float | None = None, label: str | None = None) -> None:
        super().__init__()
        self.owner, self.index, self.lm, self.vis = owner, index, landmark, visibility_m
        self.from_bearing, self.label = from_bearing_rad, label or landmark.id
        self.centre = np.asarray(landmark.position_ned_m, float)
        self.top_m = float(self.centre[2]) - 0.5 * float(landmark.height_m)
        above = 4.0 if visibility_m is None else min(4.0, 0.5 * visibility_m)
        self.photo_depth_m = max(1.0, self.top_m - above)
        self.run_in_m = float(landmark.radius_m) + 60.0
        self.approach = _Navigate(owner, self._run_in_point, owner.cfg.arrive_m, legs)
        self.settle: _Depth | None = None
        self.align: _Realign | None = None
        self.photo: _Photo | None = None
        self.phase = "start"
        self.best_h = math.inf
        self.tries = 0

    def _run_in_point(self, ctx: MissionContext) -> FloatArray:
        if self.from_bearing is None:
            return standoff_point(self.centre, ctx.position_ne_m, self.run_in_m)
        b = self.from_bearing
        return self.centre[:2] + self.run_in_m * np.array([math.cos(b), math.sin(b)])

    def _surface_distance(self, ctx: MissionContext) -> float:
        p = ctx.nav.position_ned_m
        h = max(float(np.hypot(*(p[:2] - self.centre[:2]))) - float(self.lm.radius_m), 0.0)
        dz = max(self.top_m - float(p[2]), float(p[2]) - (float(self.centre[2]) + 0.5 * float(self.lm.height_m)), 0.0)
        return float(math.hypot(h, dz))

    def _depth_off_m(self, ctx: MissionContext) -> float:
        return abs(float(ctx.nav.position_ned_m[2]) - self.photo_depth_m)

    def _rises_past_top(self, ctx: MissionContext) -> bool:
        """Whether the way to the photo depth crosses the object's own depth: the vehicle is not clear above
        its top (a mid-water object over the cruise depth). From above, the way down to the photo depth
        (above the top) never does, and holding off near the object is safe."""
        z = float(ctx.nav.position_ned_m[2])
        return z > self.top_m - ctx.safety.min_clearance_m and self.photo_depth_m < z - PASS_DEPTH_TOLERANCE_M

    def _run_in_reaches_depth(self, ctx: MissionContext) -> bool:
        """Whether the run-in from here is safe for depth: from above the object, always; from below its top,
        when the photo depth is reached before ``PASS_HOLD_OFF_M`` of the object."""
        off = self._depth_off_m(ctx)
        if off <= PASS_DEPTH_TOLERANCE_M or not self._rises_past_top(ctx):
            return True
        h = float(np.hypot(*(ctx.position_ne_m - self.centre[:2])))
        runway = h - float(self.lm.radius_m) - PASS_HOLD_OFF_M
        return runway > 0.0 and off - PASS_DEPTH_TOLERANCE_M <= PASS_DEPTH_PER_M * runway

    def _run_in_course(self, ctx: MissionContext) -> float:
        """The course of the run-in: at the object's centre; for a pass from a set bearing, along the line
        in from that bearing (:func:`run_in_course`), so that the side the photo sees is the bearing's,
        wherever the turn at the run-in point left the vehicle."""
        if self.from_bearing is None:
            return _bearing(ctx.position_ne_m, self.centre)
        return run_in_course(ctx.position_ne_m, self.centre, self.from_bearing, PASS_LOS_LOOKAHEAD_M, PASS_HIT_M)

    def _part(self, ctx: MissionContext, part: _Skill, failure: str) -> tuple[str, AutopilotSetpoint | None]:
        """Step a part of the pass: ("active", its setpoint), ("failed", None) with the pass ended, or ("done", None)."""
        sp = part.step(ctx)
        if part.status == "active":
            return "active", sp
        if part.status == "failed":
            self.end("failed", f"{failure}: {part.reason}")
            return "failed", None
        return "done", None

    def _again(self, ctx: MissionContext, why: str, **detail: Any) -> bool:
        """A new run-in from the run-in point (False when the tries are spent: the pass has failed)."""
        self.tries += 1
        ctx.log.event(ctx.time_s, why, target=self.lm.id, attempt=self.tries, **detail)
        if self.tries >= PASS_TRIES:
            return False
        self.approach = _Navigate(self.owner, self._run_in_point, self.owner.cfg.arrive_m)
        self.phase, self.best_h = "approach", math.inf
        return True

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.phase == "start":
            if self.from_bearing is not None:
                near_run_in = float(np.hypot(*(ctx.position_ne_m - self._run_in_point(ctx)))) < self.owner.cfg.arrive_m
                self.phase = "settle" if near_run_in else "approach"
            else:
                close = self.vis is None or self._surface_distance(ctx) <= 0.6 * self.vis
                far = float(np.hypot(*(ctx.position_ne_m - self.centre[:2]))) > self.run_in_m + 10.0
                # too close to reach the photo depth on the way in: out to the run-in point first
                self.phase = "shoot" if close else (
                    "approach" if far or not self._run_in_reaches_depth(ctx) else "run")
        if self.phase == "approach":
            state, sp = self._part(ctx, self.approach, "could not reach the run-in point")
            if state != "done":
                return sp
            self.phase = "settle"
        if self.phase == "settle":
            # at the run-in point: to the photo depth here, clear of the object, unless the run-in gets there
            if self.settle is None and self._run_in_reaches_depth(ctx):
                self.phase = "align"
            else:
                if self.settle is None:
                    ctx.task = f"take_photo({self.lm.id}): to {self.photo_depth_m:.0f} m at the run-in point"
                    self.settle = _Depth(self.owner, self.photo_depth_m, hold_s=0.0,
                                         tolerance_m=PASS_DEPTH_TOLERANCE_M - 0.5, sets_operating_depth=False)
                state, sp = self._part(ctx, self.settle, "could not reach the photo depth")
                if state != "done":
                    return sp
                self.settle, self.phase = None, "align"
        if self.phase == "align":
            # a pass from a set bearing: the run-in starts heading in along its line (the circling at the
            # depth, or the approach, may have left it heading anywhere), else it sees another side
            if self.align is None:
                inbound = None if self.from_bearing is None else float(wrap_to_pi(self.from_bearing + math.pi))
                if inbound is None or abs(float(wrap_to_pi(ctx.nav.yaw_rad - inbound))) <= PASS_ALIGN_RAD:
                    self.phase = "run"
                else:
                    ctx.task = f"take_photo({self.lm.id}): round onto the run-in"
                    self.align = _Realign(self.owner, inbound, depth_m=self.photo_depth_m)
            if self.align is not None:
                state, sp = self._part(ctx, self.align, "could not turn onto the run-in")
                if state != "done":
                    return sp
                self.align, self.phase = None, "run"
        if self.phase == "run":
            if not self.owner.clearance_ok(ctx):
                self.end("failed", ctx.reason)
                return None
            h = float(np.hypot(*(ctx.position_ne_m - self.centre[:2])))
            receding = h > self.best_h + 1.0
            if h <= PASS_HIT_M or (receding and self.best_h <= PASS_CLOSE_M):
                self.phase = "shoot"
            elif receding and self.best_h < float(self.lm.radius_m) + 30.0:
                # the pass missed the object (a turn too wide, a current): a new run-in from further out
                best = self.best_h
                if not self._again(ctx, "photo_pass_missed", closest_m=round(best, 1)):
                    self.end("failed", f"{PASS_TRIES} run-ins passed {self.lm.id} at {best:.0f} m at best")
                    return None
                return self.step(ctx)
            elif (self._depth_off_m(ctx) > PASS_DEPTH_TOLERANCE_M and self._rises_past_top(ctx)
                  and h < float(self.lm.radius_m) + PASS_HOLD_OFF_M):
                # this near, still to rise past the object's top: never run in at it, nor turn away this
                # close at its depth; out to the run-in point, settle at the photo depth there, run in again
                off = self._depth_off_m(ctx)
                if not self._again(ctx, "photo_pass_off_depth", depth_off_m=round(off, 1)):
                    self.end("failed", f"{PASS_TRIES} run-ins reached {self.lm.id} {off:.1f} m off "
                                       f"the photo depth ({self.photo_depth_m:.0f} m)")
                    return None
                return self.step(ctx)
            else:
                course = self._run_in_course(ctx)
                speed = min(1.0, ctx.speed_m_s)
                off_depth = self._depth_off_m(ctx) > PASS_DEPTH_TOLERANCE_M
                if off_depth and h < float(self.lm.radius_m) + PASS_HOLD_OFF_M:
                    # above the object, not down at the photo depth yet: hold off (circle) while descending
                    ctx.task = f"take_photo({self.lm.id}): reaching {self.photo_depth_m:.0f} m before the run-in"
                    self.best_h = math.inf
                    return AutopilotSetpoint(heading_rad=float(wrap_to_pi(course + math.pi / 2)),
                                             depth_m=self.photo_depth_m, speed_m_s=speed)
                self.best_h = min(self.best_h, h)
                ctx.task = f"take_photo({self.lm.id}): run in over it"
                return AutopilotSetpoint(heading_rad=ctx.heading_for_course(course, speed),
                                         depth_m=self.photo_depth_m, speed_m_s=speed)
        if self.photo is None:
            self.photo = _Photo(self.index, self.lm.id, self.centre, self.label)
            self.evidence["believed_surface_distance_m"] = round(self._surface_distance(ctx), 2)
        sp = self.photo.step(ctx)
        if self.photo.status != "active":
            self.evidence.update(self.photo.evidence)
            self.end(self.photo.status, self.photo.reason)
            return None
        return AutopilotSetpoint(heading_rad=sp.heading_rad if sp is not None else ctx.nav.yaw_rad,
                                 depth_m=self.photo_depth_m if self.phase != "shoot" or self.vis else
                                 ctx.operating_depth_m, speed_m_s=min(1.0, ctx.speed_m_s))


class _Passes(_Skill):
    """An inspection where the water is too murky for an orbit the vehicle can turn: a cloverleaf of
    ``INSPECT_PHOTOS`` photo passes over the object, each run in from a bearing a quarter turn on from
    the last (the first from where the vehicle is), so the photos see it from distinct sides."""

    def __init__(self, owner: GoalPilot, index: int, landmark: Any, visibility_m: float | None,
                 legs: Sequence[Any]) -> None:
        super().__init__()
        self.owner, self.index, self.lm, self.vis, self.legs = owner, index, landmark, visibility_m, list(legs)
        self.passes: list[_PhotoPass] = []
        self.k = 0

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if not self.passes:
            c = np.asarray(self.lm.position_ned_m, float)[:2]
            b0 = _bearing(c, ctx.position_ne_m)
            self.passes = [_PhotoPass(self.owner, self.index, self.lm, self.vis, self.legs if k == 0 else (),
                                      b0 + k * math.pi / 2, f"{self.lm.id}-{k + 1}") for k in range(INSPECT_PHOTOS)]
            self.evidence |= {"mode": "passes", "pass_bearings_deg": [round(math.degrees(b0 + k * math.pi / 2) % 360, 1)
                                                                       for k in range(INSPECT_PHOTOS)]}
        while self.k < len(self.passes):
            p = self.passes[self.k]
            sp = p.step(ctx)
            if sp is not None and p.status == "active":
                return sp
            if p.status != "done":
                self.end("failed", f"photo pass {self.k + 1}: {p.reason}", photos=self._photos())
                return None
            self.k += 1
        self.end("done", None, photos=self._photos())
        return None

    def _photos(self) -> list[str]:
        return [str(p.evidence["photo"]) for p in self.passes if "photo" in p.evidence]


class _Track(_Skill):
    """Fly a fixed path (an orbit, a lawnmower) with LOS tracking, the safety clearance and a look-out
    for mapped obstacles on the path ahead."""

    def __init__(self, owner: GoalPilot, approach: _Navigate | None) -> None:
        super().__init__()
        self.owner, self.approach = owner, approach
        self.tracker: PathTracker | None = None
        self.started_s = 0.0
        self.expected_s = 0.0
        self._steps = 0

    def build(self, ctx: MissionContext) -> FloatArray:
        raise NotImplementedError

    def progress(self, ctx: MissionContext) -> bool:
        """Update what was flown; True once the path's purpose is achieved."""
        raise NotImplementedError

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.approach is not None and self.approach.status == "active":
            sp = self.approach.step(ctx)
            if self.approach.status == "active":
                return sp
            if self.approach.status == "failed":
                self.end("failed", f"could not reach the start: {self.approach.reason}")
                return None
        if ctx.done:
            self.end("failed", ctx.reason)
            return None
        if self.tracker is None:
            path = self.build(ctx)
            self.tracker = PathTracker(path, ctx.operating_depth_m, lookahead_m=self.owner.cfg.lookahead_m)
            self.started_s = ctx.time_s
            self.expected_s = self.tracker.length_m / max(ctx.speed_m_s, 0.1)
            ctx.planned_paths.append(np.asarray(path, float).copy())
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        if self.progress(ctx):
            return None
        self._steps += 1
        pos = ctx.position_ne_m
        # the look-out on the monitoring period, as the navigators' (the clearance above every step)
        ahead = self.tracker.remaining(pos, 40.0) if self._steps % self.owner.cfg.check_period_steps == 0 else None
        if ahead is not None and ctx.path_blocked(ahead, self.owner.cfg.margin_m - 1.5):
            ctx.log.event(ctx.time_s, "obstacle_on_path", position_ne_m=pos)
            self.end("failed", "a mapped obstacle lies on the planned track ahead")
            return None
        if ctx.time_s - self.started_s > 2.0 * self.expected_s + 60.0:
            self.end("failed", f"the track took over {ctx.time_s - self.started_s:.0f} s")
            return None
        heading, depth, _ = self.tracker.update(ctx)
        return AutopilotSetpoint(heading_rad=heading, depth_m=depth, speed_m_s=ctx.speed_m_s)


class _Orbit(_Track):
    """Orbit a landmark ``turns`` times (clockwise, the object to starboard); with ``photos`` one photo
    per quarter, the camera panned at the object."""

    def __init__(self, owner: GoalPilot, index: int, landmark: Any, turns: int, photos: bool,
                 legs: Sequence[Any], arcs: Sequence[Any]) -> None:
        self.centre = np.asarray(landmark.position_ned_m, float)
        self.radius_m = orbit_radius_m(owner.model.min_turn_radius_m, landmark)
        approach = _Navigate(owner, lambda ctx: standoff_point(self.centre, ctx.position_ne_m, self.radius_m),
                             owner.cfg.arrive_m, legs)
        super().__init__(owner, approach)
        self.index, self.landmark_id, self.turns, self.photos = index, landmark.id, int(turns), photos
        self.arcs = list(arcs)
        self.swept = 0.0
        self._last_angle: float | None = None
        self.shots: list[str] = []
        self._asked = -1

    def _angle(self, ctx: MissionContext) -> float:
        d = ctx.position_ne_m - self.centre[:2]
        return math.atan2(float(d[1]), float(d[0]))

    def build(self, ctx: MissionContext) -> FloatArray:
        self._last_angle = self._angle(ctx)
        self.evidence |= {"orbit_started_s": round(ctx.time_s, 2), "radius_m": round(self.radius_m, 1), "centre_ne_m": [float(x) for x in self.centre[:2]]}
        return orbit_path(self.centre, self.radius_m, self._last_angle, 2 * math.pi * self.turns + math.radians(30))

    def progress(self, ctx: MissionContext) -> bool:
        a = self._angle(ctx)
        if self._last_angle is not None:
            self.swept += float(wrap_to_pi(a - self._last_angle))
        self._last_angle = a
        k = int(max(self.swept, 0.0) // (math.pi / 2))
        if self.arcs:
            ctx.task = str(self.arcs[min(k, len(self.arcs) - 1)])
        if self.photos:
            if self._asked >= 0 and len(ctx.photos) > self._asked:
                self.shots.append(ctx.photos[self._asked])
                self._asked = -1
            if self._asked < 0 and len(self.shots) < min(k, INSPECT_PHOTOS):
                pan, tilt = point_camera(ctx.nav.position_ned_m, ctx.nav.yaw_rad, self.centre)
                self._asked = len(ctx.photos)
                ctx.photo_requests.append(PhotoRequest(self.index, self.landmark_id, pan, tilt, ctx.time_s,
                                                       f"{self.landmark_id}-{len(self.shots) + 1}"))
        enough = not self.photos or len(self.shots) >= INSPECT_PHOTOS
        if self.swept >= 2 * math.pi * self.turns and enough:
            self.end("done", None, swept_deg=round(math.degrees(self.swept), 1), photos=list(self.shots))
            return True
        self.evidence["swept_deg"] = round(math.degrees(self.swept), 1)
        return False


class _Survey(_Track):
    """A lawnmower over the area, lanes spaced by the survey sensor's swath at the believed altitude."""

    def __init__(self, owner: GoalPilot, task: Any, centre_ne_m: FloatArray, legs: Sequence[Any]) -> None:
        self.task, self.centre = task, np.asarray(centre_ne_m, float)[:2]
        self.ends: FloatArray | None = None
        self.path: FloatArray | None = None
        approach = _Navigate(owner, self._first_end, owner.cfg.arrive_m, legs)
        super().__init__(owner, approach)

    def _layout(self, ctx: MissionContext) -> None:
        # the altitude the lanes will be flown at: the DVL's now, moved to the operating depth
        alt = (ctx.nav.altitude_m + float(ctx.nav.position_ned_m[2]) - ctx.operating_depth_m
               if math.isfinite(ctx.nav.altitude_m) else None)
        lanes, spacing, swath = self.owner.survey_lanes(self.task, alt)
        yaw = _bearing(ctx.position_ne_m, self.centre) if float(np.hypot(*(self.centre - ctx.position_ne_m))) > 1.0 \
            else float(ctx.nav.yaw_rad)
        r = self.owner.model.min_turn_radius_m * 1.2
        self.path, self.ends = lawnmower(self.centre, float(self.task.width_m), float(self.task.length_m), yaw,
                                         lanes, r)
        self.evidence |= {"area": {"centre_ne_m": [float(x) for x in self.centre], "width_m": float(self.task.width_m),
                                   "length_m": float(self.task.length_m), "yaw_rad": round(yaw, 4)},
                          "lanes": lanes, "track_spacing_m": round(spacing, 2), "swath_m": round(swath, 2),
                          "altitude_estimate_m": None if alt is None else round(alt, 1)}

    def _first_end(self, ctx: MissionContext) -> FloatArray:
        self._layout(ctx)
        assert self.ends is not None
        return self.ends[0]

    def build(self, ctx: MissionContext) -> FloatArray:
        if self.path is None:
            self._layout(ctx)
        assert self.path is not None
        return self.path

    def progress(self, ctx: MissionContext) -> bool:
        assert self.tracker is not None
        done_m = self.tracker.progress_m(ctx.position_ne_m)
        self.evidence["flown_fraction"] = round(done_m / max(self.tracker.length_m, 1e-6), 3)
        if done_m >= self.tracker.length_m - 3.0 or self.tracker.los.done:
            self.end("done", None)
            return True
        return False


class _Loiter(_Skill):
    """A skill that stays where it is while the depth changes: it circles at the turning radius to the
    side where the turn stays clear of the walls already mapped (straight on when neither does)."""

    def __init__(self, owner: GoalPilot) -> None:
        super().__init__()
        self.owner = owner
        self.side: float | None = None
        self._flipped_s = -math.inf

    def loiter_heading(self, ctx: MissionContext) -> float:
        yaw = float(ctx.nav.yaw_rad)
        alt = ctx.nav.altitude_m
        low = math.isfinite(alt) and alt < ctx.safety.min_altitude_m + 3.0
        if self.side is None or (low and ctx.time_s - self._flipped_s > 20.0):
            eng = self.owner.ltm_engine()
            pose = ctx.planning_pose()
            free = [sd for sd in (1.0, -1.0)
                    if not ctx.path_blocked(eng._escape_arc(pose, sd), ctx.safety.min_clearance_m + 2.0)]
            if low and self.side is not None:
                self.side, self._flipped_s = -self.side, ctx.time_s  # the floor rises on this side: the other
            elif len(free) == 2:
                self.side = self._more_open_side(ctx)
            else:
                self.side = free[0] if free else 0.0
            ctx.log.decision(ctx.time_s, "loiter", side={1.0: "starboard", -1.0: "port", 0.0: "none"}[self.side],
                             low_altitude=low)
        return float(wrap_to_pi(yaw + self.side * math.radians(35.0)))

    @staticmethod
    def _more_open_side(ctx: MissionContext) -> float:
        """+1 (starboard) or -1 (port): the side whose horizontal beams see further, the belief agreeing."""
        v = ctx.mapper.horizontal_beams(ctx.observation, ctx.nav.position_ned_m, ctx.nav.yaw_rad)
        score = 0.0
        for az, length in zip(v.azimuths_body_rad(), v.lengths_m, strict=True):
            if abs(math.sin(az)) > 0.3:
                h = float(wrap_to_pi(ctx.nav.yaw_rad + az))
                score += math.copysign(min(float(length), ctx.believed_free_m(h, float(length))), math.sin(az))
        return 1.0 if score >= 0.0 else -1.0


class _Depth(_Loiter):
    """Change depth at a safe pitch (the depth autopilot's), circling in place, the floor kept below.
    Done when within ``tolerance_m`` for ``hold_s``; a depth task makes it the operating depth."""

    def __init__(self, owner: GoalPilot, depth_m: float, hold_s: float = DEPTH_HOLD_S,
                 tolerance_m: float = DEPTH_TOLERANCE_M, sets_operating_depth: bool = True) -> None:
        super().__init__(owner)
        self.depth_m = float(depth_m)
        self.hold_s, self.tolerance_m, self.sets_operating_depth = float(hold_s), float(tolerance_m), sets_operating_depth
        self.heading: float | None = None
        self.held_since: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.heading is None:
            self.heading = float(ctx.nav.yaw_rad)
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        z = float(ctx.nav.position_ned_m[2])
        alt = ctx.nav.altitude_m
        deeper = self.depth_m > z + DEPTH_TOLERANCE_M
        if deeper and math.isfinite(alt) and alt < ctx.safety.min_altitude_m + 3.0:
            self.end("failed", f"the seabed is {alt:.1f} m below at {z:.1f} m: {self.depth_m:g} m is out of reach",
                     depth_m=round(z, 2))
            return None
        if abs(z - self.depth_m) <= self.tolerance_m:
            self.held_since = ctx.time_s if self.held_since is None else self.held_since
            if ctx.time_s - self.held_since >= self.hold_s:
                if self.sets_operating_depth:
                    ctx.operating_depth_m = self.depth_m
                self.end("done", None, depth_m=round(z, 2))
                return None
        else:
            self.held_since = None
        return self.hold(ctx, self.loiter_heading(ctx), self.depth_m)


CHART_TASKS = ("survey_area", "inspect_object", "circle", "take_photo")
"""Tasks judged against charted positions: with aided navigation they start from a fresh fix."""


class _Realign(_Loiter):
    """Keep circling (at the cruise depth, or ``depth_m``) until the heading is back within 15 deg of ``heading_rad``: a
    loiter circle tangent to the track brings the vehicle back to where it left it, flying the same way
    (at most one more circle, ``max_s``)."""

    def __init__(self, owner: GoalPilot, heading_rad: float, max_s: float = 150.0,
                 depth_m: float | None = None) -> None:
        super().__init__(owner)
        self.target_heading, self.max_s = float(heading_rad), float(max_s)
        self.depth_m = depth_m  # None: the cruise depth
        self.started_s: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        self.started_s = ctx.time_s if self.started_s is None else self.started_s
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        off = abs(float(wrap_to_pi(float(ctx.nav.yaw_rad) - self.target_heading)))
        if off <= math.radians(15.0) or ctx.time_s - self.started_s > self.max_s:
            self.end("done", None, heading_off_deg=round(math.degrees(off), 1))
            return None
        return self.hold(ctx, self.loiter_heading(ctx),
                         self.owner.cruise_depth_m if self.depth_m is None else self.depth_m)


class _Surface(_Loiter):
    """Come up, circling in place; at the surface wait for a GPS fix and reset dead reckoning
    to it."""

    def __init__(self, owner: GoalPilot) -> None:
        super().__init__(owner)
        self.heading: float | None = None
        self.surfaced_s: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.heading is None:
            self.heading = float(ctx.nav.yaw_rad)
        z = float(ctx.nav.position_ned_m[2])
        if z <= SURFACE_DEPTH_M:
            self.surfaced_s = ctx.time_s if self.surfaced_s is None else self.surfaced_s
            fix = ctx.nav.gps_fix(ctx.observation) if ctx.observation is not None else None
            if fix is not None:
                offset = fix[:2] - ctx.nav.position_ned_m[:2]
                err = ctx.nav.reset_to_fix(fix)
                cells = ctx.mapper.shift(offset)  # the map seen from the old estimate moves with it
                ctx.log.event(ctx.time_s, "gps_fix", position_ned_m=fix, correction_m=round(err, 2),
                              map_shift_cells=list(cells),
                              heading_correction_deg=round(math.degrees(ctx.nav.heading_correction_rad), 3),
                              speed_scale=round(ctx.nav.speed_scale, 5),
                              drift_fraction=round(ctx.nav.absolute_drift_fraction, 5))
                self.end("done", None, depth_m=round(z, 2), fix_ne_m=[round(float(x), 2) for x in fix[:2]],
                         correction_m=round(err, 2))
                return None
            if ctx.time_s - self.surfaced_s > 120.0:
                self.end("failed", "no GPS fix after 120 s at the surface", depth_m=round(z, 2))
                return None
        return self.hold(ctx, self.loiter_heading(ctx), 0.0)  # cruise speed: the fins need it to climb


class _Turn(_Skill):
    """The operator's literal turn by an angle (+ to starboard), refused if the turn circle would cross
    mapped terrain."""

    def __init__(self, owner: GoalPilot, angle_rad: float) -> None:
        super().__init__()
        self.owner, self.angle = owner, float(angle_rad)
        self.turned = 0.0
        self.last: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        yaw = float(ctx.nav.yaw_rad)
        if self.last is None:
            r = self.owner.model.min_turn_radius_m * 1.2
            side = 1.0 if self.angle > 0 else -1.0
            arc = self.owner.ltm_engine()._escape_arc(ctx.planning_pose(), side) if r > 0 else np.zeros((0, 2))
            if len(arc) and ctx.path_blocked(arc, ctx.safety.min_clearance_m):
                self.end("failed", "refused before motion: the turn would cross mapped terrain")
                return None
            self.last = yaw
        self.turned += float(wrap_to_pi(yaw - self.last))
        self.last = yaw
        remaining = abs(self.angle) - abs(self.turned)
        if remaining <= math.radians(3.0):
            self.end("done", None, turned_deg=round(math.degrees(self.turned), 1))
            return None
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        step = math.copysign(min(remaining, math.radians(45.0)), self.angle)
        return self.hold(ctx, float(wrap_to_pi(yaw + step)))


class _Forward(_Skill):
    """The operator's literal move forward, refused if the straight line crosses mapped terrain."""

    def __init__(self, owner: GoalPilot, distance_m: float) -> None:
        super().__init__()
        self.owner, self.distance_m = owner, float(distance_m)
        self.start_m: float | None = None
        self.heading = 0.0

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.start_m is None:
            self.heading = float(ctx.nav.yaw_rad)
            u = np.array([math.cos(self.heading), math.sin(self.heading)])
            line = ctx.position_ne_m[None, :] + np.linspace(0.0, self.distance_m, 20)[:, None] * u[None, :]
            if ctx.path_blocked(line, ctx.safety.min_clearance_m + 1.0):
                self.end("failed", "refused before motion: mapped terrain lies on the line ahead")
                return None
            self.start_m = ctx.nav.distance_m
        flown = ctx.nav.distance_m - self.start_m
        if flown >= self.distance_m:
            self.end("done", None, distance_m=round(flown, 2))
            return None
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        return self.hold(ctx, self.heading)


class _Instant(_Skill):
    """perception / check: sensing is continuous; check reports what the lasers see ahead."""

    def __init__(self, action: str) -> None:
        super().__init__()
        self.action = action

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        hits = ctx.range_hits_ne()
        near = int(np.sum(np.linalg.norm(hits - ctx.position_ne_m[None, :], axis=1) < 20.0)) if len(hits) else 0
        self.end("done", None, hits_within_20m=near)
        return None


class GoalPilot:
    """The ``ltm`` / ``lm`` executive for any goal (see the module docstring). ``steps`` are the goal's
    tasks with their HTN actions (``ltm``) or without (``lm``)."""

    def __init__(self, pipeline: str, model: UnicycleModel, cfg: ExecutiveConfig | None, goal: Any, scene: Any,
                 steps: Sequence[Any], swath: SurveySwath | None = None) -> None:
        self.name = pipeline
        self.model = model
        self.base_cfg = cfg
        self.cfg = cfg or ExecutiveConfig()
        self.goal, self.scene = goal, scene
        self.steps = list(steps)
        self.swath = swath or SurveySwath()
        self.k = -1
        self.skill: _Skill | None = None
        self._ltm: LTMPilot | None = None
        self.cruise_depth_m = math.nan
        self._rising = False
        self._fix: _Sequence | None = None  # a surfacing for a navigation fix, interrupting a navigation
        self._fix_failed = False
        self._fix_checked_s = -math.inf
        self._fix_started_s = 0.0
        self._fix_deferred = False

    # ---------------------------------------------------------------- shared pieces
    def navigator(self) -> LTMPilot | LMPilot:
        return LTMPilot(self.model, self.base_cfg) if self.name == "ltm" else LMPilot(self.model, self.base_cfg)

    def ltm_engine(self) -> LTMPilot:
        if self._ltm is None:
            self._ltm = LTMPilot(self.model, self.base_cfg)
        return self._ltm

    def clearance_ok(self, ctx: MissionContext) -> bool:
        return self.ltm_engine()._clearance_ok(ctx)

    def survey_lanes(self, task: Any, altitude_m: float | None) -> tuple[int, float, float]:
        return self.survey_layout(task, altitude_m, self.swath)

    @staticmethod
    def survey_layout(task: Any, altitude_m: float | None, swath: SurveySwath) -> tuple[int, float, float]:
        """(lanes, spacing_m, swath_m) of a survey at the believed altitude (20 m when unknown): the
        spacing is the task's, or the swath's (with overlap) where that is narrower."""
        alt = 20.0 if altitude_m is None or not math.isfinite(altitude_m) else float(altitude_m)
        width = float(swath.width_m(alt))
        spacing = min(float(task.track_spacing_m), float(swath.track_spacing_m(alt)))
        # a spacing said to the millimetre ('4 lanes' over 100 m: 33.333 m) is not a lane more for 0.001 m
        lanes = max(2, math.ceil(float(task.width_m) / max(spacing, 0.5) - 1e-3) + 1)
        return lanes, spacing, width

    @staticmethod
    def lanes_at(task: Any, altitude_m: float | None, swath: SurveySwath) -> int:
        return GoalPilot.survey_layout(task, altitude_m, swath)[0]

    # ---------------------------------------------------------------- the task sequence
    def start(self, ctx: MissionContext) -> None:
        self.cruise_depth_m = ctx.operating_depth_m
        ctx.tasks = [TaskRecord(i, t.action, target_of(t)) for i, t in enumerate(self.goal.tasks)]
        ctx.log.plan(ctx.time_s, "goal_tasks", pipeline=self.name,
                     tasks=[{"action": r.action, "target": r.target} for r in ctx.tasks],
                     actions=[[str(a) for a in getattr(s, "actions", ())] for s in self.steps])

    def _make(self, ctx: MissionContext, step: Any) -> _Skill:
        t, i = step.task, step.index
        acts = list(getattr(step, "actions", ()))
        legs = [a for a in acts if a.name in ("perception", "turn_left", "turn_right", "move_forward", "check")]
        a = t.action
        if a == "transit_canyon":
            region = self.scene.region(t.region_id) or self.scene.canyons()[0]
            ext = np.asarray(region.exit_ned_m, float)
            return _Navigate(self, lambda c: ext, self.cfg.arrive_m, legs)
        if a == "go_to_position":
            pos = np.asarray(t.position_ned_m, float)
            return _Navigate(self, lambda c: pos, self.cfg.arrive_m, legs)
        if a == "return_home":
            home = np.asarray(self.scene.position_ned_m, float)
            return _Navigate(self, lambda c: home, self.cfg.arrive_m, legs)
        if a == "go_to_landmark":
            lm = self.scene.landmark(t.landmark_id)
            d = float(lm.radius_m) + STANDOFF_M
            return _Navigate(self, lambda c: standoff_point(lm.position_ned_m, c.position_ne_m, d),
                             self.cfg.arrive_m, legs)
        if a == "take_photo":
            lm = self.scene.landmark(t.landmark_id) if t.landmark_id else None
            if lm is None:
                return _Photo(i, None, None)
            return _PhotoPass(self, i, lm, getattr(self.scene, "visibility_m", None), legs)
        if a in ("inspect_object", "circle"):
            lm = self.scene.landmark(t.landmark_id)
            arcs = [x for x in acts if x.name == "orbit_arc"]
            vis = getattr(self.scene, "visibility_m", None)
            radius = orbit_radius_m(self.model.min_turn_radius_m, lm)
            if a == "inspect_object" and vis is not None and radius - float(lm.radius_m) > 0.6 * vis:
                return _Passes(self, i, lm, vis, legs)
            return _Orbit(self, i, lm, int(getattr(t, "turns", 1)), a == "inspect_object", legs, arcs)
        if a == "survey_area":
            centre = survey_centre(t, self.scene)
            lane_legs = _until_first_lane(acts)
            return _Survey(self, t, centre, lane_legs)
        if a == "change_depth":
            return _Depth(self, float(t.depth_m))
        if a == "surface":
            return _Surface(self)
        if a in ("turn_left", "turn_right"):
            return _Turn(self, math.radians(float(t.angle_deg)) * (1.0 if a == "turn_right" else -1.0))
        if a == "move_forward":
            return _Forward(self, float(t.distance_m) if t.distance_m is not None else self.cfg.leg_m)
        return _Instant(a)

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        while True:
            if self.skill is None:
                self.k += 1
                if self.k >= len(self.steps):
                    ctx.finish("completed")
                    return None
                step = self.steps[self.k]
                self._task_depth(ctx, step)
                if self._needs_dive(ctx, step):
                    self.skill = _Sequence([_Depth(self, self.cruise_depth_m), self._make(ctx, step)])
                else:
                    self.skill = self._make(ctx, step)
                ctx.begin_task(step.index)
                if not isinstance(self.skill, _Navigate | _Track | _Sequence):
                    ctx.task = f"{step.task.action}"
                self._fix_before(ctx, step.task.action)
            fix_sp = self._navigation_fix(ctx)
            if fix_sp is not None:
                return self._keep_altitude(ctx, fix_sp)
            sp = self.skill.step(ctx)
            if sp is not None and self.skill.status == "active":
                return self._keep_altitude(ctx, sp)
            idx = self.steps[self.k].index
            if self.skill.status == "active":  # a navigator holding without a setpoint (ctx.done)
                self.skill.end("failed", ctx.reason or "the navigator stopped")
            ctx.end_task(idx, self.skill.status, self.skill.reason, **self.skill.evidence)
            if self.skill.status == "failed":
                ctx.log.decision(ctx.time_s, "task_failed", index=idx, reason=self.skill.reason)
            self.skill = None
            if ctx.done:
                ctx.skip_open_tasks(ctx.reason or "the mission ended")
                return None

    def _interrupted_navigation(self) -> _Navigate | _Survey | None:
        """The navigation now flying, if any: a transit to a point (a task's own, or the way to an orbit's
        start, a survey's first lane or a photo pass's run-in point), or a survey's lanes."""
        sk: _Skill | None = self.skill
        if isinstance(sk, _Sequence) and sk.i < len(sk.parts):
            sk = sk.parts[sk.i]
        if isinstance(sk, _Passes) and sk.k < len(sk.passes):
            sk = sk.passes[sk.k]
        if isinstance(sk, _PhotoPass) and sk.phase == "approach":
            sk = sk.approach
        if isinstance(sk, _Track) and sk.tracker is None and sk.approach is not None:
            sk = sk.approach
        if isinstance(sk, _Navigate) and sk.engine is not None and sk.target is not None:
            return sk
        return sk if isinstance(sk, _Survey) and sk.tracker is not None else None

    def _navigation_fix(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        """Aided navigation: when the estimate's 1-sigma bound passes ``fix_sigma_m`` during a navigation
        still more than ``fix_min_to_go_m`` from its point, interrupt it: surface, take a GPS fix (the
        estimate resets and calibrates, the map moves with it), dive back to the cruise depth, and resume
        with a fresh plan. Within ``fix_final_m`` of the point the limit is halved, once per navigation
        (arrival is judged on the true position). The setpoint while that runs, else None."""
        nav = self._interrupted_navigation()
        if self._fix is None:
            to_go = (float(np.hypot(*(nav.target - ctx.position_ne_m)))
                     if isinstance(nav, _Navigate) and nav.target is not None else math.inf)
            # the final approach to a point is flown from a fix once the bound has passed half its limit:
            # arrival is judged on the true position
            final = isinstance(nav, _Navigate) and not nav.final_fix and to_go <= self.cfg.fix_final_m
            bound = 0.5 * self.cfg.fix_sigma_m if final else self.cfg.fix_sigma_m
            if (not ctx.aided_navigation or self._fix_failed or nav is None or to_go <= self.cfg.fix_min_to_go_m
                    or ctx.nav.sigma_m <= bound or ctx.time_s - self._fix_checked_s < 2.0):
                return None
            self._fix_checked_s = ctx.time_s
            if not self._start_fix(ctx, bound, final_approach=final):
                if not self._fix_deferred:
                    ctx.log.decision(ctx.time_s, "navigation_fix_deferred", sigma_m=round(ctx.nav.sigma_m, 2),
                                     reason="no room here to circle up and down clear of the walls mapped")
                self._fix_deferred = True
                return None
            self._fix_deferred = False
            if final and isinstance(nav, _Navigate):
                nav.final_fix = True
        assert self._fix is not None
        label = ctx.task
        ctx.task = "navigation fix"
        sp = self._fix.step(ctx)
        if sp is not None and self._fix.status == "active":
            return sp
        ctx.task = label
        if self._fix.status != "done":
            self._fix_failed = True  # no second try: fly on by dead reckoning
            ctx.log.event(ctx.time_s, "navigation_fix_failed", reason=self._fix.reason)
        self._fix = None
        if isinstance(nav, _Navigate):
            nav.route_at_s = -math.inf
            nav.replan_why = "navigation_fix"
        elif isinstance(nav, _Survey):
            nav.started_s += ctx.time_s - self._fix_started_s  # the lanes' time limit does not count the fix
        return None

    def _start_fix(self, ctx: MissionContext, bound_m: float, **why: Any) -> bool:
        """Begin a fix where there is room to loiter (False where there is none): circle up to the surface
        for it, down to the cruise depth, and round to the heading flown, all on the side found free."""
        side = self._room_to_loiter(ctx)
        if side is None:
            return False
        ctx.log.decision(ctx.time_s, "navigation_fix", sigma_m=round(ctx.nav.sigma_m, 2),
                         side="starboard" if side > 0 else "port", bound_m=bound_m,
                         depth_m=round(float(ctx.nav.position_ned_m[2]), 2), **why)
        up, down = _Surface(self), _Depth(self, self.cruise_depth_m)
        back = _Realign(self, float(ctx.nav.yaw_rad))
        up.side = down.side = back.side = side
        self._fix = _Sequence([up, down, back])
        self._fix_started_s = ctx.time_s
        return True

    def _fix_before(self, ctx: MissionContext, action: str) -> None:
        """Aided navigation: a task judged against charted positions (a survey's area, an inspection's or a
        photo's object) starts from a fix when the bound has passed half ``fix_sigma_m``, room allowing."""
        if (not ctx.aided_navigation or self._fix_failed or self._fix is not None or action not in CHART_TASKS
                or ctx.nav.sigma_m <= 0.5 * self.cfg.fix_sigma_m):
            return
        self._start_fix(ctx, 0.5 * self.cfg.fix_sigma_m, before=action)

    def _room_to_loiter(self, ctx: MissionContext) -> float | None:
        """The side (+1 starboard, -1 port) where a loiter circle of the minimum turn radius beside the
        vehicle lies in water believed free (known, not merely unseen) with the safety clearance plus 3 m around it: the
        climb to the surface and the dive back circle in place, and a canyon narrows with depth."""
        g = ctx.mapper.grid
        res = g.spec.resolution_m
        r = float(self.model.min_turn_radius_m)
        reach = r + ctx.safety.min_clearance_m + 3.0
        pos = ctx.position_ne_m
        yaw = float(ctx.nav.yaw_rad)
        for side in (1.0, -1.0):
            centre = pos + r * np.array([-math.sin(yaw) * side, math.cos(yaw) * side])
            lo = g.cell_of((centre - reach)[None, :])[0]
            hi = g.cell_of((centre + reach)[None, :])[0] + 1
            nx, ny = g.spec.shape
            if lo[0] < 0 or lo[1] < 0 or hi[0] > nx or hi[1] > ny:
                continue
            block = g.states_in(slice(lo[0], hi[0]), slice(lo[1], hi[1]))
            cn = g.spec.origin_ne_m[0] + (np.arange(lo[0], hi[0]) + 0.5) * res
            ce = g.spec.origin_ne_m[1] + (np.arange(lo[1], hi[1]) + 0.5) * res
            inside = np.hypot(cn[:, None] - centre[0], ce[None, :] - centre[1]) <= reach
            if bool(np.all(block[inside] == CellState.FREE)):
                return side
        return None

    def _keep_altitude(self, ctx: MissionContext, sp: AutopilotSetpoint) -> AutopilotSetpoint:
        """Terrain following's floor: where the DVL sees the seabed closer than ``ALTITUDE_FLOOR_M`` above
        the safety envelope's minimum, the depth setpoint is raised by the shortfall (a rising floor
        under the vehicle is invisible to the horizontal lasers until it reaches their plane)."""
        alt = ctx.nav.altitude_m
        want = ctx.safety.min_altitude_m + ALTITUDE_FLOOR_M
        if not math.isfinite(alt) or alt >= want:
            return sp
        z = float(ctx.nav.position_ned_m[2])
        limit = max(0.0, z - (want - alt))
        if sp.depth_m <= limit:
            return sp
        if not self._rising:
            ctx.log.event(ctx.time_s, "terrain_floor", altitude_m=round(alt, 2), depth_limit_m=round(limit, 2))
        self._rising = True
        return AutopilotSetpoint(heading_rad=sp.heading_rad, depth_m=limit, speed_m_s=sp.speed_m_s)

    def _task_depth(self, ctx: MissionContext, step: Any) -> None:
        """A task said "at 12 m" (its ``depth_m``; ``change_depth``'s is its target instead) is flown at
        that depth, and so are the tasks after it, until another depth is said: the cruise depth, the
        depth slice the belief maps and the navigators' setpoints all move there. Kept inside the safety
        envelope and the goal's depth limit."""
        from oceanchat.language.goal import said_depth_m  # (the language layer loads with the goal anyway)

        want = said_depth_m(step.task)
        if want is None:
            return
        lim = ctx.safety.max_depth_m - 1.0
        max_depth = getattr(getattr(self.goal, "constraints", None), "max_depth_m", None)
        if max_depth is not None:
            lim = min(lim, float(max_depth))
        depth = min(max(want, 1.0), lim)
        ctx.operating_depth_m = depth
        ctx.mapper.operating_depth_m = depth
        self.cruise_depth_m = depth
        ctx.log.decision(ctx.time_s, "task_depth", index=step.index, depth_m=round(depth, 2),
                         asked_m=round(want, 2))

    def _needs_dive(self, ctx: MissionContext, step: Any) -> bool:
        """After surfacing, a task that moves the vehicle first dives back to the cruise depth."""
        if step.task.action in ("surface", "change_depth", "take_photo", "perception", "check", "turn_left",
                                "turn_right", "move_forward"):
            return False  # a literal manoeuvre is flown as said (its depth setpoint is the cruise depth)
        return float(ctx.nav.position_ned_m[2]) < self.cruise_depth_m - 3.0 and math.isfinite(self.cruise_depth_m)


class _Sequence(_Skill):
    """Skills one after another (an approach, then a photo; a dive, then the task)."""

    def __init__(self, parts: list[_Skill]) -> None:
        super().__init__()
        self.parts = parts
        self.i = 0

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        while self.i < len(self.parts):
            part = self.parts[self.i]
            sp = part.step(ctx)
            if sp is not None and part.status == "active":
                return sp
            self.evidence.update(part.evidence)
            if part.status != "done":
                self.end("failed", part.reason or ctx.reason)
                return None
            self.i += 1
        self.end("done", None)
        return None


def target_of(t: Any) -> str | None:
    for name in ("landmark_id", "region_id", "target_id"):
        v = getattr(t, name, None)
        if v:
            return str(v)
    if getattr(t, "position_ned_m", None) is not None:
        return ",".join(f"{x:g}" for x in t.position_ned_m)
    if t.action == "return_home":
        return "start"
    if t.action == "change_depth":
        return f"{t.depth_m:g} m"
    return None


def survey_centre(t: Any, scene: Any) -> FloatArray:
    """The centre (north, east) of a survey task's area: its target's, its own, or the start's."""
    if t.target_id is not None:
        lm, reg = scene.landmark(t.target_id), scene.region(t.target_id)
        c = lm.position_ned_m if lm is not None else reg.center_ned_m
        return np.asarray(c, float)[:2]
    if t.center_ned_m is not None:
        return np.asarray(t.center_ned_m, float)[:2]
    return np.asarray(scene.position_ned_m, float)[:2]


def _until_first_lane(acts: Sequence[Any]) -> list[Any]:
    """The navigation legs of a survey's plan, for its approach: the navigator flies them in order until it
    arrives at the first lane end (the travel's legs come first; the sweep's lanes after them are then
    left to the coverage path, which flies all lanes as one tracked path)."""
    return [a for a in acts if a.name in ("perception", "turn_left", "turn_right", "move_forward", "check")]
