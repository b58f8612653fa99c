"""The belief route (motion/route.py): shortest way through believed-free water with the margin."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from oceanchat.motion.route import plan_route
from oceanchat.perception.occupancy import CellState, GridSpec, OccupancyGrid


def _grid(states: np.ndarray, res: float = 2.0) -> OccupancyGrid:
    nx, ny = states.shape
    g = OccupancyGrid(GridSpec.covering(0.0, nx * res, 0.0, ny * res, res))
    lo = np.where(states == CellState.OCCUPIED, 5.0, np.where(states == CellState.FREE, -5.0, 0.0))
    g.write_window(0, 0, lo[: g.spec.shape[0], : g.spec.shape[1]])
    return g


def test_the_route_goes_round_a_wall_through_the_gap() -> None:
    st_ = np.full((200, 200), CellState.FREE)
    st_[95:105, :150] = CellState.OCCUPIED  # a wall across, open at the east end
    g = _grid(st_)
    r = plan_route(g, np.array([100.0, 50.0]), np.array([300.0, 50.0]), margin_m=5.0)
    assert r.found
    pts = r.points_ne_m
    # it passes the wall's end (east of 300 m + margin), never through it
    assert pts[:, 1].max() > 305.0
    assert np.all(g.clearance_at(pts[1:-1]) >= 5.0)
    assert r.length_m > 2 * np.hypot(100.0, 255.0)  # round the wall, not across it
    c = r.carrot(np.array([100.0, 50.0]), 40.0)
    assert 30.0 < np.hypot(*(c - [100.0, 50.0])) <= 42.0


def test_unknown_water_is_a_wall_and_no_route_is_said() -> None:
    st_ = np.full((100, 100), CellState.FREE)
    st_[:, 45:55] = CellState.UNKNOWN  # a band never seen splits the map
    r = plan_route(_grid(st_), np.array([100.0, 20.0]), np.array([100.0, 180.0]), margin_m=3.0)
    assert r.status == "no_route" and not r.found and r.length_m == np.inf
    off = plan_route(_grid(st_), np.array([100.0, 20.0]), np.array([900.0, 20.0]), margin_m=3.0)
    assert off.status == "outside"


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), density=st.floats(0.0, 0.35))
def test_a_route_exists_exactly_when_the_free_cells_connect(seed: int, density: float) -> None:
    rng = np.random.default_rng(seed)
    states = np.where(rng.random((40, 40)) < density, CellState.OCCUPIED, CellState.FREE)
    states[1, 1] = states[38, 38] = CellState.FREE
    g = _grid(states, res=1.0)
    # margin 0: every free cell is passable; within 0.5 m of the ends the discs add nothing new
    r = plan_route(g, np.array([1.5, 1.5]), np.array([38.5, 38.5]), margin_m=0.0, free_radius_m=0.4)
    free = g.states() == CellState.FREE
    lab, _ = ndimage.label(free, structure=np.ones((3, 3)))
    assert r.found == (lab[1, 1] == lab[38, 38])
    if r.found:
        cells = g.cell_of(r.points_ne_m)
        assert free[cells[:, 0], cells[:, 1]].all()
        steps = np.abs(np.diff(cells, axis=0))
        assert steps.max() <= 1  # 8-connected, no jumps
        assert r.length_m >= np.hypot(37.0, 37.0) - 1e-6
