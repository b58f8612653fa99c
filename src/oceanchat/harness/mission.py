"""One mission, end to end: command -> goal -> pipeline -> simulator, with evaluation.

:func:`run_mission` is the entry point the ``pilot`` command and the canyon benchmark share. It builds
the simulator, summarises the scene for the language layer (entry, exit, landmarks: allowed to
planners), interprets the command, runs the selected pipeline in closed loop at the control rate and
evaluates the run against ground truth (which only this evaluation reads: the outcome, the true
trajectory, the clearance statistics).

Outcomes: ``success`` (within ``success_radius_m`` of the canyon exit, or the explicit manoeuvres done,
with no collision), ``collision``, ``timeout`` (simulated time ran out), ``aborted`` (the safety
envelope stopped the mission, the language layer answered with a clarification or refusal, or the
vehicle believed it had arrived but was not there), ``infeasible`` (no plan could be found).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray, rotation_body_to_ned
from oceanchat.executive.context import (
    MissionContext,
    SafetyEnvelope,
    TaskRecord,
    no_go_discs_ne_m,
    target_in_no_go,
)
from oceanchat.executive.describe import MIN_TIME_LIMIT_S, mission_time_limit_s
from oceanchat.executive.log import EventLog
from oceanchat.executive.navigation import FLOOR_DRIFT_FRACTION, DeadReckoning, NavDatasheet
from oceanchat.executive.pilots import REGISTRY, build_pilot
from oceanchat.executive.pilots.goal_pilot import GoalPilot, target_of
from oceanchat.executive.pilots.open_loop import compose_open_loop
from oceanchat.executive.pipelines import (
    PIPELINES,
    ExecutiveConfig,
)
from oceanchat.perception.current import CurrentEstimate
from oceanchat.perception.mapping import BeliefMapper
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid
from oceanchat.sensors.swath import SurveySwath

BACKENDS: tuple[str, ...] = ("offline", "openai", "replay")
OUTCOMES: tuple[str, ...] = ("success", "task_failed", "collision", "timeout", "aborted", "infeasible")


NAVIGATION_MODES = ("auto", "dead-reckoning", "aided")


def check_navigation_mode(mode: str, field: str = "navigation") -> str:
    """``mode`` if it is one of :data:`NAVIGATION_MODES`, else a ConfigError naming ``field``."""
    if mode not in NAVIGATION_MODES:
        raise ConfigError(field, f"got {mode!r}; allowed {', '.join(NAVIGATION_MODES)}")
    return mode


@dataclass(frozen=True)
class MissionConfig:
    """What to run. ``scenario``: a registered id or a :class:`oceanchat.world.ScenarioSpec`;
    ``pipeline``: one of :data:`PIPELINES`; ``backend``: the language backend; ``max_time_s``: simulated
    time limit (s; None: fitted to the goal, :func:`~oceanchat.executive.describe.mission_time_limit_s`,
    at least an hour); ``run_dir``: a folder to write events/trajectory/summary/map (None: nothing written);
    ``record_frames``: keep animation frames (one per ``frame_period_s`` of mission time, at most
    ``max_frames``)."""

    scenario: Any = "canyon-v0"
    seed: int = 0
    pipeline: str = "ltm"
    backend: str = "offline"
    command: str = "navigate through the canyon"
    max_time_s: float | None = None
    run_dir: str | Path | None = None
    record_frames: bool = False
    frame_period_s: float = 5.0
    max_frames: int = 200
    success_radius_m: float = 25.0
    sensors: dict[str, Any] | None = None
    executive: ExecutiveConfig | None = None
    replay_path: str | Path | None = None
    navigation: str = "auto"
    """``dead-reckoning``: DVL and compass only (GPS only at a surface task the operator asked for);
    ``aided``: also surface for GPS fixes when the estimate's bound grows, and calibrate the heading and
    scale errors from them; ``auto``: aided when the sensor suite declares navigation errors (a real
    compass or DVL error model, see canyon-nav-v0) and has a GPS, else dead reckoning."""

    def __post_init__(self) -> None:
        check_navigation_mode(self.navigation)
        if self.pipeline not in PIPELINES:
            raise ConfigError("pipeline", f"got {self.pipeline!r}; allowed {', '.join(PIPELINES)}")
        if self.backend not in BACKENDS:
            raise ConfigError("backend", f"got {self.backend!r}; allowed {', '.join(BACKENDS)}")
        check_range("seed", self.seed, 0, 2**32 - 1)
        if self.max_time_s is not None:
            check_range("max_time_s", self.max_time_s, 1.0, 86_400.0, "s")
        check_range("frame_period_s", self.frame_period_s, 0.1, 3600.0, "s")
        check_range("max_frames", self.max_frames, 1, 10_000)
        check_range("success_radius_m", self.success_radius_m, 0.1, 1e4, "m")


@dataclass
class Frame:
    """One animation frame: the true rigid-body state (for the RGB picture only), the depth image, the
    laser beams as segments in the navigation frame, and a crop of the belief map around the vehicle."""

    time_s: float
    true_state: Any
    depth_m: np.ndarray
    beams_ne_m: np.ndarray  # (K, 2, 2): start, end of each horizontal beam
    beam_hit: np.ndarray  # (K,)
    nav_ne_m: FloatArray
    yaw_rad: float
    belief_states: np.ndarray  # int8 crop of CellState
    belief_origin_ne_m: tuple[float, float]
    resolution_m: float
    distance_to_go_m: float
    task: str


@dataclass
class MissionResult:
    """``summary``: JSON-able dict (see the module docstring); ``trajectory_ned_m`` (N, 3) true positions
    (evaluation only); ``nav_trajectory_ned_m`` (N, 3) the vehicle's own estimate; ``grid``: the belief
    at the end; ``planned_paths``: every adopted motion plan (N_i, 2); ``events``: the log records."""

    summary: dict[str, Any]
    trajectory_ned_m: np.ndarray
    nav_trajectory_ned_m: np.ndarray
    times_s: np.ndarray
    grid: OccupancyGrid | None
    planned_paths: list[np.ndarray] = field(default_factory=list)
    events: list[dict[str, Any]] = field(default_factory=list)
    frames: list[Frame] = field(default_factory=list)
    goal: dict[str, Any] | None = None
    run_dir: Path | None = None


def _target(goal: Any, scene: Any) -> tuple[str, FloatArray | None, str | None]:
    """(mode, target_ne_m, problem): mode ``goal`` (every task can be flown; ``target_ne_m`` is the last
    place a task leads to, None when no task moves the vehicle to a place) or ``none`` (``problem`` says
    why not). Positions come from the scene summary."""
    last: FloatArray | None = None
    for i, t in enumerate(goal.tasks):
        a = t.action
        if a == "transit_canyon":
            region = scene.region(t.region_id) or (scene.canyons()[0] if scene.canyons() else None)
            if region is None or region.exit_ned_m is None:
                return "none", None, "the scene has no canyon exit to go to"
            last = np.asarray(region.exit_ned_m, dtype=float)[:2]
        elif a == "go_to_position":
            last = np.asarray(t.position_ned_m, dtype=float)[:2]
        elif a == "return_home":
            last = np.asarray(scene.position_ned_m, dtype=float)[:2]
        elif a in ("go_to_landmark", "inspect_object", "circle", "take_photo") and getattr(t, "landmark_id", None):
            lm = scene.landmark(t.landmark_id)
            if lm is None:
                return "none", None, f"unknown landmark {t.landmark_id!r} (task {i + 1})"
            last = np.asarray(lm.position_ned_m, dtype=float)[:2]
        elif a == "survey_area" and t.target_id is not None:
            if scene.landmark(t.target_id) is None and scene.region(t.target_id) is None:
                return "none", None, f"unknown survey target {t.target_id!r} (task {i + 1})"
    return "goal", last, None


def _start_altitude(obs: Any) -> float | None:
    """The DVL's altitude in the first observation (m), None without bottom lock."""
    if obs is None or "dvl" not in obs:
        return None
    alt = float(np.asarray(obs["dvl"].altitude_m).reshape(-1)[0])
    return alt if alt >= 0 else None


