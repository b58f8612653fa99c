"""Occupancy updates from synthetic beams."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError
from oceanchat.perception import CellState, GridSpec, OccupancyGrid


@pytest.fixture
def grid():
    return OccupancyGrid(GridSpec((0.0, 0.0), 1.0, (100, 100)))


def test_new_grid_is_unknown(grid):
    assert np.all(grid.states() == CellState.UNKNOWN)
    assert grid.known_fraction() == 0.0


def test_a_hit_marks_free_then_occupied(grid):
    # beam north from (10.5, 50.5) hitting at 20 m
    grid.update_beams([[10.5, 50.5]], [[1.0, 0.0]], [20.0], [True], 50.0)
    grid.update_beams([[10.5, 50.5]], [[1.0, 0.0]], [20.0], [True], 50.0)
    s = grid.states()
    assert np.all(s[11:29, 50] == CellState.FREE)
    assert s[30, 50] == CellState.OCCUPIED
    assert s[35, 50] == CellState.UNKNOWN  # behind the wall
    assert s[20, 60] == CellState.UNKNOWN  # not on the beam


def test_no_hit_clears_up_to_max_range(grid):
    for _ in range(2):
        grid.update_beams([[5.5, 5.5]], [[0.0, 1.0]], [-1.0], [False], 40.0)
    s = grid.states()
    assert np.all(s[5, 6:44] == CellState.FREE)
    assert not np.any(s == CellState.OCCUPIED)


def test_repeated_free_observations_override_a_spurious_hit(grid):
    grid.update_beams([[50.5, 10.5]], [[0.0, 1.0]], [20.0], [True], 50.0)
    assert grid.states()[50, 30] == CellState.OCCUPIED
    for _ in range(6):
        grid.update_beams([[50.5, 10.5]], [[0.0, 1.0]], [-1.0], [False], 30.0)
    assert grid.states()[50, 30] == CellState.FREE


def test_pose_uncertainty_thickens_walls(grid):
    sharp = grid.copy()
    sharp.update_beams([[10.5, 50.5]], [[1.0, 0.0]], [20.0], [True], 50.0)
    grid.update_beams([[10.5, 50.5]], [[1.0, 0.0]], [20.0], [True], 50.0, position_sigma_m=2.0)
    assert (grid.log_odds > 0).sum() > (sharp.log_odds > 0).sum()


def test_clearance_and_path_queries():
    spec = GridSpec((0.0, 0.0), 1.0, (50, 50))
    occ = np.zeros(spec.shape, bool)
    occ[:, 30] = True  # a wall along north at east = 30..31
    known = np.zeros(spec.shape, bool)
    known[:, :35] = True
    g = OccupancyGrid.from_arrays(spec, occ, known)
    c = g.clearance_at(np.array([[25.5, 20.5]]))
    assert c[0] == pytest.approx(9.5, abs=0.01)  # centre of cell 20 (20.5 m) to the wall cell edge at 30 m
    assert g.is_path_clear(np.array([[25.5, 10.5], [25.5, 20.5]]), margin_m=5.0)
    assert not g.is_path_clear(np.array([[25.5, 27.5]]), margin_m=5.0)
    assert not g.is_path_clear(np.array([[25.5, 70.5]]), margin_m=0.0)  # outside the map
    # unknown beyond the wall: obstacle only when pessimistic
    assert g.clearance_at(np.array([[25.5, 40.5]]), unknown_is_obstacle=True)[0] == 0.0
    assert g.clearance_at(np.array([[25.5, 40.5]]), unknown_is_obstacle=False)[0] > 0.0


def test_bad_arrays_are_rejected():
    with pytest.raises(ConfigError):
        OccupancyGrid.from_arrays(GridSpec((0, 0), 1.0, (5, 5)), np.zeros((4, 4), bool))
    with pytest.raises(ConfigError):
        GridSpec((0, 0), 0.0, (5, 5))


@settings(max_examples=50, deadline=None)
@given(st.floats(5, 95), st.floats(5, 95), st.floats(0, 2 * np.pi), st.floats(2, 40), st.booleans())
def test_cells_between_origin_and_hit_never_become_occupied(n, e, ang, rng, is_hit):
    g = OccupancyGrid(GridSpec((0.0, 0.0), 1.0, (100, 100)))
    d = np.array([[np.cos(ang), np.sin(ang)]])
    g.update_beams([[n, e]], d, [rng], [is_hit], rng)
    # points well before the end are never occupied
    ts = np.linspace(0, max(rng - 2.0, 0), 10)
    pts = np.array([n, e]) + d * ts[:, None]
    inside = g.in_bounds(pts)
    cells = g.cell_of(pts[inside])
    assert np.all(g.states()[cells[:, 0], cells[:, 1]] != CellState.OCCUPIED)


def test_depth_points_in_the_slice_update_the_map(grid):
    pts = np.array([[30.0, 50.0, 10.0], [30.0, 50.0, 40.0]])  # one in the slice, one far below
    n = grid.update_points(np.array([10.0, 50.0]), pts, slice_depth_m=10.0)
    assert n > 0
    assert grid.log_odds[30, 50] > 0


# ----------------------------------------------------------------------------- one clearance function
# The three distance transforms that clearance_from_states replaced, as they were written (issue 10):
# the grid's, the executive's local window's and A*'s known-obstacle lookup. Same floats, same dtype.
def _grid_reference(states, res, unknown_is_obstacle):
    from scipy import ndimage

    obst = (states == 1) | ((states == -1) if unknown_is_obstacle else False)
    padded = np.pad(~obst, 1, constant_values=False)
    dist = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    clear = np.maximum(dist - 0.5, 0.0) * res
    clear[obst] = 0.0
    return clear.astype(np.float32)


def _window_reference(states, res, unknown_is_obstacle):
    from scipy import ndimage

    obst = (states == 1) | (states == -1) if unknown_is_obstacle else (states == 1)
    padded = np.pad(~obst, 1, constant_values=not unknown_is_obstacle)
    dist = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    clear = np.maximum(dist - 0.5, 0.0) * float(res)
    clear[obst] = 0.0
    out = np.zeros(states.shape, dtype=np.float32)
    out[:] = clear
    return out


def _astar_reference(states, res, sides):
    from scipy import ndimage

    occ = states == 1
    free = np.pad(~occ, 1, constant_values=True)
    if sides[0]:
        free[0, :] = False
    if sides[1]:
        free[-1, :] = False
    if sides[2]:
        free[:, 0] = False
    if sides[3]:
        free[:, -1] = False
    dist = ndimage.distance_transform_edt(free)[1:-1, 1:-1]
    clear = np.maximum(dist - 0.5, 0.0) * res
    clear[occ] = 0.0
    return clear


def _random_states(seed, shape):
    rng = np.random.default_rng(seed)
    return rng.choice(np.array([-1, 0, 1], dtype=np.int8), size=shape, p=[0.3, 0.6, 0.1])


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("unknown_is_obstacle", [True, False])
def test_clearance_from_states_is_bit_for_bit_the_three_it_replaced(seed, unknown_is_obstacle):
    from oceanchat.perception import clearance_from_states

    st = _random_states(seed, (37 + seed, 23 + 2 * seed))
    res = (2.0, 0.5, 1.0, 3, 0.25, 2.0)[seed]
    got = clearance_from_states(st, res, unknown_is_obstacle)
    ref = _grid_reference(st, res, unknown_is_obstacle)
    assert got.dtype == np.float32 and np.array_equal(got, ref)
    got = clearance_from_states(st, res, unknown_is_obstacle, border_is_obstacle=unknown_is_obstacle)
    ref = _window_reference(st, res, unknown_is_obstacle)
    assert got.dtype == np.float32 and np.array_equal(got, ref)
    sides = tuple(bool(b) for b in np.random.default_rng(seed).integers(0, 2, 4))
    got = clearance_from_states(st, float(res), False, border_is_obstacle=sides, dtype=np.float64)
    ref = _astar_reference(st, float(res), sides)
    assert got.dtype == np.float64 and np.array_equal(got, ref)


def test_grid_clearance_is_the_function_on_its_states():
    from oceanchat.perception import clearance_from_states

    spec = GridSpec((0.0, 0.0), 2.0, (40, 30))
    st = _random_states(7, spec.shape)
    g = OccupancyGrid.from_arrays(spec, st == 1, st != -1)
    assert np.array_equal(g.states(), st)
    for pessimistic in (True, False):
        assert np.array_equal(g.clearance_m(pessimistic), clearance_from_states(st, 2.0, pessimistic))


def test_clearance_border_sides():
    from oceanchat.perception import clearance_from_states

    st = np.zeros((5, 7), dtype=np.int8)  # all free
    c = clearance_from_states(st, 1.0, border_is_obstacle=(True, False, False, False), dtype=np.float64)
    assert np.allclose(c[:, 3], np.arange(5) + 0.5)  # distance to the north-min edge only
    with pytest.raises(ConfigError):
        clearance_from_states(st, 1.0, border_is_obstacle=(True, False))  # type: ignore[arg-type]
