"""Sensor configuration: pydantic schemas, the default suite and error translation.

A suite configuration is a mapping ``sensor name -> sensor spec``, optionally wrapped as
``{"sensors": {...}}`` (the shape a scenario file uses). Each spec has a ``type`` that mirrors the
HoloOcean vocabulary (``RangeFinderSensor``, ``DepthCamera``, ``RGBCamera``, ``DVLSensor``,
``IMUSensor``, ``DepthSensor``, ``CompassSensor``, ``GPSSensor``, ``LocationSensor``), a rate ``hz``
that must divide the physics rate exactly, a mounting pose in the body frame and its noise.

Angles are in **degrees** in configuration (the edge of the system); the sensor definitions built from
these specs hold radians. Where HoloOcean has a key of its own (``LaserMaxDistance``, ``LaserCount``,
``LaserAngle``, ``CaptureWidth``, ``CaptureHeight``, ``Hz``, ``Sigma``, ``AccelSigma``, ...), it is
accepted as an alias of the snake-case field.

Every problem is raised as :class:`~oceanchat.core.errors.ConfigError` (numeric bounds as
:class:`~oceanchat.core.errors.ParameterRangeError`) whose field is the dotted path, e.g.
``sensors.rgb.hz``.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import AliasChoices, BaseModel, ConfigDict, Field, TypeAdapter, ValidationError

from oceanchat.core.errors import ConfigError, ParameterRangeError

WATER_TYPES: tuple[str, ...] = ("I", "IA", "IB", "II", "III", "1C", "3C", "5C", "7C", "9C")
"""The ten Jerlov water types (Jerlov 1976): five oceanic, five coastal."""


def _alias(*names: str) -> Any:
    return AliasChoices(*names)


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True, frozen=True)

    hz: float = Field(10.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    """Sample rate in Hz; physics_hz / hz must be a whole number."""
    enabled: bool = True
    """A disabled sensor is left out of the suite entirely (so shapes stay fixed while running)."""
    position_body_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Mounting position in the body frame (x forward, y starboard, z down), metres."""
    orientation_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Mounting orientation (roll, pitch, yaw; ZYX) of the sensor frame in the body frame, degrees."""


class BeamSpec(BaseModel):
    """One laser of a range finder, in the sensor frame (x forward, y starboard, z down)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    name: str
    azimuth_deg: float = Field(ge=-360.0, le=360.0)
    """Towards starboard is positive (left is negative)."""
    elevation_deg: float = Field(ge=-90.0, le=90.0)
    """Downwards is positive (``down`` is 90)."""


#: The eight lasers of the OceanChat paper: forward, down, and 30°, 45°, 60° to port and starboard.
PAPER_BEAMS: tuple[tuple[str, float, float], ...] = (
    ("forward", 0.0, 0.0),
    ("down", 0.0, 90.0),
    ("left_30", -30.0, 0.0),
    ("right_30", 30.0, 0.0),
    ("left_45", -45.0, 0.0),
    ("right_45", 45.0, 0.0),
    ("left_60", -60.0, 0.0),
    ("right_60", 60.0, 0.0),
)


def _paper_beams() -> tuple[BeamSpec, ...]:
    return tuple(BeamSpec(name=n, azimuth_deg=a, elevation_deg=e) for n, a, e in PAPER_BEAMS)


class RangeFinderSpec(_Spec):
    """Single-beam lasers (HoloOcean RangeFinderSensor). No hit or dropout reads -1.

    Either ``beams`` (explicit list; default the paper's eight) or HoloOcean's ``LaserCount`` lasers
    spread evenly in azimuth starting forward, all at elevation ``LaserAngle`` (degrees, positive *down*
    in our body convention).
    """

    type: Literal["RangeFinderSensor"] = "RangeFinderSensor"
    max_range_m: float = Field(50.0, gt=0.0, le=10000.0, validation_alias=_alias("max_range_m", "LaserMaxDistance"))
    beams: tuple[BeamSpec, ...] | None = None
    laser_count: int | None = Field(None, ge=1, le=4096, validation_alias=_alias("laser_count", "LaserCount"))
    laser_angle_deg: float = Field(0.0, ge=-90.0, le=90.0, validation_alias=_alias("laser_angle_deg", "LaserAngle"))
    noise_sigma_m: float = Field(0.05, ge=0.0, le=100.0, validation_alias=_alias("noise_sigma_m", "Sigma"))
    dropout_probability: float = Field(0.0, ge=0.0, le=1.0)

    def beam_list(self) -> tuple[BeamSpec, ...]:
        if self.beams is not None:
            return self.beams
        if self.laser_count is not None:
            n = self.laser_count
            return tuple(
                BeamSpec(name=f"laser_{i}", azimuth_deg=360.0 * i / n, elevation_deg=self.laser_angle_deg)
                for i in range(n)
            )
        return _paper_beams()


