"""Range finders against flat walls and floors at known distances."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.sensors import NO_HIT, PAPER_BEAMS, RangeReading, SensorSuite


def _suite(**range_cfg) -> SensorSuite:
    cfg = {"range": {"type": "RangeFinderSensor", "hz": 10, "noise_sigma_m": 0.0, **range_cfg}}
    suite = SensorSuite.from_config(cfg, physics_hz=50)
    suite.reset(np.random.default_rng(1))
    return suite


def _ranges(suite, rc, state, scenes) -> RangeReading:
    return suite.observe(0, scenes.context(rc, state)).get("range", RangeReading)


def test_paper_beams_against_wall_and_floor(scenes, wall_and_floor):
    r = _ranges(_suite(), wall_and_floor, scenes.state_at(), scenes)
    names = [n for n, _, _ in PAPER_BEAMS]
    got = dict(zip(names, r.values, strict=True))
    assert got["forward"] == pytest.approx(10.0, abs=1e-6)
    assert got["down"] == pytest.approx(10.0, abs=1e-6)  # floor at 30 m, vehicle at 20 m
    for side in ("left", "right"):
        for deg in (30, 45, 60):
            assert got[f"{side}_{deg}"] == pytest.approx(10.0 / np.cos(np.radians(deg)), abs=1e-6)
    assert r.valid.tolist() == [1] * 8
    assert r.fresh and r.time_s == 0.0
    # the reported world beams reproduce the hit points
    pts = r.origins_ned_m + r.values[:, None] * r.directions_ned
    assert np.allclose(pts[0], [10.0, 0.0, 20.0])
    assert np.allclose(pts[1], [0.0, 0.0, 30.0])
    assert np.allclose(pts[2:, 0], 10.0)  # horizontal beams all end on the wall
    assert np.allclose(pts[2:6:2, 1], -pts[3:6:2, 1]) and pts[2, 1] < 0  # left is port (negative east)


def test_no_hit_reads_minus_one(scenes):
    rc = scenes.caster(scenes.wall_x(10.0))  # no floor
    r = _ranges(_suite(max_range_m=50.0), rc, scenes.state_at(), scenes)
    assert r.values[1] == NO_HIT and r.valid[1] == 0  # down sees nothing
    assert r.values[0] == pytest.approx(10.0)
    # beyond max range counts as no hit: the 60° beams need 20 m
    r2 = _ranges(_suite(max_range_m=15.0), rc, scenes.state_at(), scenes)
    assert r2.values[0] == pytest.approx(10.0)
    assert r2.values[6] == NO_HIT and r2.values[7] == NO_HIT and r2.valid[6] == 0


def test_dropout_and_noise(scenes, wall_and_floor):
    r = _ranges(_suite(dropout_probability=1.0), wall_and_floor, scenes.state_at(), scenes)
    assert np.all(r.values == NO_HIT) and np.all(r.valid == 0)
    suite = SensorSuite.from_config({"range": {"type": "RangeFinderSensor", "noise_sigma_m": 0.5,
                                               "beams": [{"name": "f", "azimuth_deg": 0, "elevation_deg": 0}]}}, 10)
    suite.reset(np.random.default_rng(3))
    vals = np.array([suite.observe(k, scenes.context(wall_and_floor, scenes.state_at())).get("range", RangeReading)
                     .values[0] for k in range(400)])
    assert abs(vals.mean() - 10.0) < 0.1
    assert 0.4 < vals.std() < 0.6


def test_holoocean_laser_ring(scenes, wall_and_floor):
    r = _ranges(_suite(LaserCount=4, LaserAngle=0, LaserMaxDistance=25), wall_and_floor, scenes.state_at(), scenes)
    assert r.values.shape == (4,)
    assert r.values[0] == pytest.approx(10.0)  # forward first, then clockwise (starboard)
    assert r.values[1] == NO_HIT and r.values[2] == NO_HIT and r.values[3] == NO_HIT


@settings(max_examples=40, deadline=None)
@given(yaw_deg=st.floats(-60.0, 60.0), north_m=st.floats(-20.0, 5.0), pitch_deg=st.floats(-10.0, 10.0))
def test_forward_beam_follows_pose(scenes, wall_and_floor, yaw_deg, north_m, pitch_deg):
    """Forward beam to the wall x = 10: range = (10 - x) / (cos(yaw) cos(pitch)) while it hits the wall."""
    yaw, pitch = np.radians(yaw_deg), np.radians(pitch_deg)
    state = scenes.state_at((north_m, 3.0, 20.0), (0.0, pitch, yaw))
    expected = (10.0 - north_m) / (np.cos(yaw) * np.cos(pitch))
    r = _ranges(_suite(max_range_m=200.0), wall_and_floor, state, scenes)
    z_hit = 20.0 - expected * np.sin(pitch)
    if 0.0 < z_hit < 30.0:
        assert r.values[0] == pytest.approx(expected, rel=1e-6, abs=1e-6)