def _beams(ctx: MissionContext, obs: Any) -> tuple[np.ndarray, np.ndarray]:
    """The horizontal range-finder beams as segments (K, 2, 2) in the navigation frame, and hit flags."""
    v = ctx.mapper.horizontal_beams(obs, ctx.nav.position_ned_m, ctx.nav.yaw_rad)
    return v.segments_ne(), v.hit


def _frame(sim: Any, ctx: MissionContext, obs: Any, half_m: float = 120.0) -> Frame:
    g = ctx.mapper.grid
    res = g.spec.resolution_m
    c = g.cell_of(ctx.position_ne_m[None, :])[0]
    k = int(half_m / res)
    nx, ny = g.spec.shape
    i0, i1 = max(c[0] - k, 0), min(c[0] + k, nx)
    j0, j1 = max(c[1] - k, 0), min(c[1] + k, ny)
    states = g.states_in(slice(i0, i1), slice(j0, j1)) if i1 > i0 and j1 > j0 else np.zeros((1, 1), np.int8)
    n0, e0 = g.spec.origin_ne_m
    segs, hit = _beams(ctx, obs)
    depth = np.asarray(obs["depth_camera"].values, dtype=np.float32).copy() if "depth_camera" in obs else np.zeros((1, 1))
    return Frame(
        time_s=ctx.time_s, true_state=sim.vehicle.rigid_body(), depth_m=depth, beams_ne_m=segs, beam_hit=hit,
        nav_ne_m=ctx.position_ne_m, yaw_rad=float(ctx.nav.yaw_rad), belief_states=states,
        belief_origin_ne_m=(n0 + i0 * res, e0 + j0 * res), resolution_m=res,
        distance_to_go_m=ctx.distance_to_go_m(), task=ctx.task,
    )


