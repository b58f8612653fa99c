"""Heading, depth and speed autopilots reach their setpoints on both presets."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.core.errors import ParameterRangeError
from oceanchat.vehicle import Autopilot, AutopilotSetpoint, VehicleDynamics, load_preset


def _fly(name: str, setpoint: AutopilotSetpoint, seconds: float, start_depth_m: float = 10.0,
         current: np.ndarray | None = None) -> list[tuple[float, float, float, float, float]]:
    p = load_preset(name)
    dyn, ap = VehicleDynamics(p), Autopilot(p)
    ap.reset()
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, start_depth_m]), surge_m_s=p.cruise_speed_m_s)
    out = []
    for _ in range(round(seconds * 10)):  # control at 10 Hz, physics at 50 Hz
        cmd = ap.update(s, setpoint, 0.1)
        assert abs(cmd.rudder_rad) <= p.max_fin_rad and abs(cmd.stern_rad) <= p.max_fin_rad
        assert 0.0 <= cmd.rpm <= p.max_rpm
        s = dyn.step(s, cmd, current_ned_m_s=current, dt_s=0.02, n_steps=5)
        out.append((s.time_s, s.yaw_rad, s.depth_m, s.surge_m_s, s.pitch_rad))
    return out


@pytest.mark.parametrize("name", ["remus100", "ecomapper"])
def test_heading_and_depth_reach_setpoint(name: str) -> None:
    sp = AutopilotSetpoint(heading_rad=math.radians(120.0), depth_m=25.0, speed_m_s=1.2)
    h = np.array(_fly(name, sp, 120.0))
    yaw_err = np.degrees(np.abs((h[:, 1] - sp.heading_rad + np.pi) % (2 * np.pi) - np.pi))
    last = h[:, 0] > 90.0
    assert yaw_err[last].max() < 2.0
    assert np.abs(h[last, 2] - 25.0).max() < 0.5
    assert np.abs(h[last, 3] - 1.2).max() < 0.05
    assert np.degrees(yaw_err).max() < 1e9  # finite throughout
    # bounded overshoot: never more than 10 deg past the target, never deeper than 27 m
    assert h[:, 2].max() < 27.0
    signed = np.degrees((h[:, 1] - sp.heading_rad + np.pi) % (2 * np.pi) - np.pi)
    assert signed.max() < 10.0


def test_heading_wraps_the_short_way() -> None:
    # from 0 deg to -170 deg: turn to port (negative yaw rate), not 190 deg to starboard
    sp = AutopilotSetpoint(heading_rad=math.radians(-170.0), depth_m=10.0, speed_m_s=1.5)
    h = np.array(_fly("remus100", sp, 20.0))
    assert h[20, 1] < 0.0  # after 2 s the yaw is negative
    assert np.all(h[:100, 1] < 0.1)


def test_depth_holds_in_a_cross_current() -> None:
    sp = AutopilotSetpoint(heading_rad=0.0, depth_m=15.0, speed_m_s=1.5)
    h = np.array(_fly("remus100", sp, 100.0, start_depth_m=5.0, current=np.array([0.0, 0.4, 0.0])))
    last = h[:, 0] > 70.0
    assert np.abs(h[last, 2] - 15.0).max() < 0.5
    # the heading autopilot holds the heading (the vehicle crabs; guidance would correct the track)
    assert np.degrees(np.abs(h[last, 1])).max() < 2.0


def test_reset_clears_integrators() -> None:
    p = load_preset("remus100")
    dyn, ap = VehicleDynamics(p), Autopilot(p)
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]), surge_m_s=1.5)
    sp = AutopilotSetpoint(heading_rad=1.0, depth_m=30.0, speed_m_s=1.5)
    first = ap.update(s, sp, 0.1)
    for _ in range(50):
        ap.update(s, sp, 0.1)
    wound = ap.update(s, sp, 0.1)
    ap.reset()
    again = ap.update(s, sp, 0.1)
    assert again == first
    assert wound != first or abs(first.rudder_rad) == p.max_fin_rad


def test_speed_map_feed_forward() -> None:
    p = load_preset("ecomapper")
    ap = Autopilot(p)
    assert ap.rpm_for_speed(0.0) == 0.0
    assert ap.rpm_for_speed(p.cruise_speed_m_s) == pytest.approx(p.cruise_rpm, rel=0.01)
    assert ap.rpm_for_speed(10.0) == p.max_rpm


def test_setpoint_validation() -> None:
    p = load_preset("ecomapper")
    sp = AutopilotSetpoint.validated(p, heading_rad=4.0, depth_m=50.0, speed_m_s=1.3)
    assert -math.pi <= sp.heading_rad < math.pi
    with pytest.raises(ParameterRangeError, match="depth_m"):
        AutopilotSetpoint.validated(p, heading_rad=0.0, depth_m=150.0, speed_m_s=1.0)
    with pytest.raises(ParameterRangeError, match="speed_m_s"):
        AutopilotSetpoint.validated(p, heading_rad=0.0, depth_m=10.0, speed_m_s=3.0)
