"""Current fields: divergence, vortex profile, Gauss–Markov statistics, composition."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.world.currents import (
    CurrentField,
    DoubleGyre,
    GaussMarkovTurbulence,
    LambOseenVortex,
    MeanderingJet,
    StratifiedCurrent,
    UniformCurrent,
)

H = 1e-3


def divergence_2d(component, pts: np.ndarray, t: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    en = np.array([H, 0.0, 0.0])
    ee = np.array([0.0, H, 0.0])
    dvn = component.velocity(pts + en, t, None)[:, 0] - component.velocity(pts - en, t, None)[:, 0]
    dve = component.velocity(pts + ee, t, None)[:, 1] - component.velocity(pts - ee, t, None)[:, 1]
    return np.asarray((dvn + dve) / (2 * H))


@pytest.mark.parametrize(
    "component",
    [
        LambOseenVortex((50.0, -20.0), 30.0, 0.4),
        DoubleGyre((0.0, 0.0), 300.0, 0.4, 0.25, 600.0),
        MeanderingJet((10.0, 0.0), 0.4, 0.5, 60.0, 50.0, 500.0, 0.05),
    ],
)
def test_stream_function_fields_are_divergence_free(component) -> None:  # type: ignore[no-untyped-def]
    pts = np.random.default_rng(1).uniform(-400, 400, (500, 3))
    speed = np.linalg.norm(component.velocity(pts, 123.0, None), axis=1).max()
    assert speed > 0.05
    assert np.abs(divergence_2d(component, pts, 123.0)).max() < 1e-6


def test_gyre_and_jet_velocity_are_derivatives_of_their_stream_function() -> None:
    pts = np.random.default_rng(2).uniform(-300, 300, (300, 3))
    for c in (DoubleGyre((0.0, 0.0), 250.0, 0.3), MeanderingJet((0.0, 0.0), 1.0, 0.6, 40.0, 30.0, 400.0)):
        en = np.array([H, 0.0, 0.0])
        ee = np.array([0.0, H, 0.0])
        v = c.velocity(pts, 7.0, None)
        v_north = (c.stream_function(pts + ee, 7.0) - c.stream_function(pts - ee, 7.0)) / (2 * H)
        v_east = -(c.stream_function(pts + en, 7.0) - c.stream_function(pts - en, 7.0)) / (2 * H)
        np.testing.assert_allclose(v[:, 0], v_north, atol=1e-6)
        np.testing.assert_allclose(v[:, 1], v_east, atol=1e-6)


def test_jet_core_flows_along_its_heading_at_peak_speed() -> None:
    jet = MeanderingJet((0.0, 0.0), math.radians(30.0), 0.6, 40.0, 0.0, 400.0)
    v = jet.velocity(np.array([[0.0, 0.0, 10.0], [300.0, 0.0, 10.0]]), 0.0, None)
    assert v[0, 0] == pytest.approx(0.6 * math.cos(math.radians(30)))
    assert v[0, 1] == pytest.approx(0.6 * math.sin(math.radians(30)))
    assert np.linalg.norm(v[1]) < 0.05  # far across the jet: almost still


def test_lamb_oseen_tangential_profile_and_direction() -> None:
    vortex = LambOseenVortex((0.0, 0.0), core_radius_m=20.0, peak_speed_m_s=0.5, clockwise=True)
    r = np.linspace(0.1, 200.0, 20_000)
    vt = vortex.tangential_speed_m_s(r)
    assert vt.max() == pytest.approx(0.5, rel=1e-6)
    assert r[np.argmax(vt)] == pytest.approx(1.1209 * 20.0, rel=1e-3)
    # far field ~ potential vortex Γ/(2πr), near the axis ~ solid-body rotation
    gamma = vortex.circulation_m2_s
    assert vortex.tangential_speed_m_s(400.0) == pytest.approx(gamma / (2 * math.pi * 400.0), rel=1e-9)
    assert vortex.tangential_speed_m_s(0.5) == pytest.approx(gamma / (2 * math.pi) * 0.5 / 20.0**2, rel=1e-3)
    # clockwise seen from above: north of the centre the water moves east
    v = vortex.velocity(np.array([[30.0, 0.0, 5.0]]), 0.0, None)[0]
    assert v[1] > 0 and abs(v[0]) < 1e-12 and v[2] == 0.0
    ccw = LambOseenVortex((0.0, 0.0), 20.0, 0.5, clockwise=False)
    assert ccw.velocity(np.array([[30.0, 0.0, 5.0]]), 0.0, None)[0, 1] < 0


def test_stratified_profile_interpolates_in_depth() -> None:
    c = StratifiedCurrent((0.0, 50.0), ((0.2, 0.0), (0.0, -0.2)))
    v = c.velocity(np.array([[0, 0, -5.0], [0, 0, 25.0], [0, 0, 80.0]]), 0.0, None)
    np.testing.assert_allclose(v, [[0.2, 0, 0], [0.1, -0.1, 0], [0, -0.2, 0]])


def test_gauss_markov_stationary_variance_and_correlation() -> None:
    sigma = (0.2, 0.1, 0.05)
    tau = 10.0
    dt = 2.0
    field = CurrentField((GaussMarkovTurbulence(sigma, tau),))
    rng = np.random.default_rng(0)
    state = field.initial_state(rng)
    n = 40_000
    xs = np.empty((n, 3))
    for k in range(n):
        state = field.advance(state, dt, rng)
        xs[k] = field.velocity_ned_m_s(np.zeros(3), k * dt, state)
    # Effective sample size ~ n (1 - a) / (1 + a) ≈ 4000: std of the variance estimate ≈ 2.2 %.
    np.testing.assert_allclose(xs.std(axis=0), sigma, rtol=0.06)
    a = math.exp(-dt / tau)
    lag1 = np.mean(xs[1:, 0] * xs[:-1, 0]) / np.mean(xs[:, 0] ** 2)
    assert lag1 == pytest.approx(a, abs=0.03)


def test_fields_compose_and_shapes() -> None:
    u = CurrentField((UniformCurrent((0.1, 0.2, 0.0)),))
    v = CurrentField((LambOseenVortex((0.0, 0.0), 10.0, 0.3),))
    both = u + v
    p = np.array([[15.0, 5.0, 3.0], [-4.0, 9.0, 1.0]])
    st = both.initial_state(np.random.default_rng(0))
    np.testing.assert_allclose(
        both.velocity_ned_m_s(p, 0.0, st), u.velocity_ned_m_s(p, 0.0) + v.velocity_ned_m_s(p, 0.0)
    )
    assert both.velocity_ned_m_s(p[0], 0.0, st).shape == (3,)
    assert CurrentField().velocity_ned_m_s(p, 0.0).shape == (2, 3)
    with pytest.raises(ConfigError, match="position_ned_m"):
        u.velocity_ned_m_s(np.zeros(2), 0.0)
    with pytest.raises(ConfigError, match="current_state"):
        both.velocity_ned_m_s(p, 0.0, u.initial_state(np.random.default_rng(0)))


def test_current_parameters_are_range_checked() -> None:
    with pytest.raises(ParameterRangeError, match=r"vortex\.core_radius_m"):
        LambOseenVortex((0.0, 0.0), 0.0, 0.3)
    with pytest.raises(ParameterRangeError, match=r"turbulence\.sigma_ned_m_s\.n"):
        GaussMarkovTurbulence((-0.1, 0.0, 0.0))
    with pytest.raises(ParameterRangeError, match=r"double_gyre\.epsilon"):
        DoubleGyre((0.0, 0.0), 100.0, 0.2, epsilon=0.9)
