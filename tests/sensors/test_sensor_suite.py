"""The suite: rates and freshness, fixed shapes, spaces, determinism and per-sensor noise streams."""

from __future__ import annotations

import numpy as np
import pytest

from oceanchat.sensors import RangeReading, SensorSuite, default_sensor_config


def _run(suite, rc, scenes, n_steps, physics_hz=50):
    out = []
    for k in range(n_steps):
        st = scenes.state_at((0.1 * k, 0.0, 20.0), velocity_body_m_s=np.array([1.0, 0.0, 0.0]))
        out.append(suite.observe(k, scenes.context(rc, st, time_s=k / physics_hz)))
    return out


def test_rates_and_freshness(scenes, wall_and_floor):
    suite = SensorSuite.from_config(None, 50)
    suite.reset(np.random.default_rng(0))
    obs = _run(suite, wall_and_floor, scenes, 100)
    for name in suite.names():
        period = suite.period_steps(name)
        fresh = [o[name].fresh for o in obs]
        if name == "gps":  # never a fix at 20 m
            assert not any(fresh)
            continue
        assert fresh == [k % period == 0 for k in range(100)], name
        # a stale reading is the last fresh one, unchanged
        for k in range(100):
            last = obs[k - k % period][name]
            assert obs[k][name].time_s == last.time_s == (k - k % period) / 50
            assert np.array_equal(obs[k][name].values, last.values)
    assert obs[0].fresh_names() == ["range", "depth_camera", "dvl", "imu", "depth", "compass"]
    assert obs[1].fresh_names() == ["imu"]


def test_fixed_shapes_and_space(scenes, wall_and_floor):
    cfg = default_sensor_config()
    cfg["rgb"].update(enabled=True, width_px=16, height_px=12)
    cfg["loc"] = {"type": "LocationSensor", "hz": 5}
    suite = SensorSuite.from_config(cfg, 50)
    suite.reset(np.random.default_rng(0))
    space = suite.observation_space()
    assert set(space.spaces) == set(suite.names())
    shapes = None
    for o in _run(suite, wall_and_floor, scenes, 30):
        arrays = o.as_arrays()
        assert space.contains(arrays), o.step_index
        s = {(n, f): a.shape for n, d in arrays.items() for f, a in d.items()}
        shapes = shapes or s
        assert s == shapes
    assert shapes[("rgb", "values")] == (12, 16, 3)
    assert shapes[("depth_camera", "values")] == (48, 64)
    assert shapes[("range", "values")] == (8,)
    # before any measurement (fresh suite, odd step) the keys are all there, with flags down
    suite.reset(np.random.default_rng(0))
    o = suite.observe(1, scenes.context(wall_and_floor, scenes.state_at()))
    assert space.contains(o.as_arrays())
    assert o["range"].time_s == -1.0 and not o["range"].fresh
    assert np.all(o.get("range", RangeReading).valid == 0)


def test_same_seed_same_readings_other_seed_differs(scenes, wall_and_floor):
    def arrays(seed):
        suite = SensorSuite.from_config(None, 50)
        suite.reset(np.random.default_rng(seed))
        return [o.as_arrays() for o in _run(suite, wall_and_floor, scenes, 30)]

    a, b, c = arrays(7), arrays(7), arrays(8)
    flat = lambda xs: np.concatenate([v.ravel().astype(float) for o in xs for d in o.values() for v in d.values()])  # noqa: E731
    assert np.array_equal(flat(a), flat(b))
    assert not np.array_equal(flat(a), flat(c))


def test_adding_a_sensor_keeps_other_noise(scenes, wall_and_floor):
    base = {"range": {"type": "RangeFinderSensor", "noise_sigma_m": 0.1},
            "imu": {"type": "IMUSensor", "hz": 50}}
    more = {"depth": {"type": "DepthSensor", "hz": 50}, **base, "compass": {"type": "CompassSensor", "hz": 50}}
    s1, s2 = SensorSuite.from_config(base, 50), SensorSuite.from_config(more, 50)
    s1.reset(np.random.default_rng(5))
    s2.reset(np.random.default_rng(5))
    o1 = _run(s1, wall_and_floor, scenes, 20)
    o2 = _run(s2, wall_and_floor, scenes, 20)
    for a, b in zip(o1, o2, strict=True):
        assert np.array_equal(a["range"].values, b["range"].values)
        assert np.array_equal(a["imu"].values, b["imu"].values)


def test_readings_are_read_only(scenes, wall_and_floor):
    suite = SensorSuite.from_config(None, 50)
    suite.reset(np.random.default_rng(0))
    o = suite.observe(0, scenes.context(wall_and_floor, scenes.state_at()))
    with pytest.raises(ValueError):
        o["range"].values[0] = 3.0


def test_steps_until_due_lands_on_due_steps():
    suite = SensorSuite.from_config({"range": {"hz": 10}, "dvl": {"hz": 5}, "gps": {"hz": 1}}, 50)
    periods = [suite.period_steps(n) for n in suite.names()]
    for k in range(1, 120):
        n = suite.steps_until_due(k)
        landing = k + n - 1
        assert n >= 1 and any(landing % p == 0 for p in periods)
        assert not any(m % p == 0 for m in range(k, landing) for p in periods)


def test_reading_conveniences(scenes, wall_and_floor):
    from oceanchat.sensors import DVLReading, ScalarReading

    suite = SensorSuite.from_config(None, 50)
    suite.reset(np.random.default_rng(0))
    o = suite.observe(0, scenes.context(wall_and_floor, scenes.state_at()))
    dvl = o.get("dvl", DVLReading)
    assert dvl.velocity_valid and dvl.altitude_valid and dvl.velocity_body_m_s is dvl.values
    assert np.all(o.get("range", RangeReading).max_range_m == 50.0)
    assert o.get("depth", ScalarReading).value == pytest.approx(20.0, abs=0.2)
    with pytest.raises(Exception, match="no sensor named"):
        o["sonar"]