class Mission:
    """One mission you can step: the form :func:`run_mission` and the web app share.

    ``Mission(cfg)`` builds the simulator and the scene summary; :meth:`interpret` turns a command into a
    goal (call it again with a longer command to answer a clarification); :meth:`begin` sets up the
    belief, the navigation and the pipeline (and opens the run folder); :meth:`step` runs one control
    step and returns False once the mission has ended; :meth:`stop` aborts it for the operator;
    :meth:`finish` evaluates the run against ground truth and returns the :class:`MissionResult`.
    ``log.listeners`` and :meth:`telemetry` are for live displays."""

    def __init__(self, cfg: MissionConfig) -> None:
        from oceanchat.language import scene_from_world
        from oceanchat.motion import warm_up
        from oceanchat.sim.simulator import Simulator

        warm_up()  # compile the planners' kernels now, not inside the planning time
        self.cfg = cfg
        self.wall0 = time.perf_counter()
        self.sim = Simulator(cfg.scenario, cfg.seed, sensors=cfg.sensors)
        self.world = self.sim.world  # evaluation, the scene summary and pictures only
        self.scenario_id = self.sim.spec.id
        self.scene = scene_from_world(self.world, self.sim.params)
        self.log = EventLog(None)
        self.run_dir: Path | None = Path(cfg.run_dir) if cfg.run_dir is not None else None
        self.command = cfg.command
        self.planning_s = 0.0
        self.goal: Any = None
        self.time_limit_s: float = MIN_TIME_LIMIT_S if cfg.max_time_s is None else float(cfg.max_time_s)
        self.goal_json: dict[str, Any] | None = None
        self.interpretation: Any = None
        self.ctx: MissionContext | None = None
        self.pilot: Any = None
        self.result: MissionResult | None = None
        self._outcome: str | None = None
        self._reason: str | None = None
        self._started = False
        self._leg_reached = 0
        self.log.event(0.0, "mission_start", scenario=self.scenario_id, seed=cfg.seed, pipeline=cfg.pipeline,
                       backend=cfg.backend, command=cfg.command)

    # ---------------------------------------------------------------- language
    def interpret(self, command: str | None = None) -> Any:
        """Interpret ``command`` (default: the configured one) into ``self.goal``; returns the
        :class:`~oceanchat.language.InterpretResult`. The time counts as planning time."""
        from oceanchat.language import interpret, make_backend

        if self._started:
            raise ConfigError("mission", "already started: interpret before begin()")
        if command is not None:
            self.command = command
        t0 = time.perf_counter()
        backend = make_backend(self.cfg.backend, replay_path=self.cfg.replay_path)
        ires = interpret(self.command, self.scene, backend)
        self.planning_s += time.perf_counter() - t0
        self.interpretation = ires
        self.goal = ires.goal
        self.goal_json = self.goal.to_json_dict() if self.goal is not None else None
        self.log.plan(0.0, "goal", status=str(ires.status), backend=ires.backend, goal=self.goal_json,
                      latency_s=round(ires.latency_s, 4), command=self.command,
                      backend_used=ires.backend_used, fallback_reason=ires.fallback_reason)
        return ires

    @property
    def base_summary(self) -> dict[str, Any]:
        cfg = self.cfg
        ires = self.interpretation  # which language layer really answered (an LLM may have fallen back)
        return {"pipeline": cfg.pipeline, "scenario": self.scenario_id, "seed": int(cfg.seed),
                "command": self.command, "backend": cfg.backend,
                "backend_used": ires.backend_used if ires is not None else None,
                "fallback_reason": ires.fallback_reason if ires is not None else None}

    def _open_run_dir(self) -> None:
        if self.run_dir is not None:
            self.run_dir.mkdir(parents=True, exist_ok=True)
            self.log.attach(self.run_dir / "events.jsonl")

    def _early(self, outcome: str, reason: str, **extra: Any) -> MissionResult:
        from oceanchat.sim.recording import write_json

        self._open_run_dir()
        self.log.write(0.0, "outcome", outcome, reason=reason)
        self.log.close()
        summary = self.base_summary | {
            "outcome": outcome, "success": False, "planning_time_s": self.planning_s, "sim_time_s": 0.0,
            "mission_time_s": 0.0, "wall_time_s": time.perf_counter() - self.wall0, "path_length_m": 0.0,
            "replans": 0, "collisions": 0, "reason": reason, **extra,
        }
        if self.run_dir:
            write_json(self.run_dir / "summary.json", summary)
        p0 = np.asarray(self.world.start_position_ned_m, float)[None, :]
        self.result = MissionResult(summary, p0, p0.copy(), np.zeros(1), None, goal=self.goal_json,
                                    run_dir=self.run_dir)
        return self.result

    def target(self) -> tuple[str, FloatArray | None, str | None]:
        """(mode, target_ne_m, problem) of the current goal (see :func:`_target`)."""
        if self.goal is None or self.goal.kind.value != "goal":
            return "none", None, "no goal"
        return _target(self.goal, self.scene)

    # ---------------------------------------------------------------- set-up
    def begin(self, run_dir: str | Path | None = None) -> MissionResult | None:
        """Set the mission up to fly the interpreted goal. Returns the (early) result when there is
        nothing to fly (no goal, a clarification, a refusal, no target), else None."""
        from oceanchat.motion import UnicycleModel
        from oceanchat.sim.recording import JsonlWriter

        if self._started:
            raise ConfigError("mission", "begin() was already called")
        if self.interpretation is None:
            self.interpret()
        self._started = True
        if run_dir is not None:
            self.run_dir = Path(run_dir)
        cfg, sim, scene, goal = self.cfg, self.sim, self.scene, self.goal  # no world: what plans sees the scene
        ires = self.interpretation
        if goal is None:
            return self._early("aborted", "the language layer gave no goal: " + "; ".join(ires.errors),
                               goal_kind="none")
        if goal.kind.value != "goal":
            if goal.kind.value == "clarification":
                return self._early("aborted", f"clarification: {goal.question}", goal_kind="clarification",
                                   question=goal.question)
            return self._early("aborted", f"refusal: {goal.reason}", goal_kind="refusal", question=None)
        mode, target, why_not = _target(goal, scene)
        if mode == "none":
            return self._early("infeasible", why_not or "no target", goal_kind="goal")
        fenced = target_in_no_go(goal, scene)
        if fenced is not None:
            return self._early("infeasible", fenced, goal_kind="goal")
        self.time_limit_s = cfg.max_time_s if cfg.max_time_s is not None else mission_time_limit_s(goal, scene)
        model = UnicycleModel.from_vehicle(sim.spec.vehicle.preset)
        steps: list[Any] = []
        if cfg.pipeline == "ltm":
            from oceanchat.tasks.missions import plan_goal

            t_plan = time.perf_counter()
            swath = SurveySwath()
            alt0 = _start_altitude(sim.observation)
            mplan = plan_goal(goal, scene, leg_m=(cfg.executive or ExecutiveConfig()).leg_m,
                              lanes_for=lambda t: GoalPilot.lanes_at(t, alt0, swath))
            self.planning_s += time.perf_counter() - t_plan
            if not mplan.found:
                return self._early("infeasible", f"the task planner found no plan ({mplan.result.status})",
                                   goal_kind="goal")
            steps = list(mplan.steps)
            self.log.plan(0.0, "task", pipeline="ltm", reason="goal", status=str(mplan.result.status),
                          tasks=[str(c) for c in mplan.problem.tasks], actions=[str(a) for a in mplan.result.plan],
                          plan_time_ms=round(1e3 * mplan.result.time_s, 2))
        elif cfg.pipeline == "lm":
            from oceanchat.tasks.missions import MissionStep

            steps = [MissionStep(i, t, ()) for i, t in enumerate(goal.tasks)]
        self._open_run_dir()

        # ------------------------------------------------------------ the belief and the vehicle's state
        start_ned = np.asarray(scene.position_ned_m, dtype=float)
        from oceanchat.language.goal import said_depth_m

        said = next((d for d in map(said_depth_m, goal.tasks) if d is not None), None)
        if scene.operating_depth_m is None and goal.constraints.max_depth_m is None and said is None:
            return self._early("infeasible", "the scene summary gives no operating depth: say one (e.g. 'at 30 m')",
                               goal_kind="goal")
        # the scene's operating depth, else the first depth the operator said for a task, else the limit
        depth_m = float(scene.operating_depth_m if scene.operating_depth_m is not None
                        else said if said is not None else goal.constraints.max_depth_m)
        if goal.constraints.max_depth_m is not None:
            depth_m = min(depth_m, float(goal.constraints.max_depth_m))
        if goal.constraints.min_depth_m is not None:
            depth_m = max(depth_m, float(goal.constraints.min_depth_m))
        corners = [start_ned[:2]] + ([target] if target is not None else []) + [
            np.asarray(lm.position_ned_m, float)[:2] for lm in scene.landmarks]
        for reg in scene.canyons():
            for p in (reg.entry_ned_m, reg.exit_ned_m):
                if p is not None:
                    corners.append(np.asarray(p, float)[:2])
        pts = np.asarray(corners)
        spec = BeliefMapper.area_spec(pts.min(axis=0), pts.max(axis=0), margin_m=300.0, resolution_m=2.0)
        area = scene.operating_area_ne_m
        if area is not None:
            # the belief covers the whole operating area too (a route may go where the box around the
            # known points does not); the grid is unchanged when the area lies inside that box
            n0, n1, e0, e1 = spec.extent_ne_m
            if area[0] < n0 or area[1] > n1 or area[2] < e0 or area[3] > e1:
                res = spec.resolution_m
                n0 = n0 - res * math.ceil(max(n0 - area[0], 0.0) / res)
                e0 = e0 - res * math.ceil(max(e0 - area[2], 0.0) / res)
                spec = GridSpec.covering(n0, max(n1, area[1]), e0, max(e1, area[3]), res)
        mapper = BeliefMapper(spec, depth_m,
                              sensor_config=cfg.sensors if cfg.sensors is not None else sim.spec.sensors,
                              self_free_radius_m=8.0)
        specs = {name: s.spec for name, s in sim.sensors.sensors.items()}  # the suite the simulator parsed
        sheet = NavDatasheet.from_specs(specs)
        datasheet = sheet.drift_fraction
        has_gps = any(getattr(x, "type", "") == "GPSSensor" for x in specs.values())
        # a minimum depth the operator said ("staying between 10 and 30 m deep") rules out surfacing for GPS
        # fixes unless aided navigation was asked for by name (then the evaluator reports the broken limit)
        no_surfacing = goal.constraints.min_depth_m is not None and goal.constraints.min_depth_m > 0.5
        aided = cfg.navigation == "aided" or (cfg.navigation == "auto" and has_gps and not no_surfacing
                                               and datasheet > FLOOR_DRIFT_FRACTION)
        self.navigation_mode = "aided" if aided else "dead-reckoning"
        if aided and cfg.max_time_s is None:  # the fitted limit counts the fixes aided navigation will take
            self.time_limit_s = mission_time_limit_s(goal, scene, fix_drift_fraction=datasheet)
        nav = DeadReckoning(start_ned, float(scene.heading_rad), datasheet=sheet, calibrate=aided, tilt=sheet.modelled)
        current = CurrentEstimate()
        ext = spec.extent_ne_m
        if scene.operating_area_ne_m is not None:
            fence_inset_m = 10.0
            mapper.set_fence(scene.operating_area_ne_m, inset_m=fence_inset_m)
            a = scene.operating_area_ne_m
            ext = (max(ext[0], a[0]), min(ext[1], a[1]), max(ext[2], a[2]), min(ext[3], a[3]))
        keep_out = no_go_discs_ne_m(goal.constraints, scene)
        if keep_out:
            mapper.set_keep_out(keep_out)
            self.log.decision(0.0, "keep_out", discs_ne_m=[[round(x, 1) for x in d] for d in keep_out])
        safety = SafetyEnvelope(
            max_depth_m=min(float(scene.envelope.depth_rating_m) - 5.0,
                            float(goal.constraints.max_depth_m or 1e9) + 5.0),
            geofence_ne_m=ext,
        )
        # A vehicle deployed at or below the envelope's depth limit (the operator said "keeping above 40 m" at
        # 45 m) rises into it first: until it is a metre inside, it may be as deep as it started (and a metre for
        # the depth control), never deeper; from then on the limit holds
        self._start_depth_allowance_m: float | None = None
        if start_ned[2] + 1.0 > safety.max_depth_m:
            self._start_depth_allowance_m = float(start_ned[2]) + 1.0
            self.log.decision(0.0, "rise_into_depth_limit", start_depth_m=round(float(start_ned[2]), 2),
                              max_depth_m=round(safety.max_depth_m, 2), operating_depth_m=round(depth_m, 2))
        speed = float(goal.constraints.speed_m_s or sim.params.cruise_speed_m_s)
        speed = min(speed, float(sim.params.max_speed_m_s))
        ctx = MissionContext(nav=nav, mapper=mapper, current=current, log=self.log, goal_ne_m=target,
                             operating_depth_m=depth_m, speed_m_s=speed, safety=safety, aided_navigation=aided)
        self.log.decision(0.0, "navigation", mode=self.navigation_mode, asked=cfg.navigation,
                          datasheet_drift_fraction=round(datasheet, 5), gps=has_gps,
                          **({"no_surfacing": f"min_depth_m {goal.constraints.min_depth_m:g}"} if no_surfacing else {}))
        ctx.planning_time_s = self.planning_s
        obs = sim.observation
        ctx.observation = obs
        nav.update(obs, current)
        mapper.update(obs, nav.pose())

        self.guarded = cfg.pipeline != "llm"
        if not REGISTRY[cfg.pipeline].closed_loop:
            ctx.tasks = [TaskRecord(i, t.action, target_of(t)) for i, t in enumerate(goal.tasks)]

        def open_loop() -> list[Any]:
            t1 = time.perf_counter()
            areas: dict[int, dict[str, Any]] = {}
            actions = compose_open_loop(goal, scene, depth_m, model.min_turn_radius_m, areas)
            assert ctx is not None
            ctx.planning_time_s += time.perf_counter() - t1
            for k, area in areas.items():
                ctx.tasks[k].evidence["area"] = area
            return actions

        pilot = build_pilot(cfg.pipeline, model=model, cfg=cfg.executive, goal=goal, scene=scene, steps=steps,
                            open_loop=open_loop)
        pilot.start(ctx)
        self.ctx, self.pilot, self.target_ne_m = ctx, pilot, target
        self.photo_records: list[Any] = []

        # ------------------------------------------------------------ the record of the run
        self._traj_w = JsonlWriter(self.run_dir / "trajectory.jsonl") if self.run_dir else None
        self.true_traj = [sim.vehicle.eta[:3].copy()]
        self.nav_traj = [nav.position_ned_m.copy()]
        self.times = [0.0]
        # the true speed through the water at each step, kept only when the operator said a speed (it is judged)
        self.true_speed_m_s: list[float] | None = [] if goal.constraints.speed_m_s is not None else None
        self.frames: list[Frame] = []
        self.collisions = 0
        self.min_clear = sim.clearance_m()
        self._next_frame_s = 0.0
        self._steps = 0
        self._running = True
        self.task_history: list[str] = []
        self._last_task = ctx.task
        return None

    @property
    def running(self) -> bool:
        return self._started and self.result is None and getattr(self, "_running", False)

    # ---------------------------------------------------------------- the closed loop
    def step(self) -> bool:
        """One control step (pilot, safety envelope, simulator, estimators). False once it has ended."""
        from oceanchat.sim.events import SimEventKind

        if not self.running:
            return False
        ctx, cfg, sim, pilot = self.ctx, self.cfg, self.sim, self.pilot
        assert ctx is not None
        nav, safety = ctx.nav, ctx.safety
        obs = ctx.observation
        if cfg.record_frames and ctx.time_s >= self._next_frame_s and len(self.frames) < cfg.max_frames:
            self.frames.append(_frame(sim, ctx, obs))
            self._next_frame_s += cfg.frame_period_s
        if ctx.time_s >= self.time_limit_s:
            given = "" if cfg.max_time_s is not None else " (fitted to the goal; set another with --max-time)"
            self._end("timeout", f"simulated time limit {self.time_limit_s:g} s reached{given}")
            self.log.event(ctx.time_s, "timeout", max_time_s=self.time_limit_s)
            return False
        sp = pilot.step(ctx)
        if ctx.photo_requests:
            self._service_photos(ctx)
        if ctx.task != self._last_task:
            self.task_history.append(self._last_task)
            self._last_task = ctx.task
        if ctx.done or sp is None:
            self._end(None, None)
            return False
        if self.guarded:
            p = nav.position_ned_m
            n0, n1, e0, e1 = safety.geofence_ne_m
            bad = None
            if not (n0 <= p[0] <= n1 and e0 <= p[1] <= e1):
                bad = "geofence"
            elif self._past_depth_limit(float(p[2]), safety.max_depth_m):
                bad = "max_depth"
            elif math.isfinite(nav.altitude_m) and nav.altitude_m < safety.min_altitude_m:
                bad = "min_altitude"
            if bad is not None:
                self.log.event(ctx.time_s, f"safety_{bad}", position_ned_m=p, altitude_m=nav.altitude_m)
                self.log.decision(ctx.time_s, "abort_and_surface")
                ctx.finish("aborted", f"safety envelope: {bad}")
                self._end(None, None)
                return False
        r = sim.step(sp)
        self._steps += 1
        ctx.time_s = float(r.time_s)
        obs = r.observation
        ctx.observation = obs
        nav.update(obs, ctx.current)
        ctx.mapper.update(obs, nav.pose())
        pos = sim.vehicle.eta[:3].copy()
        self.true_traj.append(pos)
        self.nav_traj.append(nav.position_ned_m.copy())
        self.times.append(ctx.time_s)
        if self.true_speed_m_s is not None:
            self.true_speed_m_s.append(self._speed_through_water_m_s())
        clear = sim.clearance_m()
        self.min_clear = min(self.min_clear, clear)
        if self._traj_w is not None and self._steps % 10 == 0:
            self._traj_w.write({"time_s": ctx.time_s, "position_ned_m": pos, "nav_position_ned_m": nav.position_ned_m,
                                "yaw_rad": float(sim.vehicle.eta[5]), "nav_yaw_rad": nav.yaw_rad,
                                "clearance_m": clear, "task": ctx.task})
        for e in r.events:
            self.log.event(ctx.time_s, "sim_" + str(e.kind), message=e.message, data=e.data)
            if e.kind is SimEventKind.COLLISION:
                self.collisions += 1
        if r.terminated:
            kinds = [str(e.kind) for e in r.events]
            self._end("collision" if self.collisions else "aborted",
                      f"simulator ended the episode: {', '.join(kinds) or 'terminated'}")
            return False
        return True

    def _speed_through_water_m_s(self) -> float:
        """The vehicle's true speed through the water (m/s): its velocity over ground less the true current."""
        v = self.sim.vehicle
        over_ground = rotation_body_to_ned(*(float(x) for x in v.eta[3:6])) @ v.nu[:3]
        return float(np.linalg.norm(over_ground - self.sim.current_at_vehicle()))

    def _verify(self, ctx: MissionContext, true_ned_m: np.ndarray, times_s: np.ndarray) -> list[dict[str, Any]]:
        """Every goal task's claim (``ctx.tasks``) checked against truth (:mod:`oceanchat.harness.verify`)."""
        from oceanchat.harness.verify import verify_tasks

        records = [r.to_json() for r in ctx.tasks]
        return verify_tasks(self.world, self.goal, records, self.photo_records, true_ned_m, times_s,
                            run_dir=self.run_dir, arrival_m=self.cfg.success_radius_m)

    def _service_photos(self, ctx: MissionContext) -> None:
        """Take the photos the executive asked for, from the true pose (the payload is real), and
        acknowledge each with its file name."""
        from oceanchat.harness.photos import take_photo

        for req in ctx.photo_requests:
            k = len(self.photo_records)
            rec, _ = take_photo(self.sim, req, ctx.nav.position_ned_m, ctx.nav.yaw_rad, self.run_dir, k,
                                rng=np.random.default_rng([self.cfg.seed, 7, k]))
            self.photo_records.append(rec)
            ctx.photos.append(rec.file)
            self.log.event(ctx.time_s, "photo", file=rec.file, target=req.target_id, task_index=req.task_index,
                           pan_deg=round(math.degrees(req.pan_rad), 1), tilt_deg=round(math.degrees(req.tilt_rad), 1))
        ctx.photo_requests.clear()

    def _past_depth_limit(self, depth_m: float, max_depth_m: float) -> bool:
        """The envelope's depth check, once per step: past ``max_depth_m``, except for a vehicle that started
        below it (see ``begin``) and is no deeper than it started; that allowance ends for good once the
        vehicle is a metre inside the limit."""
        allowance = self._start_depth_allowance_m
        if allowance is not None and depth_m <= max_depth_m - 1.0:
            self._start_depth_allowance_m = allowance = None
        return depth_m > max_depth_m and not (allowance is not None and depth_m <= allowance)

    def _end(self, outcome: str | None, reason: str | None) -> None:
        self._running = False
        self._outcome, self._reason = outcome, reason
        if self._traj_w is not None:
            self._traj_w.close()
            self._traj_w = None

    # ---------------------------------------------------------------- live views (web app, displays)
    def pending_tasks(self) -> list[str]:
        """What the pilot still has queued, in words (the HTN actions of ``ltm``, the open-loop
        actions of ``llm``; ``lm`` has one long plan)."""
        from oceanchat.executive.describe import task_label

        p = self.pilot
        queue = getattr(p, "queue", None)
        if queue is not None:
            from oceanchat.executive.describe import leg_index

            _, offset, last = self._leg_offsets()
            first = leg_index(queue[0]) if queue else None
            if first is not None and first < last:
                offset += self._leg_reached  # a new plan, not yet begun
            return [task_label(a, offset) for a in queue]
        actions = getattr(p, "actions", None)
        if actions is not None:
            return [a.label for a in actions]
        return ["reach the goal"] if self.running else []

    def task_key(self) -> tuple[str, int, int, int]:
        """Changes whenever :meth:`task_view` would (cheap: for deciding when to send it)."""
        if self.ctx is None:
            return ("", 0, 0, 0)
        p = self.pilot
        q: Any = getattr(p, "queue", None)
        if q is None:
            q = getattr(p, "actions", ())
        progress = sum(("pending", "active").index(r.status) + 1 if r.status in ("pending", "active") else 3
                       for r in self.ctx.tasks)
        return (self.ctx.task, len(self.task_history), len(q), progress)

    def task_view(self, before: int = 4, after: int = 12) -> dict[str, Any]:
        """The task list around the active task: ``items`` [{label, status}], ``done_count``,
        ``pending_count``."""
        from oceanchat.executive.describe import task_label

        if self.ctx is None:
            return {"items": [], "done_count": 0, "pending_count": 0}
        offsets, current, _ = self._leg_offsets()
        n = len(self.task_history)
        done = [task_label(self.task_history[k], offsets[k]) for k in range(max(0, n - before), n)]
        pending = self.pending_tasks()
        items = [{"label": t, "status": "done"} for t in done]
        finished = self.result is not None or not self.running
        items.append({"label": task_label(self.ctx.task, current), "status": "done" if finished else "active"})
        items += [{"label": t, "status": "pending"} for t in pending[:after]]
        return {"items": items, "done_count": len(self.task_history) + (1 if finished else 0),
                "pending_count": len(pending),
                "goal_tasks": [{"label": f"{r.action}" + (f" {r.target}" if r.target else ""), "status": r.status}
                               for r in self.ctx.tasks]}

    def _leg_offsets(self) -> tuple[list[int], int, int]:
        """Leg numbering across task-level replans: each new HTN plan starts again at ``p0`` where the
        vehicle is, so its legs continue the count of the old plan. Returns the offset of every history
        entry, the offset of the active task, and the place the last numbered task started at."""
        from oceanchat.executive.describe import leg_index, place_reached

        offsets: list[int] = []
        base, first, reached = 0, -1, 0
        for t in [*self.task_history, self.ctx.task if self.ctx is not None else ""]:
            i = leg_index(t)
            if i is not None:
                if i < first:
                    base += reached  # a new plan: its p0 is where the old one had got to
                first, reached = i, int(place_reached(t) or i)
            offsets.append(base)
        self._leg_reached = reached
        return offsets[:-1], offsets[-1], first

    def beams_ne(self) -> np.ndarray:
        """Horizontal range-finder beams of the latest reading in the navigation frame, (K, 5):
        n0, e0, n1, e1, hit (1.0 if the beam hit something within range)."""
        if self.ctx is None or self.ctx.observation is None:
            return np.zeros((0, 5))
        segs, hit = _beams(self.ctx, self.ctx.observation)
        if len(segs) == 0:
            return np.zeros((0, 5))
        return np.column_stack([segs[:, 0, :], segs[:, 1, :], hit.astype(float)])

    def telemetry(self) -> dict[str, Any]:
        """What a live display shows about the vehicle now: the estimate (``position_ned_m``), the truth
        (``true_position_ned_m``, for the display only), attitude, speed, current, task, replans."""
        ctx, sim = self.ctx, self.sim
        true_p = sim.vehicle.eta[:3]
        if ctx is None:
            yaw = float(sim.vehicle.eta[5])
            return {"time_s": 0.0, "position_ned_m": true_p.tolist(), "true_position_ned_m": true_p.tolist(),
                    "yaw_rad": yaw, "heading_deg": math.degrees(yaw) % 360.0, "depth_m": float(true_p[2]),
                    "altitude_m": None, "speed_m_s": 0.0, "current_ne_m_s": [0.0, 0.0],
                    "distance_to_go_m": None, "task": "waiting", "replans": 0}
        nav = ctx.nav
        v = nav.velocity_ne_m_s
        cur = ctx.current.velocity_ne_m_s(nav.position_ned_m[None, :2])[0]
        dist = ctx.distance_to_go_m()
        alt = float(nav.altitude_m)
        return {
            "time_s": float(ctx.time_s),
            "position_ned_m": [float(x) for x in nav.position_ned_m],
            "true_position_ned_m": [float(x) for x in true_p],
            "yaw_rad": float(nav.yaw_rad),
            "heading_deg": math.degrees(float(nav.yaw_rad)) % 360.0,
            "depth_m": float(nav.position_ned_m[2]),
            "altitude_m": alt if math.isfinite(alt) else None,
            "speed_m_s": float(np.hypot(v[0], v[1])),
            "current_ne_m_s": [float(cur[0]), float(cur[1])],
            "distance_to_go_m": dist if math.isfinite(dist) else None,
            "task": ctx.task,
            "replans": int(ctx.replans),
        }

    def stop(self, reason: str = "stopped by the operator") -> None:
        """Abort a running mission (outcome ``aborted`` with ``reason``); :meth:`finish` evaluates it."""
        if self.running:
            assert self.ctx is not None
            self.log.decision(self.ctx.time_s, "operator_stop", reason=reason)
            self._end("aborted", reason)

    # ---------------------------------------------------------------- evaluation (ground truth)
    def finish(self) -> MissionResult:
        """Evaluate the ended (or stopped) mission and write summary.json; idempotent."""
        from oceanchat.sim.recording import write_json

        if self.result is not None:
            return self.result
        if not self._started:
            raise ConfigError("mission", "finish() before begin()")
        if self.running:
            self.stop("finished before the mission ended")
        ctx, sim, world = self.ctx, self.sim, self.world
        assert ctx is not None
        target = self.target_ne_m
        outcome, reason = self._outcome, self._reason
        true_final = sim.vehicle.eta[:3].copy()
        exit_true = world.exit_ned_m
        final_dist = (float(np.hypot(*(true_final[:2] - np.asarray(exit_true)[:2])))
                      if exit_true is not None else math.nan)
        goal_dist = float(np.hypot(*(true_final[:2] - target))) if target is not None else math.nan
        tt = np.asarray(self.true_traj)
        nt = np.asarray(self.nav_traj)
        times = np.asarray(self.times)
        length = float(np.linalg.norm(np.diff(tt[:, :2], axis=0), axis=1).sum()) if len(tt) > 1 else 0.0
        if outcome is not None or ctx.outcome not in (None, "completed", "arrived"):
            ctx.skip_open_tasks(reason or ctx.reason or str(ctx.outcome))
        tasks = self._verify(ctx, tt, times)
        failed = next((k for k, t in enumerate(tasks) if not (t["status"] == "done" and t["verified"])), None)
        from oceanchat.harness.verify import verify_constraints

        speeds = np.asarray(self.true_speed_m_s) if self.true_speed_m_s is not None else None
        constraints = verify_constraints(world, self.goal, tt, true_speed_m_s=speeds)
        broken = next((c for c in constraints if not c["verified"]), None)
        if self.collisions:
            outcome = "collision"
            reason = reason or "the vehicle hit the seabed or a wall"
        elif outcome is None:
            o = ctx.outcome
            if o in ("arrived", "completed") and failed is None and broken is None:
                outcome, reason = "success", None
            elif o in ("arrived", "completed") and failed is None:
                assert broken is not None
                outcome = "constraint_violated"
                reason = f"every task verified, but the operator's limit {broken['constraint']} " \
                         f"({broken['limit']}) was not kept: {broken['verification']}"
            elif o in ("arrived", "completed"):
                assert failed is not None
                t = tasks[failed]
                outcome = "task_failed"
                if t["status"] == "done":
                    reason = f"task {failed + 1} ({t['action']}) was done but not verified: {t.get('verification')}"
                else:
                    reason = f"task {failed + 1} ({t['action']}) {t['status']}: {t['reason']}"
            else:
                outcome, reason = (o or "aborted"), ctx.reason
        nav_err = float(np.hypot(*(nt[-1, :2] - tt[-1, :2])))
        summary = self.base_summary | {
            "outcome": outcome,
            "success": outcome == "success",
            "planning_time_s": float(ctx.planning_time_s),
            "sim_time_s": float(ctx.time_s),
            "mission_time_s": float(ctx.time_s),
            "wall_time_s": time.perf_counter() - self.wall0,
            "path_length_m": length,
            "replans": int(ctx.replans),
            "task_replans": int(ctx.task_replans),
            "plans": int(ctx.plans),
            "collisions": int(self.collisions),
            "reason": reason,
            "question": ctx.question,
            "goal_kind": "goal",
            "final_distance_to_goal_m": goal_dist,
            "final_distance_to_exit_m": final_dist,
            "navigation_error_m": nav_err,
            "navigation_error_pct": 100.0 * nav_err / length if length > 0 else 0.0,
            "max_time_s": self.time_limit_s,
            "navigation_mode": getattr(self, "navigation_mode", None),  # flown; "navigation" is the mode asked
            "navigation": self.cfg.navigation,
            "navigation_fixes": int(ctx.nav.fixes),
            "heading_correction_deg": math.degrees(ctx.nav.heading_correction_rad),
            "speed_scale": float(ctx.nav.speed_scale),
            "min_clearance_m": float(self.min_clear),
            "known_fraction": float(ctx.mapper.grid.known_fraction()),
            "belief_map": {  # the tiled belief grid: what it spans and what it holds in memory
                "shape": list(ctx.mapper.grid.spec.shape), "resolution_m": float(ctx.mapper.grid.spec.resolution_m),
                "tiles": ctx.mapper.grid.allocated_tiles, "allocated_bytes": ctx.mapper.grid.allocated_bytes,
                "dense_bytes": 4 * int(np.prod(ctx.mapper.grid.spec.shape)),
            },
            "tasks": tasks,
            "constraints": constraints,
            "failed_task": failed,
            "photos": [p.file for p in self.photo_records],
            "final_distance_to_start_m": float(np.hypot(*(true_final[:2] - np.asarray(world.start_position_ned_m)[:2]))),
        }
        self.log.write(ctx.time_s, "outcome", str(outcome), reason=reason, success=summary["success"])
        self.log.close()
        self.result = MissionResult(summary, tt, nt, np.asarray(self.times), ctx.mapper.grid, ctx.planned_paths,
                                    self.log.records, self.frames, self.goal_json, self.run_dir)
        if self.run_dir is not None:
            write_json(self.run_dir / "summary.json", summary)
        return self.result


def run_mission(cfg: MissionConfig, progress: Callable[[dict[str, Any]], None] | None = None) -> MissionResult:
    """Run one mission (see the module docstring). ``progress(dict)`` is called about once per second
    of wall time with ``time_s``, ``distance_to_go_m``, ``task``, ``replans``."""
    mission = Mission(cfg)
    mission.interpret()
    early = mission.begin()
    if early is not None:
        return early
    ctx = mission.ctx
    assert ctx is not None
    last_progress = time.perf_counter()
    try:
        while mission.step():
            if progress is not None and time.perf_counter() - last_progress >= 1.0:
                last_progress = time.perf_counter()
                progress({"time_s": ctx.time_s, "distance_to_go_m": ctx.distance_to_go_m(), "task": ctx.task,
                          "replans": ctx.replans, "pipeline": cfg.pipeline})
    finally:
        if mission.running:
            mission.stop("interrupted")
    return mission.finish()
