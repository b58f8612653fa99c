"""The compiled search loop (numba) and the Python reference give the same plan, bit for bit: status,
terminal, primitives, poses, cost, expansions and generated nodes, on random maps with unknown space,
both heuristics, both unknown rules, the known-edge rule, the clearance preference and currents."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError
from oceanchat.motion import (
    AStarConfig,
    AStarPlanner,
    MotionPlanResult,
    MotionStatus,
    PrimitiveSet,
    UnicycleModel,
)
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid

from .test_astar import _free_point, _random_map

MODEL = UnicycleModel(1.3, 10.0)


def _swirl(points: np.ndarray) -> np.ndarray:
    """A current that varies in space (a slow vortex round (45, 45) plus a drift), m/s."""
    d = points - 45.0
    r2 = (d**2).sum(axis=1) + 100.0
    return np.column_stack([-d[:, 1] * 30.0 / r2 + 0.15, d[:, 0] * 30.0 / r2 - 0.1])


def _assert_same(a: MotionPlanResult, b: MotionPlanResult) -> None:
    assert a.status is b.status, (a.status, b.status, a.message, b.message)
    assert a.terminal == b.terminal
    assert a.primitives == b.primitives and a.primitive_indices == b.primitive_indices
    assert a.expansions == b.expansions and a.generated == b.generated
    assert a.cost == b.cost and (a.value == b.value or (math.isinf(a.value) and math.isinf(b.value)))
    assert np.array_equal(a.poses, b.poses)
    assert np.array_equal(a.swept_path_ne_m, b.swept_path_ne_m)
    assert a.message == b.message and a.heuristic == b.heuristic


def _both(grid: OccupancyGrid, prims: PrimitiveSet, cfg: AStarConfig, start, goal, current=None):  # type: ignore[no-untyped-def]
    py = AStarPlanner(MODEL, prims, replace(cfg, engine="python")).plan(grid, start, goal, current=current)
    jit = AStarPlanner(MODEL, prims, replace(cfg, engine="compiled")).plan(grid, start, goal, current=current)
    return py, jit


@given(
    seed=st.integers(0, 10_000),
    pessimistic=st.booleans(),
    heuristic=st.sampled_from(["euclidean", "dijkstra"]),
    horizon=st.floats(15.0, 150.0),
    margin=st.floats(0.0, 4.0),
    with_current=st.booleans(),
    preference=st.sampled_from([(0.0, 0.0), (12.0, 0.5), (5.0, 2.0)]),
    psi=st.floats(-math.pi, math.pi),
    resolution=st.sampled_from([(2.0, 15.0), (1.0, 15.0), (5.0, 30.0), (10.0, 15.0)]),
)
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_compiled_and_python_engines_agree(
    seed: int, pessimistic: bool, heuristic: str, horizon: float, margin: float, with_current: bool,
    preference: tuple[float, float], psi: float, resolution: tuple[float, float],
) -> None:
    rng = np.random.default_rng(seed)
    grid = _random_map(seed, unknown_frac=0.12 if pessimistic else 0.08)
    start = _free_point(grid, rng, margin, pessimistic)
    goal = _free_point(grid, rng, 0.0, False)
    if start is None or goal is None:
        return
    prims = PrimitiveSet.from_model(MODEL, [math.radians(a) for a in (15, 30, 45)], [5.0, 10.0, 20.0])
    cfg = AStarConfig(
        horizon_m=horizon, margin_m=margin, heuristic=heuristic, unknown_is_obstacle=pessimistic,
        clearance_preference_m=preference[0], clearance_weight=preference[1],
        position_resolution_m=resolution[0], heading_resolution_rad=math.radians(resolution[1]),
        max_expansions=3_000, time_budget_s=600.0,
    )
    py, jit = _both(grid, prims, cfg, (start[0], start[1], psi), goal, _swirl if with_current else None)
    _assert_same(py, jit)


def test_engines_agree_on_budgets_fallbacks_and_infeasible_currents() -> None:
    grid = _random_map(3, unknown_frac=0.1)
    prims = PrimitiveSet.from_model(MODEL)
    start, goal = (5.0, 5.0, 0.3), (85.0, 85.0)
    for cfg in (
        AStarConfig(horizon_m=500.0, margin_m=0.5, max_expansions=7),  # node budget
        AStarConfig(horizon_m=500.0, margin_m=0.5, heuristic="dijkstra", unknown_is_obstacle=False),
        AStarConfig(horizon_m=40.0, margin_m=1.0, stop_at_known_edge=False),  # best progress or horizon
    ):
        _assert_same(*_both(grid, prims, cfg, start, goal))

    def cross(p: np.ndarray) -> np.ndarray:
        return np.tile([0.0, 2.0], (len(p), 1))  # faster than the vehicle: every primitive infeasible

    py, jit = _both(grid, prims, AStarConfig(horizon_m=60.0, margin_m=0.5), start, goal, cross)
    _assert_same(py, jit)
    assert jit.primitives == ()


def test_compiled_engine_honours_the_time_budget() -> None:
    spec = GridSpec((0.0, 0.0), 1.0, (400, 400))
    grid = OccupancyGrid.from_arrays(spec, np.zeros(spec.shape, bool), np.ones(spec.shape, bool))
    prims = PrimitiveSet.from_model(MODEL, [math.radians(a) for a in (5, 10, 15)], [1.0, 2.0])
    cfg = AStarConfig(horizon_m=5_000.0, margin_m=0.0, time_budget_s=1e-6, engine="compiled",
                      position_resolution_m=1e-6, heading_resolution_rad=1e-6, max_expansions=10**9)
    r = AStarPlanner(MODEL, prims, cfg).plan(grid, (5.0, 5.0, 0.0), (395.0, 395.0))
    assert r.status is MotionStatus.TIMEOUT
    assert "time_budget_s exhausted" in r.message


def test_engine_choice_is_validated_and_custom_heuristics_need_python() -> None:
    with pytest.raises(ConfigError, match="unknown engine"):
        AStarConfig(engine="fortran")
    grid = _random_map(1)

    class Zero:  # a heuristic of one's own (admissible: zero everywhere)
        name = "zero"

        def __call__(self, points: np.ndarray) -> np.ndarray:
            return np.zeros(len(np.atleast_2d(points)))

    prims = PrimitiveSet.from_model(MODEL)
    start, goal = (5.0, 5.0, 0.0), (40.0, 40.0)
    with pytest.raises(ConfigError, match="engine='python'"):
        AStarPlanner(MODEL, prims, AStarConfig(engine="compiled", margin_m=0.0)).plan(
            grid, start, goal, heuristic=Zero()
        )
    auto = AStarPlanner(MODEL, prims, AStarConfig(margin_m=0.0, max_expansions=200)).plan(
        grid, start, goal, heuristic=Zero()
    )
    assert auto.heuristic == "zero" and auto.expansions > 0


def test_warm_up_compiles_what_the_pipelines_plan_with() -> None:
    """After warm_up() the compiled search has the signatures a belief-map plan uses (both heuristics,
    with a current estimate), so a mission's first plan does not compile inside its planning time."""
    from oceanchat.motion import _astar_kernel, warm_up
    from oceanchat.perception.current import CurrentEstimate

    warm_up()
    warm_up()  # once per process
    before = len(_astar_kernel.search.signatures)
    assert before >= 2
    grid = _random_map(11, unknown_frac=0.1)
    est = CurrentEstimate()
    est.add(np.array([10.0, 10.0]), np.array([0.2, -0.1]))
    prims = PrimitiveSet.from_model(MODEL)
    for h in ("euclidean", "dijkstra"):
        AStarPlanner(MODEL, prims, AStarConfig(heuristic=h, margin_m=1.0, max_expansions=100)).plan(
            grid, (5.0, 5.0, 0.0), (80.0, 80.0), current=est
        )
    assert len(_astar_kernel.search.signatures) == before
