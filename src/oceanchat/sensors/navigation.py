"""Proprioceptive and navigation sensors: IMU, pressure depth, compass, GPS, ground-truth location."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from oceanchat.core.frames import wrap_to_pi
from oceanchat.sensors.base import Reading, Sensor, SensorContext, SensorState, base_space, box, frozen
from oceanchat.sensors.config import CompassSpec, DepthSensorSpec, GPSSpec, IMUSpec, LocationSpec


@dataclass(frozen=True)
class IMUReading(Reading):
    """``values`` (6,) = [f_x, f_y, f_z, p, q, r]: specific force (m/s^2, body frame, gravity included:
    a level vehicle at rest reads f = (0, 0, -g)) then angular rate (rad/s, body frame); the same split
    into ``linear_acceleration_m_s2`` (3,) and ``angular_velocity_rad_s`` (3,)."""

    linear_acceleration_m_s2: np.ndarray
    angular_velocity_rad_s: np.ndarray


class IMU(Sensor):
    """Strapdown IMU: white noise plus a bias that does a random walk with sigma * sqrt(dt) per sample.

    The specific force is ``a_body - R^T g_ned`` with ``a_body`` the state's
    ``acceleration_body_m_s2`` (taken as the inertial acceleration expressed in body axes) and
    ``g_ned = (0, 0, g)``. The lever arm of the mount is ignored (IMU at the centre of the body frame).
    """

    kind = "IMUSensor"

    def __init__(self, name: str, spec: IMUSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.s: IMUSpec = spec
        self._r_body_to_sensor = self.mount.sensor_to_body.T
        self._sqdt = np.sqrt(self.period_s)
        self._g_ned = np.array([0.0, 0.0, spec.gravity_m_s2])

    def init_state(self, rng: np.random.Generator) -> SensorState:
        st = super().init_state(rng)
        st.extra["accel_bias_m_s2"] = np.zeros(3)
        st.extra["gyro_bias_rad_s"] = np.zeros(3)
        return st

    deferrable = True

    def measure(self, ctx: SensorContext, st: SensorState) -> IMUReading:
        return self.materialize(ctx, st, self.advance(st))

    def advance(self, st: SensorState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The bias random walk and the noise draws of one sample: (normals, accel bias, gyro bias)."""
        s = self.s
        sqdt = self._sqdt
        # one draw of 12 normals is the same stream as four draws of 3 (accel walk, gyro walk, accel
        # noise, gyro noise, in that order)
        z = st.rng.standard_normal(12)
        extra = st.extra
        ba = extra["accel_bias_m_s2"] + z[0:3] * s.accel_bias_walk_m_s2_sqrt_s * sqdt
        bg = extra["gyro_bias_rad_s"] + z[3:6] * s.gyro_bias_walk_rad_s_sqrt_s * sqdt
        extra["accel_bias_m_s2"] = ba
        extra["gyro_bias_rad_s"] = bg
        return z, ba, bg

    def materialize(self, ctx: SensorContext, st: SensorState, token: tuple[np.ndarray, ...]) -> IMUReading:
        s = self.s
        z, ba, bg = token
        state = ctx.state
        r = ctx.rotation
        f_body = np.asarray(state.acceleration_body_m_s2, dtype=float) - r.T @ self._g_ned
        w_body = np.asarray(state.angular_velocity_body_rad_s, dtype=float)
        f = self._r_body_to_sensor @ f_body + ba + z[6:9] * s.accel_sigma_m_s2
        w = self._r_body_to_sensor @ w_body + bg + z[9:12] * s.gyro_sigma_rad_s
        return IMUReading(
            fresh=True,
            time_s=float(ctx.time_s),
            values=frozen(np.concatenate([f, w])),
            linear_acceleration_m_s2=frozen(f),
            angular_velocity_rad_s=frozen(w),
        )

    def empty(self) -> IMUReading:
        return IMUReading(False, -1.0, frozen(np.zeros(6)), frozen(np.zeros(3)), frozen(np.zeros(3)))

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((6,))
        d["linear_acceleration_m_s2"] = box((3,))
        d["angular_velocity_rad_s"] = box((3,))
        return spaces.Dict(d)


