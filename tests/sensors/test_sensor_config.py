"""Configuration validation: bad configs raise ConfigError naming the field."""

from __future__ import annotations

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.sensors import SensorSuite, default_sensor_config, render_rgb


def test_default_suite_names_and_rates():
    suite = SensorSuite.from_config(None, physics_hz=50)
    assert suite.names() == ["range", "depth_camera", "dvl", "imu", "depth", "compass", "gps"]
    assert [suite.period_steps(n) for n in suite.names()] == [5, 25, 10, 1, 5, 5, 50]
    cfg = default_sensor_config()
    cfg["rgb"]["enabled"] = True
    assert "rgb" in SensorSuite.from_config(cfg, 50).names()
    assert default_sensor_config()["rgb"]["enabled"] is False  # a fresh copy every call


def test_rate_must_divide_physics_rate():
    cfg = default_sensor_config()
    cfg["rgb"].update(enabled=True, hz=7)
    with pytest.raises(ConfigError) as e:
        SensorSuite.from_config(cfg, physics_hz=50)
    assert str(e.value) == "sensors.rgb.hz: 7 does not divide physics_hz 50"
    assert e.value.field == "sensors.rgb.hz"
    with pytest.raises(ConfigError, match=r"sensors\.imu\.hz: 100 does not divide physics_hz 50"):
        SensorSuite.from_config({"imu": {"type": "IMUSensor", "hz": 100}}, 50)
    # fractional rates are fine when they divide: 0.5 Hz at 50 Hz is every 100 steps
    assert SensorSuite.from_config({"gps": {"type": "GPSSensor", "hz": 0.5}}, 50).period_steps("gps") == 100


@pytest.mark.parametrize(
    ("cfg", "field", "fragment"),
    [
        ({"range": {"type": "RangeFinderSensor", "max_range_m": -5}}, "sensors.range.max_range_m", "0"),
        ({"range": {"type": "RangeFinderSensor", "LaserMaxDistance": 0}}, "sensors.range.LaserMaxDistance", "0"),
        ({"range": {"type": "RangeFinderSensor", "dropout_probability": 1.5}}, "sensors.range.dropout_probability",
         "1"),
        ({"cam": {"type": "DepthCamera", "hfov_deg": 200}}, "sensors.cam.hfov_deg", "180"),
        ({"cam": {"type": "DepthCamera", "CaptureWidth": 0}}, "sensors.cam.CaptureWidth", "1"),
        ({"x": {"type": "Sonar"}}, "sensors.x.type", "RangeFinderSensor"),
        ({"x": {"hz": 5}}, "sensors.x.type", "missing"),
        ({"x": {"type": "IMUSensor", "colour": "red"}}, "sensors.x.colour", "xtra"),
        ({"x": {"type": "IMUSensor", "hz": "fast"}}, "sensors.x.hz", "number"),
        ({"x": 3}, "sensors.x", "mapping"),
        ({"range": {"type": "RangeFinderSensor", "beams": [{"name": "a", "azimuth_deg": 0, "elevation_deg": 95}]}},
         "sensors.range.beams.0.elevation_deg", "90"),
    ],
)
def test_bad_config_names_field(cfg, field, fragment):
    with pytest.raises(ConfigError) as e:
        SensorSuite.from_config(cfg, physics_hz=50)
    assert e.value.field == field
    assert fragment in str(e.value)


def test_range_errors_carry_bounds():
    with pytest.raises(ParameterRangeError) as e:
        SensorSuite.from_config({"r": {"type": "RangeFinderSensor", "max_range_m": -5}}, 50)
    assert e.value.low == 0.0 and e.value.value == -5.0 and "m" in str(e.value)


@pytest.mark.parametrize("hz", [0, -1.5, 1.5])
def test_bad_physics_rate_or_sensor_rate(hz):
    with pytest.raises(ConfigError):
        SensorSuite.from_config({"imu": {"type": "IMUSensor", "hz": hz}}, 50)


@pytest.mark.parametrize("physics_hz", [0, -10, 2.5, True])
def test_bad_physics_hz(physics_hz):
    with pytest.raises(ConfigError, match="physics_hz"):
        SensorSuite.from_config(None, physics_hz)


def test_wrapped_config_and_aliases():
    cfg = {"sensors": {"lidar": {"type": "RangeFinderSensor", "Hz": 25, "LaserCount": 6, "LaserMaxDistance": 30}}}
    suite = SensorSuite.from_config(cfg, 50)
    assert suite.names() == ["lidar"] and suite.period_steps("lidar") == 2


def test_unknown_water_type(scenes, wall_and_floor):
    with pytest.raises(ConfigError, match="water_type"):
        render_rgb(wall_and_floor, scenes.state_at(), {"width_px": 8, "height_px": 6}, "XIV")


def test_observe_before_reset_and_bad_rng(scenes, wall_and_floor):
    from oceanchat.core.errors import SimulationError

    suite = SensorSuite.from_config(None, 50)
    with pytest.raises(SimulationError):
        suite.observe(0, scenes.context(wall_and_floor, scenes.state_at()))
    with pytest.raises(ConfigError, match="rng"):
        suite.reset(np.random.RandomState(0))  # type: ignore[arg-type]


def test_untyped_entry_overrides_the_default_of_that_name():
    cfg = {"range": {"hz": 5, "LaserMaxDistance": 30}, "depth_camera": {"width": 32, "height": 24},
           "rgb": {"enabled": False}}
    suite = SensorSuite.from_config(cfg, 50)
    assert suite.names() == ["range", "depth_camera"]
    assert suite.period_steps("range") == 10 and suite.period_steps("depth_camera") == 25
    cam = suite.sensors["depth_camera"].geometry  # type: ignore[attr-defined]
    assert (cam.width_px, cam.height_px) == (32, 24)
    with pytest.raises(ConfigError, match=r"sensors\.lidar\.type"):
        SensorSuite.from_config({"lidar": {"hz": 5}}, 50)  # not a default name: type required
