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

The skills it dispatches to live beside it (:mod:`~oceanchat.executive.pilots.skills` and the modules it
names); this module holds the dispatch, the safety checks around every skill and aided navigation's fixes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from oceanchat.core.frames import FloatArray
from oceanchat.executive.context import MissionContext, TaskRecord
from oceanchat.executive.pilots.geometry import standoff_point
from oceanchat.executive.pilots.manoeuvres import (
    CLIMB_GRADIENT,
    CLIMB_SPARE_M,
    RISE_LOOKAHEAD_M,
    SAID_ALTITUDE_SPARE_M,
    DepthChange,
    Forward,
    Realign,
    SeabedRise,
    Surface,
    Turn,
)
from oceanchat.executive.pilots.navigate import Navigate
from oceanchat.executive.pilots.photos import Photo, PhotoPass, PhotoPasses
from oceanchat.executive.pilots.skills import Instant, Skill, SkillSequence
from oceanchat.executive.pilots.tracks import STANDOFF_M, Orbit, Survey, Track, orbit_radius_m
from oceanchat.executive.pipelines import ExecutiveConfig, LMPilot, LTMPilot
from oceanchat.motion import UnicycleModel
from oceanchat.perception.occupancy import CellState
from oceanchat.sensors.swath import SurveySwath
from oceanchat.vehicle import AutopilotSetpoint

