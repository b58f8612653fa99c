"""A* motion planner: soundness (collision-free with margin), optimality against brute force, unknown-space
rules, heuristics, statuses for bad input, budgets, currents and determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.motion import (
    AStarConfig,
    AStarPlanner,
    DijkstraHeuristic,
    EuclideanHeuristic,
    MotionStatus,
    PrimitiveSet,
    UnicycleModel,
)
from oceanchat.motion.primitives import move_forward, turn_left, turn_right
from oceanchat.perception.occupancy import CellState, GridSpec, OccupancyGrid

MODEL = UnicycleModel(1.3, 10.0)
EXACT = {"position_resolution_m": 1e-6, "heading_resolution_rad": 1e-6}


def _random_map(seed: int, size: int = 90, n_blobs: int = 6, unknown_frac: float = 0.0) -> OccupancyGrid:
    rng = np.random.default_rng(seed)
    spec = GridSpec((0.0, 0.0), 1.0, (size, size))
    ii, jj = np.meshgrid(np.arange(size) + 0.5, np.arange(size) + 0.5, indexing="ij")
    occ = np.zeros(spec.shape, bool)
    for _ in range(n_blobs):
        c = rng.uniform(0, size, 2)
        r = rng.uniform(3, 10)
        occ |= (ii - c[0]) ** 2 + (jj - c[1]) ** 2 <= r * r
    known = np.ones(spec.shape, bool)
    if unknown_frac > 0:
        for _ in range(3):
            c = rng.uniform(0, size, 2)
            r = size * unknown_frac
            known &= (ii - c[0]) ** 2 + (jj - c[1]) ** 2 > r * r
    return OccupancyGrid.from_arrays(spec, occ, known)


def _free_point(grid: OccupancyGrid, rng: np.random.Generator, margin: float, pessimistic: bool) -> np.ndarray | None:
    c = grid.clearance_m(pessimistic)
    cand = np.argwhere(c >= margin + 1.0)
    if len(cand) == 0:
        return None
    return grid.center_of(cand[rng.integers(len(cand))][None, :])[0]


def _rollout(planner: AStarPlanner, start: np.ndarray, indices: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    pose = np.asarray(start, float)
    poses = [pose]
    pts = [pose[None, :2]]
    for i in indices:
        p = planner.primitives[i]
        pts.append(p.swept_path_ne(pose))
        pose = p.end_pose(pose)
        poses.append(pose)
    return np.array(poses), np.concatenate(pts)


@given(
    seed=st.integers(0, 10_000),
    pessimistic=st.booleans(),
    heuristic=st.sampled_from(["euclidean", "dijkstra"]),
    horizon=st.floats(15.0, 120.0),
    margin=st.floats(0.0, 4.0),
)
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_every_returned_path_is_collision_free_with_margin(
    seed: int, pessimistic: bool, heuristic: str, horizon: float, margin: float
) -> None:
    grid = _random_map(seed, unknown_frac=0.15)
    rng = np.random.default_rng(seed + 1)
    s = _free_point(grid, rng, margin, pessimistic)
    g = _free_point(grid, rng, 0.0, False)
    assume(s is not None and g is not None)
    assert s is not None and g is not None
    start = np.array([s[0], s[1], rng.uniform(-math.pi, math.pi)])
    prims = PrimitiveSet.from_model(MODEL, [math.radians(30), math.radians(60)], [4.0, 8.0])
    cfg = AStarConfig(
        horizon_m=horizon, margin_m=margin, heuristic=heuristic, unknown_is_obstacle=pessimistic,
        goal_tolerance_m=3.0, max_expansions=3000,
    )
    planner = AStarPlanner(MODEL, prims, cfg)
    r = planner.plan(grid, start, g)
    assert r.status in set(MotionStatus)
    if r.primitives:
        assert grid.is_path_clear(r.swept_path_ne_m, margin, unknown_is_obstacle=pessimistic)
        # what is returned is exactly what the primitives fly from the start
        poses, pts = _rollout(planner, start, r.primitive_indices)
        assert np.allclose(poses[:, :2], r.poses[:, :2])
        assert np.allclose(pts, r.swept_path_ne_m)
        assert r.path_length_m == pytest.approx(sum(prims[i].length_m for i in r.primitive_indices))
    if r.reached_goal:
        assert np.hypot(*(r.poses[-1, :2] - g)) <= cfg.goal_tolerance_m + 1e-9


def _brute_force(
    planner: AStarPlanner, grid: OccupancyGrid, start: np.ndarray, goal: np.ndarray, depth: int
) -> tuple[float, int]:
    """Least g + h over all primitive sequences of at most ``depth`` primitives that end in a terminal
    node (goal region or beyond the horizon), each collision-checked; returns (value, its length)."""
    cfg = planner.config
    h = EuclideanHeuristic((float(goal[0]), float(goal[1])), cfg.goal_tolerance_m)
    best = (math.inf, -1)
    stack = [(np.asarray(start, float), 0.0, 0)]
    while stack:
        pose, g, d = stack.pop()
        if d >= depth:
            continue
        for p in planner.primitives:
            if not grid.is_path_clear(p.swept_path_ne(pose), cfg.margin_m, cfg.unknown_is_obstacle):
                continue
            end = p.end_pose(pose)
            g2 = g + p.length_m + cfg.turn_penalty_m_per_rad * abs(p.delta_heading_rad)
            at_goal = np.hypot(*(end[:2] - goal)) <= cfg.goal_tolerance_m
            beyond = np.hypot(*(end[:2] - start[:2])) > cfg.horizon_m
            if at_goal or beyond:
                v = g2 + h.scalar(end[0], end[1])
                if v < best[0]:
                    best = (v, d + 1)
            else:
                stack.append((end, g2, d + 1))
    return best


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
@pytest.mark.parametrize("horizon", [18.0, 200.0])
def test_astar_is_optimal_against_brute_force_on_tiny_maps(seed: int, horizon: float) -> None:
    rng = np.random.default_rng(seed)
    spec = GridSpec((0.0, 0.0), 1.0, (40, 40))
    occ = np.zeros(spec.shape, bool)
    i0, j0 = rng.integers(14, 22, 2)
    occ[i0 : i0 + 4, j0 - 6 : j0 + 2] = True  # a block between start and goal
    grid = OccupancyGrid.from_arrays(spec, occ, np.ones_like(occ))
    prims = PrimitiveSet(
        (turn_left(math.radians(45), 6.0, 1.0), turn_right(math.radians(45), 6.0, 1.0), move_forward(5.0, 1.0))
    )
    cfg = AStarConfig(horizon_m=horizon, margin_m=1.0, goal_tolerance_m=3.0, turn_penalty_m_per_rad=1.5, **EXACT)
    planner = AStarPlanner(MODEL, prims, cfg)
    start = np.array([5.0, 20.0 + rng.uniform(-3, 3), rng.uniform(-0.3, 0.3)])
    goal = np.array([34.0, 20.0 + rng.uniform(-5, 5)])
    r = planner.plan(grid, start, goal)
    depth = 9
    best, _best_len = _brute_force(planner, grid, start, goal, depth)
    assert r.status is MotionStatus.FOUND
    assert math.isfinite(best)
    assert r.terminal in ("goal", "horizon")
    assert r.value <= best + 1e-9  # A* is never worse than any enumerated sequence
    if len(r.primitives) <= depth:
        assert r.value == pytest.approx(best, abs=1e-9)


def test_pessimistic_avoids_unknown_optimistic_goes_through() -> None:
    spec = GridSpec((0.0, 0.0), 1.0, (120, 80))
    occ = np.zeros(spec.shape, bool)
    known = np.ones(spec.shape, bool)
    known[50:70, 20:60] = False  # an unobserved patch across the direct route
    grid = OccupancyGrid.from_arrays(spec, occ, known)
    prims = PrimitiveSet.from_model(MODEL, [math.radians(30)], [5.0, 10.0])
    start, goal = np.array([10.0, 40.0, 0.0]), np.array([110.0, 40.0])
    res = {}
    for pess in (True, False):
        cfg = AStarConfig(
            horizon_m=500.0, margin_m=2.0, unknown_is_obstacle=pess, goal_tolerance_m=5.0, stop_at_known_edge=False
        )
        res[pess] = AStarPlanner(MODEL, prims, cfg).plan(grid, start, goal)
        assert res[pess].reached_goal
    states = grid.states()
    cells_p = grid.cell_of(res[True].swept_path_ne_m)
    cells_o = grid.cell_of(res[False].swept_path_ne_m)
    assert not np.any(states[cells_p[:, 0], cells_p[:, 1]] == CellState.UNKNOWN)
    assert np.any(states[cells_o[:, 0], cells_o[:, 1]] == CellState.UNKNOWN)
    assert res[False].cost < res[True].cost
    assert grid.is_path_clear(res[True].swept_path_ne_m, 2.0, unknown_is_obstacle=True)
    assert not grid.is_path_clear(res[False].swept_path_ne_m, 2.0, unknown_is_obstacle=True)


def test_pessimistic_plan_stops_at_the_edge_of_knowledge() -> None:
    spec = GridSpec((0.0, 0.0), 1.0, (300, 100))
    ii, jj = np.meshgrid(np.arange(300) + 0.5, np.arange(100) + 0.5, indexing="ij")
    known = (ii - 20) ** 2 + (jj - 50) ** 2 <= 45**2  # seen within 45 m of the vehicle
    grid = OccupancyGrid.from_arrays(spec, np.zeros(spec.shape, bool), known)
    prims = PrimitiveSet.from_model(MODEL, [math.radians(30)], [5.0, 10.0])
    cfg = AStarConfig(horizon_m=200.0, margin_m=2.0)
    r = AStarPlanner(MODEL, prims, cfg).plan(grid, (20.0, 50.0, 0.0), (290.0, 50.0))
    assert r.status is MotionStatus.FOUND and not r.reached_goal
    assert r.terminal == "known_edge"
    assert grid.is_path_clear(r.swept_path_ne_m, 2.0, unknown_is_obstacle=True)
    assert r.poses[-1, 0] > 40.0  # it went towards the goal
    assert r.expansions < 200  # and did not exhaust the known pocket


def test_dijkstra_heuristic_is_admissible_and_more_informed() -> None:
    # a thick wall (a canyon bend) with a gap at one side: the straight line is far too low behind it.
    # (Walls thinner than a coarse Dijkstra cell vanish from the coarse map: still admissible.)
    spec = GridSpec((0.0, 0.0), 1.0, (120, 100))
    occ = np.zeros(spec.shape, bool)
    occ[50:70, 0:85] = True
    grid = OccupancyGrid.from_arrays(spec, occ, np.ones_like(occ))
    prims = PrimitiveSet.from_model(MODEL, [math.radians(30), math.radians(60)], [5.0, 10.0])
    goal = np.array([110.0, 20.0])
    start = np.array([20.0, 20.0, 0.0])
    out = {}
    for h in ("euclidean", "dijkstra"):
        cfg = AStarConfig(horizon_m=1000.0, margin_m=2.0, heuristic=h, goal_tolerance_m=5.0, max_expansions=100_000)
        out[h] = AStarPlanner(MODEL, prims, cfg).plan(grid, start, goal)
        assert out[h].reached_goal
    dij = DijkstraHeuristic.from_grid(grid, goal, 5.0)
    eu = EuclideanHeuristic((110.0, 20.0), 5.0)
    h_start_d = float(dij(start[None, :2])[0])
    h_start_e = float(eu(start[None, :2])[0])
    optimal = min(out["euclidean"].cost, out["dijkstra"].cost)
    assert h_start_e < h_start_d <= optimal  # more informed, still a lower bound
    assert out["dijkstra"].expansions < out["euclidean"].expansions
    assert out["dijkstra"].cost == pytest.approx(out["euclidean"].cost, rel=0.05)


@given(seed=st.integers(0, 10_000))
@settings(max_examples=15, deadline=None)
def test_dijkstra_lower_bound_never_exceeds_optimal_cost(seed: int) -> None:
    grid = _random_map(seed, size=70, n_blobs=5)
    rng = np.random.default_rng(seed)
    s = _free_point(grid, rng, 1.0, True)
    g = _free_point(grid, rng, 0.0, True)
    assume(s is not None and g is not None)
    assert s is not None and g is not None
    start = np.array([s[0], s[1], rng.uniform(-math.pi, math.pi)])
    prims = PrimitiveSet.from_model(MODEL, [math.radians(45)], [3.0, 6.0])
    cfg = AStarConfig(horizon_m=1000.0, margin_m=1.0, goal_tolerance_m=3.0, max_expansions=20_000, time_budget_s=5.0)
    r = AStarPlanner(MODEL, prims, cfg).plan(grid, start, g)
    assume(r.reached_goal)
    for cell in (1.0, 4.0, 8.0):
        h = DijkstraHeuristic.from_grid(grid, g, 3.0, coarse_cell_m=cell)
        # the vehicle's path is a continuous path, so the bound must be below its length
        assert float(h(start[None, :2])[0]) <= r.path_length_m + 1e-9


def test_statuses_and_typed_errors_for_bad_input() -> None:
    spec = GridSpec((0.0, 0.0), 1.0, (50, 50))
    occ = np.zeros(spec.shape, bool)
    occ[20:30, 20:30] = True
    grid = OccupancyGrid.from_arrays(spec, occ, np.ones_like(occ))
    prims = PrimitiveSet.from_model(MODEL, [math.radians(30)], [5.0])
    planner = AStarPlanner(MODEL, prims, AStarConfig(horizon_m=30.0, margin_m=2.0))
    r = planner.plan(grid, (5.0, 5.0, 0.0), (80.0, 5.0))
    assert r.status is MotionStatus.GOAL_OUTSIDE_MAP and "outside the map" in r.message
    with pytest.raises(ConfigError, match="goal_ne_m"):
        r.raise_for_status()
    r = planner.plan(grid, (25.0, 25.0, 0.0), (45.0, 45.0))
    assert r.status is MotionStatus.START_IN_COLLISION and "obstacle" in r.message
    with pytest.raises(ConfigError, match="start_pose"):
        r.raise_for_status()
    r = planner.plan(grid, (-5.0, 5.0, 0.0), (45.0, 45.0))
    assert r.status is MotionStatus.START_IN_COLLISION and "outside the map" in r.message
    r = planner.plan(grid, (21.0, 5.0, 0.0), (45.0, 45.0))  # 1 m from the block: inside the 2 m margin?
    assert r.status is MotionStatus.FOUND or grid.clearance_at(np.array([[21.0, 5.0]]))[0] < 2.0
    with pytest.raises(ConfigError, match="start_pose"):
        planner.plan(grid, (5.0, math.inf, 0.0), (45.0, 45.0))
    with pytest.raises(ConfigError, match="goal_ne_m"):
        planner.plan(grid, (5.0, 5.0, 0.0), (45.0,))
    with pytest.raises(ParameterRangeError, match="horizon_m"):
        AStarConfig(horizon_m=0.0)
    with pytest.raises(ParameterRangeError, match="horizon_m"):
        AStarConfig(horizon_m=-5.0)
    with pytest.raises(ParameterRangeError, match="margin_m"):
        AStarConfig(margin_m=-1.0)
    with pytest.raises(ParameterRangeError, match="max_expansions"):
        AStarConfig(max_expansions=0)
    with pytest.raises(ConfigError, match="heuristic"):
        AStarConfig(heuristic="manhattan")
    with pytest.raises(ConfigError, match="primitives"):
        AStarPlanner(MODEL, PrimitiveSet.from_model(MODEL, [], []))
    with pytest.raises(ConfigError, match="current"):
        planner.plan(grid, (5.0, 5.0, 0.0), (45.0, 45.0), current=3.0)


def test_enclosed_start_has_no_path_and_budgets_stop_the_search() -> None:
    spec = GridSpec((0.0, 0.0), 1.0, (60, 60))
    ii, jj = np.meshgrid(np.arange(60) + 0.5, np.arange(60) + 0.5, indexing="ij")
    d = np.hypot(ii - 30, jj - 30)
    occ = (d > 12) & (d < 16)  # a ring around the start, too tight to turn in
    grid = OccupancyGrid.from_arrays(spec, occ, np.ones_like(occ))
    prims = PrimitiveSet.from_model(UnicycleModel(1.3, 20.0), [math.radians(30)], [5.0])
    cfg = AStarConfig(horizon_m=40.0, margin_m=1.0, min_progress_m=20.0)
    r = AStarPlanner(UnicycleModel(1.3, 20.0), prims, cfg).plan(grid, (30.0, 30.0, 0.0), (55.0, 55.0))
    assert r.status is MotionStatus.NO_PATH_WITHIN_HORIZON
    assert r.primitives == () and not r.reached_goal
    # budgets
    open_grid = OccupancyGrid.from_arrays(spec, np.zeros_like(occ), np.ones_like(occ))
    p2 = PrimitiveSet.from_model(MODEL, [math.radians(30)], [2.0])
    r = AStarPlanner(MODEL, p2, AStarConfig(horizon_m=500.0, max_expansions=5, margin_m=0.0)).plan(
        open_grid, (5.0, 5.0, 0.0), (55.0, 55.0)
    )
    assert r.status is MotionStatus.NODE_BUDGET and r.expansions == 5
    assert r.terminal in ("best_progress", "none")
    r = AStarPlanner(MODEL, p2, AStarConfig(horizon_m=500.0, time_budget_s=1e-6, margin_m=0.0)).plan(
        open_grid, (5.0, 5.0, 0.0), (55.0, 55.0)
    )
    assert r.status is MotionStatus.TIMEOUT


def test_current_costs_extra_distance_and_can_forbid_primitives() -> None:
    spec = GridSpec((0.0, 0.0), 1.0, (200, 60))
    grid = OccupancyGrid.from_arrays(spec, np.zeros(spec.shape, bool), np.ones(spec.shape, bool))
    prims = PrimitiveSet.from_model(MODEL, [math.radians(30)], [10.0])
    cfg = AStarConfig(horizon_m=60.0, margin_m=1.0)
    planner = AStarPlanner(MODEL, prims, cfg)
    start, goal = (10.0, 30.0, 0.0), (190.0, 30.0)
    still = planner.plan(grid, start, goal)

    def head(p: np.ndarray) -> np.ndarray:
        return np.tile([-0.5, 0.0], (len(p), 1))  # 0.5 m/s against the vehicle (flowing south)

    def follow(p: np.ndarray) -> np.ndarray:
        return np.tile([0.5, 0.0], (len(p), 1))

    against = planner.plan(grid, start, goal, current=head)
    along = planner.plan(grid, start, goal, current=follow)
    assert against.cost > still.cost * 1.3  # v / (v - c) = 1.3 / 0.8 for the straight moves
    assert along.cost == pytest.approx(still.cost)  # no credit for a following current (admissibility)

    class Estimate:  # an object with velocity_ne_m_s, like perception.current.CurrentEstimate
        def velocity_ne_m_s(self, p: np.ndarray) -> np.ndarray:
            return head(p)

    assert planner.plan(grid, start, goal, current=Estimate()).cost == pytest.approx(against.cost)

    def cross(p: np.ndarray) -> np.ndarray:
        return np.tile([0.0, 2.0], (len(p), 1))  # faster than the vehicle: nothing is feasible

    r = planner.plan(grid, start, goal, current=cross)
    assert r.primitives == ()


def test_planning_is_deterministic() -> None:
    grid = _random_map(7, unknown_frac=0.1)
    prims = PrimitiveSet.from_model(MODEL)
    for h in ("euclidean", "dijkstra"):
        cfg = AStarConfig(horizon_m=60.0, margin_m=1.0, heuristic=h)
        a = AStarPlanner(MODEL, prims, cfg).plan(grid, (5.0, 5.0, 0.7), (85.0, 85.0))
        b = AStarPlanner(MODEL, prims, cfg).plan(grid, (5.0, 5.0, 0.7), (85.0, 85.0))
        assert a.status == b.status and a.primitives == b.primitives and a.expansions == b.expansions
        assert np.array_equal(a.swept_path_ne_m, b.swept_path_ne_m)
