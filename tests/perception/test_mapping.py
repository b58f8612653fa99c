"""BeliefMapper: readings from a real simulator into the occupancy grid of the depth slice."""

from __future__ import annotations

import numpy as np
import pytest

from oceanchat.core.errors import ParameterRangeError
from oceanchat.perception import CellState
from oceanchat.perception.mapping import BeliefMapper, NavPose
from oceanchat.sim import Simulator


@pytest.fixture(scope="module")
def sim() -> Simulator:
    return Simulator("canyon-hard-v0", 0)


def _mapper(sim: Simulator) -> BeliefMapper:
    w = sim.world
    spec = BeliefMapper.area_spec(np.asarray(w.entry_ned_m)[:2], np.asarray(w.exit_ned_m)[:2], 100.0, 2.0)
    return BeliefMapper(spec, float(w.operating_depth_m), sensor_config=sim.spec.sensors)


def _true_pose(sim: Simulator) -> NavPose:
    return NavPose(sim.vehicle.eta[:3].copy(), float(sim.vehicle.eta[5]), 0.0)


def test_occupied_cells_are_true_walls_and_free_cells_are_water(sim: Simulator) -> None:
    m = _mapper(sim)
    from oceanchat.vehicle import AutopilotSetpoint

    obs = sim.observation
    m.update(obs, _true_pose(sim))
    for _ in range(150):  # 15 s of flight along the start heading
        r = sim.step(AutopilotSetpoint(float(sim.vehicle.eta[5]), float(sim.world.operating_depth_m), 1.3))
        m.update(r.observation, _true_pose(sim))
    g = m.grid
    st = g.states()
    occ = np.argwhere(st == CellState.OCCUPIED)
    free = np.argwhere(st == CellState.FREE)
    assert len(free) > 200 and m.stats.range_updates > 100 and m.stats.camera_updates > 10
    depth = sim.world.operating_depth_m
    b = sim.world.bathymetry
    fc = g.center_of(free)
    seabed_free = np.asarray(b.seabed_depth_at(fc[:, 0], fc[:, 1], outside="nan"))
    # almost all believed-free cells are water at the operating depth (seabed deeper than the slice)
    assert np.nanmean(seabed_free > depth - 3.0) > 0.97
    if len(occ):
        oc = g.center_of(occ)
        seabed_occ = np.asarray(b.seabed_depth_at(oc[:, 0], oc[:, 1], outside="nan"))
        # occupied cells sit on the wall: the seabed there is near or above the slice
        assert np.nanmean(seabed_occ < depth + 6.0) > 0.9


def test_only_fresh_readings_are_integrated(sim: Simulator) -> None:
    m = _mapper(sim)
    obs = sim.observation
    pose = _true_pose(sim)
    assert m.update(obs, pose) > 0
    before = m.grid.log_odds.copy()

    class Stale:
        def __init__(self, o):  # every reading marked not fresh
            self._o = o

        def __contains__(self, k):
            return k in self._o

        def __getitem__(self, k):
            return self._o[k].stale()

    assert m.update(Stale(obs), pose) == 0
    assert np.array_equal(before, m.grid.log_odds)


def test_the_down_beam_is_not_mapped(sim: Simulator) -> None:
    m = _mapper(sim)
    assert m._beam_use is not None and m._beam_dirs_body is not None
    down = np.argmax(m._beam_dirs_body[:, 2])
    assert not m._beam_use[down] and m._beam_use.sum() == 7


def test_area_spec_covers_entry_exit_with_margin() -> None:
    spec = BeliefMapper.area_spec(np.array([0.0, 0.0]), np.array([1000.0, -50.0]), 200.0, 2.0)
    n0, n1, e0, e1 = spec.extent_ne_m
    assert n0 <= -200.0 and n1 >= 1200.0 and e0 <= -250.0 and e1 >= 200.0
    with pytest.raises(ParameterRangeError):
        BeliefMapper.area_spec(np.zeros(2), np.ones(2), -1.0)


