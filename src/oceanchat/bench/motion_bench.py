"""Benchmark of the A* motion planner (``oceanchat bench motion``), with OMPL's Dubins car side by side.

What it measures, on canyon maps (``canyon-v0`` worlds built by :func:`oceanchat.world.build_world`, or
seeded synthetic corridors):

* **Receding-horizon transit.** The vehicle starts at the canyon entry knowing nothing. Each horizon it
  plans on its belief (cells within ``sensor_radius_m`` of where it has been are known; the rest is
  unknown), executes the first ``execute_m`` metres of the plan, reveals what it passes, and plans again
  until it is within the goal tolerance of the exit. Per-horizon plan time (median / p95), expansions,
  the executed path length and success are recorded for each heuristic (the paper's Euclidean one and the
  Dijkstra one) and unknown-space rule.
* **Optimal reference on the fully known map**: the 8-connected grid geodesic from entry to exit with the
  same safety margin (a near lower bound: it ignores the turning radius), and one A* without horizon.
* **OMPL** (``pip install ompl``): a Dubins-car path (``DubinsStateSpace`` with the same turning radius,
  validity checker on the same clearance map and margin) from entry to exit on the fully known map with
  RRT: time to first solution and path length; and on each horizon problem (same start pose, goal = the
  end of our plan) the time to first solution.

The benchmark reads the true world only to *synthesise beliefs*; the planner sees only the belief grid.
Sensing is idealised as a disc (no occlusion): this measures the planner, not the mapper.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray
from oceanchat.motion.astar import AStarConfig, AStarPlanner, MotionPlanResult
from oceanchat.motion.heuristics import OCTILE_OVER_EUCLID_MAX, DijkstraHeuristic
from oceanchat.motion.primitives import PrimitiveSet
from oceanchat.motion.unicycle import UnicycleModel
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid

NAVIGABLE_CLEARANCE_M = 1.0  # seabed this far below the operating depth still counts as a wall


@dataclass(frozen=True)
class CanyonMap:
    """Ground truth of one benchmark map at the operating depth (bench-side only).

    ``wall`` (nx, ny) bool on ``spec``; ``entry_pose`` (n, e, psi); ``exit_ne_m`` (2,); ``route_ne_m``
    (M, 2) the centreline (used for nothing but plots).
    """

    name: str
    spec: GridSpec
    wall: np.ndarray
    entry_pose: FloatArray
    exit_ne_m: FloatArray
    route_ne_m: FloatArray


def canyon_map_from_world(scenario_id: str, seed: int, resolution_m: float = 2.0) -> CanyonMap:
    """Walls of ``scenario_id``'s world at its operating depth, sampled on a ``resolution_m`` grid: a cell is
    a wall where the seabed is shallower than the operating depth + 1 m (or outside the DEM)."""
    from oceanchat.world.scenario import get_scenario
    from oceanchat.world.world import build_world

    check_range("resolution_m", resolution_m, 0.25, 20.0, "m")
    w = build_world(get_scenario(scenario_id), seed)
    if w.exit_ned_m is None:
        raise ConfigError("scenario", f"{scenario_id} has no canyon exit to plan towards")
    b = w.bathymetry
    n0, n1, e0, e1 = b.bounds
    spec = GridSpec.covering(n0, n1, e0, e1, resolution_m)
    nx, ny = spec.shape
    cn = n0 + (np.arange(nx) + 0.5) * resolution_m
    ce = e0 + (np.arange(ny) + 0.5) * resolution_m
    nn, ee = np.meshgrid(cn, ce, indexing="ij")
    depth = np.asarray(b.seabed_depth_at(nn, ee, outside="nan"), dtype=float)
    wall = ~(depth > w.operating_depth_m + NAVIGABLE_CLEARANCE_M)  # NaN (outside) -> wall
    start = np.array([w.start_position_ned_m[0], w.start_position_ned_m[1], w.start_yaw_rad])
    return CanyonMap(
        f"{scenario_id}#{seed}",
        spec,
        wall,
        start,
        np.asarray(w.exit_ned_m[:2], dtype=float),
        np.asarray(w.route_ned_m[:, :2], dtype=float),
    )


def synthetic_corridor(
    rng: np.random.Generator,
    length_m: float = 600.0,
    min_width_m: float = 60.0,
    max_width_m: float = 120.0,
    n_outcrops: int = 4,
    resolution_m: float = 2.0,
    lead_m: float = 40.0,
) -> CanyonMap:
    """A seeded sinuous corridor running north: centreline east(n) = sum of two sinusoids, width varying
    smoothly in [min_width_m, max_width_m], with ``n_outcrops`` half-discs jutting from the walls (each
    leaves at least ``min_width_m / 2`` of the passage free). Open water ``lead_m`` beyond both ends."""
    check_range("length_m", length_m, 50.0, 1e4, "m")
    check_range("min_width_m", min_width_m, 10.0, 1e3, "m")
    check_range("max_width_m", max_width_m, min_width_m, 1e3, "m")
    amp = 0.6 * max_width_m
    half_span = amp + max_width_m
    spec = GridSpec.covering(-lead_m, length_m + lead_m, -half_span, half_span, resolution_m)
    nx, ny = spec.shape
    cn = spec.origin_ne_m[0] + (np.arange(nx) + 0.5) * resolution_m
    ce = spec.origin_ne_m[1] + (np.arange(ny) + 0.5) * resolution_m
    ph = rng.uniform(0, 2 * np.pi, 3)
    wl = rng.uniform(250.0, 500.0, 2)
    s = np.clip(cn / length_m, 0.0, 1.0)
    taper = np.sin(np.pi * s)  # centreline starts and ends at east = 0
    centre = (
        taper
        * amp
        * (0.7 * np.sin(2 * np.pi * cn / wl[0] + ph[0]) + 0.3 * np.sin(2 * np.pi * cn / wl[1] + ph[1]))
    )
    centre -= taper * amp * (0.7 * np.sin(ph[0]) + 0.3 * np.sin(ph[1]))
    width = min_width_m + (max_width_m - min_width_m) * 0.5 * (1 + np.sin(2 * np.pi * cn / 300.0 + ph[2]))
    off = ce[None, :] - centre[:, None]
    wall = np.abs(off) > 0.5 * width[:, None]
    inside = (cn >= 0) & (cn <= length_m)
    wall[~inside, :] = False
    for _ in range(int(n_outcrops)):
        k = int(rng.integers(int(0.15 * nx), int(0.85 * nx)))
        side = 1.0 if rng.random() < 0.5 else -1.0
        r = float(rng.uniform(0.15, 0.25)) * width[k]
        c_e = centre[k] + side * 0.5 * width[k]
        d2 = (cn[:, None] - cn[k]) ** 2 + (ce[None, :] - c_e) ** 2
        wall |= (d2 <= r * r) & inside[:, None]
    route = np.column_stack([cn[inside], centre[inside]])
    entry = np.array([-0.5 * lead_m, 0.0, 0.0])
    exit_ne = np.array([length_m + 0.5 * lead_m, 0.0])
    return CanyonMap(f"corridor#{int(rng.integers(1 << 30))}", spec, wall, entry, exit_ne, route)


def _disc(radius_m: float, res: float) -> tuple[np.ndarray, np.ndarray]:
    r = math.ceil(radius_m / res)
    a = np.arange(-r, r + 1)
    ii, jj = np.meshgrid(a, a, indexing="ij")
    keep = (ii * ii + jj * jj) * res * res <= radius_m * radius_m
    return ii[keep], jj[keep]


def reveal(
    seen: np.ndarray, spec: GridSpec, points_ne_m: FloatArray, radius_m: float, every_m: float = 4.0
) -> None:
    """Mark as known (in place) every cell within ``radius_m`` of the polyline ``points_ne_m``."""
    p = np.atleast_2d(points_ne_m)
    if len(p) > 1:
        seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        t = np.arange(0.0, s[-1] + 1e-9, every_m)
        p = np.column_stack([np.interp(t, s, p[:, 0]), np.interp(t, s, p[:, 1])]) if len(t) else p[-1:]
    res = spec.resolution_m
    di, dj = _disc(radius_m, res)
    nx, ny = spec.shape
    cells = np.floor((p - np.asarray(spec.origin_ne_m)) / res).astype(np.int64)
    ii = (cells[:, :1] + di[None, :]).ravel()
    jj = (cells[:, 1:2] + dj[None, :]).ravel()
    ok = (ii >= 0) & (ii < nx) & (jj >= 0) & (jj < ny)
    seen[ii[ok], jj[ok]] = True


def _belief(cmap: CanyonMap, seen: np.ndarray) -> OccupancyGrid:
    return OccupancyGrid.from_arrays(cmap.spec, cmap.wall & seen, seen)


def grid_geodesic_m(cmap: CanyonMap, margin_m: float) -> float:
    """8-connected grid shortest path (m) from entry to exit through cells with clearance >= margin on
    the fully known map (turning radius ignored; within a factor 1.08 of the continuous shortest path)."""
    g = OccupancyGrid.from_arrays(cmap.spec, cmap.wall, np.ones_like(cmap.wall))
    h = DijkstraHeuristic.build(
        g.clearance_m(True) < margin_m,
        cmap.spec.origin_ne_m,
        cmap.spec.resolution_m,
        tuple(cmap.exit_ne_m),
        0.0,
        coarse_cell_m=cmap.spec.resolution_m,
    )
    i, j = np.floor((cmap.entry_pose[:2] - np.asarray(cmap.spec.origin_ne_m)) / h.cell_m).astype(int)
    return float(h.distance_m[i, j])


def _percentile(xs: Sequence[float], q: float) -> float:
    return float(np.percentile(np.asarray(xs, dtype=float), q)) if xs else math.nan


def receding_horizon_run(
    cmap: CanyonMap,
    planner: AStarPlanner,
    sensor_radius_m: float,
    execute_m: float,
    max_horizons: int = 400,
    ompl_model: UnicycleModel | None = None,
    ompl_time_s: float = 1.0,
) -> dict[str, Any]:
    """Transit ``cmap`` from entry to exit in receding horizons (see the module docstring)."""
    cfg = planner.config
    seen = np.zeros(cmap.spec.shape, dtype=bool)
    pose = cmap.entry_pose.astype(float).copy()
    reveal(seen, cmap.spec, pose[None, :2], sensor_radius_m)
    times: list[float] = []
    expansions: list[int] = []
    clearance_times: list[float] = []
    ompl_times: list[float] = []
    ompl_fail = 0
    statuses: dict[str, int] = {}
    travelled = 0.0
    path = [pose[None, :2].copy()]
    outcome = "max_horizons"
    for _ in range(max_horizons):
        if np.hypot(*(pose[:2] - cmap.exit_ne_m)) <= cfg.goal_tolerance_m:
            outcome = "reached_goal"
            break
        grid = _belief(cmap, seen)
        tc = time.perf_counter()
        grid.clearance_m(cfg.unknown_is_obstacle)  # the map's own cached EDT, shared by all its users
        clearance_times.append(time.perf_counter() - tc)
        r = planner.plan(grid, pose, cmap.exit_ne_m)
        times.append(r.time_s)
        expansions.append(r.expansions)
        statuses[r.status.value] = statuses.get(r.status.value, 0) + 1
        if not r.primitives:
            outcome = f"stuck:{r.status.value}"
            break
        if not grid.is_path_clear(r.swept_path_ne_m, cfg.margin_m, cfg.unknown_is_obstacle):
            outcome = "planner_returned_colliding_path"  # must never happen
            break
        if ompl_model is not None:
            t_o = ompl_first_solution(grid, cfg, ompl_model, pose, r.poses[-1], ompl_time_s)
            if t_o.get("solved"):
                ompl_times.append(float(t_o["time_s"]))
            else:
                ompl_fail += 1
        # execute the first execute_m metres (at least one primitive)
        done = 0.0
        k = 0
        while k < len(r.primitive_indices) and done < execute_m:
            done += planner.primitives[r.primitive_indices[k]].length_m
            k += 1
        n_pts = 1 + sum(planner.primitives[i].samples_body.shape[0] for i in r.primitive_indices[:k])
        executed = r.swept_path_ne_m[:n_pts]
        reveal(seen, cmap.spec, executed, sensor_radius_m)
        path.append(executed[1:])
        travelled += done
        pose = r.poses[k].copy()
        if not _belief(cmap, np.ones_like(seen)).is_path_clear(executed, 0.0, True):
            outcome = "collided_with_true_wall"
            break
    else:
        if np.hypot(*(pose[:2] - cmap.exit_ne_m)) <= cfg.goal_tolerance_m:
            outcome = "reached_goal"
    out: dict[str, Any] = {
        "outcome": outcome,
        "horizons": len(times),
        "plan_time_ms_median": 1e3 * statistics.median(times) if times else math.nan,
        "plan_time_ms_p95": 1e3 * _percentile(times, 95),
        "plan_time_ms_max": 1e3 * max(times) if times else math.nan,
        "map_clearance_ms_median": 1e3 * statistics.median(clearance_times) if clearance_times else math.nan,
        "expansions_median": float(statistics.median(expansions)) if expansions else math.nan,
        "expansions_p95": _percentile([float(x) for x in expansions], 95),
        "statuses": statuses,
        "travelled_m": travelled,
        "path_ne_m": np.concatenate(path, axis=0),
    }
    if ompl_model is not None:
        out["ompl_horizon_first_solution_ms_median"] = (
            1e3 * statistics.median(ompl_times) if ompl_times else math.nan
        )
        out["ompl_horizon_first_solution_ms_p95"] = 1e3 * _percentile(ompl_times, 95)
        out["ompl_horizon_failures"] = ompl_fail
    return out


# ------------------------------------------------------------------------------------------- OMPL
def ompl_available() -> tuple[bool, str]:
    try:
        from ompl import base as ob  # noqa: F401
        from ompl import geometric as og  # noqa: F401
    except Exception as exc:  # pragma: no cover - depends on the environment
        return False, f"{type(exc).__name__}: {exc}"
    return True, ""


def _ompl_setup(grid: OccupancyGrid, cfg: AStarConfig, model: UnicycleModel) -> tuple[Any, Any, Any]:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    clearance = grid.clearance_m(cfg.unknown_is_obstacle)
    spec = grid.spec
    n0, e0 = spec.origin_ne_m
    res = spec.resolution_m
    nx, ny = spec.shape
    space = ob.DubinsStateSpace(model.min_turn_radius_m)
    b = ob.RealVectorBounds(2)
    b.setLow(0, n0)
    b.setHigh(0, n0 + nx * res)
    b.setLow(1, e0)
    b.setHigh(1, e0 + ny * res)
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    margin = cfg.margin_m

    def valid(s: Any) -> bool:
        i = math.floor((s.getX() - n0) / res)
        j = math.floor((s.getY() - e0) / res)
        return bool(0 <= i < nx and 0 <= j < ny and clearance[i, j] >= margin)

    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(min(1.0, 0.5 * res) / space.getMaximumExtent())
    return ss, space, si


def ompl_first_solution(
    grid: OccupancyGrid,
    cfg: AStarConfig,
    model: UnicycleModel,
    start_pose: FloatArray,
    goal_pose: FloatArray,
    time_limit_s: float = 5.0,
    goal_tolerance_m: float | None = None,
) -> dict[str, Any]:
    """OMPL RRT on a Dubins car (radius = ``model.min_turn_radius_m``) from ``start_pose`` to ``goal_pose``
    (n, e, psi) on ``grid`` with the planner's margin: time to first exact solution and its length."""
    ok, why = ompl_available()
    if not ok:
        return {"available": False, "error": why}
    from ompl import geometric as og

    ss, space, si = _ompl_setup(grid, cfg, model)
    st = space.allocState()
    st.setX(float(start_pose[0]))
    st.setY(float(start_pose[1]))
    st.setYaw(float(start_pose[2]))
    gl = space.allocState()
    gl.setX(float(goal_pose[0]))
    gl.setY(float(goal_pose[1]))
    gl.setYaw(float(goal_pose[2]))
    tol = cfg.goal_tolerance_m if goal_tolerance_m is None else goal_tolerance_m
    ss.setStartAndGoalStates(st, gl, float(tol))
    ss.setPlanner(og.RRT(si))
    t0 = time.perf_counter()
    ss.solve(float(time_limit_s))
    dt = time.perf_counter() - t0
    exact = bool(ss.haveExactSolutionPath())
    length = float(ss.getSolutionPath().length()) if exact else math.nan
    return {"available": True, "solved": exact, "time_s": dt, "path_length_m": length}


