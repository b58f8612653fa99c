"""Proprioceptive and navigation sensors: IMU, pressure depth, compass, GPS, ground-truth location."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces

from oceanchat.sensors.base import (
    Reading,
    Sensor,
    SensorContext,
    SensorState,
    base_space,
    box,
    error_rng,
    frozen,
)
from oceanchat.sensors.config import CompassSpec, DepthSensorSpec, GPSSpec, IMUSpec, LocationSpec


def _wrap_to_pi(angle_rad: float) -> float:
    """:func:`~oceanchat.core.frames.wrap_to_pi` of one float, in Python floats: numpy's float64
    remainder and Python's ``%`` are the same (C ``fmod``, then the result moved to the divisor's sign
    by adding the divisor once), so it gives the same float."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


# read-only ``fix`` flags that readings share (readings are values: their arrays are never written)
_FIX = frozen(np.ones(1, dtype=np.int8))
_NO_FIX = frozen(np.zeros(1, dtype=np.int8))


@dataclass(frozen=True)
class IMUReading(Reading):
    """``values`` (6,) = [f_x, f_y, f_z, p, q, r]: specific force (m/s^2, body frame, gravity included:
    a level vehicle at rest reads f = (0, 0, -g)) then angular rate (rad/s, body frame); the same split
    into ``linear_acceleration_m_s2`` (3,) and ``angular_velocity_rad_s`` (3,)."""

    linear_acceleration_m_s2: np.ndarray
    angular_velocity_rad_s: np.ndarray


class _Block:
    """Samples an IMU drew ahead: normals (K, 12) and the biases after each sample (K, 6), read-only;
    ``i`` the next row to use, ``last`` the bias row handed out last (None before the first)."""

    __slots__ = ("b", "i", "last", "z")

    def __init__(self, z: np.ndarray, b: np.ndarray) -> None:
        self.z = z
        self.b = b
        self.i = 0
        self.last: np.ndarray | None = None


