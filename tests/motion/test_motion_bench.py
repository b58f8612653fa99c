"""The motion benchmark on a small seeded corridor: it transits, never returns a colliding path, and
reports the figures the CLI prints."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.bench.motion_bench import (
    grid_geodesic_m,
    ompl_available,
    ompl_first_solution,
    receding_horizon_run,
    reveal,
    synthetic_corridor,
)
from oceanchat.motion import AStarConfig, AStarPlanner, PrimitiveSet, UnicycleModel
from oceanchat.perception.occupancy import OccupancyGrid

MODEL = UnicycleModel(1.3, 19.6)


def test_synthetic_corridor_is_seeded_and_navigable() -> None:
    a = synthetic_corridor(np.random.default_rng(3), length_m=300.0)
    b = synthetic_corridor(np.random.default_rng(3), length_m=300.0)
    assert np.array_equal(a.wall, b.wall)
    assert 0.2 < a.wall.mean() < 0.8
    geo = grid_geodesic_m(a, margin_m=4.0)
    straight = float(np.hypot(*(a.exit_ne_m - a.entry_pose[:2])))
    assert straight <= geo < 2.0 * straight


def test_reveal_marks_a_disc() -> None:
    cm = synthetic_corridor(np.random.default_rng(0), length_m=200.0)
    seen = np.zeros(cm.spec.shape, bool)
    reveal(seen, cm.spec, np.array([[50.0, 0.0]]), 10.0)
    area = seen.sum() * cm.spec.resolution_m**2
    assert area == pytest.approx(math.pi * 100.0, rel=0.2)


@pytest.mark.parametrize("heuristic", ["euclidean", "dijkstra"])
def test_receding_horizon_transit_reaches_the_exit(heuristic: str) -> None:
    cm = synthetic_corridor(np.random.default_rng(1), length_m=300.0)
    cfg = AStarConfig(horizon_m=60.0, margin_m=4.0, heuristic=heuristic)
    planner = AStarPlanner(MODEL, PrimitiveSet.from_model(MODEL), cfg)
    out = receding_horizon_run(cm, planner, sensor_radius_m=50.0, execute_m=25.0)
    assert out["outcome"] == "reached_goal", out
    geo = grid_geodesic_m(cm, 4.0)
    assert 0.85 * geo < out["travelled_m"] < 1.5 * geo
    assert out["statuses"].get("found", 0) == out["horizons"]


@pytest.mark.skipif(not ompl_available()[0], reason="ompl is not installed")
def test_ompl_dubins_finds_a_valid_path_on_the_same_map() -> None:
    cm = synthetic_corridor(np.random.default_rng(2), length_m=200.0)
    full = OccupancyGrid.from_arrays(cm.spec, cm.wall, np.ones_like(cm.wall))
    goal = np.array([cm.exit_ne_m[0], cm.exit_ne_m[1], 0.0])
    r = ompl_first_solution(full, AStarConfig(margin_m=4.0), MODEL, cm.entry_pose, goal, 5.0, goal_tolerance_m=10.0)
    assert r["available"] and r["solved"]
    assert r["path_length_m"] >= np.hypot(*(goal[:2] - cm.entry_pose[:2])) - 10.0