def test_bad_depth_is_a_range_error() -> None:
    spec = BeliefMapper.area_spec(np.zeros(2), np.ones(2) * 10, 10.0)
    with pytest.raises(ParameterRangeError) as e:
        BeliefMapper(spec, -5.0)
    assert e.value.field == "operating_depth_m"


# ----------------------------------------------------------------------------- the public beam view
def _old_range_hits_ne(m: BeliefMapper, obs, pos, yaw):
    """MissionContext.range_hits_ne as it was written against the mapper's privates."""
    import math

    r = obs[m.range_sensor]
    vals = np.asarray(r.values, dtype=float)
    hit = np.asarray(r.valid, dtype=bool) & (vals >= 0) & m._beam_use
    if not hit.any():
        return np.zeros((0, 2))
    c, s = math.cos(yaw), math.sin(yaw)
    d = m._beam_dirs_body[hit]
    d_ne = np.column_stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]])
    return pos[None, :2] + d_ne * vals[hit, None]


def _old_segments(m: BeliefMapper, obs, pos, yaw):
    """The mission harness's beam segments (executive/mission.py ``_beams``) as they were written."""
    import math

    r = obs[m.range_sensor]
    vals = np.asarray(r.values, dtype=float)
    use = m._beam_use
    hit = (np.asarray(r.valid, bool) & (vals >= 0))[use]
    length = np.where(hit, vals[use], np.asarray(r.max_range_m)[use])
    cy, sy = math.cos(yaw), math.sin(yaw)
    d = m._beam_dirs_body[use]
    d_ne = np.column_stack([cy * d[:, 0] - sy * d[:, 1], sy * d[:, 0] + cy * d[:, 1]])
    p0 = np.repeat(pos[None, :2], len(d), axis=0)
    return np.stack([p0, p0 + d_ne * length[:, None]], axis=1), hit


def test_horizontal_beams_give_the_numbers_the_executive_computed(sim: Simulator) -> None:
    import math

    from oceanchat.vehicle import AutopilotSetpoint

    m = _mapper(sim)
    obs = sim.observation
    for _ in range(400):  # until a wall is in range
        if (np.asarray(obs[m.range_sensor].values)[m.horizontal_beam_indices] >= 0).any():
            break
        obs = sim.step(AutopilotSetpoint(float(sim.vehicle.eta[5]), float(sim.world.operating_depth_m), 1.3)).observation
    pos = np.array([12.25, -3.5, 30.0])  # any navigation estimate: the view never reads the truth
    for yaw in (0.3, -2.9, float(sim.vehicle.eta[5])):
        v = m.horizontal_beams(obs, pos, yaw)
        assert len(v) == 7 and v.hit.any()
        assert np.array_equal(v.hit_points_ne(), _old_range_hits_ne(m, obs, pos, yaw))
        segs, hit = _old_segments(m, obs, pos, yaw)
        assert np.array_equal(v.segments_ne(), segs) and np.array_equal(v.hit, hit)
        # the ltm pilot's open-heading scan: values with -1 read as the maximum range, body azimuths
        r = obs[m.range_sensor]
        vals = np.where(np.asarray(r.values) < 0, np.asarray(r.max_range_m), np.asarray(r.values))
        k = np.flatnonzero(m._beam_use)
        assert np.array_equal(v.lengths_m, vals[k])
        assert v.azimuths_body_rad() == [math.atan2(d[1], d[0]) for d in m._beam_dirs_body[k]]
    assert not v.dirs_body.flags.writeable and not m.horizontal_beam_indices.flags.writeable


def test_horizontal_beams_are_empty_without_a_reading(sim: Simulator) -> None:
    m = _mapper(sim)
    for view in (m.horizontal_beams(None, np.zeros(3), 0.0),
                 m.horizontal_beams({}, np.zeros(2), 0.0)):
        assert len(view) == 0 and view.hit_points_ne().shape == (0, 2) and view.segments_ne().shape == (0, 2, 2)
    w = sim.world
    spec = BeliefMapper.area_spec(np.asarray(w.entry_ned_m)[:2], np.asarray(w.exit_ned_m)[:2], 100.0, 2.0)
    blind = BeliefMapper(spec, float(w.operating_depth_m), sensor_config=sim.spec.sensors, range_sensor="none")
    assert len(blind.horizontal_beams(sim.observation, np.zeros(2), 0.0)) == 0


