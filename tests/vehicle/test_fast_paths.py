"""The cached / shortened paths of the vehicle model give the same floats (bit for bit) as the
straightforward computation: parameter matrices, the dynamics step, LOS guidance."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError
from oceanchat.vehicle import ActuatorCommand, LOSGuidance, VehicleDynamics, list_presets, load_preset
from oceanchat.vehicle.params import VehicleParams


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


# ---- parameters ---------------------------------------------------------------------------------
def skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def reference_mrb(p: VehicleParams) -> np.ndarray:
    m = p.mass_kg
    s = skew(np.asarray(p.r_bg_m, dtype=float))
    mrb = np.zeros((6, 6))
    mrb[:3, :3] = m * np.eye(3)
    mrb[:3, 3:] = -m * s
    mrb[3:, :3] = m * s
    mrb[3:, 3:] = np.diag(p.inertia_kg_m2) - m * s @ s
    return mrb


def reference_damping(p: VehicleParams) -> np.ndarray:
    m = reference_mrb(p) + np.diag(p.added_mass)
    gm_w = p.weight_n * p.metacentric_height_m
    w_roll = math.sqrt(gm_w / m[3, 3])
    w_pitch = math.sqrt(gm_w / m[4, 4])
    return np.array(
        [
            m[0, 0] / p.t_surge_s,
            m[1, 1] / p.t_sway_s,
            m[2, 2] / p.t_heave_s,
            m[3, 3] * 2.0 * p.zeta_roll * w_roll,
            m[4, 4] * 2.0 * p.zeta_pitch * w_pitch,
            m[5, 5] / p.t_yaw_s,
        ]
    )


def reference_surge_force(p: VehicleParams, u: float, rpm: float) -> float:
    rho = p.rho_kg_m3
    n = rpm / 60.0
    dp = p.prop_diameter_m
    va = (1.0 - p.wake_fraction) * u
    ktj = (p.kt_jmax - p.kt0) / p.j_max
    thrust = (
        rho * dp**4 * (p.kt0 * n * n + ktj * (va / dp) * n) if n > 0 else rho * dp**4 * p.kt0 * abs(n) * n
    )
    s = p.lift_area_m2
    b = p.diameter_m / 2.0
    cd0 = p.hull_drag_coefficient * math.pi * b * b / s
    drag = 0.5 * rho * u * abs(u) * s * cd0
    d_lin = reference_damping(p)[0] * math.exp(-p.linear_damping_fade_s_m * abs(u)) * u
    return float((1.0 - p.thrust_deduction) * thrust - drag - d_lin)


@pytest.mark.parametrize("name", list_presets())
def test_parameter_matrices_equal_the_formulas(name: str) -> None:
    p = load_preset(name)
    for _ in range(2):  # first computed, then cached
        assert same_bits(p.rigid_body_mass_matrix(), reference_mrb(p))
        assert same_bits(p.mass_matrix(), reference_mrb(p) + np.diag(p.added_mass))
        assert same_bits(p.linear_damping(), reference_damping(p))


@pytest.mark.parametrize("name", list_presets())
def test_parameter_matrices_are_fresh_writable_copies(name: str) -> None:
    p = load_preset(name)
    for get in (p.rigid_body_mass_matrix, p.mass_matrix, p.linear_damping):
        a = get()
        assert a.flags.writeable and a is not get()
        a[...] = 123.0
        assert not np.any(get() == 123.0)
    # equality and hashing see the fields only, not the cache
    q = load_preset(name)
    assert p == q


@pytest.mark.parametrize("name", list_presets())
def test_surge_map_equals_the_formulas(name: str) -> None:
    p = load_preset(name)
    for u in (0.0, 0.3, 1.0, 1.3, 2.2):
        for rpm in (0.0, 300.0, p.cruise_rpm, p.max_rpm):
            assert p._surge_force_n(u, rpm) == reference_surge_force(p, u, rpm)
    lo, hi = 0.0, p.max_rpm
    speed = 1.1
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if reference_surge_force(p, speed, mid) > 0.0:
            hi = mid
        else:
            lo = mid
    assert p.rpm_for_speed(speed) == 0.5 * (lo + hi)


# ---- dynamics -----------------------------------------------------------------------------------
def test_step_reuses_a_held_command_without_changing_results() -> None:
    params = load_preset("remus100")
    dyn_held = VehicleDynamics(params)
    dyn_fresh = VehicleDynamics(params)
    s_held = dyn_held.initial_state((0.0, 0.0, 10.0), yaw_rad=0.3, surge_m_s=1.2)
    s_fresh = s_held.copy()
    commands = [ActuatorCommand(0.1, -0.05, 1200.0), ActuatorCommand(-0.2, 0.1, 900.0), ActuatorCommand()]
    current = np.array([0.1, -0.2, 0.01])
    for k in range(60):
        cmd = commands[(k // 4) % 3]  # each held for 4 chunks, then a new one
        n = 1 + k % 3
        s_held = dyn_held.step(s_held, cmd, current, 0.02, n_steps=n)
        fresh = ActuatorCommand(cmd.rudder_rad, cmd.stern_rad, cmd.rpm)
        s_fresh = dyn_fresh.step(s_fresh, fresh, current.tolist(), 0.02, n_steps=n)
        assert same_bits(s_held.vector, s_fresh.vector)
        assert same_bits(s_held.acceleration_body_m_s2, s_fresh.acceleration_body_m_s2)
        assert s_held.time_s == s_fresh.time_s
    assert not s_held.vector.flags.writeable and not s_held.acceleration_body_m_s2.flags.writeable
    assert type(s_held).__name__ == "VehicleState"


def test_step_still_checks_its_inputs() -> None:
    dyn = VehicleDynamics(load_preset("remus100"))
    s = dyn.initial_state()
    cmd = ActuatorCommand(rpm=800.0)
    with pytest.raises(ConfigError):
        dyn.step(s, cmd, np.array([0.0, math.nan, 0.0]))
    with pytest.raises(ConfigError):
        dyn.step(s, cmd, np.zeros(2))
    with pytest.raises(ConfigError):
        dyn.step(s, cmd, np.zeros(3), dt_s=0.0)
    # float32 and integer currents are converted as before
    a = dyn.step(s, cmd, np.array([0.1, 0.0, 0.0], dtype=np.float32))
    b = dyn.step(s, cmd, np.array([0.1, 0.0, 0.0], dtype=np.float32).astype(np.float64))
    assert same_bits(a.vector, b.vector)
    assert same_bits(dyn.step(s, cmd, np.array([1, 0, 0])).vector, dyn.step(s, cmd, [1.0, 0.0, 0.0]).vector)


# ---- guidance -----------------------------------------------------------------------------------
class ReferenceLOS:
    """LOS guidance with numpy arrays throughout (the straightforward version)."""

    def __init__(self, wps: np.ndarray, lookahead_m: float, acceptance_radius_m: float) -> None:
        self.wps = np.asarray(wps, dtype=float)
        self.la = lookahead_m
        self.acc = acceptance_radius_m
        self.index = 0
        self.start: np.ndarray | None = None
        self.done = False
        self.path_angle = 0.0

    def update(self, position: np.ndarray) -> tuple[float, float, bool]:
        pos = np.asarray(position, dtype=np.float64)
        if self.start is None:
            self.start = pos.copy()
        wps = self.wps
        while not self.done:
            a = self.start if self.index == 0 else wps[self.index - 1]
            b = wps[self.index]
            dn, de = b[0] - a[0], b[1] - a[1]
            seg_len = math.hypot(dn, de)
            dist = math.hypot(b[0] - pos[0], b[1] - pos[1])
            along = ((pos[0] - a[0]) * dn + (pos[1] - a[1]) * de) / seg_len if seg_len > 1e-9 else 0.0
            if dist <= self.acc or along >= seg_len:
                self.index += 1
                if self.index >= wps.shape[0]:
                    self.done = True
                continue
            ang = math.atan2(de, dn)
            self.path_angle = ang
            e = -(pos[0] - a[0]) * math.sin(ang) + (pos[1] - a[1]) * math.cos(ang)
            heading = ang - math.atan(e / self.la)
            frac = min(max(along / seg_len, 0.0), 1.0)
            depth = float(a[2] + frac * (b[2] - a[2]))
            return float((heading + math.pi) % (2.0 * math.pi) - math.pi), depth, False
        return float(self.path_angle), float(wps[-1][2]), True


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n_wp=st.integers(1, 6))
def test_guidance_equals_reference(seed: int, n_wp: int) -> None:
    rng = np.random.default_rng(seed)
    wps = np.cumsum(rng.uniform(-60.0, 60.0, (n_wp, 3)), axis=0)
    wps[:, 2] = rng.uniform(2.0, 40.0, n_wp)
    if n_wp > 2:
        wps[2] = wps[1]  # a zero-length segment
    g = LOSGuidance(wps, lookahead_m=8.0, acceptance_radius_m=3.0)
    ref = ReferenceLOS(wps, 8.0, 3.0)
    pos = rng.uniform(-20.0, 20.0, 3)
    for _ in range(300):
        out = g.update(pos)
        expected = ref.update(pos)
        assert out == expected
        assert all(type(x) is type(y) for x, y in zip(out, expected, strict=True))
        assert g.target_index == ref.index
        heading = out[0]
        pos = pos + np.array([2.0 * math.cos(heading), 2.0 * math.sin(heading), 0.3 * rng.standard_normal()])


def test_guidance_accepts_lists_and_views_and_rejects_bad_positions() -> None:
    wps = np.array([[100.0, 0.0, 20.0], [100.0, 100.0, 20.0]])
    a, b = LOSGuidance(wps), LOSGuidance(wps)
    x = np.array([0.0, 0.0, 5.0, 0.1, 0.2, 0.3])
    x.setflags(write=False)
    assert a.update(x[:3]) == b.update([0.0, 0.0, 5.0])
    assert a.update(np.array([10, 3, 6])) == b.update([10.0, 3.0, 6.0])
    assert a.cross_track_error_m([20.0, 2.0, 5.0]) == b.cross_track_error_m(np.array([20.0, 2.0, 5.0]))
    for bad in ([0.0, math.nan, 1.0], [0.0, 1.0], np.zeros((1, 3)), [math.inf, 0.0, 0.0]):
        with pytest.raises(ConfigError):
            a.update(bad)
    a.reset()
    assert a.update([50.0, 50.0, 5.0]) == LOSGuidance(wps).update([50.0, 50.0, 5.0])