class _CameraSpec(_Spec):
    width_px: int = Field(64, ge=1, le=4096, validation_alias=_alias("width_px", "CaptureWidth", "width"))
    height_px: int = Field(48, ge=1, le=4096, validation_alias=_alias("height_px", "CaptureHeight", "height"))
    hfov_deg: float = Field(90.0, gt=0.0, lt=180.0, validation_alias=_alias("hfov_deg", "FOV"))
    """Horizontal field of view (pinhole, square pixels; the vertical one follows from the aspect)."""
    max_range_m: float = Field(50.0, gt=0.0, le=10000.0)


class DepthCameraSpec(_CameraSpec):
    """Metric z-depth image (distance along the optical axis) by ray casting; -1 where nothing is hit."""

    type: Literal["DepthCamera"] = "DepthCamera"
    hz: float = Field(2.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    noise_sigma_m: float = Field(0.0, ge=0.0, le=100.0)


class RGBCameraSpec(_CameraSpec):
    """Colour camera with the water-optics model of :mod:`oceanchat.sensors.optics`."""

    type: Literal["RGBCamera"] = "RGBCamera"
    hz: float = Field(1.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    width_px: int = Field(160, ge=1, le=4096, validation_alias=_alias("width_px", "CaptureWidth", "width"))
    height_px: int = Field(120, ge=1, le=4096, validation_alias=_alias("height_px", "CaptureHeight", "height"))
    max_range_m: float = Field(100.0, gt=0.0, le=10000.0)
    lamp_intensity: float = Field(1.0, ge=0.0, le=1e6)
    """Radiant intensity of the vehicle's lamp, in units of (surface downwelling irradiance) x m^2: the
    irradiance it puts on a surface 1 m away facing it, before water attenuation."""
    exposure: float = Field(20.0, gt=0.0, le=1e6)
    """Fixed gain from linear radiance (relative to surface irradiance / sr) to display units; fixed
    (no auto-exposure) so that brightness stays a cue to distance."""
    gamma: float = Field(2.2, gt=0.0, le=10.0)
    noise_sigma: float = Field(0.002, ge=0.0, le=1.0)
    """Additive Gaussian sensor noise on the exposed linear image (display units, 0..1)."""
    diffuse_fraction: float = Field(0.3, ge=0.0, le=1.0)
    """Share of downwelling light that is diffuse (sky + in-water scattering) rather than from the sun."""
    sun_azimuth_deg: float = Field(180.0, ge=-360.0, le=360.0)
    """Azimuth of the sun, clockwise from north (default: due south)."""


class DVLSpec(_Spec):
    """Doppler velocity log: four Janus beams, bottom track, altitude and water track."""

    type: Literal["DVLSensor"] = "DVLSensor"
    hz: float = Field(5.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    max_range_m: float = Field(100.0, gt=0.0, le=10000.0)
    """Slant range of each beam beyond which the bottom is not seen."""
    beam_angle_deg: float = Field(30.0, ge=0.0, lt=90.0)
    """Angle of each beam from the sensor's z (down) axis; beams at azimuths 45, 135, 225, 315 deg."""
    velocity_sigma_m_s: float = Field(0.01, ge=0.0, le=100.0, validation_alias=_alias("velocity_sigma_m_s", "VelSigma"))
    water_track_sigma_m_s: float = Field(0.02, ge=0.0, le=100.0)
    range_sigma_m: float = Field(0.05, ge=0.0, le=100.0, validation_alias=_alias("range_sigma_m", "RangeSigma"))
    min_valid_beams: int = Field(3, ge=1, le=4)
    """Bottom lock needs at least this many beams hitting the bottom (3 for a 3-D velocity)."""
    # --- the error model of a real DVL (all off by default: the v0 scenarios keep their numbers)
    scale_factor_error: float = Field(0.0, ge=-0.2, le=0.2)
    """Fixed scale-factor error of the bottom-track velocity: the log reads ``(1 + error) * v``."""
    scale_factor_sigma: float = Field(0.0, ge=0.0, le=0.2)
    """1-sigma of a scale-factor error drawn once per run and added to ``scale_factor_error``
    (a few tenths of a percent, 0.002-0.005, for a calibrated 600 kHz log)."""
    velocity_bias_sigma_m_s: float = Field(0.0, ge=0.0, le=1.0)
    """1-sigma of a constant bottom-track velocity bias per body axis, drawn once per run (m/s)."""
    bottom_lock_max_altitude_m: float | None = Field(None, gt=0.0, le=10000.0)
    """Bottom lock is lost above this altitude (the log's rated bottom-track range), as well as where
    the beams' slant range ``max_range_m`` does not reach the bottom. None: only the slant range."""
    dropout_probability: float = Field(0.0, ge=0.0, le=1.0)
    """Chance that a sample loses bottom lock anyway (aeration, fish, a soft bottom); water track stays."""


class IMUSpec(_Spec):
    """Gyroscope and accelerometer (specific force, gravity included) with random-walk biases."""

    type: Literal["IMUSensor"] = "IMUSensor"
    hz: float = Field(50.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    accel_sigma_m_s2: float = Field(0.02, ge=0.0, le=100.0, validation_alias=_alias("accel_sigma_m_s2", "AccelSigma"))
    gyro_sigma_rad_s: float = Field(0.002, ge=0.0, le=10.0, validation_alias=_alias("gyro_sigma_rad_s", "AngVelSigma"))
    accel_bias_walk_m_s2_sqrt_s: float = Field(
        5e-4, ge=0.0, le=10.0, validation_alias=_alias("accel_bias_walk_m_s2_sqrt_s", "AccelBiasSigma")
    )
    gyro_bias_walk_rad_s_sqrt_s: float = Field(
        2e-5, ge=0.0, le=1.0, validation_alias=_alias("gyro_bias_walk_rad_s_sqrt_s", "AngVelBiasSigma")
    )
    gravity_m_s2: float = Field(9.80665, ge=0.0, le=100.0)


class DepthSensorSpec(_Spec):
    """Pressure depth sensor."""

    type: Literal["DepthSensor"] = "DepthSensor"
    hz: float = Field(10.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    sigma_m: float = Field(0.02, ge=0.0, le=100.0, validation_alias=_alias("sigma_m", "Sigma"))


class CompassSpec(_Spec):
    """Magnetic compass: yaw plus a bias and a heading-dependent deviation (both off by default) plus
    white noise, output in radians in [-pi, pi)."""

    type: Literal["CompassSensor"] = "CompassSensor"
    hz: float = Field(10.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    sigma_deg: float = Field(1.0, ge=0.0, le=180.0, validation_alias=_alias("sigma_deg", "Sigma"))
    # --- the error model of a real magnetic compass (all off by default: the v0 scenarios keep their numbers)
    bias_deg: float = Field(0.0, ge=-180.0, le=180.0)
    """Fixed heading bias (the compass reads ``true + bias``), degrees."""
    bias_sigma_deg: float = Field(0.0, ge=0.0, le=90.0)
    """1-sigma of a heading bias drawn once per run and added to ``bias_deg`` (uncorrected declination
    and mounting misalignment: 0.5-2 degrees on EcoMapper-class vehicles)."""
    deviation_deg: float = Field(0.0, ge=0.0, le=90.0)
    """Amplitude of the one-cycle (hard-iron) deviation ``A sin(heading + phase)``, degrees; the phase is
    drawn once per run."""
    quadrantal_deviation_deg: float = Field(0.0, ge=0.0, le=90.0)
    """Amplitude of the two-cycle (soft-iron) deviation ``B sin(2 heading + phase2)``, degrees."""


class GPSSpec(_Spec):
    """GPS: a position fix only while the antenna is near the surface."""

    type: Literal["GPSSensor"] = "GPSSensor"
    hz: float = Field(1.0, gt=0.0, le=10000.0, validation_alias=_alias("hz", "Hz"))
    sigma_m: float = Field(1.5, ge=0.0, le=1000.0, validation_alias=_alias("sigma_m", "Sigma"))
    max_fix_depth_m: float = Field(0.5, ge=0.0, le=100.0, validation_alias=_alias("max_fix_depth_m", "Depth"))


class LocationSpec(_Spec):
    """Ground-truth position (HoloOcean LocationSensor) with optional noise. For debugging and oracles:
    planners must not use it (see DESIGN.md)."""

    type: Literal["LocationSensor"] = "LocationSensor"
    sigma_m: float = Field(0.0, ge=0.0, le=1000.0, validation_alias=_alias("sigma_m", "Sigma"))


SensorSpec = Annotated[
    RangeFinderSpec
    | DepthCameraSpec
    | RGBCameraSpec
    | DVLSpec
    | IMUSpec
    | DepthSensorSpec
    | CompassSpec
    | GPSSpec
    | LocationSpec,
    Field(discriminator="type"),
]

SENSOR_TYPES: tuple[str, ...] = (
    "RangeFinderSensor",
    "DepthCamera",
    "RGBCamera",
    "DVLSensor",
    "IMUSensor",
    "DepthSensor",
    "CompassSensor",
    "GPSSensor",
    "LocationSensor",
)

_SPEC_ADAPTER: TypeAdapter[Any] = TypeAdapter(SensorSpec)

_DEFAULT_CONFIG: dict[str, dict[str, Any]] = {
    "range": {"type": "RangeFinderSensor", "hz": 10, "max_range_m": 50.0, "noise_sigma_m": 0.05},
    "depth_camera": {"type": "DepthCamera", "hz": 2, "width_px": 64, "height_px": 48, "hfov_deg": 90.0},
    # 160x120 costs ~10 ms a frame on one core (see tests/sensors/test_perf.py), more than the whole
    # simulator budget at 1 Hz; it is in the default config but switched off.
    "rgb": {"type": "RGBCamera", "hz": 1, "width_px": 160, "height_px": 120, "enabled": False},
    "dvl": {"type": "DVLSensor", "hz": 5, "max_range_m": 100.0},
    "imu": {"type": "IMUSensor", "hz": 50},
    "depth": {"type": "DepthSensor", "hz": 10},
    "compass": {"type": "CompassSensor", "hz": 10},
    "gps": {"type": "GPSSensor", "hz": 1},
}


def default_sensor_config() -> dict[str, dict[str, Any]]:
    """The default suite as a plain (JSON-able) dict, a fresh copy each call.

    Eight paper range finders at 10 Hz, a 64x48 forward depth camera at 2 Hz, a 160x120 RGB camera at
    1 Hz (present but ``enabled: False``), DVL 5 Hz, IMU 50 Hz, depth sensor, compass, GPS.
    """
    return copy.deepcopy(_DEFAULT_CONFIG)


_UNITS = (("_m_s2_sqrt_s", "m/s^2/sqrt(s)"), ("_rad_s_sqrt_s", "rad/s/sqrt(s)"), ("_m_s2", "m/s^2"),
          ("_rad_s", "rad/s"), ("_m_s", "m/s"), ("_deg", "deg"), ("_m", "m"), ("_px", "px"), ("hz", "Hz"))


def _unit_of(field: str) -> str:
    for suffix, unit in _UNITS:
        if field.endswith(suffix):
            return unit
    return ""


def translate_validation_error(prefix: str, err: ValidationError) -> ConfigError:
    """The first pydantic error as a ConfigError (ParameterRangeError for a numeric bound)."""
    first = err.errors()[0]
    loc = [str(p) for p in first.get("loc", ()) if not str(p).endswith("Spec")]
    # A discriminated union puts the tag (e.g. "RGBCamera") first in loc; drop it.
    if loc and loc[0] in SENSOR_TYPES:
        loc = loc[1:]
    field = ".".join([prefix, *loc]) if loc else prefix
    etype = first.get("type", "")
    ctx = first.get("ctx") or {}
    value = first.get("input")
    if etype in ("greater_than", "greater_than_equal", "less_than", "less_than_equal") and isinstance(
        value, int | float
    ):
        low = ctx.get("gt", ctx.get("ge"))
        high = ctx.get("lt", ctx.get("le"))
        return ParameterRangeError(
            field,
            float(value),
            None if low is None else float(low),
            None if high is None else float(high),
            _unit_of(loc[-1] if loc else ""),
        )
    if etype == "union_tag_invalid" or etype == "union_tag_not_found":
        return ConfigError(field + ".type", f"got {value.get('type') if isinstance(value, dict) else value!r}; "
                           f"must be one of {', '.join(SENSOR_TYPES)}")
    return ConfigError(field, f"{first.get('msg', 'invalid')} (got {value!r})")


def parse_sensor_spec(name: str, raw: Mapping[str, Any]) -> Any:
    """Validate one sensor's spec; errors name ``sensors.<name>.<field>``."""
    prefix = f"sensors.{name}"
    if not isinstance(raw, Mapping):
        raise ConfigError(prefix, f"must be a mapping with a 'type' key, got {type(raw).__name__}")
    if "type" not in raw:
        raise ConfigError(prefix + ".type", f"missing; must be one of {', '.join(SENSOR_TYPES)}")
    try:
        return _SPEC_ADAPTER.validate_python(dict(raw))
    except ValidationError as err:
        raise translate_validation_error(prefix, err) from None


_SPEC_CLASSES: dict[str, type[_Spec]] = {
    cls.model_fields["type"].default: cls
    for cls in (RangeFinderSpec, DepthCameraSpec, RGBCameraSpec, DVLSpec, IMUSpec, DepthSensorSpec, CompassSpec,
                GPSSpec, LocationSpec)
}


def _merge_default(default: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """``default`` updated by ``override``, where a key given in ``override`` under any of a field's
    names (e.g. ``width`` for ``width_px``) replaces the default's key for that field."""
    merged = dict(default)
    cls = _SPEC_CLASSES[str(default["type"])]
    for fname, info in cls.model_fields.items():
        names = {fname}
        if isinstance(info.validation_alias, AliasChoices):
            names |= {c for c in info.validation_alias.choices if isinstance(c, str)}
        if names & set(override):
            for n in names:
                merged.pop(n, None)
    merged.update(override)
    return merged


def parse_suite_config(config: Mapping[str, Any] | None) -> dict[str, Any]:
    """Validate a whole suite config (``None`` -> the default); returns ``{name: spec}`` of enabled sensors,
    in the config's order.

    The config lists *all* sensors of the suite. An entry without ``type`` whose name is one of the
    default sensors (``range``, ``depth_camera``, ``rgb``, ``dvl``, ``imu``, ``depth``, ``compass``,
    ``gps``) starts from that default entry: ``{"range": {"hz": 5}}`` is the paper's lasers at 5 Hz.
    """
    if config is None:
        config = default_sensor_config()
    if not isinstance(config, Mapping):
        raise ConfigError("sensors", f"must be a mapping of sensor name to spec, got {type(config).__name__}")
    if set(config.keys()) == {"sensors"} and isinstance(config["sensors"], Mapping):
        config = config["sensors"]
    out: dict[str, Any] = {}
    for name, raw in config.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise ConfigError(f"sensors.{name}", "sensor names must be identifiers (letters, digits, _)")
        if isinstance(raw, Mapping) and "type" not in raw and name in _DEFAULT_CONFIG:
            # An entry without a type that is named like a default sensor overrides that default.
            raw = _merge_default(_DEFAULT_CONFIG[name], raw)
        spec = parse_sensor_spec(name, raw)
        if spec.enabled:
            out[name] = spec
    return out