def test_the_fence_stays_occupied_where_the_lasers_see_through_it(sim: Simulator) -> None:
    """The operator's fence is a wall to the belief whatever the beams report: free-space updates that
    cross it (the fence re-applied only where an update wrote) leave every fenced cell occupied."""
    m = _mapper(sim)
    from oceanchat.vehicle import AutopilotSetpoint

    pose = _true_pose(sim)
    n, e = float(pose.position_ned_m[0]), float(pose.position_ned_m[1])
    # a fence 20 m around the vehicle: the lasers (tens of metres) reach far past it
    fenced = m.set_fence((n - 30.0, n + 30.0, e - 30.0, e + 30.0), inset_m=10.0)
    mask = m.grid.log_odds >= m.grid.model.clamp
    assert fenced > 0 and int(mask.sum()) == fenced
    for _ in range(100):
        r = sim.step(AutopilotSetpoint(float(sim.vehicle.eta[5]) + 0.3, float(sim.world.operating_depth_m), 1.0))
        m.update(r.observation, _true_pose(sim))
    assert np.all(m.grid.log_odds[mask] == m.grid.model.clamp)
    inside = ~mask
    assert np.any(m.grid.log_odds[inside] < 0.0)  # the water inside the fence was mapped free


def test_shift_moves_the_belief_with_a_navigation_fix_and_keeps_the_fence(sim: Simulator) -> None:
    """After a fix moves the estimate, the map seen from the old estimate moves with it, by whole cells;
    uncovered cells become unknown; the fence stays where the operator put it."""
    m = _mapper(sim)
    m.update(sim.observation, _true_pose(sim))
    before = m.grid.log_odds.copy()
    version = m.grid.version
    assert m.shift(np.array([0.4, -0.9])) == (0, 0)  # under half a cell: nothing moves
    assert np.array_equal(m.grid.log_odds, before)
    di, dj = m.shift(np.array([6.2, -4.1]))  # 2 m cells: 3 north, 2 west
    assert (di, dj) == (3, -2) and m.grid.version > version
    assert np.array_equal(m.grid.log_odds[3:, :-2], before[:-3, 2:])
    assert np.all(m.grid.log_odds[:3, :] == 0.0) and np.all(m.grid.log_odds[:, -2:] == 0.0)
    pose = _true_pose(sim)
    n, e = float(pose.position_ned_m[0]), float(pose.position_ned_m[1])
    m.set_fence((n - 50.0, n + 50.0, e - 50.0, e + 50.0), inset_m=0.0)
    bare = _mapper(sim)  # the fence alone: walls the lasers mapped at the clamp inside it move with a shift
    bare.set_fence((n - 50.0, n + 50.0, e - 50.0, e + 50.0), inset_m=0.0)
    fence = bare.grid.log_odds >= bare.grid.model.clamp
    m.shift(np.array([-20.0, 20.0]))
    assert np.all(m.grid.log_odds[fence] == m.grid.model.clamp)


def test_lasers_map_the_slice_only_near_its_depth(sim: Simulator) -> None:
    """Far above the slice (surfacing for a fix, diving back) the horizontal lasers see the walls at
    another depth; they must not write the slice (a canyon widens upwards: they would clear its walls)."""
    m = _mapper(sim)
    pose = _true_pose(sim)
    high = NavPose(pose.position_ned_m - np.array([0.0, 0.0, 15.0]), pose.yaw_rad, 0.0)
    m.update(sim.observation, high)
    assert m.stats.range_updates == 0
    m.update(sim.observation, pose)
    assert m.stats.range_updates == 1