class IMU(Sensor):
    """Strapdown IMU: white noise plus a bias that does a random walk with sigma * sqrt(dt) per sample.

    The specific force is ``a_body - R^T g_ned`` with ``a_body`` the state's
    ``acceleration_body_m_s2`` (taken as the inertial acceleration expressed in body axes) and
    ``g_ned = (0, 0, g)``. The lever arm of the mount is ignored (IMU at the centre of the body frame).
    The biases are ``st.extra["bias"]`` (6,): accelerometer (m/s^2, 3) then gyroscope (rad/s, 3).

    Each sample takes 12 normals from the sensor's generator (accel walk, gyro walk, accel noise, gyro
    noise, 3 each). They are drawn :data:`BLOCK` samples at a time, with the bias walk of the block
    (a running sum): the same numbers in the same order, and the same sums, as one sample at a time; the
    generator is just up to a block ahead. After a bias is set from outside (``st.extra["bias"]``) the
    rest of the block walks on from it.
    """

    kind = "IMUSensor"
    BLOCK: ClassVar[int] = 64
    """Samples drawn at once."""

    def __init__(self, name: str, spec: IMUSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.s: IMUSpec = spec
        self._r_body_to_sensor = self.mount.sensor_to_body.T
        self._sqdt = np.sqrt(self.period_s)
        self._g_ned = np.array([0.0, 0.0, spec.gravity_m_s2])
        # per component of [accel, gyro]: the bias walk sigma (times sqrt(dt) after) and the noise sigma
        a, g = spec.accel_bias_walk_m_s2_sqrt_s, spec.gyro_bias_walk_rad_s_sqrt_s
        self._walk = np.array([a, a, a, g, g, g])
        a, g = spec.accel_sigma_m_s2, spec.gyro_sigma_rad_s
        self._sigma = np.array([a, a, a, g, g, g])

    def init_state(self, rng: np.random.Generator) -> SensorState:
        st = super().init_state(rng)
        st.extra["bias"] = np.zeros(6)
        st.extra["block"] = None
        return st

    deferrable = True

    def measure(self, ctx: SensorContext, st: SensorState) -> IMUReading:
        return self.materialize(ctx, st, self.advance(st))

    def _bias_walk(self, bias: np.ndarray, z: np.ndarray) -> np.ndarray:
        """The biases after each sample of normals ``z`` (k, 12), from ``bias``: per sample
        ``bias + (z[0:6] * walk) * sqrt(dt)``, accel and gyro components side by side (elementwise:
        the same products as per 3-vector); ``np.cumsum`` adds row after row, the same sums as one
        sample at a time. Read-only (k, 6)."""
        steps = np.empty((z.shape[0] + 1, 6))
        steps[0] = bias
        np.multiply(z[:, 0:6], self._walk, out=steps[1:])
        steps[1:] *= self._sqdt
        return frozen(np.cumsum(steps, axis=0)[1:])

    def advance(self, st: SensorState) -> tuple[np.ndarray, np.ndarray]:
        """The bias random walk and the noise draws of one sample: (normals (12,), biases (6,))."""
        extra = st.extra
        blk = extra["block"]
        if blk is None or blk.i == self.BLOCK:
            # the stream of BLOCK draws of 12 normals, row after row
            z = frozen(st.rng.standard_normal((self.BLOCK, 12)))
            blk = extra["block"] = _Block(z, self._bias_walk(np.asarray(extra["bias"], dtype=float), z))
        elif extra["bias"] is not blk.last:
            # the bias was set from outside: the walk of the rest of the block starts from it
            i = blk.i
            rest = self._bias_walk(np.asarray(extra["bias"], dtype=float), blk.z[i:])
            blk.b = frozen(np.concatenate([blk.b[:i], rest]))
        i = blk.i
        z = blk.z[i]
        b = blk.b[i]
        blk.i = i + 1
        blk.last = b
        extra["bias"] = b
        return z, b

    def materialize(self, ctx: SensorContext, st: SensorState, token: tuple[np.ndarray, np.ndarray]) -> IMUReading:
        z, b = token
        state = ctx.state
        r = ctx.rotation
        f_body = np.asarray(state.acceleration_body_m_s2, dtype=float) - r.T @ self._g_ned
        w_body = np.asarray(state.angular_velocity_body_rad_s, dtype=float)
        values = np.empty(6)
        values[0:3] = self._r_body_to_sensor @ f_body
        values[3:6] = self._r_body_to_sensor @ w_body
        values += b
        values += z[6:12] * self._sigma
        frozen(values)
        return IMUReading.make(
            fresh=True,
            time_s=float(ctx.time_s),
            values=values,
            linear_acceleration_m_s2=values[0:3],
            angular_velocity_rad_s=values[3:6],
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
        return ScalarReading.make(fresh=True, time_s=float(ctx.time_s), values=frozen(np.array([depth])))

    def empty(self) -> ScalarReading:
        return ScalarReading(False, -1.0, frozen(np.zeros(1)))

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((1,))
        return spaces.Dict(d)


class Compass(Sensor):
    """Heading (yaw) in radians in [-pi, pi): ``true + bias + deviation(true) + noise``.

    The bias is ``bias_deg`` plus a draw of ``bias_sigma_deg`` once per run; the deviation is
    ``A sin(yaw + phase1) + B sin(2 yaw + phase2)`` (one- and two-cycle, hard- and soft-iron) with
    phases drawn once per run. ``st.extra["bias_rad"]``, ``["phase1_rad"]`` and ``["phase2_rad"]`` hold
    the run's constants (ground truth, for tests and the harness: never for planners). With every error
    term at zero nothing is drawn and the readings are those of a compass without the model."""

    kind = "CompassSensor"

    def __init__(self, name: str, spec: CompassSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.sigma_rad = float(np.radians(spec.sigma_deg))
        self.has_error_model = bool(spec.bias_deg or spec.bias_sigma_deg or spec.deviation_deg
                                    or spec.quadrantal_deviation_deg)
        self.deviation_rad = math.radians(spec.deviation_deg)
        self.quadrantal_rad = math.radians(spec.quadrantal_deviation_deg)

    def init_state(self, rng: np.random.Generator) -> SensorState:
        st = super().init_state(rng)
        if self.has_error_model:
            g = error_rng(st)
            s = self.spec
            assert isinstance(s, CompassSpec)
            st.extra["bias_rad"] = math.radians(s.bias_deg + s.bias_sigma_deg * float(g.standard_normal()))
            st.extra["phase1_rad"], st.extra["phase2_rad"] = (float(x) for x in g.uniform(-math.pi, math.pi, 2))
        return st

    def error_rad(self, st: SensorState, yaw_rad: float) -> float:
        """The systematic error (bias plus deviation) at true heading ``yaw_rad`` in this run."""
        if not self.has_error_model:
            return 0.0
        e = st.extra
        return float(e["bias_rad"] + self.deviation_rad * math.sin(yaw_rad + e["phase1_rad"])
                     + self.quadrantal_rad * math.sin(2.0 * yaw_rad + e["phase2_rad"]))

    def measure(self, ctx: SensorContext, st: SensorState) -> ScalarReading:
        true_yaw = ctx.state.yaw_rad
        # error_rad is 0.0 without the model, and yaw + 0.0 is yaw: the same float as before the model
        yaw = _wrap_to_pi(true_yaw + self.error_rad(st, true_yaw) + st.rng.standard_normal() * self.sigma_rad)
        return ScalarReading.make(fresh=True, time_s=float(ctx.time_s), values=frozen(np.array([yaw])))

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
            return PositionReading.make(fresh=False, time_s=last.time_s, values=last.values, fix=_NO_FIX)
        return PositionReading.make(fresh=True, time_s=float(ctx.time_s), values=frozen(p + noise), fix=_FIX)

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
        return PositionReading.make(fresh=True, time_s=float(ctx.time_s), values=frozen(p), fix=_FIX)

    def empty(self) -> PositionReading:
        return PositionReading(False, -1.0, frozen(np.zeros(3)), frozen(np.zeros(1, dtype=np.int8)))

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((3,))
        d["fix"] = spaces.MultiBinary(1)
        return spaces.Dict(d)
