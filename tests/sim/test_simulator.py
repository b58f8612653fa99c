"""The simulator: stepping, rates, events, determinism, bad input."""

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError, ParameterRangeError, ScenarioNotFoundError
from oceanchat.sensors import RangeReading
from oceanchat.sim import SimEventKind, Simulator
from oceanchat.vehicle import ActuatorCommand, AutopilotSetpoint, VehicleState


@pytest.fixture(scope="module")
def canyon():
    return Simulator("canyon-v0", seed=0)


def cruise(sim, heading_rad=None):
    psi = float(sim.vehicle.eta[5]) if heading_rad is None else heading_rad
    return AutopilotSetpoint(heading_rad=psi, depth_m=float(sim.world.operating_depth_m), speed_m_s=1.3)


def test_step_advances_one_control_period(canyon):
    canyon.reset()
    r = canyon.step(cruise(canyon))
    assert r.time_s == pytest.approx(1.0 / canyon.control_hz)
    assert canyon.step_index == canyon.physics_hz // canyon.control_hz
    assert not r.terminated and not r.truncated


def test_observation_keys_are_fixed_and_freshness_follows_rates(canyon):
    canyon.reset()
    keys = None
    depth_cam_fresh = []
    for _ in range(10):  # one simulated second at 10 Hz control
        obs = canyon.step(cruise(canyon)).observation
        keys = keys or list(obs)
        assert list(obs) == keys
        assert obs.get("range", RangeReading).values.shape == (8,)
        depth_cam_fresh.append(obs["depth_camera"].fresh)
        assert obs["range"].fresh  # 10 Hz lasers are due at every control step
    assert sum(depth_cam_fresh) == 2  # the 2 Hz depth camera: twice a second


def test_same_seed_same_trajectory():
    a = Simulator("canyon-currents-v0", seed=7)
    b = Simulator("canyon-currents-v0", seed=7)
    for _ in range(30):
        ra, rb = a.step(cruise(a)), b.step(cruise(b))
        assert np.array_equal(a.vehicle.eta, b.vehicle.eta)
        assert np.array_equal(ra.observation["range"].values, rb.observation["range"].values)
    first = a.vehicle.eta.copy()
    a.reset()
    for _ in range(30):
        a.step(cruise(a))
    assert np.array_equal(a.vehicle.eta, first)


def test_other_seed_other_canyon():
    a = Simulator("canyon-v0", seed=1)
    b = Simulator("canyon-v0", seed=2)
    assert not np.array_equal(a.world.bathymetry.seabed_depth_m, b.world.bathymetry.seabed_depth_m)


def test_driving_into_the_wall_is_a_collision_that_ends_the_episode():
    sim = Simulator("canyon-v0", seed=0)
    # cruise for a while into the canyon, then turn hard east into the wall
    for _ in range(400):
        sim.step(cruise(sim, heading_rad=float(sim.vehicle.eta[5])))
    events = []
    for _ in range(3000):
        r = sim.step(cruise(sim, heading_rad=np.pi / 2))
        events += r.events
        if r.terminated:
            break
    assert r.terminated
    assert [e.kind for e in events] == [SimEventKind.COLLISION]
    assert sim.ground_truth().clearance_m < 0.0
    with pytest.raises(ConfigError, match="reset"):
        sim.step(cruise(sim))


def test_collision_can_be_reported_without_ending():
    sim = Simulator("canyon-v0", seed=0, end_on_collision=False)
    floor = float(sim.world.bathymetry.seabed_depth_at(0.0, 0.0))
    sim.vehicle = sim.dynamics.initial_state(position_ned_m=[0.0, 0.0, floor + 0.5], yaw_rad=0.0)
    r = sim.step(ActuatorCommand(0.0, 0.0, 0.0))
    assert any(e.kind is SimEventKind.COLLISION for e in r.events)
    assert not r.terminated
    r2 = sim.step(ActuatorCommand(0.0, 0.0, 0.0))
    assert not any(e.kind is SimEventKind.COLLISION for e in r2.events)  # reported once per contact


def test_leaving_the_map_is_an_event():
    sim = Simulator("reef-survey-v0", seed=0)
    _n_min, n_max, e_min, e_max = sim.world.bathymetry.bounds
    sim.vehicle = sim.dynamics.initial_state(
        position_ned_m=[n_max - 0.2, 0.5 * (e_min + e_max), 10.0], yaw_rad=0.0, surge_m_s=2.0
    )
    events = []
    for _ in range(20):
        r = sim.step(ActuatorCommand(0.0, 0.0, 1200.0))
        events += r.events
        if r.terminated:
            break
    assert r.terminated
    assert events[-1].kind is SimEventKind.LEFT_MAP


def test_divergence_is_an_event_not_a_crash():
    sim = Simulator("reef-survey-v0", seed=0)
    # a vehicle standing on its nose: the Euler-angle kinematics are singular at 90 degrees pitch
    eta = np.r_[sim.world.start_position_ned_m, 0.0, np.radians(89.99), 0.0]
    sim.vehicle = VehicleState(eta, [1.0, 0, 0, 0, 0.5, 0])
    r = sim.step(ActuatorCommand(0.0, 0.0, 0.0))
    assert r.terminated
    assert r.events[0].kind is SimEventKind.PHYSICS_DIVERGED


def test_time_limit_truncates():
    sim = Simulator("reef-survey-v0", seed=0, max_time_s=1.0)
    results = sim.run_for(AutopilotSetpoint(heading_rad=0.0, depth_m=10.0, speed_m_s=1.0), 5.0)
    assert results[-1].truncated and not results[-1].terminated
    assert results[-1].events[-1].kind is SimEventKind.TIME_LIMIT
    assert sim.time_s == pytest.approx(1.0)


def test_passive_vehicle_drifts_with_the_current():
    sim = Simulator("canyon-currents-v0", seed=3)
    start = sim.vehicle.eta[:3].copy()
    currents = []
    for _ in range(600):  # 60 s with the propeller stopped
        currents.append(sim.current_at_vehicle())
        sim.step(ActuatorCommand(0.0, 0.0, 0.0))
    drift = (sim.vehicle.eta[:2] - start[:2]) / sim.time_s
    mean_current = np.mean(currents, axis=0)[:2]
    assert np.linalg.norm(mean_current) > 0.05
    assert np.linalg.norm(drift - mean_current) < 0.3 * np.linalg.norm(mean_current)


def test_bad_input_is_named():
    with pytest.raises(ScenarioNotFoundError, match="canyon-v0"):
        Simulator("canyon-v99")
    with pytest.raises(ConfigError, match="control_hz"):
        Simulator("reef-survey-v0", control_hz=7)
    with pytest.raises(ConfigError, match="does not divide"):
        Simulator("reef-survey-v0", sensors={"range": {"hz": 7}})
    sim = Simulator("reef-survey-v0")
    with pytest.raises(ConfigError, match="command"):
        sim.step("full ahead")  # type: ignore[arg-type]
    with pytest.raises(ParameterRangeError, match="rpm"):
        sim.step(ActuatorCommand(0.0, 0.0, 99999.0))