@dataclass(frozen=True)
class ScalarReading(Reading):
    """``values`` (1,): depth (m, positive down) for the depth sensor, heading (rad, clockwise from
    north, in [-pi, pi)) for the compass."""

    @property
    def value(self) -> float:
        """The one number, as a float."""
        return float(self.values[0])


class DepthSensor(Sensor):
    """Pressure depth of the sensor point with Gaussian noise (m, positive down)."""

    kind = "DepthSensor"

    def __init__(self, name: str, spec: DepthSensorSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.sigma_m = float(spec.sigma_m)

    def measure(self, ctx: SensorContext, st: SensorState) -> ScalarReading:
        r = ctx.rotation
        depth = float(self.mount.origin_ned_m(ctx.state, r)[2]) + st.rng.standard_normal() * self.sigma_m
        return ScalarReading(True, float(ctx.time_s), frozen(np.array([depth])))

    def empty(self) -> ScalarReading:
        return ScalarReading(False, -1.0, frozen(np.zeros(1)))

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((1,))
        return spaces.Dict(d)


class Compass(Sensor):
    """Heading (yaw) with Gaussian noise, radians in [-pi, pi). True north; no deviation model."""

    kind = "CompassSensor"

    def __init__(self, name: str, spec: CompassSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.sigma_rad = float(np.radians(spec.sigma_deg))

    def measure(self, ctx: SensorContext, st: SensorState) -> ScalarReading:
        yaw = float(wrap_to_pi(ctx.state.yaw_rad + st.rng.standard_normal() * self.sigma_rad))
        return ScalarReading(True, float(ctx.time_s), frozen(np.array([yaw])))

    def empty(self) -> ScalarReading:
        return ScalarReading(False, -1.0, frozen(np.zeros(1)))

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((1,), -np.pi, np.pi)
        return spaces.Dict(d)


@dataclass(frozen=True)
class PositionReading(Reading):
    """``values`` (3,): position in NED (m). For GPS, ``fix`` (1,) int8 says whether the latest due sample
    had a fix; without one the reading is not fresh and ``values``/``time_s`` are those of the last fix."""

    fix: np.ndarray


class GPS(Sensor):
    """GPS fix (NED metres, Gaussian noise on each axis) only when the antenna depth is at most
    ``max_fix_depth_m``."""

    kind = "GPSSensor"

    def __init__(self, name: str, spec: GPSSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.sigma_m = float(spec.sigma_m)
        self.max_fix_depth_m = float(spec.max_fix_depth_m)

    def measure(self, ctx: SensorContext, st: SensorState) -> PositionReading:
        r = ctx.rotation
        p = self.mount.origin_ned_m(ctx.state, r)
        noise = st.rng.standard_normal(3) * self.sigma_m
        if p[2] > self.max_fix_depth_m:
            last = st.last
            assert isinstance(last, PositionReading)
            return PositionReading(False, last.time_s, last.values, frozen(np.zeros(1, dtype=np.int8)))
        return PositionReading(True, float(ctx.time_s), frozen(p + noise), frozen(np.ones(1, dtype=np.int8)))

    def empty(self) -> PositionReading:
        return PositionReading(False, -1.0, frozen(np.zeros(3)), frozen(np.zeros(1, dtype=np.int8)))

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((3,))
        d["fix"] = spaces.MultiBinary(1)
        return spaces.Dict(d)


class Location(Sensor):
    """Ground-truth position of the mount point (HoloOcean LocationSensor), optional Gaussian noise.
    ``fix`` is always 1. Not for planners (DESIGN.md: planners never read ground truth)."""

    kind = "LocationSensor"

    def __init__(self, name: str, spec: LocationSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.sigma_m = float(spec.sigma_m)

    def measure(self, ctx: SensorContext, st: SensorState) -> PositionReading:
        r = ctx.rotation
        p = self.mount.origin_ned_m(ctx.state, r) + st.rng.standard_normal(3) * self.sigma_m
        return PositionReading(True, float(ctx.time_s), frozen(p), frozen(np.ones(1, dtype=np.int8)))

    def empty(self) -> PositionReading:
        return PositionReading(False, -1.0, frozen(np.zeros(3)), frozen(np.zeros(1, dtype=np.int8)))

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((3,))
        d["fix"] = spaces.MultiBinary(1)
        return spaces.Dict(d)
