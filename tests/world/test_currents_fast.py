"""The single-point and still-field paths of CurrentField give the same floats (bit for bit) as the
straightforward evaluation: (N,3) points, a zero array, one component added after another."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.world.currents import (
    CurrentField,
    CurrentState,
    DoubleGyre,
    GaussMarkovTurbulence,
    LambOseenVortex,
    MeanderingJet,
    StratifiedCurrent,
    UniformCurrent,
)

COMPONENTS = {
    "uniform": UniformCurrent((0.1, -0.2, 0.03)),
    "uniform_signed_zeros": UniformCurrent((-0.0, 0.0, -0.0)),
    "stratified": StratifiedCurrent((0.0, 20.0, 60.0), ((0.3, 0.0), (0.1, -0.2), (0.0, 0.05))),
    "vortex": LambOseenVortex((50.0, -20.0), 30.0, 0.4),
    "vortex_ccw": LambOseenVortex((0.0, 0.0), 12.0, 0.25, clockwise=False),
    "gyre": DoubleGyre((0.0, 0.0), 300.0, 0.4, 0.25, 600.0),
    "jet": MeanderingJet((10.0, 0.0), 0.4, 0.5, 60.0, 50.0, 500.0, 0.05),
    "turbulence": GaussMarkovTurbulence((0.04, 0.04, 0.01), 60.0),
}

FIELDS = {
    "still": CurrentField(),
    **{name: CurrentField((c,)) for name, c in COMPONENTS.items()},
    "canyon_currents": CurrentField((COMPONENTS["uniform"], COMPONENTS["vortex"], COMPONENTS["turbulence"])),
    "everything": CurrentField(tuple(COMPONENTS.values())),
}


def reference_velocity(
    field: CurrentField, point: np.ndarray, time_s: float, state: CurrentState | None
) -> np.ndarray:
    """The general path written out: (1,3) points, a zero array, each component added in turn."""
    p = np.atleast_2d(np.asarray(point, dtype=float))
    states = state.components if state is not None else (None,) * len(field.components)
    out = np.zeros_like(p)
    for c, s in zip(field.components, states, strict=True):
        out += c.velocity(p, float(time_s), s)
    return out[0]


def reference_advance(
    field: CurrentField, state: CurrentState, dt_s: float, rng: np.random.Generator
) -> CurrentState:
    parts = []
    for c, s in zip(field.components, state.components, strict=True):
        if isinstance(c, GaussMarkovTurbulence) and s is not None:
            a = math.exp(-dt_s / c.correlation_time_s)
            parts.append(a * s + np.asarray(c.sigma_ned_m_s) * math.sqrt(1 - a * a) * rng.standard_normal(3))
        else:
            parts.append(s)
    return CurrentState(tuple(parts))


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_single_point_equals_reference_bit_for_bit(name: str) -> None:
    field = FIELDS[name]
    rng = np.random.default_rng(3)
    state = field.initial_state(np.random.default_rng(4))
    pts = rng.uniform(-400.0, 400.0, (200, 3))
    pts[:, 2] = rng.uniform(-5.0, 80.0, 200)
    pts[0] = (50.0, -20.0, 10.0)  # the vortex centre (r = 0)
    pts[1] = (0.0, 0.0, 0.0)
    for k, p in enumerate(pts):
        t = 0.1 * k
        fast = field.velocity_ned_m_s(p, t, state)
        assert fast.shape == (3,) and fast.dtype == np.float64
        assert same_bits(fast, reference_velocity(field, p, t, state))
        # the (N,3) path of the same point, and a read-only view (what the simulator passes)
        assert same_bits(fast, field.velocity_ned_m_s(p[None, :], t, state)[0])
        view = np.concatenate([p, [1.0, 2.0, 3.0]])[:3]
        view.setflags(write=False)
        assert same_bits(field.velocity_ned_m_s(view, t, state), fast)


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_batched_points_unchanged(name: str) -> None:
    field = FIELDS[name]
    state = field.initial_state(np.random.default_rng(5))
    pts = np.random.default_rng(6).uniform(-300.0, 300.0, (64, 3))
    batched = field.velocity_ned_m_s(pts, 42.0, state)
    for p, v in zip(pts, batched, strict=True):
        assert same_bits(field.velocity_ned_m_s(p, 42.0, state), v)


def test_signed_zeros_are_those_of_the_reference() -> None:
    field = FIELDS["uniform_signed_zeros"]
    v = field.velocity_ned_m_s(np.array([1.0, 2.0, 3.0]), 0.0)
    assert same_bits(v, np.zeros(3))  # 0 + (-0) = +0, as in the general path
    assert not any(math.copysign(1.0, x) < 0 for x in v)


def test_other_inputs_take_the_general_path() -> None:
    field = FIELDS["everything"]
    state = field.initial_state(np.random.default_rng(7))
    p = np.array([12.0, -30.0, 20.0])
    fast = field.velocity_ned_m_s(p, 3.0, state)
    assert same_bits(field.velocity_ned_m_s([12.0, -30.0, 20.0], 3.0, state), fast)
    assert same_bits(field.velocity_ned_m_s(p.astype(np.float32), 3.0, state), fast)
    assert same_bits(field.velocity_ned_m_s(np.array([12, -30, 20]), 3.0, state), fast)


def test_still_field_returns_fresh_zeros() -> None:
    field = CurrentField()
    a = field.velocity_ned_m_s(np.array([1.0, 2.0, 3.0]), 0.0)
    assert same_bits(a, np.zeros(3)) and a.flags.writeable
    a[0] = 5.0
    assert field.velocity_ned_m_s(np.array([1.0, 2.0, 3.0]), 0.0)[0] == 0.0


def test_fast_path_still_validates() -> None:
    field = FIELDS["canyon_currents"]
    with pytest.raises(ConfigError):
        field.velocity_ned_m_s(np.zeros(3), 0.0, CurrentState((None,)))
    with pytest.raises(ConfigError):  # turbulence without its state
        field.velocity_ned_m_s(np.zeros(3), 0.0)
    with pytest.raises(ConfigError):
        field.velocity_ned_m_s(np.zeros(4), 0.0)


def test_uniform_result_is_not_the_cached_array() -> None:
    field = FIELDS["uniform"]
    v = field.velocity_ned_m_s(np.zeros(3), 0.0)
    v += 1.0
    assert same_bits(field.velocity_ned_m_s(np.zeros(3), 0.0), np.array([0.1, -0.2, 0.03]))
    comp = COMPONENTS["uniform"]
    out = comp.velocity(np.zeros((2, 3)), 0.0, None)
    out[:] = 9.0
    assert same_bits(comp.velocity(np.zeros((1, 3)), 0.0, None)[0], np.array([0.1, -0.2, 0.03]))


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_advance_equals_reference(name: str) -> None:
    field = FIELDS[name]
    state = field.initial_state(np.random.default_rng(8))
    ref_state = state
    rng = np.random.default_rng(9)
    ref_rng = np.random.default_rng(9)
    for k in range(50):
        dt = 0.02 * (1 + k % 5)
        state = field.advance(state, dt, rng)
        ref_state = reference_advance(field, ref_state, dt, ref_rng)
        for s, r in zip(state.components, ref_state.components, strict=True):
            assert (s is None and r is None) or same_bits(np.asarray(s), np.asarray(r))
    # the same number of draws were taken
    assert rng.standard_normal() == ref_rng.standard_normal()


def test_deterministic_field_advance_returns_the_same_state() -> None:
    for name in ("still", "uniform", "vortex", "gyre"):
        field = FIELDS[name]
        state = field.initial_state(np.random.default_rng(0))
        assert field.advance(state, 0.1, np.random.default_rng(0)) is state


def test_advance_checks_dt_and_state() -> None:
    field = FIELDS["canyon_currents"]
    state = field.initial_state(np.random.default_rng(0))
    rng = np.random.default_rng(0)
    for bad in (-0.1, math.nan, math.inf):
        with pytest.raises((ConfigError, ParameterRangeError)):
            field.advance(state, bad, rng)
    with pytest.raises(ConfigError):
        field.advance(CurrentState((None,)), 0.1, rng)
    with pytest.raises(ConfigError):
        FIELDS["still"].advance(CurrentState((None,)), 0.1, rng)
    # non-float time steps are accepted as before
    a = field.advance(state, np.float64(0.1), np.random.default_rng(1))
    b = field.advance(state, 0.1, np.random.default_rng(1))
    assert same_bits(np.asarray(a.components[2]), np.asarray(b.components[2]))
    assert field.advance(state, 0, np.random.default_rng(1)).components[2] is not None


def test_vortex_circulation_formula() -> None:
    for v in (COMPONENTS["vortex"], COMPONENTS["vortex_ccw"]):
        assert isinstance(v, LambOseenVortex)
        g = (
            v.peak_speed_m_s
            * 2.0
            * math.pi
            * v.core_radius_m
            / ((1.0 - math.exp(-(1.1209059099**2))) / 1.1209059099)
        )
        assert v.circulation_m2_s == (g if v.clockwise else -g)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # r ~ 1e-323: inf * 0 = NaN both ways
@pytest.mark.parametrize("name", ["vortex", "vortex_ccw"])
def test_vortex_single_point_at_all_scales(name: str) -> None:
    field = FIELDS[name]
    vortex = COMPONENTS[name]
    assert isinstance(vortex, LambOseenVortex)
    rng = np.random.default_rng(11)
    centre = np.array([*vortex.centre_ne_m, 0.0])
    scales = 10.0 ** rng.uniform(-300.0, 6.0, 3000)
    angles = rng.uniform(-math.pi, math.pi, 3000)
    offsets = np.column_stack([scales * np.cos(angles), scales * np.sin(angles), rng.uniform(0, 50, 3000)])
    pts = np.vstack(
        [
            centre + offsets,
            centre,
            centre + np.array([5e-324, 0.0, 0.0]),
            centre + np.array([0.0, -5e-324, 1.0]),
        ]
    )
    for p in pts:
        assert same_bits(field.velocity_ned_m_s(p, 0.0), reference_velocity(field, p, 0.0, None))
    batched = field.velocity_ned_m_s(pts, 0.0)
    for p, v in zip(pts, batched, strict=True):
        assert same_bits(field.velocity_ned_m_s(p, 0.0), v)
