"""Physics of the 6-DOF model: equilibrium, damping, currents, stability, determinism, errors."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError, ParameterRangeError, PhysicsDivergedError
from oceanchat.core.frames import rotation_body_to_ned
from oceanchat.core.state import RigidBodyState
from oceanchat.vehicle import ActuatorCommand, VehicleDynamics, VehicleState, _kernels, load_preset

REMUS = load_preset("remus100")


@pytest.fixture(scope="module")
def dyn() -> VehicleDynamics:
    return VehicleDynamics(REMUS)


def test_neutral_vehicle_without_input_holds_depth(dyn: VehicleDynamics) -> None:
    # start tilted: the metacentric height must level it while depth stays put
    s = dyn.initial_state(position_ned_m=np.array([5.0, -3.0, 25.0]), roll_rad=0.3, pitch_rad=0.2)
    s = dyn.step(s, ActuatorCommand(), dt_s=0.02, n_steps=50 * 120)
    assert s.depth_m == pytest.approx(25.0, abs=0.05)
    np.testing.assert_allclose(s.position_ned_m[:2], [5.0, -3.0], atol=0.1)
    assert abs(s.eta[3]) < math.radians(1.0) and abs(s.eta[4]) < math.radians(1.0)
    assert np.all(np.abs(s.nu) < 1e-2)


def test_drag_slows_a_coasting_vehicle(dyn: VehicleDynamics) -> None:
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]), surge_m_s=2.0, rpm=0.0)
    speeds = [s.surge_m_s]
    for _ in range(60):
        s = dyn.step(s, ActuatorCommand(0.0, 0.0, 0.0), dt_s=0.02, n_steps=50)
        speeds.append(s.surge_m_s)
    assert all(b < a for a, b in itertools.pairwise(speeds))
    assert speeds[-1] < 0.5
    # quadratic hull drag dominates at speed: the first second loses more than 1/10 of the speed
    assert speeds[1] < 0.9 * speeds[0] + 0.1


@pytest.mark.parametrize("current", [(0.3, 0.2, 0.0), (-0.5, 0.0, 0.0), (0.0, 0.4, 0.05)])
def test_passive_vehicle_drifts_with_the_current(dyn: VehicleDynamics, current: tuple[float, float, float]) -> None:
    vc = np.array(current)
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 30.0]), yaw_rad=0.7)
    s = dyn.step(s, ActuatorCommand(), current_ned_m_s=vc, dt_s=0.02, n_steps=50 * 300)
    v_ned = s.rigid_body().velocity_ned_m_s()
    np.testing.assert_allclose(v_ned, vc, atol=0.01 * float(np.linalg.norm(vc)) + 1e-4)


def test_vehicle_at_current_speed_stays_drifting(dyn: VehicleDynamics) -> None:
    vc = np.array([0.4, -0.3, 0.0])
    eta = np.array([0.0, 0.0, 20.0, 0.0, 0.0, 1.0])
    nu = np.zeros(6)
    nu[:3] = rotation_body_to_ned(0.0, 0.0, 1.0).T @ vc
    s = VehicleState(eta, nu)
    s = dyn.step(s, ActuatorCommand(), current_ned_m_s=vc, dt_s=0.02, n_steps=50 * 50)
    np.testing.assert_allclose(s.position_ned_m, [20.0, -15.0, 20.0], atol=1e-6)


def _manoeuvre(dyn: VehicleDynamics, dt: float, seconds: float) -> VehicleState:
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 20.0]), surge_m_s=1.0, roll_rad=0.2)
    cmd = ActuatorCommand(math.radians(15.0), math.radians(-5.0), 1400.0)
    return dyn.step(s, cmd, current_ned_m_s=np.array([0.2, -0.1, 0.0]), dt_s=dt, n_steps=round(seconds / dt))


def test_stable_and_accurate_at_50_hz(dyn: VehicleDynamics) -> None:
    coarse = _manoeuvre(dyn, 0.02, 60.0)
    fine = _manoeuvre(dyn, 0.002, 60.0)
    assert np.all(np.isfinite(coarse.vector))
    np.testing.assert_allclose(coarse.position_ned_m, fine.position_ned_m, atol=0.01)
    np.testing.assert_allclose(coarse.nu, fine.nu, atol=1e-3)


def test_roll_disturbance_decays_at_50_hz(dyn: VehicleDynamics) -> None:
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 20.0]), surge_m_s=1.5, roll_rad=0.6)
    roll = []
    for _ in range(300):  # 30 s sampled at 10 Hz
        s = dyn.step(s, ActuatorCommand(0.0, 0.0, s.rpm), dt_s=0.02, n_steps=5)
        roll.append(s.eta[3])
    r = np.array(roll)
    steady = r[-50:].mean()  # small offset from the propeller torque
    assert abs(steady) < 0.02
    envelope = [np.abs(r[i : i + 20] - steady).max() for i in range(0, 300, 20)]
    assert envelope[0] > 0.3
    assert envelope[-1] < 1e-3
    assert all(b <= a + 1e-6 for a, b in itertools.pairwise(envelope))


def test_determinism(dyn: VehicleDynamics) -> None:
    a = _manoeuvre(dyn, 0.02, 20.0)
    b = _manoeuvre(VehicleDynamics(load_preset("remus100")), 0.02, 20.0)
    assert np.array_equal(a.vector, b.vector) and a.time_s == b.time_s


def test_substeps_equal_repeated_single_steps(dyn: VehicleDynamics) -> None:
    s0 = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]), surge_m_s=1.2)
    cmd = ActuatorCommand(0.1, -0.05, 1000.0)
    many = s0
    for _ in range(25):
        many = dyn.step(many, cmd, dt_s=0.02, n_steps=1)
    once = dyn.step(s0, cmd, dt_s=0.02, n_steps=25)
    np.testing.assert_array_equal(once.vector, many.vector)
    assert once.time_s == pytest.approx(0.5)


@settings(max_examples=25, deadline=None)
@given(
    x=st.lists(st.floats(-1.0, 1.0), min_size=15, max_size=15),
    cmd=st.lists(st.floats(-0.3, 0.3), min_size=2, max_size=2),
    rpm=st.floats(0.0, 1525.0),
    vc=st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
)
def test_compiled_rhs_matches_python(x: list[float], cmd: list[float], rpm: float, vc: list[float]) -> None:
    xv = np.array(x)
    xv[14] = abs(xv[14]) * 1500
    c = np.array([cmd[0], cmd[1], rpm])
    p = REMUS.packed()
    out_jit = np.empty(15)
    out_py = np.empty(15)
    _kernels.rhs(xv, c, np.array(vc), p, out_jit)
    _kernels.rhs.py_func(xv, c, np.array(vc), p, out_py)
    np.testing.assert_allclose(out_jit, out_py, rtol=1e-9, atol=1e-9)


def test_actuators_follow_with_lag_rate_limit_and_saturation(dyn: VehicleDynamics) -> None:
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]), surge_m_s=1.5)
    cmd = ActuatorCommand(rudder_rad=1.0, stern_rad=-1.0, rpm=5000.0)  # beyond every limit
    s1 = dyn.step(s, cmd, dt_s=0.02, n_steps=5)  # 0.1 s: rate limit 60 deg/s -> <= 6 deg
    assert 0 < s1.rudder_rad <= REMUS.fin_rate_max_rad_s * 0.1 + 1e-9
    s2 = dyn.step(s1, cmd, dt_s=0.02, n_steps=100)
    assert s2.rudder_rad == pytest.approx(REMUS.max_fin_rad)
    assert s2.stern_rad == pytest.approx(-REMUS.max_fin_rad)
    assert s2.rpm <= REMUS.max_rpm
    # rpm: first-order lag with T_n = 1 s from the initial rpm
    s3 = dyn.step(s, ActuatorCommand(0.0, 0.0, 1500.0), dt_s=0.02, n_steps=50)
    expected = 1500.0 + (s.rpm - 1500.0) * math.exp(-1.0)
    assert s3.rpm == pytest.approx(expected, rel=1e-3)


def test_rigid_body_view_and_acceleration(dyn: VehicleDynamics) -> None:
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]))
    cmd = ActuatorCommand(math.radians(15.0), 0.0, 1000.0)
    s = dyn.step(s, cmd, dt_s=0.02, n_steps=50 * 100)  # steady turn
    rb = s.rigid_body()
    assert isinstance(rb, RigidBodyState)
    assert rb.time_s == pytest.approx(100.0)
    np.testing.assert_array_equal(rb.position_ned_m, s.position_ned_m)
    u, r = s.nu[0], s.nu[5]
    # steady turn: d/dt nu = 0, so the acceleration is the centripetal omega x v, about u r to starboard
    assert rb.acceleration_body_m_s2[1] == pytest.approx(u * r, rel=0.05)
    np.testing.assert_allclose(rb.acceleration_body_m_s2, np.cross(s.nu[3:], s.nu[:3]), atol=2e-3)
    # from rest with full thrust: forward acceleration
    s0 = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]), rpm=1525.0)
    s1 = dyn.step(s0, ActuatorCommand(0.0, 0.0, 1525.0), dt_s=0.02)
    assert s1.acceleration_body_m_s2[0] > 0.5


def test_state_copy_and_readonly(dyn: VehicleDynamics) -> None:
    s = dyn.initial_state(position_ned_m=np.array([1.0, 2.0, 3.0]), yaw_rad=0.5, surge_m_s=1.0)
    c = s.copy()
    assert c == s and c.vector is not s.vector
    with pytest.raises(ValueError):
        s.eta[0] = 5.0
    assert s.eta.shape == (6,) and s.nu.shape == (6,)
    assert s.yaw_rad == 0.5 and s.depth_m == 3.0 and s.surge_m_s == 1.0
    assert s.rpm == pytest.approx(REMUS.rpm_for_speed(1.0))
    assert "VehicleState" in repr(s)


def test_divergence_raises_named_error(dyn: VehicleDynamics) -> None:
    fast = VehicleState(np.array([0, 0, 10.0, 0, 0, 0]), np.array([25.0, 0, 0, 0, 0, 0]))
    with pytest.raises(PhysicsDivergedError, match="velocity"):
        dyn.step(fast, ActuatorCommand(), dt_s=0.02)
    flipping = VehicleState(np.array([0, 0, 10.0, 0, 1.5, 0]), np.array([1.0, 0, 0, 0, 3.0, 0]))
    with pytest.raises(PhysicsDivergedError, match="pitch"):
        dyn.step(flipping, ActuatorCommand(), dt_s=0.02, n_steps=50)
    # a fin servo far too fast for the step (T = 1 ms at dt = 20 ms, outside the RK4 region) stays
    # bounded: the rate limit and the saturation hold the fin states
    weird = dataclasses.replace(REMUS, fin_time_constant_s=0.001)
    s = VehicleDynamics(weird).initial_state(position_ned_m=np.array([0, 0, 10.0]), surge_m_s=1.0)
    s2 = VehicleDynamics(weird).step(s, ActuatorCommand(0.2, 0.0, 1000.0), dt_s=0.02, n_steps=10)
    assert np.all(np.isfinite(s2.vector))  # saturation keeps the fins bounded


def test_bad_inputs_raise_typed_errors(dyn: VehicleDynamics) -> None:
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]))
    with pytest.raises(ConfigError, match="current_ned_m_s"):
        dyn.step(s, ActuatorCommand(), current_ned_m_s=np.zeros(2))
    with pytest.raises(ConfigError, match="current_ned_m_s"):
        dyn.step(s, ActuatorCommand(), current_ned_m_s=np.array([0.1, np.nan, 0.0]))
    with pytest.raises(ConfigError, match="dt_s"):
        dyn.step(s, ActuatorCommand(), dt_s=0.0)
    with pytest.raises(ConfigError, match="dt_s"):
        dyn.step(s, ActuatorCommand(), dt_s=float("nan"))
    with pytest.raises(ConfigError, match="n_steps"):
        dyn.step(s, ActuatorCommand(), n_steps=-1)
    with pytest.raises(ConfigError, match="position_ned_m"):
        dyn.initial_state(position_ned_m=np.zeros(2))
    with pytest.raises(ParameterRangeError, match="rpm"):
        dyn.initial_state(rpm=2000.0)
    with pytest.raises(ConfigError, match="state"):
        VehicleState(np.array([0, 0, np.nan, 0, 0, 0]), np.zeros(6))
    with pytest.raises(ConfigError, match="eta"):
        VehicleState(np.zeros(5), np.zeros(6))


def test_actuator_command_validation() -> None:
    ok = ActuatorCommand.validated(REMUS, rudder_rad=math.radians(15.0), stern_rad=-0.1, rpm=1525.0)
    assert ok.rpm == 1525.0
    with pytest.raises(ParameterRangeError, match="rudder_rad"):
        ActuatorCommand.validated(REMUS, rudder_rad=math.radians(16.0))
    with pytest.raises(ParameterRangeError, match="stern_rad"):
        ActuatorCommand.validated(REMUS, stern_rad=-0.5)
    with pytest.raises(ParameterRangeError, match="rpm"):
        ActuatorCommand(0.0, 0.0, -1.0).check(REMUS)
    with pytest.raises(ParameterRangeError, match=r"\[0, 1525\]"):
        ActuatorCommand(0.0, 0.0, 1600.0).check(REMUS)
    # the same name works on an instance: it checks that command's own values
    cmd = ActuatorCommand(0.1, -0.1, 900.0)
    assert cmd.validated(REMUS) == cmd
    with pytest.raises(ParameterRangeError, match="rudder_rad"):
        ActuatorCommand(0.5, 0.0, 900.0).validated(REMUS)
