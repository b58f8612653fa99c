"""The mission loop's shortcuts change nothing (issue 5): what the faster code computes is bit for bit
what the straightforward code computes.

* The simulator observes only at the end of a control period; in between the sensors only advance (a
  reading replaced before the period ends is not built). Reference: the simulator observing after
  every physics chunk, as it used to. Observations, states and events must be identical, also when the
  physics diverges in the middle of a period.
* The current estimate keeps its samples in arrays; reference: lists stacked on every query (the field
  equal to rounding: it is now computed by a compiled loop, which adds in another order than numpy).
* The mapper clears the disc around the vehicle from cached cell centres; reference: every (i, j) pair.
* The ``lm`` search ends on its node budget (deterministic), not on the clock.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from oceanchat.core.errors import PhysicsDivergedError
from oceanchat.executive.pipelines import LM_MAX_EXPANSIONS, LMPilot
from oceanchat.motion import AStarPlanner, UnicycleModel
from oceanchat.perception.current import CurrentEstimate
from oceanchat.perception.mapping import BeliefMapper
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid
from oceanchat.sensors import Observation, default_sensor_config
from oceanchat.sim.events import SimEventKind
from oceanchat.sim.simulator import Simulator
from oceanchat.vehicle import AutopilotSetpoint

from .conftest import short_canyon

MODEL = UnicycleModel(1.3, 10.0)


# ----------------------------------------------------------------------------- simulator / sensors
def _reference_step(sim: Simulator, command: AutopilotSetpoint) -> Observation:
    """Simulator.step as it was: every sensor due is measured after every physics chunk."""
    actuators = sim._to_actuators(command)
    remaining = sim.steps_per_control
    obs = sim.observation
    try:
        while remaining > 0:
            n = min(remaining, sim.sensors.steps_until_due(sim.step_index + 1))
            current = sim.current_at_vehicle()
            sim.vehicle = sim.dynamics.step(sim.vehicle, actuators, current, sim.dt_s, n_steps=n)
            sim._current_state = sim.world.current.advance(sim._current_state, n * sim.dt_s, sim._current_rng)
            sim.step_index += n
            sim.time_s = sim.step_index * sim.dt_s
            remaining -= n
            obs = sim._observe()
    except PhysicsDivergedError:
        pass
    sim.observation = obs
    return obs


def _assert_same_observation(a: Observation, b: Observation) -> None:
    assert a.step_index == b.step_index and a.time_s == b.time_s
    assert list(a) == list(b)
    for name in a:
        ra, rb = a[name], b[name]
        assert type(ra) is type(rb), name
        assert ra.fresh == rb.fresh and ra.time_s == rb.time_s, name
        fa, fb = ra.as_arrays(), rb.as_arrays()
        assert fa.keys() == fb.keys(), name
        for k in fa:
            x, y = np.asarray(fa[k]), np.asarray(fb[k])
            assert x.dtype == y.dtype and x.shape == y.shape, (name, k)
            assert x.tobytes() == y.tobytes(), (name, k)  # bit for bit (also -0.0 and NaN)


def _commands(k: int) -> AutopilotSetpoint:
    return AutopilotSetpoint(heading_rad=0.4 * math.sin(0.05 * k), depth_m=30.0 + 2.0 * math.sin(0.03 * k),
                             speed_m_s=1.0 + 0.3 * math.cos(0.07 * k))


def _odd_rates() -> dict[str, Any]:
    """Sensors due inside the control period too: two IMUs (50 and 25 Hz), a 25 Hz range finder and
    depth sensor, the camera and DVL at their usual rates."""
    cfg = default_sensor_config()
    cfg["range"]["hz"] = 25
    cfg["depth"]["hz"] = 25
    cfg["imu_slow"] = {"type": "IMUSensor", "hz": 25}
    cfg["compass"]["hz"] = 50
    return cfg


SCENARIO = short_canyon(length_m=500.0)


@pytest.mark.parametrize(
    ("sensors", "control_hz"),
    [(None, None), (_odd_rates(), None), (_odd_rates(), 5)],
    ids=["scenario-sensors", "odd-rates", "odd-rates-5Hz-control"],
)
def test_observing_only_at_the_end_of_a_control_period_changes_nothing(sensors: Any, control_hz: Any) -> None:
    fast = Simulator(SCENARIO, 3, sensors=sensors, control_hz=control_hz)
    ref = Simulator(SCENARIO, 3, sensors=sensors, control_hz=control_hz)
    _assert_same_observation(fast.observation, ref.observation)
    for k in range(60):
        cmd = _commands(k)
        r = fast.step(cmd)
        obs = _reference_step(ref, cmd)
        _assert_same_observation(r.observation, obs)
        assert fast.vehicle.vector.tobytes() == ref.vehicle.vector.tobytes()
        assert fast.time_s == ref.time_s and fast.step_index == ref.step_index
        assert fast.clearance_m() == ref.clearance_m()
        assert fast.current_at_vehicle().tobytes() == ref.current_at_vehicle().tobytes()


class _DivergesAt:
    """The simulator's own dynamics, failing at the ``k``-th integration call (a real divergence cannot
    be placed at a chosen physics step; what is tested is what the simulator reports then)."""

    def __init__(self, dynamics: Any, k: int) -> None:
        self._d, self._k, self.calls = dynamics, k, 0

    def __getattr__(self, name: str) -> Any:
        return getattr(self._d, name)

    def step(self, *args: Any, **kw: Any) -> Any:
        self.calls += 1
        if self.calls == self._k:
            raise PhysicsDivergedError("diverged (test)")
        return self._d.step(*args, **kw)


@pytest.mark.parametrize("k", [1, 2, 3, 5, 9, 12])
def test_divergence_inside_a_control_period_reports_the_last_integrated_step(k: int) -> None:
    fast = Simulator(SCENARIO, 1, sensors=_odd_rates())
    ref = Simulator(SCENARIO, 1, sensors=_odd_rates())
    fast.dynamics = _DivergesAt(fast.dynamics, k)  # type: ignore[assignment]
    ref.dynamics = _DivergesAt(ref.dynamics, k)  # type: ignore[assignment]
    for i in range(4):
        cmd = _commands(i)
        r = fast.step(cmd)
        obs = _reference_step(ref, cmd)
        _assert_same_observation(r.observation, obs)
        if r.terminated:
            assert [e.kind for e in r.events] == [SimEventKind.PHYSICS_DIVERGED]
            break
    else:
        pytest.fail("the dynamics did not diverge")


# ----------------------------------------------------------------------------- current estimate
class _ListCurrentEstimate:
    """The current estimate as it was: samples in lists, stacked on every query."""

    def __init__(self, max_samples: int, length_scale_m: float = 150.0, prior_weight: float = 0.5) -> None:
        self.max_samples, self.length_scale_m, self.prior_weight = max_samples, length_scale_m, prior_weight
        self._pos: list[np.ndarray] = []
        self._vel: list[np.ndarray] = []

    def add(self, position_ne_m: np.ndarray, current_ne_m_s: np.ndarray) -> None:
        v = np.asarray(current_ne_m_s, float)[:2]
        if not np.all(np.isfinite(v)):
            return
        self._pos.append(np.asarray(position_ne_m, float)[:2].copy())
        self._vel.append(v.copy())
        if len(self._pos) > self.max_samples:
            self._pos = self._pos[-self.max_samples :]
            self._vel = self._vel[-self.max_samples :]

    def velocity_ne_m_s(self, points_ne_m: np.ndarray) -> np.ndarray:
        p = np.atleast_2d(np.asarray(points_ne_m, float))[:, :2]
        if not self._pos:
            return np.zeros((len(p), 2))
        s, v = np.asarray(self._pos), np.asarray(self._vel)
        d2 = ((p[:, None, :] - s[None, :, :]) ** 2).sum(axis=2)
        w = np.exp(-0.5 * d2 / self.length_scale_m**2)
        return (w @ v + self.prior_weight * v.mean(axis=0)) / (w.sum(axis=1, keepdims=True) + self.prior_weight)


@pytest.mark.parametrize("max_samples", [3, 17, 5000])
def test_current_estimate_in_arrays_gives_the_same_field(max_samples: int) -> None:
    rng = np.random.default_rng(max_samples)
    fast, ref = CurrentEstimate(max_samples=max_samples), _ListCurrentEstimate(max_samples)
    for i in range(150):
        v = rng.normal(size=2) * 0.3
        if i % 23 == 5:
            v[1] = np.nan  # dropped by both
        p = rng.normal(size=2) * 300.0
        fast.add(p, v)
        ref.add(p, v)
        q = rng.normal(size=(1 + i % 7, 2)) * 300.0
        # the compiled kernel regression adds the weights in another order than numpy: equal to rounding
        np.testing.assert_allclose(fast.velocity_ne_m_s(q), ref.velocity_ne_m_s(q), rtol=1e-12, atol=1e-15)
        assert fast.n_samples == len(ref._pos)
        if ref._vel:
            assert fast.mean_ne_m_s().tobytes() == np.mean(np.asarray(ref._vel), axis=0).tobytes()


# ----------------------------------------------------------------------------- mapper
def _reference_free_around(grid: OccupancyGrid, centre_ne: np.ndarray, rad: float) -> None:
    res = grid.spec.resolution_m
    k = math.ceil(rad / res)
    c = grid.cell_of(centre_ne[None, :])[0]
    nx, ny = grid.spec.shape
    i0, i1 = max(c[0] - k, 0), min(c[0] + k + 1, nx)
    j0, j1 = max(c[1] - k, 0), min(c[1] + k + 1, ny)
    if i0 >= i1 or j0 >= j1:
        return
    ii, jj = np.meshgrid(np.arange(i0, i1), np.arange(j0, j1), indexing="ij")
    centres = grid.center_of(np.column_stack([ii.ravel(), jj.ravel()]))
    inside = np.hypot(centres[:, 0] - centre_ne[0], centres[:, 1] - centre_ne[1]) <= rad
    block = grid.window(i0, i1, j0, j1).reshape(-1)
    occ_lo = math.log(grid.model.occupied_threshold / (1.0 - grid.model.occupied_threshold))
    sel = inside & (block < occ_lo)
    block[sel] = np.minimum(block[sel], np.float32(grid.model.log_odds_free * 3.0))
    grid.write_window(i0, j0, block.reshape(i1 - i0, j1 - j0))


def test_mapper_clears_the_same_disc_around_the_vehicle() -> None:
    rng = np.random.default_rng(7)
    for _ in range(60):
        res = float(rng.choice([0.3, 0.5, 1.0, 2.0]))
        spec = GridSpec((float(rng.normal() * 50), float(rng.normal() * 50)), res,
                        (int(rng.integers(4, 60)), int(rng.integers(4, 60))))
        rad = float(rng.uniform(0.5, 12.0))
        mapper = BeliefMapper(spec, 30.0, self_free_radius_m=rad)
        ref = OccupancyGrid(spec)
        lo = (rng.normal(size=spec.shape) * 2.0).astype(np.float32)
        mapper.grid.write_window(0, 0, lo)
        ref.write_window(0, 0, lo)
        n0, n1, e0, e1 = spec.extent_ne_m
        for _ in range(4):
            c = np.array([rng.uniform(n0 - 10, n1 + 10), rng.uniform(e0 - 10, e1 + 10)])
            mapper._free_around(c)
            _reference_free_around(ref, c, rad)
            assert mapper.grid.log_odds.tobytes() == ref.log_odds.tobytes()


# ----------------------------------------------------------------------------- lm budget
def test_lm_search_ends_on_its_node_budget() -> None:
    """A search that cannot finish stops after exactly its node budget, whatever the clock says: the
    same partial plan twice. The pilot's own budget is the node budget; its clock cap is far above."""
    spec = GridSpec((0.0, 0.0), 2.0, (600, 200))
    occ = np.zeros(spec.shape, bool)
    occ[:, :5] = True
    occ[:, 195:] = True
    grid = OccupancyGrid.from_arrays(spec, occ, np.ones(spec.shape, bool))
    pilot = LMPilot(MODEL)
    assert pilot.astar.max_expansions == LM_MAX_EXPANSIONS
    assert pilot.astar.time_budget_s >= 300.0  # a last-resort cap, not the bound
    small = replace(pilot.astar, max_expansions=40)
    runs = [AStarPlanner(MODEL, pilot.prims, small).plan(grid, (20.0, 200.0, 0.0), (1180.0, 200.0)) for _ in range(2)]
    for r in runs:
        assert r.status.name == "NODE_BUDGET", r.message
        assert r.expansions == 40
    assert runs[0].primitives == runs[1].primitives
    assert np.asarray(runs[0].swept_path_ne_m).tobytes() == np.asarray(runs[1].swept_path_ne_m).tobytes()
