"""A scripted flight for demonstrating and benchmarking the simulator.

It follows the scenario's ground-truth route with line-of-sight guidance and the vehicle's
autopilots. It reads ground truth on purpose (it is not a planner): the planning pipelines live in
``executive/`` and see only observations.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.sim.events import SimEventKind
from oceanchat.sim.recording import JsonlWriter, write_json
from oceanchat.sim.simulator import Simulator
from oceanchat.vehicle import AutopilotSetpoint, LOSGuidance


@dataclass
class DemoResult:
    outcome: str  # "reached_end", "collision", "time_limit", "left_map", ...
    scenario_id: str
    seed: int
    sim_time_s: float
    wall_time_s: float
    path_length_m: float
    collisions: int
    min_clearance_m: float
    trajectory_ned_m: np.ndarray = field(repr=False)
    events: list[dict[str, Any]] = field(default_factory=list)

    @property
    def success(self) -> bool:
        return self.outcome == "reached_end"

    def summary(self) -> dict[str, Any]:
        return {
            "outcome": self.outcome,
            "success": self.success,
            "scenario": self.scenario_id,
            "seed": self.seed,
            "sim_time_s": round(self.sim_time_s, 3),
            "wall_time_s": round(self.wall_time_s, 3),
            "real_time_factor": round(self.sim_time_s / max(self.wall_time_s, 1e-9), 1),
            "path_length_m": round(self.path_length_m, 2),
            "collisions": self.collisions,
            "min_clearance_m": round(self.min_clearance_m, 3),
            "events": self.events,
        }


def fly_route(
    sim: Simulator,
    *,
    speed_m_s: float | None = None,
    max_time_s: float = 7200.0,
    lookahead_m: float = 30.0,
    run_dir: Path | None = None,
    progress: Callable[[float, float], None] | None = None,
) -> DemoResult:
    """Fly ``sim``'s ground-truth route from the current state; return what happened.

    If ``run_dir`` is given, ``trajectory.jsonl`` and ``events.jsonl`` are appended as the flight
    goes, so an interrupted run keeps what it flew. ``progress(distance_done_m, distance_total_m)``
    is called once per control step.
    """
    world = sim.world
    route = world.route_ned_m
    if route is None or len(route) < 2:
        raise ConfigError("scenario", f"{world.scenario_id} has no route to fly (open-water scenario)")
    check_range("max_time_s", max_time_s, 0.0, None, "s")
    speed = float(speed_m_s if speed_m_s is not None else sim.params.cruise_speed_m_s)
    check_range("speed_m_s", speed, 0.1, sim.params.max_speed_m_s, "m/s")
    waypoints = np.asarray(route, dtype=float).copy()
    waypoints[:, 2] = world.operating_depth_m
    guide = LOSGuidance(waypoints, lookahead_m=lookahead_m, acceptance_radius_m=10.0)
    seg = np.linalg.norm(np.diff(waypoints[:, :2], axis=0), axis=1)
    total_m = float(seg.sum())
    traj_w = JsonlWriter(run_dir / "trajectory.jsonl") if run_dir else None
    ev_w = JsonlWriter(run_dir / "events.jsonl") if run_dir else None
    traj = [sim.vehicle.eta[:3].copy()]
    events: list[dict[str, Any]] = []
    min_clear = sim.clearance_m()
    collisions = 0
    outcome = "time_limit"
    t0 = time.perf_counter()
    try:
        while sim.time_s < max_time_s:
            pos = sim.vehicle.eta[:3]
            heading, depth, done = guide.update(pos)
            if done:
                outcome = "reached_end"
                break
            r = sim.step(AutopilotSetpoint(heading_rad=heading, depth_m=depth, speed_m_s=speed))
            p = sim.vehicle.eta[:3].copy()
            traj.append(p)
            clear = sim.clearance_m()
            min_clear = min(min_clear, clear)
            if traj_w:
                traj_w.write(
                    {
                        "time_s": sim.time_s,
                        "position_ned_m": p,
                        "yaw_rad": float(sim.vehicle.eta[5]),
                        "clearance_m": clear,
                    }
                )
            for e in r.events:
                events.append(e.to_json())
                if ev_w:
                    ev_w.write(e.to_json())
                if e.kind is SimEventKind.COLLISION:
                    collisions += 1
            if progress:
                done_m = total_m - _remaining_along(waypoints, p)
                progress(max(0.0, done_m), total_m)
            if r.terminated:
                kinds = [e.kind for e in r.events]
                outcome = str(kinds[0]) if kinds else "terminated"
                break
    finally:
        if traj_w:
            traj_w.close()
        if ev_w:
            ev_w.close()
    t = np.asarray(traj)
    length = float(np.linalg.norm(np.diff(t, axis=0), axis=1).sum()) if len(t) > 1 else 0.0
    res = DemoResult(
        outcome,
        world.scenario_id,
        sim.seed,
        sim.time_s,
        time.perf_counter() - t0,
        length,
        collisions,
        min_clear,
        t,
        events,
    )
    if run_dir:
        write_json(run_dir / "summary.json", res.summary())
    return res


def _remaining_along(waypoints: np.ndarray, p: np.ndarray) -> float:
    """Distance left along the polyline from the point of it nearest to ``p``."""
    a, b = waypoints[:-1, :2], waypoints[1:, :2]
    ab = b - a
    L = np.linalg.norm(ab, axis=1)
    t = np.clip(np.einsum("ij,ij->i", p[:2] - a, ab) / np.maximum(L**2, 1e-12), 0.0, 1.0)
    proj = a + ab * t[:, None]
    i = int(np.argmin(np.linalg.norm(proj - p[:2], axis=1)))
    return float((1.0 - t[i]) * L[i] + L[i + 1 :].sum())
