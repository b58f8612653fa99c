"""DVL: bottom track, altitude from four Janus beams, water track = velocity relative to water."""

from __future__ import annotations

import numpy as np
import pytest

from oceanchat.sensors import NO_HIT, DVLReading, SensorSuite


def _dvl(rc, state, scenes, current=(0.0, 0.0, 0.0), **cfg) -> DVLReading:
    spec = {"type": "DVLSensor", "hz": 5, "velocity_sigma_m_s": 0.0, "water_track_sigma_m_s": 0.0,
            "range_sigma_m": 0.0, **cfg}
    suite = SensorSuite.from_config({"dvl": spec}, physics_hz=50)
    suite.reset(np.random.default_rng(0))
    return suite.observe(0, scenes.context(rc, state, current=current)).get("dvl", DVLReading)


def test_altitude_and_beams_over_flat_floor(scenes):
    rc = scenes.caster(scenes.floor_z(30.0))
    r = _dvl(rc, scenes.state_at((0.0, 0.0, 18.0)), scenes)
    assert r.altitude_m[0] == pytest.approx(12.0, abs=1e-6)
    assert np.allclose(r.beam_ranges_m, 12.0 / np.cos(np.radians(30.0)))
    assert r.beam_valid.tolist() == [1, 1, 1, 1] and r.bottom_valid[0] == 1


def test_bottom_track_in_body_frame(scenes):
    rc = scenes.caster(scenes.floor_z(30.0))
    state = scenes.state_at((0.0, 0.0, 20.0), (0.0, 0.0, 1.0), velocity_body_m_s=np.array([1.2, 0.1, -0.05]))
    r = _dvl(rc, state, scenes)
    assert np.allclose(r.values, [1.2, 0.1, -0.05])


def test_invalid_beyond_range(scenes):
    rc = scenes.caster(scenes.floor_z(300.0))
    r = _dvl(rc, scenes.state_at((0.0, 0.0, 20.0), velocity_body_m_s=np.array([1.0, 0, 0])), scenes)
    assert r.bottom_valid[0] == 0 and r.altitude_m[0] == NO_HIT
    assert np.all(r.beam_ranges_m == NO_HIT) and np.all(r.values == 0.0)
    assert r.fresh  # water track still measured
    assert np.allclose(r.water_track_m_s, [1.0, 0.0, 0.0])


@pytest.mark.parametrize("yaw_deg", [0.0, 90.0, -135.0])
def test_water_track_is_minus_current_at_rest(scenes, yaw_deg):
    rc = scenes.caster(scenes.floor_z(30.0))
    current_ned = np.array([0.4, -0.2, 0.0])
    yaw = np.radians(yaw_deg)
    r = _dvl(rc, scenes.state_at(euler=(0.0, 0.0, yaw)), scenes, current=current_ned)
    c, s = np.cos(yaw), np.sin(yaw)
    current_body = np.array([c * current_ned[0] + s * current_ned[1], -s * current_ned[0] + c * current_ned[1], 0.0])
    assert np.allclose(r.water_track_m_s, -current_body)
    assert np.allclose(r.values, 0.0)  # at rest over ground


def test_three_beams_suffice_two_do_not(scenes):
    # A wall just ahead at shallow depth: the floor is out of range, only forward-tilted beams could hit.
    rc = scenes.caster(scenes.floor_z(30.0), scenes.wall_x(0.5))
    r = _dvl(rc, scenes.state_at((0.0, 0.0, 20.0)), scenes, max_range_m=5.0)
    # forward beams (azimuth 45 and 315 deg) hit the wall, aft ones see nothing within 5 m
    assert r.beam_valid.tolist() == [1, 0, 0, 1]
    assert r.bottom_valid[0] == 0
