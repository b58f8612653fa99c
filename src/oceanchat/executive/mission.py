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
from oceanchat.core.frames import FloatArray
from oceanchat.executive.context import MissionContext, SafetyEnvelope
from oceanchat.executive.log import EventLog
from oceanchat.executive.navigation import DeadReckoning
from oceanchat.executive.pipelines import (
    PIPELINES,
    ExecutiveConfig,
    SequencePilot,
    actions_from_goal_tasks,
    compose_straight_line,
    make_pilot,
)
from oceanchat.perception.current import CurrentEstimate
from oceanchat.perception.mapping import BeliefMapper
from oceanchat.perception.occupancy import OccupancyGrid

BACKENDS: tuple[str, ...] = ("offline", "openai", "replay")
OUTCOMES: tuple[str, ...] = ("success", "collision", "timeout", "aborted", "infeasible")


@dataclass(frozen=True)
class MissionConfig:
    """What to run. ``scenario``: a registered id or a :class:`oceanchat.world.ScenarioSpec`;
    ``pipeline``: one of :data:`PIPELINES`; ``backend``: the language backend; ``max_time_s``: simulated
    time limit (s); ``run_dir``: a folder to write events/trajectory/summary/map (None: nothing written);
    ``record_frames``: keep animation frames (one per ``frame_period_s`` of mission time, at most
    ``max_frames``)."""

    scenario: Any = "canyon-v0"
    seed: int = 0
    pipeline: str = "ltm"
    backend: str = "offline"
    command: str = "navigate through the canyon"
    max_time_s: float = 3600.0
    run_dir: str | Path | None = None
    record_frames: bool = False
    frame_period_s: float = 5.0
    max_frames: int = 200
    success_radius_m: float = 25.0
    sensors: dict[str, Any] | None = None
    executive: ExecutiveConfig | None = None
    replay_path: str | Path | None = None

    def __post_init__(self) -> None:
        if self.pipeline not in PIPELINES:
            raise ConfigError("pipeline", f"got {self.pipeline!r}; allowed {', '.join(PIPELINES)}")
        if self.backend not in BACKENDS:
            raise ConfigError("backend", f"got {self.backend!r}; allowed {', '.join(BACKENDS)}")
        check_range("seed", self.seed, 0, 2**32 - 1)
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
    """(mode, target_ne_m, problem): mode ``goto`` (a target point) or ``sequence`` (explicit manoeuvres)."""
    actions = [t.action for t in goal.tasks]
    end = goal.end_state
    if "transit_canyon" in actions or (end is not None and end.kind == "canyon_exit"):
        rid = next((t.region_id for t in goal.tasks if t.action == "transit_canyon"), None)
        region = scene.region(rid) if rid else None
        region = region or (scene.canyons()[0] if scene.canyons() else None)
        if region is None or region.exit_ned_m is None:
            return "none", None, "the scene has no canyon exit to go to"
        return "goto", np.asarray(region.exit_ned_m, dtype=float)[:2], None
    if end is not None and end.kind == "position" and end.position_ned_m is not None:
        return "goto", np.asarray(end.position_ned_m, dtype=float)[:2], None
    for t in goal.tasks:
        if t.action == "go_to_position":
            return "goto", np.asarray(t.position_ned_m, dtype=float)[:2], None
        if t.action == "go_to_landmark":
            lm = scene.landmark(t.landmark_id)
            if lm is None:
                return "none", None, f"unknown landmark {t.landmark_id!r}"
            return "goto", np.asarray(lm.position_ned_m, dtype=float)[:2], None
    if actions_from_goal_tasks(list(goal.tasks)) is not None:
        return "sequence", None, None
    return "none", None, f"the executive cannot fly the tasks {actions} yet"


