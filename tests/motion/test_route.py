"""The belief route (motion/route.py): shortest way through believed-free water with the margin."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from oceanchat.motion.route import plan_route
from oceanchat.perception.occupancy import CellState, GridSpec, OccupancyGrid, clearance_from_states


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


def _blobs(rng: np.random.Generator, shape: tuple[int, int], seen: float, walls: float) -> np.ndarray:
    """Seen water in smooth blobs (a strip the vehicle flew), walls inside it, unknown elsewhere."""
    seen_mask = ndimage.gaussian_filter(rng.random(shape), 6.0) > np.quantile(
        ndimage.gaussian_filter(rng.random(shape), 6.0), 1.0 - seen)
    wall = ndimage.gaussian_filter(rng.random(shape), 2.0) > np.quantile(
        ndimage.gaussian_filter(rng.random(shape), 2.0), 1.0 - walls)
    states = np.full(shape, CellState.UNKNOWN)
    states[seen_mask] = CellState.FREE
    states[seen_mask & wall] = CellState.OCCUPIED
    return states


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), seen=st.floats(0.05, 0.9), walls=st.floats(0.0, 0.3),
       cap_m=st.floats(0.5, 40.0), rows=st.integers(5, 300), cols=st.integers(5, 300))
def test_a_capped_clearance_is_the_clearance_below_the_cap(seed, seen, walls, cap_m, rows, cols) -> None:
    # the route asks for clearances only below max(margin, prefer): the tiled, capped transform gives
    # those exactly (the same float32s) and the cap for every larger one
    states = _blobs(np.random.default_rng(seed), (rows, cols), seen, walls)
    full = clearance_from_states(states, 2.0, unknown_is_obstacle=True, border_is_obstacle=True)
    capped = clearance_from_states(states, 2.0, unknown_is_obstacle=True, border_is_obstacle=True, cap_m=cap_m)
    below = full < np.float32(cap_m)
    np.testing.assert_array_equal(capped[below], full[below])
    assert np.all(capped[~below] >= np.float32(cap_m) - 1e-4)
    assert np.all(capped <= full)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), seen=st.floats(0.3, 0.9), walls=st.floats(0.0, 0.25))
def test_the_route_on_the_capped_clearance_is_the_route_on_the_full_one(seed, seen, walls) -> None:
    import oceanchat.motion.route as route

    states = _blobs(np.random.default_rng(seed), (160, 220), seen, walls)
    free = np.argwhere(states == CellState.FREE)
    rng = np.random.default_rng(seed + 1)
    a, b = free[rng.integers(len(free))], free[rng.integers(len(free))]
    g = _grid(states)
    start, goal = (a + 0.5) * 2.0, (b + 0.5) * 2.0
    capped = plan_route(g, start, goal, margin_m=5.0, prefer_m=12.0)
    full_clearance = clearance_from_states

    def uncapped(*args, cap_m=None, **kw):
        return full_clearance(*args, **kw)

    with pytest.MonkeyPatch.context() as m:
        m.setattr(route, "clearance_from_states", uncapped)
        full = plan_route(g, start, goal, margin_m=5.0, prefer_m=12.0)
    assert capped.status == full.status
    np.testing.assert_array_equal(capped.points_ne_m, full.points_ne_m)
