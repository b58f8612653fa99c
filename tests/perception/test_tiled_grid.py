"""The belief grid is stored in tiles (issue 11): memory follows the area seen, not the area spanned,
and every read and write through it agrees with a plain dense array."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError
from oceanchat.perception import CellState, GridSpec, OccupancyGrid
from oceanchat.perception.mapping import BeliefMapper, NavPose
from oceanchat.perception.occupancy import TILE_CELLS
from oceanchat.sim import Simulator
from oceanchat.vehicle import AutopilotSetpoint


@settings(max_examples=60, deadline=None)
@given(
    st.integers(1, 200), st.integers(1, 200),  # grid shape
    st.lists(st.tuples(st.integers(0, 199), st.integers(0, 199), st.integers(1, 90), st.integers(1, 90),
                       st.floats(-4, 4, width=32)), min_size=1, max_size=6),
)
def test_box_writes_and_reads_agree_with_a_dense_array(nx, ny, boxes):
    g = OccupancyGrid(GridSpec((0.0, 0.0), 1.0, (nx, ny)))
    dense = np.zeros((nx, ny), np.float32)
    rng = np.random.default_rng(len(boxes))
    for i0, j0, h, w, v in boxes:
        i0, j0 = min(i0, nx - 1), min(j0, ny - 1)
        h, w = min(h, nx - i0), min(w, ny - j0)
        block = (rng.normal(size=(h, w)) * v).astype(np.float32)
        block[rng.random((h, w)) < 0.3] = 0.0
        g.write_window(i0, j0, block)
        dense[i0 : i0 + h, j0 : j0 + w] = block
    assert np.array_equal(g.log_odds, dense)
    ii = rng.integers(0, nx, 300)
    jj = rng.integers(0, ny, 300)
    assert np.array_equal(g.log_odds_at(ii, jj), dense[ii, jj])
    a, b = sorted(rng.integers(0, nx + 1, 2))
    c, d = sorted(rng.integers(0, ny + 1, 2))
    assert np.array_equal(g.window(int(a), int(b), int(c), int(d)), dense[a:b, c:d])
    # an all-zero write never allocates a tile
    assert g.allocated_tiles <= (nx // TILE_CELLS + 1) * (ny // TILE_CELLS + 1)


def test_writing_outside_the_grid_is_refused():
    g = OccupancyGrid(GridSpec((0.0, 0.0), 1.0, (10, 10)))
    with pytest.raises(ConfigError, match="leaves the grid"):
        g.write_window(8, 0, np.ones((3, 3)))


def test_beams_give_the_same_belief_wherever_the_grid_starts():
    """The same beams on a grid placed elsewhere over the same cells (so its tiles fall differently on
    the cells): cell for cell the same log-odds."""
    rng = np.random.default_rng(3)
    a = OccupancyGrid(GridSpec((0.0, 0.0), 1.0, (300, 300)))
    b = OccupancyGrid(GridSpec((-37.0, -101.0), 1.0, (400, 450)))
    for _ in range(20):
        o = rng.uniform(60, 240, 2)
        ang = rng.uniform(0, 2 * np.pi, 40)
        d = np.column_stack([np.cos(ang), np.sin(ang)])
        r = rng.uniform(1, 55, 40)
        hit = rng.random(40) < 0.6
        s = float(rng.uniform(0, 2))
        a.update_beams(o, d, r, hit, 55.0, position_sigma_m=s)
        b.update_beams(o, d, r, hit, 55.0, position_sigma_m=s)
    assert np.array_equal(a.log_odds, b.log_odds[37:337, 101:401])
    assert np.all(b.log_odds[:37] == 0) and np.all(b.log_odds[:, :101] == 0)


def test_a_ten_kilometre_area_costs_only_what_was_seen():
    """A 10 km x 10 km operating area at 2 m cells is 25 million cells (100 MB as one float32 array);
    the tiled grid holds only the tiles the lasers reached, and its fence costs nothing."""
    spec = GridSpec((0.0, 0.0), 2.0, (5000, 5000))
    g = OccupancyGrid(spec)
    assert g.allocated_tiles == 0 and g.allocated_bytes < 100_000  # only the index of tiles
    assert g.set_fence((5, 4995, 5, 4995)) == 5000 * 5000 - 4990 * 4990
    rng = np.random.default_rng(0)
    for k in range(200):  # a 2 km leg with 60 m beams all round
        o = np.array([4000.0 + 10.0 * k, 4000.0 + 5.0 * k])
        ang = rng.uniform(0, 2 * np.pi, 64)
        g.update_beams(o, np.column_stack([np.cos(ang), np.sin(ang)]), np.full(64, 60.0), rng.random(64) < 0.5, 60.0)
    assert 0 < g.allocated_bytes < 4_000_000  # under 4 % of the dense array
    known = g.known_fraction()
    fenced = (5000 * 5000 - 4990 * 4990) / 5000**2
    assert fenced < known < fenced + 0.01
    # reads anywhere still answer: unknown where nothing was seen, occupied beyond the fence
    assert g.states_in(slice(100, 102), slice(100, 102)).tolist() == [[CellState.UNKNOWN] * 2] * 2
    assert g.states_in(slice(0, 1), slice(0, 1))[0, 0] == CellState.OCCUPIED
    assert g.log_odds_at(np.array([4999]), np.array([2500]))[0] == g.model.clamp


def test_the_fence_stays_put_when_the_belief_is_shifted():
    g = OccupancyGrid(GridSpec((0.0, 0.0), 1.0, (200, 200)))
    g.write_window(50, 50, np.full((20, 20), -3.0, np.float32))
    g.set_fence((10, 190, 10, 190))
    g.shift_cells(-30, 25)
    lo = g.log_odds
    assert np.all(lo[20:40, 75:95] == -3.0)  # the belief moved
    assert np.all(lo[:10] == g.model.clamp) and np.all(lo[:, 190:] == g.model.clamp)  # the fence did not
    assert np.all(lo[10:20, 10:190] == 0.0)  # and did not bring its walls inside with it
    g.shift_cells(-300, 0)  # everything shifted off the map: only the fence is left
    assert g.allocated_tiles == 0 and np.all(g.log_odds[10:190, 10:190] == 0.0)


def test_a_mapped_flight_allocates_a_band_along_the_track():
    """A real simulator flight over a grid spanning a large area: the belief is the same as on a grid
    spanning only the mission box, and only the tiles along the track exist."""
    sim = Simulator("canyon-v0", 2)
    w = sim.world
    small = BeliefMapper.area_spec(np.asarray(w.entry_ned_m)[:2], np.asarray(w.exit_ned_m)[:2], 100.0, 2.0)
    n0, e0 = small.origin_ne_m
    big = GridSpec((n0 - 2000.0, e0 - 3000.0), 2.0, (small.shape[0] + 2500, small.shape[1] + 3000))
    ms = BeliefMapper(small, float(w.operating_depth_m), sensor_config=sim.spec.sensors)
    mb = BeliefMapper(big, float(w.operating_depth_m), sensor_config=sim.spec.sensors)
    for _ in range(300):
        r = sim.step(AutopilotSetpoint(float(sim.vehicle.eta[5]) + 0.05, float(w.operating_depth_m), 1.3))
        pose = NavPose(sim.vehicle.eta[:3].copy(), float(sim.vehicle.eta[5]), 0.5)
        ms.update(r.observation, pose)
        mb.update(r.observation, pose)
    nx, ny = small.shape
    assert np.array_equal(mb.grid.window(1000, 1000 + nx, 1500, 1500 + ny), ms.grid.log_odds)
    assert mb.grid.allocated_tiles <= 12
    assert mb.grid.allocated_bytes < 0.01 * big.shape[0] * big.shape[1] * 4