def _frame(sim: Any, ctx: MissionContext, obs: Any, half_m: float = 120.0) -> Frame:
    g = ctx.mapper.grid
    res = g.spec.resolution_m
    c = g.cell_of(ctx.position_ne_m[None, :])[0]
    k = int(half_m / res)
    nx, ny = g.spec.shape
    i0, i1 = max(c[0] - k, 0), min(c[0] + k, nx)
    j0, j1 = max(c[1] - k, 0), min(c[1] + k, ny)
    states = g.states()[i0:i1, j0:j1].copy() if i1 > i0 and j1 > j0 else np.zeros((1, 1), np.int8)
    n0, e0 = g.spec.origin_ne_m
    m = ctx.mapper
    segs = np.zeros((0, 2, 2))
    hit = np.zeros(0, bool)
    if m._beam_dirs_body is not None and m._beam_use is not None and m.range_sensor in obs:
        r = obs[m.range_sensor]
        vals = np.asarray(r.values, dtype=float)
        use = m._beam_use
        hit = (np.asarray(r.valid, bool) & (vals >= 0))[use]
        length = np.where(hit, vals[use], np.asarray(r.max_range_m)[use])
        cy, sy = math.cos(ctx.nav.yaw_rad), math.sin(ctx.nav.yaw_rad)
        d = m._beam_dirs_body[use]
        d_ne = np.column_stack([cy * d[:, 0] - sy * d[:, 1], sy * d[:, 0] + cy * d[:, 1]])
        p0 = np.repeat(ctx.position_ne_m[None, :], len(d), axis=0)
        segs = np.stack([p0, p0 + d_ne * length[:, None]], axis=1)
    depth = np.asarray(obs["depth_camera"].values, dtype=np.float32).copy() if "depth_camera" in obs else np.zeros((1, 1))
    return Frame(
        time_s=ctx.time_s, true_state=sim.vehicle.rigid_body(), depth_m=depth, beams_ne_m=segs, beam_hit=hit,
        nav_ne_m=ctx.position_ne_m, yaw_rad=float(ctx.nav.yaw_rad), belief_states=states,
        belief_origin_ne_m=(n0 + i0 * res, e0 + j0 * res), resolution_m=res,
        distance_to_go_m=ctx.distance_to_go_m(), task=ctx.task,
    )


