"""The three planning pipelines of the paper, selectable by name (:data:`PIPELINES`).

All three see the same things: the goal from the language layer, the scene summary (entry, exit,
landmarks: no bathymetry), the vehicle's own navigation estimate and its belief map. None reads
ground truth.

``llm`` -- LLM planning (the paper's first baseline). The language planner composes the whole action
    sequence with concrete parameters from the scene summary alone: for "transit the canyon" it can only
    turn onto the bearing from the entry to the exit and move forward in legs until it has covered the
    distance ("directly traversing an unknown canyon in a straight line"). The sequence is executed as
    given: heading and distance from the compass and dead reckoning, no task logic, no motion
    optimisation, no replanning, no current compensation. It fails wherever the canyon bends more than
    its half-width away from the entry-exit line: the expected, explained failure mode.
``lm`` -- LLM-motion planning (second baseline). The goal (the canyon exit) drives the A* motion planner
    directly over the long horizon: one search over primitive sequences from the vehicle to the exit on
    the whole map, with unknown space counted free (nothing is known at the start, so a pessimistic
    search would have no path), the obstacle-aware Dijkstra heuristic, coarse primitives (turns of
    15-45 degrees, straight moves of 10-40 m) and a 10 m closed-set lattice (a hybrid-A* approximation:
    poses stay exact, the lattice only merges near-duplicate states so that a 2 km search fits its
    budget), so that it is a fair long-horizon planner. Each search is bounded by a node budget,
    :data:`LM_MAX_EXPANSIONS` expansions (about 20 s on an idle machine), not by the wall clock, so that
    a run gives the same plans however busy the machine is; the wall-clock cap
    :data:`LM_WALL_CLOCK_CAP_S` is only a last resort for a stalled machine. It replans from scratch when
    a check fails: range finders see an obstacle within the margin of the planned path, a newly mapped
    obstacle lies on it, or the vehicle drifted off it.
``ltm`` -- LLM-task-motion planning (ours). Goal -> HTN task sequence (``canyon_transit_problem`` with one
    leg per horizon: perception, turn_left, turn_right, move_forward, check) -> for each leg a
    short-horizon A* on the observed region (unknown = obstacle, the plan ends where knowledge ends),
    whose primitives fill the legs' open slots (turn angles, distance) -> execute the first ``leg_m``
    metres with LOS tracking and current compensation -> check() with the range finders -> next leg.
    Events (failed check, obstacle on the path, drift, infeasible motion plan, a run of plans shorter than
    ``short_plan_m`` -- creeping into a narrowing pocket, treated as infeasible while there is still room to
    turn --, a leg that would end where neither a quarter turn to port nor to starboard at the turning
    radius fits between the walls already seen while the vehicle has such a turn now -- it cannot stop or
    turn on the spot, so that is where it must recover --, sensor dropout, leg timeout) trigger replanning at the lowest level that can fix it: the motion
    plan first (then with a relaxed margin and a longer horizon), then the task level (a new HTN plan from
    where the vehicle is, beginning with a slow perception manoeuvre to see more: turn toward the most open
    direction, for ``recover_min_s`` and then until the heading is reached, at most ``recover_max_s``; held
    to the safety clearance like every manoeuvre), then back to the operator with a question.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.executive.context import LocalBelief, MissionContext, PathTracker
from oceanchat.motion import AStarConfig, AStarPlanner, MotionPlanResult, PrimitiveSet, UnicycleModel
from oceanchat.vehicle import AutopilotSetpoint

PIPELINES: tuple[str, ...] = ("ltm", "lm", "llm")

#: The ``lm`` baseline's long-horizon search: primitives (degrees / metres) and budget per plan.
LM_TURN_ANGLES_DEG: tuple[float, ...] = (15.0, 30.0, 45.0)
LM_FORWARD_DISTANCES_M: tuple[float, ...] = (10.0, 20.0, 40.0)
#: Node budget of one search, the bound that ends it (deterministic: the same plans on any machine, at
#: any load). It was set to the 20 s wall-clock budget the search first had, when an expansion cost
#: 110-120 us in the planner's Python loop (the canyon-v0 start plans of seeds 0-2 need 35k-57k
#: expansions); the compiled loop (``AStarConfig.engine``) now does an expansion in a few microseconds,
#: so the budget is reached in about a second, and the plans are the same as before.
LM_MAX_EXPANSIONS = 200_000
#: Wall-clock cap of one search (s): a last resort for a stalled or overloaded machine, about 25 times
#: what the node budget costs on an idle machine; a search it ends is logged with status ``timeout``.
LM_WALL_CLOCK_CAP_S = 600.0
#: The ``ltm`` horizon search: bounded by expansions (a plan takes at most a few hundred; deterministic
#: whatever the machine's load), with a wall-clock cap only as a last resort for a stalled machine.
LTM_MAX_EXPANSIONS = 20_000
LTM_WALL_CLOCK_CAP_S = 30.0
#: Spacing of the lattice on which ltm samples the current estimate once per plan (m): the estimate is a
#: Gaussian-kernel regression of 150 m length scale, which a 20 m lattice resolves (lm uses 40 m).
LTM_CURRENT_GRID_M = 20.0


@dataclass(frozen=True)
class OpenLoopAction:
    """One concrete action of an open-loop sequence: ``turn`` (signed angle, rad, + to starboard),
    ``forward`` (distance, m), ``depth`` (absolute depth, m), ``photo`` (``value`` the camera pan, rad,
    ``tilt_rad`` its tilt, ``target_id`` what the plan expects in view). ``task_index``: the goal task
    the action serves (-1: none)."""

    kind: str
    value: float
    label: str
    task_index: int = -1
    tilt_rad: float = 0.0
    target_id: str | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kind": self.kind, "value": self.value, "label": self.label}
        if self.task_index >= 0:
            out["task_index"] = self.task_index
        if self.kind == "photo":
            out |= {"tilt_rad": self.tilt_rad, "target_id": self.target_id}
        return out


def compose_straight_line(
    start_ne_m: FloatArray, start_heading_rad: float, exit_ne_m: FloatArray, leg_m: float = 100.0
) -> list[OpenLoopAction]:
    """What a language planner can compose from the scene summary alone for "transit the canyon":
    turn onto the bearing to the exit, then move forward in legs of ``leg_m`` until the distance is
    covered. Angles in radians (positive = to starboard)."""
    d = np.asarray(exit_ne_m, dtype=float)[:2] - np.asarray(start_ne_m, dtype=float)[:2]
    bearing = math.atan2(d[1], d[0])
    turn = float(wrap_to_pi(bearing - start_heading_rad))
    out: list[OpenLoopAction] = []
    if abs(turn) > math.radians(1.0):
        side = "turn_right" if turn > 0 else "turn_left"
        out.append(OpenLoopAction("turn", turn, f"{side}({abs(math.degrees(turn)):.1f} deg)"))
    dist = float(np.hypot(d[0], d[1]))
    while dist > 1e-6:
        step = min(leg_m, dist)
        out.append(OpenLoopAction("forward", step, f"move_forward({step:.1f} m)"))
        dist -= step
    return out


def actions_from_goal_tasks(tasks: list[Any]) -> list[OpenLoopAction] | None:
    """Explicit primitive tasks of a goal as open-loop actions (None if a task is not primitive)."""
    out: list[OpenLoopAction] = []
    for t in tasks:
        a = t.action
        if a == "turn_left":
            out.append(OpenLoopAction("turn", -math.radians(t.angle_deg), f"turn_left({t.angle_deg:g} deg)"))
        elif a == "turn_right":
            out.append(OpenLoopAction("turn", math.radians(t.angle_deg), f"turn_right({t.angle_deg:g} deg)"))
        elif a == "move_forward":
            d = float(t.distance_m) if t.distance_m is not None else 20.0
            out.append(OpenLoopAction("forward", d, f"move_forward({d:g} m)"))
        elif a == "change_depth":
            out.append(OpenLoopAction("depth", float(t.depth_m), f"change_depth({t.depth_m:g} m)"))
        elif a in ("perception", "check", "take_photo"):
            continue  # sensing is continuous; nothing to fly
        else:
            return None
    return out


class SequencePilot:
    """Execute an open-loop action sequence (the ``llm`` pipeline; also used for explicit manoeuvres).

    ``guarded``: stop (outcome ``aborted``) if the range finders see a wall within the safety clearance
    (the ltm/lm executives guard explicit manoeuvres; the ``llm`` baseline runs unguarded, as given)."""

    def __init__(self, actions: list[OpenLoopAction], guarded: bool = False, name: str = "llm") -> None:
        self.name = name
        self.actions = deque(actions)
        self.guarded = guarded
        self._current: OpenLoopAction | None = None
        self._heading = 0.0
        self._depth = 0.0
        self._start_dist = 0.0
        self._current_task = -1
        self._photos_before = 0

    def start(self, ctx: MissionContext) -> None:
        self._heading = float(ctx.nav.yaw_rad)
        self._depth = float(ctx.operating_depth_m)
        ctx.log.plan(ctx.time_s, "open_loop_sequence", pipeline=self.name,
                     actions=[a.to_json() for a in self.actions])

    def _next(self, ctx: MissionContext) -> None:
        prev = self._current_task
        self._current = self.actions.popleft() if self.actions else None
        nxt = self._current.task_index if self._current is not None else -1
        if prev >= 0 and nxt != prev:
            ctx.end_task(prev, "done", None, claim="the open-loop actions were flown")
        if self._current is None:
            return
        self._current_task = nxt
        if nxt >= 0:
            ctx.begin_task(nxt)
        a = self._current
        ctx.task = a.label
        ctx.log.decision(ctx.time_s, "execute", action=a.label)
        if a.kind == "photo":
            from oceanchat.core.requests import PhotoRequest

            self._photos_before = len(ctx.photos)
            ctx.photo_requests.append(PhotoRequest(max(nxt, 0), a.target_id, a.value, a.tilt_rad, ctx.time_s,
                                                   a.target_id or "ahead"))
        if a.kind == "turn":
            self._heading = float(wrap_to_pi(self._heading + a.value))
        elif a.kind == "forward":
            self._start_dist = ctx.nav.distance_m
        elif a.kind == "depth":
            self._depth = a.value

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self._current is None:
            self._next(ctx)
            if self._current is None:
                ctx.finish("completed")
                return None
        if self.guarded:
            hits = ctx.range_hits_ne()
            if len(hits):
                dmin = float(np.min(np.linalg.norm(hits - ctx.position_ne_m[None, :], axis=1)))
                if dmin < ctx.safety.min_clearance_m:
                    ctx.log.event(ctx.time_s, "safety_clearance", distance_m=dmin)
                    ctx.finish("aborted", f"a wall {dmin:.1f} m ahead during {ctx.task}")
                    return None
        a = self._current
        assert a is not None
        if a.kind == "turn":
            if abs(float(wrap_to_pi(self._heading - ctx.nav.yaw_rad))) < math.radians(3.0):
                self._current = None
        elif a.kind == "forward":
            if ctx.nav.distance_m - self._start_dist >= a.value:
                self._current = None
        elif a.kind == "depth":
            if abs(ctx.nav.position_ned_m[2] - self._depth) < 1.0:
                self._current = None
        elif a.kind == "photo" and len(ctx.photos) > self._photos_before:
            self._current = None
        return AutopilotSetpoint(heading_rad=self._heading, depth_m=self._depth, speed_m_s=ctx.speed_m_s)


@dataclass(frozen=True)
class ExecutiveConfig:
    """Parameters of the closed-loop pipelines (metres, seconds)."""

    leg_m: float = 40.0  # executed per horizon (ltm) / between checks (lm)
    horizon_m: float = 80.0  # ltm A* horizon
    margin_m: float = 5.0  # clearance of every planned path sample
    arrive_m: float = 12.0  # navigation distance to the goal counted as arrived
    drift_m: float = 8.0  # cross-track error that triggers a replan
    check_period_steps: int = 5  # monitoring period (control steps)
    min_replan_interval_s: float = 1.0
    dropout_s: float = 1.0  # range finder silent this long = sensor dropout
    max_task_replans: int = 4  # consecutive task-level replans before asking the operator
    lookahead_m: float = 10.0
    clearance_preference_m: float = 12.0  # ltm: plans prefer this clearance to known walls (soft cost)
    clearance_weight: float = 0.5  # extra metres of cost per metre of path and metre of missing clearance
    current_margin_s: float = 10.0  # ltm: margin widened by |estimated current| * this (drift in that time)
    max_current_margin_m: float = 4.0  # cap of that widening
    short_plan_m: float = 10.0  # ltm: a plan shorter than this (not reaching the goal) is "short"
    max_short_plans: int = 2  # ltm: this many short plans in a row = motion-infeasible (recover early)
    recover_min_s: float = 8.0  # ltm: the recovery perception manoeuvre lasts at least this long
    recover_max_s: float = 30.0  # ltm: and at most this long, until the heading is within 15 deg
    escape_turn_deg: float = 90.0  # ltm: the escape turn a leg must leave room for (to port or starboard)
    escape_radius_factor: float = 1.2  # ltm: its radius, x the model's minimum (slower, lagging turns)
    escape_margin_m: float = 2.0  # ltm: its clearance to cells believed occupied (the safety clearance)
    fix_sigma_m: float = 10.0  # aided navigation: surface for a GPS fix when the estimate's 1-sigma passes this
    fix_min_to_go_m: float = 60.0  # aided navigation: but not within this of the point being flown to
    fix_final_m: float = 200.0  # aided navigation: within this of the point, a fix at half fix_sigma_m (once)

    def __post_init__(self) -> None:
        for name, low, high, unit in (
            ("leg_m", 1.0, 10_000.0, "m"),
            ("horizon_m", 1.0, 100_000.0, "m"),
            ("margin_m", 0.0, 100.0, "m"),
            ("arrive_m", 0.1, 1_000.0, "m"),
            ("drift_m", 0.1, 1_000.0, "m"),
            ("check_period_steps", 1, 1_000, ""),
            ("min_replan_interval_s", 0.0, 3_600.0, "s"),
            ("dropout_s", 0.0, 3_600.0, "s"),
            ("max_task_replans", 0, 1_000, ""),
            ("lookahead_m", 0.5, 1_000.0, "m"),
            ("clearance_preference_m", 0.0, 1_000.0, "m"),
            ("clearance_weight", 0.0, 1_000.0, ""),
            ("current_margin_s", 0.0, 3_600.0, "s"),
            ("max_current_margin_m", 0.0, 100.0, "m"),
            ("short_plan_m", 0.0, 1_000.0, "m"),
            ("max_short_plans", 1, 1_000, ""),
            ("recover_min_s", 0.0, 3_600.0, "s"),
            ("recover_max_s", 0.0, 3_600.0, "s"),
            ("escape_turn_deg", 0.0, 360.0, "deg"),
            ("escape_radius_factor", 0.1, 100.0, ""),
            ("escape_margin_m", 0.0, 100.0, "m"),
            ("fix_sigma_m", 0.1, 100_000.0, "m"),
            ("fix_min_to_go_m", 0.0, 100_000.0, "m"),
            ("fix_final_m", 0.0, 100_000.0, "m"),
        ):
            check_range(f"executive.{name}", getattr(self, name), low, high, unit)
        if self.recover_max_s < self.recover_min_s:
            raise ConfigError("executive.recover_max_s", f"must be >= recover_min_s ({self.recover_min_s:g} s)")


class _PlannedPilot:
    """Shared machinery of the ``ltm`` and ``lm`` pipelines: tracking a motion plan and monitoring it."""

    name = "planned"

    def __init__(self, model: UnicycleModel, cfg: ExecutiveConfig) -> None:
        self.model = model
        self.cfg = cfg
        self.prims = PrimitiveSet.from_model(model)
        self.tracker: PathTracker | None = None
        self.leg_end_m = 0.0
        self.leg_start_s = 0.0
        self.plan_reaches_goal = False
        self._last_plan_s = -1e9
        self._step = 0
        self._dropout = False
        self._speed = 0.0
        self._planners: dict[AStarConfig, AStarPlanner] = {}
        #: False when the pilot is one task's navigation: arriving then ends the task, not the mission
        self.finish_on_arrival = True
        self.arrived = False
        self.arrive_m = cfg.arrive_m

    def _arrive(self, ctx: MissionContext) -> None:
        if self.finish_on_arrival:
            ctx.finish("arrived")
        else:
            self.arrived = True

    # -------------------------------------------------------------- motion planning
    def _run_astar(self, ctx: MissionContext, config: AStarConfig) -> MotionPlanResult:
        assert ctx.goal_ne_m is not None
        planner = self._planners.get(config)
        if planner is None:
            planner = AStarPlanner(self.model, self.prims, config)
            self._planners[config] = planner
        with ctx.planning():
            grid: Any = ctx.mapper.grid
            if config.unknown_is_obstacle:
                half = config.horizon_m + 2.0 * self.prims.max_length_m + config.margin_m + 10.0
                grid = LocalBelief(grid, ctx.position_ne_m, half)
            res = planner.plan(grid, ctx.planning_pose(), ctx.goal_ne_m, current=ctx.current)
        ctx.plans += 1
        return res

    def _adopt(self, ctx: MissionContext, res: MotionPlanResult, reason: str, leg_m: float) -> None:
        path = np.asarray(res.swept_path_ne_m)
        self.tracker = PathTracker(path, ctx.operating_depth_m, lookahead_m=self.cfg.lookahead_m)
        self.plan_reaches_goal = bool(res.reached_goal)
        total = self.tracker.length_m
        self.leg_end_m = total if res.reached_goal else min(leg_m, total)
        self.leg_start_s = ctx.time_s
        self._last_plan_s = ctx.time_s
        ctx.planned_paths.append(path.copy())
        left = sum(v for n, v in res.primitives if n == "turn_left")
        right = sum(v for n, v in res.primitives if n == "turn_right")
        fwd = sum(v for n, v in res.primitives if n == "move_forward")
        ctx.log.plan(
            ctx.time_s, "motion", pipeline=self.name, reason=reason, status=res.status.value,
            terminal=res.terminal, primitives=[list(p) for p in res.primitives],
            turn_left_deg=round(math.degrees(left), 1), turn_right_deg=round(math.degrees(right), 1),
            move_forward_m=round(fwd, 1), path_length_m=round(res.path_length_m, 1),
            execute_m=round(self.leg_end_m, 1), expansions=res.expansions,
            plan_time_ms=round(1e3 * res.time_s, 2), start_pose=ctx.planning_pose(),
        )

    # -------------------------------------------------------------- monitoring
    def _clearance_ok(self, ctx: MissionContext) -> bool:
        """The safety envelope's wall clearance: False (and the mission aborted) when a range-finder hit
        lies closer than ``safety.min_clearance_m`` to the vehicle. Every manoeuvre is held to it."""
        hits = ctx.range_hits_ne()
        if len(hits):
            dmin = float(np.min(np.linalg.norm(hits - ctx.position_ne_m[None, :], axis=1)))
            if dmin < ctx.safety.min_clearance_m:
                ctx.log.event(ctx.time_s, "safety_clearance", distance_m=round(dmin, 2))
                ctx.finish("aborted", f"a wall {dmin:.1f} m from the vehicle (safety clearance "
                           f"{ctx.safety.min_clearance_m:g} m); abort and surface")
                return False
        return True

    def _monitor(self, ctx: MissionContext) -> str | None:
        """An event that calls for a new plan, or None. Aborts (ctx.finish) on unrecoverable ones."""
        cfg = self.cfg
        pos = ctx.position_ne_m
        if not self._clearance_ok(ctx):
            return None
        last = ctx.nav.last_fresh_s.get(ctx.mapper.range_sensor, ctx.time_s)
        silent = ctx.time_s - last
        if silent > cfg.dropout_s and not self._dropout:
            self._dropout = True
            ctx.log.event(ctx.time_s, "sensor_dropout", sensor=ctx.mapper.range_sensor, silent_s=round(silent, 2))
            ctx.log.decision(ctx.time_s, "slow_down", speed_m_s=0.5)
        elif self._dropout and silent <= cfg.dropout_s:
            self._dropout = False
            ctx.log.event(ctx.time_s, "sensor_recovered", sensor=ctx.mapper.range_sensor)
            return "sensor_recovered"
        if self.tracker is None:
            return None
        if self._step % cfg.check_period_steps:
            return None
        ahead = self.tracker.remaining(pos, 2.0 * cfg.leg_m)
        if ctx.path_blocked(ahead, cfg.margin_m - 1.5):
            ctx.log.event(ctx.time_s, "obstacle_on_path", position_ne_m=pos)
            return "obstacle_on_path"
        xte = self.tracker.cross_track_m(ctx.nav.position_ned_m)
        if abs(xte) > cfg.drift_m:
            ctx.log.event(ctx.time_s, "drift", cross_track_m=round(xte, 2))
            return "drift"
        expected = self.leg_end_m / max(ctx.speed_m_s, 0.1)
        if ctx.time_s - self.leg_start_s > 3.0 * expected + 20.0:
            ctx.log.event(ctx.time_s, "timeout", leg_time_s=round(ctx.time_s - self.leg_start_s, 1))
            return "timeout"
        return None

    def _check(self, ctx: MissionContext) -> bool:
        """The paper's check(): the range finders see no obstacle within the margin of the path ahead,
        and the vehicle is on track."""
        assert self.tracker is not None
        ahead = self.tracker.remaining(ctx.position_ne_m, self.cfg.leg_m)
        near = ctx.hits_near_path(ahead, self.cfg.margin_m)
        xte = abs(self.tracker.cross_track_m(ctx.nav.position_ned_m))
        ok = near == 0 and xte <= self.cfg.drift_m
        ctx.log.decision(ctx.time_s, "check", ok=ok, hits_near_path=near, cross_track_m=round(xte, 2))
        return ok

    def _arrived(self, ctx: MissionContext) -> bool:
        return ctx.distance_to_go_m() <= self.arrive_m

    def _setpoint(self, ctx: MissionContext) -> AutopilotSetpoint:
        assert self.tracker is not None
        heading, depth, _ = self.tracker.update(ctx)
        speed = 0.5 if self._dropout else ctx.speed_m_s
        return AutopilotSetpoint(heading_rad=heading, depth_m=depth, speed_m_s=speed)

    def _hold(self, ctx: MissionContext, speed: float | None = None) -> AutopilotSetpoint:
        return AutopilotSetpoint(heading_rad=ctx.nav.yaw_rad, depth_m=ctx.operating_depth_m,
                                 speed_m_s=ctx.speed_m_s if speed is None else speed)


class LTMPilot(_PlannedPilot):
    """Ours: HTN task plan, short-horizon A* per leg on the observed region, check, replan."""

    name = "ltm"

    def __init__(self, model: UnicycleModel, cfg: ExecutiveConfig | None = None) -> None:
        super().__init__(model, cfg or ExecutiveConfig())
        c = self.cfg
        self.astar = AStarConfig(horizon_m=c.horizon_m, margin_m=c.margin_m, goal_tolerance_m=10.0,
                                 heuristic="euclidean", unknown_is_obstacle=True, stop_at_known_edge=True,
                                 max_expansions=LTM_MAX_EXPANSIONS, time_budget_s=LTM_WALL_CLOCK_CAP_S,
                                 clearance_preference_m=c.clearance_preference_m,
                                 clearance_weight=c.clearance_weight, current_grid_m=LTM_CURRENT_GRID_M)
        self.relaxed = replace(self.astar, margin_m=max(2.5, c.margin_m - 1.5), horizon_m=1.5 * c.horizon_m)
        self.queue: deque[Any] = deque()
        self.mode = "tasks"
        self.place = 0
        self.task_failures = 0
        self.recover_until_s = 0.0
        self.recover_max_until_s = 0.0
        self.recover_heading = 0.0
        self.short_plans = 0

    # -------------------------------------------------------------- task level
    def _task_plan(self, ctx: MissionContext, reason: str) -> bool:
        from oceanchat.tasks import canyon_transit_problem, plan

        legs = max(1, math.ceil(1.5 * ctx.distance_to_go_m() / self.cfg.leg_m))
        with ctx.planning():
            res = plan(canyon_transit_problem(legs))
        ctx.log.plan(ctx.time_s, "task", pipeline=self.name, reason=reason, status=str(res.status),
                     legs=legs, actions=[str(a) for a in res.plan], plan_time_ms=round(1e3 * res.time_s, 2))
        if not res.found:
            ctx.finish("infeasible", f"the task planner found no plan ({res.status})")
            return False
        self.queue = deque(res.plan)
        return True

    def start(self, ctx: MissionContext) -> None:
        self._task_plan(ctx, "start")

    def _task_replan(self, ctx: MissionContext, reason: str) -> None:
        self.task_failures += 1
        ctx.task_replans += 1
        ctx.replans += 1
        ctx.log.event(ctx.time_s, "motion_infeasible", reason=reason, consecutive=self.task_failures)
        if self.task_failures > self.cfg.max_task_replans:
            q = (f"I cannot find a safe way on from ({ctx.position_ne_m[0]:.0f}, {ctx.position_ne_m[1]:.0f}) m "
                 f"with {ctx.distance_to_go_m():.0f} m to go. Shall I return to the entry or surface here?")
            ctx.log.decision(ctx.time_s, "ask_operator", question=q)
            ctx.finish("infeasible", f"no motion plan after {self.task_failures - 1} task-level replans ({reason})",
                       question=q)
            return
        ctx.log.decision(ctx.time_s, "replan_task", reason=reason)
        if not self._task_plan(ctx, reason):
            return
        # recovery perception manoeuvre: slow down and turn toward the most open direction to see more
        self.recover_heading = self._open_heading(ctx)
        self.recover_until_s = ctx.time_s + self.cfg.recover_min_s
        self.recover_max_until_s = ctx.time_s + max(self.cfg.recover_max_s, self.cfg.recover_min_s)
        self.tracker = None
        self.short_plans = 0
        ctx.log.decision(ctx.time_s, "perception_manoeuvre", heading_rad=round(self.recover_heading, 3),
                         duration_s=self.cfg.recover_min_s, max_duration_s=self.cfg.recover_max_s)

    def _recovering(self, ctx: MissionContext) -> bool:
        """The recovery manoeuvre goes on for ``recover_min_s``, then until the vehicle heads within
        15 deg of the open heading (a fin-steered AUV needs ~R * angle / v to turn), at most
        ``recover_max_s``."""
        if ctx.time_s < self.recover_until_s:
            return True
        if ctx.time_s < self.recover_max_until_s:
            if abs(float(wrap_to_pi(self.recover_heading - ctx.course_rad()))) > math.radians(15.0):
                return True
            self.recover_max_until_s = 0.0
        return False

    def _open_heading(self, ctx: MissionContext) -> float:
        obs = ctx.observation
        v = ctx.mapper.horizontal_beams(obs, ctx.nav.position_ned_m, ctx.nav.yaw_rad)
        if obs is None or len(v) == 0:
            return float(ctx.nav.yaw_rad)
        goal_dir = math.atan2(*(ctx.goal_ne_m - ctx.position_ne_m)[::-1]) if ctx.goal_ne_m is not None else 0.0
        # away from the nearest wall seen, when it is close (escape before the safety clearance)
        hits = ctx.range_hits_ne()
        away, near_w = 0.0, 0.0
        near_m = math.inf
        reach_m = self.cfg.margin_m + 5.0
        if len(hits):
            dv = ctx.position_ne_m[None, :] - hits
            dist = np.linalg.norm(dv, axis=1)
            i = int(np.argmin(dist))
            near_m = float(dist[i])
            if near_m < reach_m:
                away = math.atan2(dv[i, 1], dv[i, 0])
                near_w = 20.0
        # ... or from the nearest believed wall (the operator's fence, walls mapped earlier) when that is
        # nearer than any wall the lasers see now
        if near_m >= reach_m:
            around = np.radians(np.arange(0.0, 360.0, 15.0))
            free = np.array([ctx.believed_free_m(float(h), reach_m, step_m=1.0) for h in around])
            k = int(np.argmin(free))
            if free[k] < min(near_m, reach_m) - 1.0:
                away = float(wrap_to_pi(around[k] + math.pi))
                near_w = 20.0
        best, best_score = float(ctx.nav.yaw_rad), -math.inf
        for az, length in zip(v.azimuths_body_rad(), v.lengths_m, strict=True):
            h = float(wrap_to_pi(ctx.nav.yaw_rad + az))
            # open as far as the beam saw and the belief agrees (the operator's fence, walls mapped before)
            length = min(float(length), ctx.believed_free_m(h, float(length)))
            score = float(length) + 10.0 * math.cos(float(wrap_to_pi(h - goal_dir)))
            score += near_w * math.cos(float(wrap_to_pi(h - away)))
            if score > best_score:
                best, best_score = h, score
        return best

    def _escape_arc(self, pose: FloatArray, side: float) -> FloatArray:
        """Points (every ~2 m) of the escape turn from ``pose`` (n, e, course): ``escape_turn_deg`` at
        ``escape_radius_factor`` x the minimum turning radius, to starboard (``side`` +1) or port (-1)."""
        n, e, psi = float(pose[0]), float(pose[1]), float(pose[2])
        r = self.model.min_turn_radius_m * self.cfg.escape_radius_factor
        ang = math.radians(self.cfg.escape_turn_deg)
        d = np.linspace(0.0, ang, max(2, math.ceil(r * ang / 2.0)) + 1)
        cn, ce = n - side * r * math.sin(psi), e + side * r * math.cos(psi)  # centre of the turn
        p = psi + side * d
        return np.column_stack([cn + side * r * np.sin(p), ce - side * r * np.cos(p)])

    def _has_escape(self, ctx: MissionContext, pose: FloatArray) -> bool:
        """A turn to port or to starboard from ``pose`` stays ``escape_margin_m`` clear of every cell
        believed occupied (unknown cells count free: this is about walls already seen)."""
        return any(not ctx.path_blocked(self._escape_arc(pose, side), self.cfg.escape_margin_m)
                   for side in (-1.0, 1.0))

    def _gives_up_escape(self, ctx: MissionContext, res: MotionPlanResult) -> bool:
        """True when the vehicle has an escape turn now but would have none at the end of the leg it
        would fly of plan ``res`` (its first ``leg_m`` metres)."""
        if self.cfg.escape_turn_deg <= 0.0:
            return False
        path = np.asarray(res.swept_path_ne_m, dtype=float)
        if len(path) < 2 or not self._has_escape(ctx, ctx.planning_pose()):
            return False
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        i = min(max(int(np.searchsorted(cum, min(self.cfg.leg_m, cum[-1]))), 1), len(path) - 1)
        j = i
        while j > 0 and cum[j] - cum[j - 1] < 1e-6:
            j -= 1
        if j == 0:
            return False
        d = path[j] - path[j - 1]
        end = np.array([path[i, 0], path[i, 1], math.atan2(d[1], d[0])])
        return not self._has_escape(ctx, end)

    def _current_margin_m(self, ctx: MissionContext) -> float:
        """Extra margin (m, multiple of 0.5 m) for the estimated current at the vehicle: the distance it
        would drift in ``current_margin_s`` if the crab angle were wrong, capped."""
        c = ctx.current.velocity_ne_m_s(ctx.position_ne_m[None, :])[0]
        extra = min(float(np.hypot(c[0], c[1])) * self.cfg.current_margin_s, self.cfg.max_current_margin_m)
        return 0.5 * math.floor(2.0 * extra)

    def _motion_configs(self, ctx: MissionContext, reason: str) -> list[tuple[AStarConfig, str]]:
        extra = self._current_margin_m(ctx)
        out: list[tuple[AStarConfig, str]] = []
        if extra > 0.0:
            out.append((replace(self.astar, margin_m=self.astar.margin_m + extra), reason + "+current_margin"))
        out += [(self.astar, reason), (self.relaxed, reason + "+relaxed")]
        return out

    def _motion(self, ctx: MissionContext, reason: str) -> bool:
        """Plan the current leg (filling its turn/move slots): first with the margin widened for the
        estimated current, then the nominal margin, then relaxed; False if infeasible."""
        for cfg, why in self._motion_configs(ctx, reason):
            res = self._run_astar(ctx, cfg)
            if res.status.value in ("found", "node_budget", "timeout") and res.primitives:
                if res.path_length_m < self.cfg.short_plan_m and not res.reached_goal:
                    self.short_plans += 1
                    if self.short_plans >= self.cfg.max_short_plans:
                        # creeping on plans of a few metres leads into a pocket with no room to turn:
                        # motion-infeasible now, while there is still room for the recovery manoeuvre
                        ctx.log.event(ctx.time_s, "short_plans", count=self.short_plans,
                                      path_length_m=round(res.path_length_m, 1))
                        self._task_replan(ctx, reason + "+short_plans")
                        return False
                else:
                    self.short_plans = 0
                if not res.reached_goal and self._gives_up_escape(ctx, res):
                    # the leg would end where neither turn fits between the walls already seen (an
                    # inevitable-collision state for a vehicle that cannot stop or turn on the spot):
                    # recover now, while the turn still fits
                    ctx.log.event(ctx.time_s, "no_escape_after_leg", execute_m=round(min(self.cfg.leg_m,
                                  res.path_length_m), 1))
                    self._task_replan(ctx, reason + "+no_escape")
                    return False
                self._adopt(ctx, res, why, self.cfg.leg_m)
                self.task_failures = 0
                return True
            ctx.log.event(ctx.time_s, "motion_plan_failed", status=res.status.value, reason=why,
                          message=res.message)
        self._task_replan(ctx, reason)
        return False

    def _replan(self, ctx: MissionContext, why: str) -> None:
        if ctx.time_s - self._last_plan_s < self.cfg.min_replan_interval_s:
            return
        ctx.replans += 1
        ctx.log.decision(ctx.time_s, "replan_motion", reason=why)
        self._motion(ctx, why)

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        self._step += 1
        if self._arrived(ctx):
            self._arrive(ctx)
            return None
        if self._recovering(ctx):
            # the recovery manoeuvre bypasses the plan monitor, not the safety envelope
            if not self._clearance_ok(ctx):
                return None
            ctx.task = "perception (recovery)"
            speed = min(0.8, ctx.speed_m_s)
            return AutopilotSetpoint(heading_rad=ctx.heading_for_course(self.recover_heading, speed),
                                     depth_m=ctx.operating_depth_m, speed_m_s=speed)
        why = self._monitor(ctx)
        if ctx.done:
            return None
        if why is not None and self.tracker is not None:
            self._replan(ctx, why)
            if ctx.done:
                return None
            if self.tracker is None:
                return self._hold(ctx, 0.6)
        # the current leg: move until its executed part is flown
        if self.tracker is not None:
            prog = self.tracker.progress_m(ctx.position_ne_m)
            if prog < self.leg_end_m - 1.0 and not self.tracker.los.done:
                return self._setpoint(ctx)
            if self.plan_reaches_goal and not self.tracker.los.done:
                return self._setpoint(ctx)
        # leg flown (or none yet): work through the task queue
        while True:
            if not self.queue:
                if not self._task_plan(ctx, "legs_exhausted"):
                    return None
                ctx.task_replans += 1
            act = self.queue.popleft()
            ctx.task = str(act)
            if act.name == "perception":
                ctx.log.decision(ctx.time_s, "task", action=str(act))
                continue
            if act.name in ("turn_left", "turn_right"):
                if act.name == "turn_left" or self.tracker is None or self.leg_start_s < ctx.time_s - 1e-9:
                    if not self._motion(ctx, "leg"):
                        if ctx.done:
                            return None
                        return self._hold(ctx, 0.6)
                continue
            if act.name == "move_forward":
                ctx.log.decision(ctx.time_s, "task", action=str(act), distance_m=round(self.leg_end_m, 1))
                break
            if act.name == "check":
                if self.tracker is not None and not self._check(ctx):
                    ctx.log.event(ctx.time_s, "check_failed")
                    ctx.replans += 1
                    ctx.log.decision(ctx.time_s, "replan_motion", reason="check_failed")
                    # the next leg's motion plan is the replan; it runs at once
                continue
            ctx.log.decision(ctx.time_s, "task_skipped", action=str(act))
        if self.tracker is None:
            return self._hold(ctx, 0.6)
        return self._setpoint(ctx)


class LMPilot(_PlannedPilot):
    """Baseline: long-horizon A* from the vehicle to the canyon exit (unknown = free), replan from
    scratch when a check fails."""

    name = "lm"

    def __init__(self, model: UnicycleModel, cfg: ExecutiveConfig | None = None) -> None:
        super().__init__(model, cfg or ExecutiveConfig(min_replan_interval_s=2.0))
        c = self.cfg
        # coarse, long primitives for the 2 km search (turns of 15-45 deg at the minimum radius, straight
        # moves of 10-40 m) on a 10 m closed-set lattice; a node budget per plan (LM_MAX_EXPANSIONS),
        # the wall clock only as a last-resort cap
        self.prims = PrimitiveSet.from_model(
            model, turn_angles_rad=tuple(math.radians(a) for a in LM_TURN_ANGLES_DEG),
            forward_distances_m=LM_FORWARD_DISTANCES_M,
        )
        self.astar = AStarConfig(horizon_m=20_000.0, margin_m=c.margin_m, goal_tolerance_m=10.0,
                                 heuristic="dijkstra", unknown_is_obstacle=False, stop_at_known_edge=False,
                                 max_expansions=LM_MAX_EXPANSIONS, time_budget_s=LM_WALL_CLOCK_CAP_S,
                                 position_resolution_m=10.0, dijkstra_cell_m=4.0, turn_penalty_m_per_rad=0.5,
                                 current_grid_m=40.0)
        self.relaxed = replace(self.astar, margin_m=max(2.5, c.margin_m - 1.5))
        self.next_check_m = c.leg_m
        self.failures = 0

    def start(self, ctx: MissionContext) -> None:
        ctx.task = "plan to the canyon exit"
        self._plan(ctx, "start")

    def _plan(self, ctx: MissionContext, reason: str) -> bool:
        for cfg, why in ((self.astar, reason), (self.relaxed, reason + "+relaxed")):
            res = self._run_astar(ctx, cfg)
            if res.primitives:
                self._adopt(ctx, res, why, math.inf)
                self.next_check_m = self.cfg.leg_m
                self.failures = 0
                return True
            ctx.log.event(ctx.time_s, "motion_plan_failed", status=res.status.value, reason=why,
                          message=res.message)
        self.failures += 1
        self.tracker = None
        if self.failures > self.cfg.max_task_replans:
            ctx.finish("infeasible", f"the long-horizon motion planner found no path ({reason})")
        return False

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        self._step += 1
        if self._arrived(ctx):
            self._arrive(ctx)
            return None
        why = self._monitor(ctx)
        if ctx.done:
            return None
        if self.tracker is None:
            if ctx.time_s - self._last_plan_s >= self.cfg.min_replan_interval_s:
                ctx.replans += 1
                self._last_plan_s = ctx.time_s
                ctx.log.decision(ctx.time_s, "replan_motion", reason="no_plan")
                self._plan(ctx, "no_plan")
            return self._hold(ctx, 0.6) if self.tracker is None else self._setpoint(ctx)
        prog = self.tracker.progress_m(ctx.position_ne_m)
        if why is None and prog >= self.next_check_m:
            self.next_check_m = prog + self.cfg.leg_m
            ctx.task = "check"
            if not self._check(ctx):
                why = "check_failed"
                ctx.log.event(ctx.time_s, "check_failed")
        if why is None and self.tracker.los.done and not self._arrived(ctx):
            why = "plan_ended"
        if why is not None and ctx.time_s - self._last_plan_s >= self.cfg.min_replan_interval_s:
            ctx.replans += 1
            ctx.log.decision(ctx.time_s, "replan_motion", reason=why)
            self._plan(ctx, why)
            if self.tracker is None:
                return self._hold(ctx, 0.6)
        ctx.task = "move_forward (long-horizon plan)"
        return self._setpoint(ctx)


def make_pilot(name: str, model: UnicycleModel, cfg: ExecutiveConfig | None = None) -> Any:
    """The closed-loop pilot of pipeline ``name`` (``ltm`` or ``lm``)."""
    if name == "ltm":
        return LTMPilot(model, cfg)
    if name == "lm":
        return LMPilot(model, cfg)
    from oceanchat.core.errors import ConfigError

    raise ConfigError("pipeline", f"got {name!r}; allowed {', '.join(PIPELINES)}")
