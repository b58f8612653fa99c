"""The navigation sensors' error models: compass bias and deviation, DVL scale factor, velocity bias,
rated bottom-track altitude and dropouts. Each is checked against its parameters; with every term at
zero the readings are those of a sensor without the model (the v0 scenarios keep their numbers)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError
from oceanchat.sensors import DVLReading, ScalarReading, SensorSuite
from oceanchat.sensors.config import parse_suite_config


def _suite(cfg, seed=0) -> SensorSuite:
    s = SensorSuite.from_config(cfg, 50)
    s.reset(np.random.default_rng(seed))
    return s


def _compass_errors(suite, scenes, rc, yaws_rad) -> np.ndarray:
    """reading - true heading (wrapped) at each heading."""
    out = []
    for k, yaw in enumerate(yaws_rad):
        ctx = scenes.context(rc, scenes.state_at(euler=(0.0, 0.0, float(yaw))))
        r = suite.observe(5 * k, ctx).get("compass", ScalarReading)
        out.append(math.remainder(r.value - float(yaw), 2 * math.pi))
    return np.asarray(out)


def test_compass_bias_is_measured_over_a_run(scenes, wall_and_floor):
    cfg = {"compass": {"type": "CompassSensor", "hz": 10, "sigma_deg": 1.0, "bias_sigma_deg": 1.5}}
    suite = _suite(cfg, seed=3)
    bias = suite._states["compass"].extra["bias_rad"]
    err = _compass_errors(suite, scenes, wall_and_floor, np.full(4000, 0.7))
    # white noise of 1 deg over 4000 samples: the mean is the run's bias to ~0.016 deg (1 sigma)
    assert math.degrees(err.mean()) == pytest.approx(math.degrees(bias), abs=0.08)
    assert math.degrees(err.std()) == pytest.approx(1.0, rel=0.05)


def test_compass_bias_spread_over_runs_matches_its_sigma():
    biases = []
    for seed in range(400):
        suite = _suite({"compass": {"type": "CompassSensor", "bias_deg": 0.5, "bias_sigma_deg": 2.0}}, seed)
        biases.append(math.degrees(suite._states["compass"].extra["bias_rad"]))
    assert np.mean(biases) == pytest.approx(0.5, abs=0.3)
    assert np.std(biases) == pytest.approx(2.0, rel=0.1)


def test_compass_deviation_follows_heading(scenes, wall_and_floor):
    cfg = {"compass": {"type": "CompassSensor", "hz": 10, "sigma_deg": 0.0, "bias_deg": 0.4,
                       "deviation_deg": 1.5, "quadrantal_deviation_deg": 0.6}}
    suite = _suite(cfg, seed=11)
    yaws = np.linspace(-math.pi, math.pi, 72, endpoint=False)
    err = np.degrees(_compass_errors(suite, scenes, wall_and_floor, yaws))
    # fit c0 + a1 sin + b1 cos + a2 sin2 + b2 cos2: the one- and two-cycle amplitudes come back
    design = np.stack([np.ones_like(yaws), np.sin(yaws), np.cos(yaws), np.sin(2 * yaws), np.cos(2 * yaws)], 1)
    c = np.linalg.lstsq(design, err, rcond=None)[0]
    assert c[0] == pytest.approx(0.4, abs=1e-6)
    assert math.hypot(c[1], c[2]) == pytest.approx(1.5, abs=1e-6)
    assert math.hypot(c[3], c[4]) == pytest.approx(0.6, abs=1e-6)
    # and the suite tells the simulator the same error (its autopilot steers on the compass)
    assert math.degrees(suite.heading_error_rad(0.3)) == pytest.approx(
        float(c[0] + c[1] * math.sin(0.3) + c[2] * math.cos(0.3) + c[3] * math.sin(0.6) + c[4] * math.cos(0.6)),
        abs=1e-6)


def test_error_models_off_leave_the_readings_unchanged(scenes, wall_and_floor):
    plain = {"compass": {"type": "CompassSensor", "sigma_deg": 1.0},
             "dvl": {"type": "DVLSensor", "hz": 10}}
    biased = {"compass": {"type": "CompassSensor", "sigma_deg": 1.0, "bias_deg": 2.0},
              "dvl": {"type": "DVLSensor", "hz": 10, "scale_factor_error": 0.01}}
    a, b = _suite(plain, seed=5), _suite(biased, seed=5)
    assert a.heading_error_rad(1.0) == 0.0
    st = scenes.state_at((0.0, 0.0, 20.0), velocity_body_m_s=np.array([1.5, 0.0, 0.0]))
    for k in range(0, 50, 5):
        ctx = scenes.context(wall_and_floor, st)
        ra, rb = a.observe(k, ctx), b.observe(k, ctx)
        # the same noise draws: the model adds exactly its constant error
        da = ra.get("compass", ScalarReading).value
        db = rb.get("compass", ScalarReading).value
        assert math.degrees(math.remainder(db - da, 2 * math.pi)) == pytest.approx(2.0, abs=1e-9)
        va, vb = ra.get("dvl", DVLReading).values, rb.get("dvl", DVLReading).values
        assert vb[0] - va[0] == pytest.approx(0.015, abs=1e-9)


def test_dvl_scale_factor_and_bias(scenes, wall_and_floor):
    cfg = {"dvl": {"type": "DVLSensor", "hz": 5, "velocity_sigma_m_s": 0.0, "scale_factor_sigma": 0.004,
                   "velocity_bias_sigma_m_s": 0.003}}
    ks = []
    for seed in range(300):
        suite = _suite(cfg, seed)
        st = suite._states["dvl"].extra
        ks.append(st["scale_factor_error"])
        if seed == 0:
            v = np.array([1.4, -0.2, 0.05])
            r = suite.observe(0, scenes.context(wall_and_floor, scenes.state_at((0.0, 0.0, 20.0),
                                                                                velocity_body_m_s=v)))
            dvl = r.get("dvl", DVLReading)
            assert np.allclose(dvl.values, (1 + st["scale_factor_error"]) * v + st["velocity_bias_m_s"], atol=1e-12)
    assert np.std(ks) == pytest.approx(0.004, rel=0.12)


def test_dvl_loses_bottom_lock_above_its_rated_altitude(scenes):
    rc = scenes.caster(scenes.floor_z(60.0))
    cfg = {"dvl": {"type": "DVLSensor", "hz": 5, "bottom_lock_max_altitude_m": 30.0}}
    v = np.array([1.0, 0.0, 0.0])
    deep = _suite(cfg).observe(0, scenes.context(rc, scenes.state_at((0.0, 0.0, 40.0), velocity_body_m_s=v)))
    high = _suite(cfg).observe(0, scenes.context(rc, scenes.state_at((0.0, 0.0, 20.0), velocity_body_m_s=v)))
    assert deep.get("dvl", DVLReading).bottom_valid[0] == 1  # 20 m above the floor
    r = high.get("dvl", DVLReading)  # 40 m above it: no bottom lock, water track still there
    assert r.bottom_valid[0] == 0 and r.altitude_m[0] < 0 and np.all(r.values == 0.0)
    assert np.allclose(r.water_track_m_s, v, atol=0.1)


def test_dvl_dropouts_happen_at_their_rate(scenes, wall_and_floor):
    suite = _suite({"dvl": {"type": "DVLSensor", "hz": 5, "dropout_probability": 0.2}})
    st = scenes.state_at((0.0, 0.0, 20.0), velocity_body_m_s=np.array([1.0, 0.0, 0.0]))
    valid = [suite.observe(10 * k, scenes.context(wall_and_floor, st)).get("dvl", DVLReading).bottom_valid[0]
             for k in range(2000)]
    assert 1.0 - np.mean(valid) == pytest.approx(0.2, abs=0.03)


@pytest.mark.parametrize("entry, field", [
    ({"type": "CompassSensor", "bias_sigma_deg": -1.0}, "sensors.compass.bias_sigma_deg"),
    ({"type": "DVLSensor", "scale_factor_sigma": 0.5}, "sensors.compass.scale_factor_sigma"),
    ({"type": "DVLSensor", "dropout_probability": 1.5}, "sensors.compass.dropout_probability"),
    ({"type": "DVLSensor", "bottom_lock_max_altitude_m": 0.0}, "sensors.compass.bottom_lock_max_altitude_m"),
])
def test_bad_error_parameters_name_the_field(entry, field):
    with pytest.raises(ConfigError) as exc:
        parse_suite_config({"compass": entry})
    assert exc.value.field == field
