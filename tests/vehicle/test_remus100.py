"""The presets reproduce their reference figures (Fossen's REMUS 100; EcoMapper datasheet)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.vehicle import ActuatorCommand, VehicleDynamics, load_preset


def _steady_surge(name: str, rpm: float, seconds: int = 120) -> float:
    dyn = VehicleDynamics(load_preset(name))
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]))
    s = dyn.step(s, ActuatorCommand(0.0, 0.0, rpm), dt_s=0.02, n_steps=50 * seconds)
    return s.surge_m_s


@pytest.mark.parametrize(("rpm", "expected_m_s"), [(800.0, 1.34), (1525.0, 2.55)])
def test_remus100_steady_surge(rpm: float, expected_m_s: float) -> None:
    assert _steady_surge("remus100", rpm) == pytest.approx(expected_m_s, rel=0.03)


def test_remus100_turning_circle_41m() -> None:
    dyn = VehicleDynamics(load_preset("remus100"))
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]))
    cmd = ActuatorCommand(math.radians(15.0), 0.0, 1000.0)
    s = dyn.step(s, cmd, dt_s=0.02, n_steps=50 * 150)  # settle
    pts = []
    for _ in range(100):  # 100 s, more than one full circle
        s = dyn.step(s, cmd, dt_s=0.02, n_steps=50)
        pts.append(s.position_ned_m[:2].copy())
    xy = np.array(pts)
    # algebraic (Kasa) circle fit
    a = np.c_[2 * xy, np.ones(len(xy))]
    c = np.linalg.lstsq(a, (xy**2).sum(axis=1), rcond=None)[0]
    radius = math.sqrt(c[2] + c[0] ** 2 + c[1] ** 2)
    residual = np.abs(np.hypot(xy[:, 0] - c[0], xy[:, 1] - c[1]) - radius).max()
    assert residual < 0.05  # it really is a steady circle
    assert 2 * radius == pytest.approx(41.0, rel=0.03)
    assert s.nu[5] > 0  # positive rudder turns to starboard (clockwise seen from above)


def test_ecomapper_cruise_speed_at_cruise_rpm() -> None:
    p = load_preset("ecomapper")
    assert _steady_surge("ecomapper", p.cruise_rpm) == pytest.approx(1.3, rel=0.03)
    assert _steady_surge("ecomapper", p.max_rpm) == pytest.approx(p.max_speed_m_s, rel=0.03)


def test_remus100_cruise_rpm_matches_cruise_speed() -> None:
    p = load_preset("remus100")
    assert _steady_surge("remus100", p.cruise_rpm) == pytest.approx(p.cruise_speed_m_s, rel=0.03)
