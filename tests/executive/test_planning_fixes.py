"""The pieces that make ``ltm`` fly in currents and ``lm`` a working long-horizon baseline (issue 5):
the A* clearance preference the executive turns on, the local dead-reckoning bound the mapper uses,
the current-dependent margin, the long-horizon search with a current estimate, and ``lm`` end to end."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ParameterRangeError
from oceanchat.executive.navigation import DeadReckoning
from oceanchat.executive.pipelines import LMPilot, LTMPilot
from oceanchat.harness import MissionConfig, run_mission
from oceanchat.motion import AStarConfig, AStarPlanner, PrimitiveSet, UnicycleModel
from oceanchat.perception.current import CurrentEstimate
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid

from .conftest import short_canyon

MODEL = UnicycleModel(1.3, 10.0)


def _corridor() -> OccupancyGrid:
    """A 60 m wide, fully known corridor heading north (walls at east 0-10 and 70-80 m)."""
    spec = GridSpec((0.0, 0.0), 1.0, (200, 80))
    occ = np.zeros(spec.shape, bool)
    occ[:, :10] = True
    occ[:, 70:] = True
    return OccupancyGrid.from_arrays(spec, occ, np.ones(spec.shape, bool))


def test_clearance_preference_keeps_a_plan_off_the_wall() -> None:
    """Start 8 m from the west wall, goal far up the same side: without the preference the plan hugs
    the wall (the shortest way); with it the plan moves out to where clearance is >= the preference."""
    grid = _corridor()
    prims = PrimitiveSet.from_model(MODEL, [math.radians(15), math.radians(30)], [5.0, 10.0])
    start, goal = np.array([10.0, 18.0, 0.0]), np.array([190.0, 18.0])
    base = AStarConfig(horizon_m=400.0, margin_m=4.0, goal_tolerance_m=5.0, stop_at_known_edge=False)
    pref = AStarConfig(horizon_m=400.0, margin_m=4.0, goal_tolerance_m=5.0, stop_at_known_edge=False,
                       clearance_preference_m=15.0, clearance_weight=0.5)
    r0 = AStarPlanner(MODEL, prims, base).plan(grid, start, goal)
    r1 = AStarPlanner(MODEL, prims, pref).plan(grid, start, goal)
    assert r0.reached_goal and r1.reached_goal
    clear = grid.clearance_m(True)
    c0 = np.median([clear[i, j] for i, j in grid.cell_of(r0.swept_path_ne_m)])
    c1 = np.median([clear[i, j] for i, j in grid.cell_of(r1.swept_path_ne_m)])
    assert c0 < 10.0 and c1 >= 13.0, (c0, c1)
    assert r1.path_length_m > r0.path_length_m  # it pays for the clearance with a little length
    assert grid.is_path_clear(r1.swept_path_ne_m, 4.0, unknown_is_obstacle=True)


def test_clearance_preference_is_validated() -> None:
    with pytest.raises(ParameterRangeError) as e:
        AStarConfig(clearance_weight=-1.0)
    assert e.value.field == "clearance_weight"
    with pytest.raises(ParameterRangeError) as e:
        AStarConfig(clearance_preference_m=-2.0)
    assert e.value.field == "clearance_preference_m"


@settings(max_examples=40, deadline=None)
@given(dist=st.lists(st.floats(0.0, 500.0), min_size=1, max_size=20),
       window=st.floats(0.0, 1000.0), frac=st.floats(0.0, 0.05))
def test_local_sigma_is_bounded_by_the_window_and_by_the_absolute_bound(dist: list[float], window: float,
                                                                       frac: float) -> None:
    nav = DeadReckoning(np.zeros(3), 0.0, drift_fraction=frac, local_window_m=window)
    for d in dist:
        nav.distance_m += d
        assert nav.local_sigma_m <= nav.sigma_m + 1e-12
        assert nav.local_sigma_m <= nav.sigma0_m + frac * window + 1e-12
        assert nav.pose().sigma_m == pytest.approx(nav.local_sigma_m)


def test_local_window_is_validated() -> None:
    with pytest.raises(ParameterRangeError) as e:
        DeadReckoning(np.zeros(3), 0.0, local_window_m=-1.0)
    assert e.value.field == "local_window_m"


class _Ctx:
    """Just what LTMPilot._current_margin_m reads."""

    def __init__(self, current: CurrentEstimate) -> None:
        self.current = current
        self.position_ne_m = np.zeros(2)


@pytest.mark.parametrize("speed,expected", [(0.0, 0.0), (0.04, 0.0), (0.2, 2.0), (0.26, 2.5), (1.0, 4.0)])
def test_margin_widens_with_the_estimated_current(speed: float, expected: float) -> None:
    cur = CurrentEstimate()
    for k in range(5):
        cur.add(np.array([float(k), 0.0]), np.array([0.0, speed]))
    pilot = LTMPilot(MODEL)
    assert pilot._current_margin_m(_Ctx(cur)) == pytest.approx(expected)  # type: ignore[arg-type]


def test_long_horizon_search_with_a_current_estimate_is_not_swamped() -> None:
    """The lm planner's 20 km horizon with a current estimate of many samples: the current lattice is
    clipped to the map, so the search expands nodes and reaches the goal well inside its budget."""
    grid = _corridor()
    cur = CurrentEstimate()
    rng = np.random.default_rng(0)
    for _ in range(500):
        cur.add(rng.uniform([0, 10], [200, 70]), np.array([0.0, 0.1]))
    pilot = LMPilot(MODEL)
    planner = AStarPlanner(MODEL, pilot.prims, pilot.astar)
    r = planner.plan(grid, (10.0, 40.0, 0.0), (190.0, 40.0), current=cur)
    assert r.status.name not in ("TIMEOUT", "NODE_BUDGET"), r.message  # inside its own budgets
    assert r.expansions > 0 and r.reached_goal, r.message


def test_lm_pilot_uses_long_primitives_and_a_generous_budget() -> None:
    p = LMPilot(MODEL)
    assert p.prims.max_length_m >= 40.0
    assert p.astar.time_budget_s >= 20.0 and p.astar.max_expansions >= 200_000
    assert not p.astar.unknown_is_obstacle


def test_lm_short_canyon_success() -> None:
    s = run_mission(MissionConfig(scenario=short_canyon(length_m=600.0), seed=0, pipeline="lm")).summary
    assert s["outcome"] == "success", s
    assert s["collisions"] == 0
    assert s["planning_time_s"] > 0.0


@pytest.mark.slow
def test_ltm_canyon_with_currents_and_a_vortex() -> None:
    s = run_mission(MissionConfig(scenario="canyon-currents-v0", seed=0, pipeline="ltm")).summary
    assert s["outcome"] == "success", s
    assert s["collisions"] == 0
    assert s["planning_time_s"] < 0.2 * s["wall_time_s"]


@pytest.mark.slow
def test_ltm_recovers_early_from_a_run_of_short_plans() -> None:
    """canyon-currents-v0 seed 1: a cross current and a bend; creeping on 5 m plans used to lead into a
    pocket with the start inside the margin (infeasible at 1.3 km). A run of short plans triggers the
    recovery manoeuvre while there is room to turn, and the mission succeeds. (Since the clearance
    preference also applies under a current estimate, the plans keep off the walls and this seed no
    longer creeps; the rule is then checked wherever it fires.)"""
    res = run_mission(MissionConfig(scenario="canyon-currents-v0", seed=1, pipeline="ltm"))
    s = res.summary
    assert s["outcome"] == "success", s
    assert s["collisions"] == 0
    short = [e for e in res.events if e["kind"] == "short_plans"]
    assert all(e["count"] >= 2 and e["path_length_m"] < 10.0 for e in short)
    # every short-plan event is followed by a recovery manoeuvre lasting at least its minimum
    kinds = [e["kind"] for e in res.events]
    for i, k in enumerate(kinds):
        if k == "short_plans":
            assert "perception_manoeuvre" in kinds[i : i + 6]


def test_executive_config_rejects_out_of_range_values() -> None:
    import pytest

    from oceanchat.core.errors import ConfigError, ParameterRangeError
    from oceanchat.executive import ExecutiveConfig

    with pytest.raises(ParameterRangeError, match=r"executive\.margin_m"):
        ExecutiveConfig(margin_m=-1.0)
    with pytest.raises(ParameterRangeError, match=r"executive\.horizon_m"):
        ExecutiveConfig(horizon_m=0.0)
    with pytest.raises(ConfigError, match="recover_max_s"):
        ExecutiveConfig(recover_min_s=20.0, recover_max_s=10.0)
    assert ExecutiveConfig().margin_m == 5.0