def run_mission(cfg: MissionConfig, progress: Callable[[dict[str, Any]], None] | None = None) -> MissionResult:
    """Run one mission (see the module docstring). ``progress(dict)`` is called about once per second
    of wall time with ``time_s``, ``distance_to_go_m``, ``task``, ``replans``."""
    from oceanchat.language import interpret, make_backend, scene_from_world
    from oceanchat.motion import UnicycleModel
    from oceanchat.sim.events import SimEventKind
    from oceanchat.sim.recording import JsonlWriter, write_json
    from oceanchat.sim.simulator import Simulator

    wall0 = time.perf_counter()
    run_dir = Path(cfg.run_dir) if cfg.run_dir is not None else None
    if run_dir is not None:
        run_dir.mkdir(parents=True, exist_ok=True)
    sim = Simulator(cfg.scenario, cfg.seed, sensors=cfg.sensors)
    world = sim.world  # evaluation and the scene summary only
    scenario_id = sim.spec.id
    log = EventLog(run_dir / "events.jsonl" if run_dir else None)
    scene = scene_from_world(world, sim.params)
    log.event(0.0, "mission_start", scenario=scenario_id, seed=cfg.seed, pipeline=cfg.pipeline,
              backend=cfg.backend, command=cfg.command)
    planning_s = 0.0
    t0 = time.perf_counter()
    backend = make_backend(cfg.backend, replay_path=cfg.replay_path)
    ires = interpret(cfg.command, scene, backend)
    planning_s += time.perf_counter() - t0
    goal = ires.goal
    goal_json = goal.to_json_dict() if goal is not None else None
    log.plan(0.0, "goal", status=str(ires.status), backend=ires.backend, goal=goal_json,
             latency_s=round(ires.latency_s, 4))

    base: dict[str, Any] = {
        "pipeline": cfg.pipeline, "scenario": scenario_id, "seed": int(cfg.seed), "command": cfg.command,
        "backend": cfg.backend,
    }

    def early(outcome: str, reason: str, **extra: Any) -> MissionResult:
        log.write(0.0, "outcome", outcome, reason=reason)
        log.close()
        summary = base | {
            "outcome": outcome, "success": False, "planning_time_s": planning_s, "sim_time_s": 0.0,
            "mission_time_s": 0.0, "wall_time_s": time.perf_counter() - wall0, "path_length_m": 0.0,
            "replans": 0, "collisions": 0, "reason": reason, **extra,
        }
        if run_dir:
            write_json(run_dir / "summary.json", summary)
        p0 = np.asarray(world.start_position_ned_m, float)[None, :]
        return MissionResult(summary, p0, p0.copy(), np.zeros(1), None, goal=goal_json, run_dir=run_dir)

    if goal is None:
        return early("aborted", "the language layer gave no goal: " + "; ".join(ires.errors), goal_kind="none")
    if goal.kind.value != "goal":
        if goal.kind.value == "clarification":
            return early("aborted", f"clarification: {goal.question}", goal_kind="clarification",
                         question=goal.question)
        return early("aborted", f"refusal: {goal.reason}", goal_kind="refusal", question=None)
    mode, target, why_not = _target(goal, scene)
    if mode == "none":
        return early("infeasible", why_not or "no target", goal_kind="goal")

    # ---------------------------------------------------------------- the belief and the vehicle's state
    start_ned = np.asarray(scene.position_ned_m, dtype=float)
    depth_m = float(world.operating_depth_m)
    if goal.constraints.max_depth_m is not None:
        depth_m = min(depth_m, float(goal.constraints.max_depth_m))
    corners = [start_ned[:2]] + ([target] if target is not None else [])
    for reg in scene.canyons():
        for p in (reg.entry_ned_m, reg.exit_ned_m):
            if p is not None:
                corners.append(np.asarray(p, float)[:2])
    pts = np.asarray(corners)
    spec = BeliefMapper.area_spec(pts.min(axis=0), pts.max(axis=0), margin_m=300.0, resolution_m=2.0)
    mapper = BeliefMapper(spec, depth_m, sensor_config=cfg.sensors if cfg.sensors is not None else sim.spec.sensors,
                          self_free_radius_m=8.0)
    nav = DeadReckoning(start_ned, float(scene.heading_rad))
    current = CurrentEstimate()
    ext = spec.extent_ne_m
    safety = SafetyEnvelope(
        max_depth_m=min(float(scene.envelope.depth_rating_m) - 5.0, float(goal.constraints.max_depth_m or 1e9) + 5.0),
        geofence_ne_m=ext,
    )
    speed = float(goal.constraints.speed_m_s or sim.params.cruise_speed_m_s)
    speed = min(speed, float(sim.params.max_speed_m_s))
    ctx = MissionContext(nav=nav, mapper=mapper, current=current, log=log, goal_ne_m=target,
                         operating_depth_m=depth_m, speed_m_s=speed, safety=safety)
    ctx.planning_time_s = planning_s
    obs = sim.observation
    ctx.observation = obs
    nav.update(obs, current)
    mapper.update(obs, nav.pose())

    guarded = cfg.pipeline != "llm"
    if cfg.pipeline == "llm" or mode == "sequence":
        if mode == "sequence":
            actions = actions_from_goal_tasks(list(goal.tasks)) or []
        else:
            assert target is not None
            t1 = time.perf_counter()
            actions = compose_straight_line(start_ned[:2], float(scene.heading_rad), target)
            ctx.planning_time_s += time.perf_counter() - t1
        pilot: Any = SequencePilot(actions, guarded=guarded, name=cfg.pipeline)
    else:
        model = UnicycleModel.from_vehicle(sim.spec.vehicle.preset)
        pilot = make_pilot(cfg.pipeline, model, cfg.executive)
    pilot.start(ctx)

    # ---------------------------------------------------------------- closed loop
    traj_w = JsonlWriter(run_dir / "trajectory.jsonl") if run_dir else None
    true_traj = [sim.vehicle.eta[:3].copy()]
    nav_traj = [nav.position_ned_m.copy()]
    times = [0.0]
    frames: list[Frame] = []
    collisions = 0
    min_clear = sim.clearance_m()
    outcome: str | None = None
    reason: str | None = None
    last_progress = time.perf_counter()
    next_frame_s = 0.0
    steps = 0
    try:
        while True:
            if cfg.record_frames and ctx.time_s >= next_frame_s and len(frames) < cfg.max_frames:
                frames.append(_frame(sim, ctx, obs))
                next_frame_s += cfg.frame_period_s
            if ctx.time_s >= cfg.max_time_s:
                outcome, reason = "timeout", f"simulated time limit {cfg.max_time_s:g} s reached"
                log.event(ctx.time_s, "timeout", max_time_s=cfg.max_time_s)
                break
            sp = pilot.step(ctx)
            if ctx.done or sp is None:
                break
            if guarded:
                p = nav.position_ned_m
                n0, n1, e0, e1 = safety.geofence_ne_m
                bad = None
                if not (n0 <= p[0] <= n1 and e0 <= p[1] <= e1):
                    bad = "geofence"
                elif p[2] > safety.max_depth_m:
                    bad = "max_depth"
                elif math.isfinite(nav.altitude_m) and nav.altitude_m < safety.min_altitude_m:
                    bad = "min_altitude"
                if bad is not None:
                    log.event(ctx.time_s, f"safety_{bad}", position_ned_m=p, altitude_m=nav.altitude_m)
                    log.decision(ctx.time_s, "abort_and_surface")
                    ctx.finish("aborted", f"safety envelope: {bad}")
                    break
            r = sim.step(sp)
            steps += 1
            ctx.time_s = float(r.time_s)
            obs = r.observation
            ctx.observation = obs
            nav.update(obs, current)
            mapper.update(obs, nav.pose())
            pos = sim.vehicle.eta[:3].copy()
            true_traj.append(pos)
            nav_traj.append(nav.position_ned_m.copy())
            times.append(ctx.time_s)
            clear = sim.clearance_m()
            min_clear = min(min_clear, clear)
            if traj_w is not None and steps % 10 == 0:
                traj_w.write({"time_s": ctx.time_s, "position_ned_m": pos, "nav_position_ned_m": nav.position_ned_m,
                              "yaw_rad": float(sim.vehicle.eta[5]), "nav_yaw_rad": nav.yaw_rad,
                              "clearance_m": clear, "task": ctx.task})
            for e in r.events:
                log.event(ctx.time_s, "sim_" + str(e.kind), message=e.message, data=e.data)
                if e.kind is SimEventKind.COLLISION:
                    collisions += 1
            if r.terminated:
                kinds = [str(e.kind) for e in r.events]
                outcome = "collision" if collisions else "aborted"
                reason = f"simulator ended the episode: {', '.join(kinds) or 'terminated'}"
                break
            if progress is not None and time.perf_counter() - last_progress >= 1.0:
                last_progress = time.perf_counter()
                progress({"time_s": ctx.time_s, "distance_to_go_m": ctx.distance_to_go_m(), "task": ctx.task,
                          "replans": ctx.replans, "pipeline": cfg.pipeline})
    finally:
        if traj_w is not None:
            traj_w.close()

    # ---------------------------------------------------------------- evaluation (ground truth)
    true_final = sim.vehicle.eta[:3].copy()
    exit_true = world.exit_ned_m
    final_dist = float(np.hypot(*(true_final[:2] - np.asarray(exit_true)[:2]))) if exit_true is not None else math.nan
    goal_dist = float(np.hypot(*(true_final[:2] - target))) if target is not None else math.nan
    if collisions:
        outcome = "collision"
        reason = reason or "the vehicle hit the seabed or a wall"
    elif outcome is None:
        o = ctx.outcome
        if o == "arrived" or (o == "completed" and target is not None):
            if goal_dist <= cfg.success_radius_m:
                outcome, reason = "success", None
            else:
                outcome = "aborted"
                reason = (f"the {'plan' if o == 'completed' else 'vehicle'} ended {goal_dist:.0f} m from the goal "
                          f"(success radius {cfg.success_radius_m:g} m)")
        elif o == "completed":
            outcome, reason = "success", None
        else:
            outcome, reason = (o or "aborted"), ctx.reason
    tt = np.asarray(true_traj)
    nt = np.asarray(nav_traj)
    length = float(np.linalg.norm(np.diff(tt[:, :2], axis=0), axis=1).sum()) if len(tt) > 1 else 0.0
    summary = base | {
        "outcome": outcome,
        "success": outcome == "success",
        "planning_time_s": float(ctx.planning_time_s),
        "sim_time_s": float(ctx.time_s),
        "mission_time_s": float(ctx.time_s),
        "wall_time_s": time.perf_counter() - wall0,
        "path_length_m": length,
        "replans": int(ctx.replans),
        "task_replans": int(ctx.task_replans),
        "plans": int(ctx.plans),
        "collisions": int(collisions),
        "reason": reason,
        "question": ctx.question,
        "goal_kind": "goal",
        "final_distance_to_goal_m": goal_dist,
        "final_distance_to_exit_m": final_dist,
        "navigation_error_m": float(np.hypot(*(nt[-1, :2] - tt[-1, :2]))),
        "min_clearance_m": float(min_clear),
        "known_fraction": float(mapper.grid.known_fraction()),
    }
    log.write(ctx.time_s, "outcome", str(outcome), reason=reason, success=summary["success"])
    log.close()
    result = MissionResult(summary, tt, nt, np.asarray(times), mapper.grid, ctx.planned_paths, log.records,
                           frames, goal_json, run_dir)
    if run_dir is not None:
        write_json(run_dir / "summary.json", summary)
    return result