#: Altitude (m) above the safety envelope's minimum below which the depth setpoint rises with the floor.
ALTITUDE_FLOOR_M = 4.0
CHART_TASKS = ("survey_area", "inspect_object", "circle", "take_photo")
"""Tasks judged against charted positions: with aided navigation they start from a fresh fix."""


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
        self.skill: Skill | None = None
        self._ltm: LTMPilot | None = None
        self.cruise_depth_m = math.nan
        self._rising = False
        self._fix: SkillSequence | None = None  # a surfacing for a navigation fix, interrupting a navigation
        self._fix_failed = False
        self._fix_checked_s = -math.inf
        self._fix_started_s = 0.0
        self._fix_deferred = False
        self._rise = SeabedRise()
        self._climb: SkillSequence | None = None  # a climb in place over a steep rise, interrupting a run forward
        self._climb_from_m = 0.0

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

    def _make(self, ctx: MissionContext, step: Any) -> Skill:
        t, i = step.task, step.index
        acts = list(getattr(step, "actions", ()))
        legs = [a for a in acts if a.name in ("perception", "turn_left", "turn_right", "move_forward", "check")]
        a = t.action
        if a == "transit_canyon":
            region = self.scene.region(t.region_id) or self.scene.canyons()[0]
            ext = np.asarray(region.exit_ned_m, float)
            return Navigate(self, lambda c: ext, self.cfg.arrive_m, legs)
        if a == "go_to_position":
            pos = np.asarray(t.position_ned_m, float)
            return Navigate(self, lambda c: pos, self.cfg.arrive_m, legs)
        if a == "return_home":
            home = np.asarray(self.scene.position_ned_m, float)
            return Navigate(self, lambda c: home, self.cfg.arrive_m, legs)
        if a == "go_to_landmark":
            lm = self.scene.landmark(t.landmark_id)
            d = float(lm.radius_m) + STANDOFF_M
            return Navigate(self, lambda c: standoff_point(lm.position_ned_m, c.position_ne_m, d),
                             self.cfg.arrive_m, legs)
        if a == "take_photo":
            lm = self.scene.landmark(t.landmark_id) if t.landmark_id else None
            if lm is None:
                return Photo(i, None, None)
            return PhotoPass(self, i, lm, getattr(self.scene, "visibility_m", None), legs)
        if a in ("inspect_object", "circle"):
            lm = self.scene.landmark(t.landmark_id)
            arcs = [x for x in acts if x.name == "orbit_arc"]
            vis = getattr(self.scene, "visibility_m", None)
            radius = orbit_radius_m(self.model.min_turn_radius_m, lm)
            if a == "inspect_object" and vis is not None and radius - float(lm.radius_m) > 0.6 * vis:
                return PhotoPasses(self, i, lm, vis, legs)
            return Orbit(self, i, lm, int(getattr(t, "turns", 1)), a == "inspect_object", legs, arcs)
        if a == "survey_area":
            centre = survey_centre(t, self.scene)
            lane_legs = _until_first_lane(acts)
            return Survey(self, t, centre, lane_legs)
        if a == "change_depth":
            return DepthChange(self, float(t.depth_m))
        if a == "surface":
            return Surface(self)
        if a in ("turn_left", "turn_right"):
            return Turn(self, math.radians(float(t.angle_deg)) * (1.0 if a == "turn_right" else -1.0))
        if a == "move_forward":
            return Forward(self, float(t.distance_m) if t.distance_m is not None else self.cfg.leg_m)
        return Instant(a)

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
                    self.skill = SkillSequence([DepthChange(self, self.cruise_depth_m, floor_ends_it=True),
                                                self._make(ctx, step)])
                else:
                    self.skill = self._make(ctx, step)
                ctx.begin_task(step.index)
                if not isinstance(self.skill, Navigate | Track | SkillSequence):
                    ctx.task = f"{step.task.action}"
                self._fix_before(ctx, step.task.action)
            fix_sp = self._navigation_fix(ctx)
            if fix_sp is not None:
                return self._keep_altitude(ctx, fix_sp)
            climb_sp = self._climb_over_rise(ctx)
            if climb_sp is not None:
                return self._keep_altitude(ctx, climb_sp)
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

    def _interrupted_navigation(self) -> Navigate | Survey | None:
        """The navigation now flying, if any: a transit to a point (a task's own, or the way to an orbit's
        start, a survey's first lane or a photo pass's run-in point), or a survey's lanes."""
        sk: Skill | None = self.skill
        if isinstance(sk, SkillSequence) and sk.i < len(sk.parts):
            sk = sk.parts[sk.i]
        if isinstance(sk, PhotoPasses) and sk.k < len(sk.passes):
            sk = sk.passes[sk.k]
        if isinstance(sk, PhotoPass) and sk.phase == "approach":
            sk = sk.approach
        if isinstance(sk, Track) and sk.tracker is None and sk.approach is not None:
            sk = sk.approach
        if isinstance(sk, Navigate) and sk.engine is not None and sk.target is not None:
            return sk
        return sk if isinstance(sk, Survey) and sk.tracker is not None else None

    def _navigation_fix(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        """Aided navigation: when the estimate's 1-sigma bound passes ``fix_sigma_m`` during a navigation
        still more than ``fix_min_to_go_m`` from its point, interrupt it: surface, take a GPS fix (the
        estimate resets and calibrates, the map moves with it), dive back to the cruise depth, and resume
        with a fresh plan. Within ``fix_final_m`` of the point the limit is halved, once per navigation
        (arrival is judged on the true position). The setpoint while that runs, else None."""
        nav = self._interrupted_navigation()
        if self._fix is None:
            to_go = (float(np.hypot(*(nav.target - ctx.position_ne_m)))
                     if isinstance(nav, Navigate) and nav.target is not None else math.inf)
            # the final approach to a point is flown from a fix once the bound has passed half its limit:
            # arrival is judged on the true position
            final = isinstance(nav, Navigate) and not nav.final_fix and to_go <= self.cfg.fix_final_m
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
            if final and isinstance(nav, Navigate):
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
        if isinstance(nav, Navigate):
            nav.route_at_s = -math.inf
            nav.replan_why = "navigation_fix"
        elif isinstance(nav, Survey):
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
        up, down = Surface(self), DepthChange(self, self.cruise_depth_m, floor_ends_it=True)
        back = Realign(self, float(ctx.nav.yaw_rad))
        up.side = down.side = back.side = side
        self._fix = SkillSequence([up, down, back])
        self._fix_started_s = ctx.time_s
        return True

    def _fix_before(self, ctx: MissionContext, action: str) -> None:
        """Aided navigation: a task judged against charted positions (a survey's area, an inspection's or a
        photo's object) starts from a fix when the bound has passed half ``fix_sigma_m``, room allowing."""
        if action in CHART_TASKS:
            self.fix_if_loose(ctx, before=action)

    def fix_if_loose(self, ctx: MissionContext, **why: Any) -> bool:
        """Aided navigation: begin a fix when the bound has passed half ``fix_sigma_m`` (room allowing), as
        before a task or a photo pass's run-in judged against charted positions. Whether one began: it
        runs from the next step on, before the skill."""
        if (not ctx.aided_navigation or self._fix_failed or self._fix is not None
                or ctx.nav.sigma_m <= 0.5 * self.cfg.fix_sigma_m):
            return False
        return self._start_fix(ctx, 0.5 * self.cfg.fix_sigma_m, **why)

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

    def said_min_altitude_m(self) -> float | None:
        """The operator's "at least 10 m off the bottom" (the goal's ``min_altitude_m``); None when none was said.
        The terrain floor keeps :data:`SAID_ALTITUDE_SPARE_M` more."""
        said = getattr(getattr(self.goal, "constraints", None), "min_altitude_m", None)
        return None if said is None else float(said)

    def _floor_altitude_m(self, ctx: MissionContext) -> float:
        """The altitude terrain following keeps: ``ALTITUDE_FLOOR_M`` above the safety envelope's minimum, or the
        goal's ``min_altitude_m`` and ``SAID_ALTITUDE_SPARE_M`` if that is more."""
        want = ctx.safety.min_altitude_m + ALTITUDE_FLOOR_M
        said = self.said_min_altitude_m()
        return want if said is None else max(want, said + SAID_ALTITUDE_SPARE_M)

    def _keep_altitude(self, ctx: MissionContext, sp: AutopilotSetpoint) -> AutopilotSetpoint:
        """Terrain following's floor: where the DVL sees the seabed closer than :meth:`_floor_altitude_m`, the
        depth setpoint is raised by the shortfall (a rising floor under the vehicle is invisible to the
        horizontal lasers until it reaches their plane)."""
        alt = ctx.nav.altitude_m
        want = self._floor_altitude_m(ctx)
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

    def _literal_forward(self) -> Forward | None:
        """The operator's literal run forward now flying (alone, or after the dive to the cruise depth), if any."""
        sk: Skill | None = self.skill
        if isinstance(sk, SkillSequence) and sk.i < len(sk.parts):
            sk = sk.parts[sk.i]
        return sk if isinstance(sk, Forward) and sk.start_m is not None and sk.status == "active" else None

    def _climb_over_rise(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        """A literal run forward has no planner to go round a bank: where the seabed rises faster than the depth
        autopilot can climb flying on (``CLIMB_GRADIENT``) and, projected ``RISE_LOOKAHEAD_M`` ahead, would come
        closer than the terrain floor's altitude, stop and climb in place by the shortfall twice as far ahead (and
        ``CLIMB_SPARE_M``), circling; then come round to the run's heading at that depth and fly on (the circles
        are not counted as the run). The setpoint while it climbs, else None. Navigation legs plan round the
        walls they see instead; the floor (:meth:`_keep_altitude`) keeps watch under both."""
        fwd = self._literal_forward()
        if self._climb is None:
            if fwd is None:
                self._rise.clear()
                return None
            self._rise.note(ctx)
            rise, alt = self._rise.rise(), ctx.nav.altitude_m
            if rise is None or rise <= CLIMB_GRADIENT or not math.isfinite(alt):
                return None
            ahead, want = alt - rise * RISE_LOOKAHEAD_M, self._floor_altitude_m(ctx)
            if ahead >= want:
                return None
            z = float(ctx.nav.position_ned_m[2])
            top = self.depth_band_m(ctx)[0]
            target = max(top, z - (want - (alt - 2.0 * rise * RISE_LOOKAHEAD_M)) - CLIMB_SPARE_M)
            if z - target < 1.0:
                return None  # no room to climb: the floor and the safety envelope keep watch
            ctx.log.decision(ctx.time_s, "climb_in_place", rise_m_per_m=round(rise, 3), altitude_m=round(alt, 2),
                             from_depth_m=round(z, 2), to_depth_m=round(target, 2))
            self._climb = SkillSequence([DepthChange(self, target, hold_s=0.0, tolerance_m=1.0),
                                         Realign(self, fwd.heading, depth_m=target)])
            self._climb_from_m = float(ctx.nav.distance_m)
        sp = self._climb.step(ctx)
        if sp is not None and self._climb.status == "active":
            return sp
        climb, self._climb = self._climb, None
        self._rise.clear()
        if fwd is not None and fwd.start_m is not None:
            fwd.start_m += float(ctx.nav.distance_m) - self._climb_from_m
            if climb.status != "done":
                fwd.end("failed", f"could not climb over the rising seabed ahead: {climb.reason}")
        return None

    def depth_band_m(self, ctx: MissionContext) -> tuple[float, float]:
        """(shallowest, deepest) depth (m) any skill may fly at: the goal's ``min_depth_m`` (at least 1 m) and its
        ``max_depth_m`` (within the safety envelope's limit, less a metre)."""
        limits = getattr(self.goal, "constraints", None)
        deep = ctx.safety.max_depth_m - 1.0
        max_depth = getattr(limits, "max_depth_m", None)
        if max_depth is not None:
            deep = min(deep, float(max_depth))
        return max(1.0, float(getattr(limits, "min_depth_m", None) or 0.0)), deep

    def _task_depth(self, ctx: MissionContext, step: Any) -> None:
        """A task said "at 12 m" (its ``depth_m``; ``change_depth``'s is its target instead) is flown at
        that depth, and so are the tasks after it, until another depth is said: the cruise depth, the
        depth slice the belief maps and the navigators' setpoints all move there. Kept inside the safety
        envelope and the goal's depth limit."""
        from oceanchat.language.goal import said_depth_m  # (the language layer loads with the goal anyway)

        want = said_depth_m(step.task)
        if want is None:
            return
        low, lim = self.depth_band_m(ctx)
        depth = min(max(want, low), lim)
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
