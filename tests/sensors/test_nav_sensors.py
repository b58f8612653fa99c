"""IMU, pressure depth, compass, GPS."""

from __future__ import annotations

import numpy as np
import pytest

from oceanchat.sensors import IMUReading, PositionReading, ScalarReading, SensorSuite


def _suite(cfg, physics_hz=50, seed=0) -> SensorSuite:
    s = SensorSuite.from_config(cfg, physics_hz)
    s.reset(np.random.default_rng(seed))
    return s


def test_imu_at_rest_reads_minus_gravity(scenes, wall_and_floor):
    suite = _suite({"imu": {"type": "IMUSensor", "hz": 50, "accel_sigma_m_s2": 0, "gyro_sigma_rad_s": 0,
                            "accel_bias_walk_m_s2_sqrt_s": 0, "gyro_bias_walk_rad_s_sqrt_s": 0}})
    r = suite.observe(0, scenes.context(wall_and_floor, scenes.state_at())).get("imu", IMUReading)
    assert np.allclose(r.linear_acceleration_m_s2, [0.0, 0.0, -9.80665])
    # pitched nose up 30°: gravity shows on x
    st = scenes.state_at(euler=(0.0, np.radians(30.0), 0.0), angular_velocity_body_rad_s=np.array([0.1, 0, -0.2]))
    r = suite.observe(1, scenes.context(wall_and_floor, st)).get("imu", IMUReading)
    assert np.allclose(r.linear_acceleration_m_s2, [9.80665 * 0.5, 0.0, -9.80665 * np.cos(np.radians(30))])
    assert np.allclose(r.angular_velocity_rad_s, [0.1, 0.0, -0.2])
    assert np.allclose(r.values, np.concatenate([r.linear_acceleration_m_s2, r.angular_velocity_rad_s]))


def test_imu_bias_random_walk_grows(scenes, wall_and_floor):
    suite = _suite({"imu": {"type": "IMUSensor", "hz": 50, "accel_sigma_m_s2": 0, "gyro_sigma_rad_s": 0,
                            "gyro_bias_walk_rad_s_sqrt_s": 0.01}})
    ctx = scenes.context(wall_and_floor, scenes.state_at())
    w = np.array([suite.observe(k, ctx).get("imu", IMUReading).angular_velocity_rad_s for k in range(2000)])
    # 2000 samples at 50 Hz = 40 s: random-walk sigma 0.01 * sqrt(40) ~ 0.063 per axis; increments ~ 0.0014
    steps = np.diff(w, axis=0)
    assert steps.std() == pytest.approx(0.01 * np.sqrt(1 / 50), rel=0.1)
    assert np.abs(w[-1]).max() > 0.0


def test_depth_and_compass(scenes, wall_and_floor):
    suite = _suite({"depth": {"type": "DepthSensor", "Sigma": 0.0},
                    "compass": {"type": "CompassSensor", "sigma_deg": 0.0}})
    st = scenes.state_at((1.0, 2.0, 17.5), (0.0, 0.0, np.radians(200.0)))
    obs = suite.observe(0, scenes.context(wall_and_floor, st))
    assert obs.get("depth", ScalarReading).values[0] == pytest.approx(17.5)
    assert obs.get("compass", ScalarReading).values[0] == pytest.approx(np.radians(200.0) - 2 * np.pi)


def test_gps_only_at_surface(scenes, wall_and_floor):
    suite = _suite({"gps": {"type": "GPSSensor", "hz": 1, "sigma_m": 0.0}}, physics_hz=10)
    deep = scenes.state_at((5.0, 6.0, 10.0))
    r = suite.observe(0, scenes.context(wall_and_floor, deep)).get("gps", PositionReading)
    assert not r.fresh and r.fix[0] == 0 and r.time_s == -1.0
    surf = scenes.state_at((5.0, 6.0, 0.3))
    r = suite.observe(10, scenes.context(wall_and_floor, surf, time_s=1.0)).get("gps", PositionReading)
    assert r.fresh and r.fix[0] == 1 and np.allclose(r.values, [5.0, 6.0, 0.3]) and r.time_s == 1.0
    r = suite.observe(11, scenes.context(wall_and_floor, surf, time_s=1.1)).get("gps", PositionReading)
    assert not r.fresh and r.fix[0] == 1  # not due: last fix kept
    r = suite.observe(20, scenes.context(wall_and_floor, deep, time_s=2.0)).get("gps", PositionReading)
    assert not r.fresh and r.fix[0] == 0 and r.time_s == 1.0 and np.allclose(r.values, [5.0, 6.0, 0.3])


def test_gps_noise_level(scenes, wall_and_floor):
    suite = _suite({"gps": {"type": "GPSSensor", "hz": 10, "sigma_m": 2.0}}, physics_hz=10)
    ctx = scenes.context(wall_and_floor, scenes.state_at((0.0, 0.0, 0.0)))
    p = np.array([suite.observe(k, ctx).get("gps", PositionReading).values for k in range(500)])
    assert np.all(np.abs(p.mean(axis=0)) < 0.4)
    assert np.allclose(p.std(axis=0), 2.0, rtol=0.15)