def run_motion_bench(
    scenario: str = "canyon-v0",
    seeds: Sequence[int] = (0, 1, 2),
    synthetic: int = 0,
    preset: str = "ecomapper",
    resolution_m: float = 2.0,
    horizon_m: float = 80.0,
    execute_m: float = 30.0,
    sensor_radius_m: float = 60.0,
    margin_m: float = 4.0,
    heuristics: Sequence[str] = ("euclidean", "dijkstra"),
    modes: Sequence[str] = ("pessimistic", "optimistic"),
    reference: bool = True,
    ompl: bool = True,
    ompl_time_s: float = 5.0,
    ompl_per_horizon: bool = True,
) -> dict[str, Any]:
    """Run the motion benchmark and return a JSON-able dict (see the module docstring).

    ``seeds``: worlds of ``scenario``; ``synthetic``: how many seeded synthetic corridors to add
    (seeds 0..synthetic-1). ``modes``: ``pessimistic`` (unknown = obstacle, the paper) and/or
    ``optimistic``. Targets: per-horizon plan time median <= 20 ms and p95 <= 100 ms.
    """
    for m in modes:
        if m not in ("pessimistic", "optimistic"):
            raise ConfigError("modes", f"unknown mode {m!r}; known: pessimistic, optimistic")
    model = UnicycleModel.from_vehicle(preset)
    prims = PrimitiveSet.from_model(model)
    maps: list[CanyonMap] = []
    for s in seeds:
        maps.append(canyon_map_from_world(scenario, int(s), resolution_m))
    for s in range(int(synthetic)):
        maps.append(synthetic_corridor(np.random.default_rng(s), resolution_m=resolution_m))
    ok_ompl, why = ompl_available() if ompl else (False, "disabled")
    out: dict[str, Any] = {
        "model": {
            "preset": preset,
            "speed_m_s": model.speed_m_s,
            "min_turn_radius_m": model.min_turn_radius_m,
        },
        "primitives": [list(p.as_tuple()) for p in prims],
        "settings": {
            "resolution_m": resolution_m,
            "horizon_m": horizon_m,
            "execute_m": execute_m,
            "sensor_radius_m": sensor_radius_m,
            "margin_m": margin_m,
        },
        "ompl": {"available": ok_ompl, "error": why},
        "maps": [],
    }
    all_times: dict[str, list[float]] = {}
    for cmap in maps:
        entry: dict[str, Any] = {"name": cmap.name, "shape": list(cmap.spec.shape)}
        geo = grid_geodesic_m(cmap, margin_m)
        entry["grid_geodesic_m"] = geo
        entry["geodesic_lower_bound_m"] = geo / OCTILE_OVER_EUCLID_MAX
        runs: dict[str, Any] = {}
        for mode in modes:
            for h in heuristics:
                cfg = AStarConfig(
                    horizon_m=horizon_m,
                    margin_m=margin_m,
                    heuristic=h,
                    unknown_is_obstacle=(mode == "pessimistic"),
                )
                planner = AStarPlanner(model, prims, cfg)
                use_ompl = ok_ompl and ompl_per_horizon and mode == "pessimistic" and h == heuristics[0]
                rr = receding_horizon_run(
                    cmap,
                    planner,
                    sensor_radius_m,
                    execute_m,
                    ompl_model=model if use_ompl else None,
                    ompl_time_s=min(ompl_time_s, 1.0),
                )
                rr.pop("path_ne_m")
                rr["travelled_over_geodesic"] = rr["travelled_m"] / geo if geo > 0 else math.nan
                runs[f"{mode}/{h}"] = rr
        entry["receding_horizon"] = runs
        full = OccupancyGrid.from_arrays(cmap.spec, cmap.wall, np.ones_like(cmap.wall))
        if reference:
            cfg_ref = AStarConfig(
                horizon_m=1e5,
                margin_m=margin_m,
                heuristic="dijkstra",
                position_resolution_m=5.0,
                heading_resolution_rad=math.radians(15.0),
                dijkstra_cell_m=4.0,
                max_expansions=200_000,
                time_budget_s=60.0,
            )
            ref: MotionPlanResult = AStarPlanner(model, prims, cfg_ref).plan(
                full, cmap.entry_pose, cmap.exit_ne_m
            )
            entry["astar_full_map"] = {
                "status": ref.status.value,
                "reached_goal": ref.reached_goal,
                "path_length_m": ref.path_length_m,
                "expansions": ref.expansions,
                "time_s": ref.time_s,
            }
        if ok_ompl:
            exit_pose = np.array([cmap.exit_ne_m[0], cmap.exit_ne_m[1], 0.0])
            res_o = ompl_first_solution(
                full,
                AStarConfig(margin_m=margin_m),
                model,
                cmap.entry_pose,
                exit_pose,
                ompl_time_s,
                goal_tolerance_m=10.0,
            )
            entry["ompl_full_map"] = res_o
        out["maps"].append(entry)
        for k, rr in runs.items():
            all_times.setdefault(k, [])
            all_times[k].append(rr["plan_time_ms_median"])
    out["summary"] = _summary(out["maps"])
    return out


def _summary(maps: list[dict[str, Any]]) -> dict[str, Any]:
    keys = sorted({k for m in maps for k in m["receding_horizon"]})
    s: dict[str, Any] = {}
    for k in keys:
        rs = [m["receding_horizon"][k] for m in maps if k in m["receding_horizon"]]
        s[k] = {
            "reached_goal": sum(r["outcome"] == "reached_goal" for r in rs),
            "maps": len(rs),
            "plan_time_ms_median_of_maps": float(np.median([r["plan_time_ms_median"] for r in rs])),
            "plan_time_ms_p95_worst_map": float(np.max([r["plan_time_ms_p95"] for r in rs])),
            "travelled_over_geodesic_mean": float(np.mean([r["travelled_over_geodesic"] for r in rs])),
            "expansions_median_of_maps": float(np.median([r["expansions_median"] for r in rs])),
        }
    s["targets"] = {"plan_time_ms_median": 20.0, "plan_time_ms_p95": 100.0}
    return s
