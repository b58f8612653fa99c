"""Ray-cast ranging sensors: laser range finders and the Doppler velocity log."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from oceanchat.core.frames import FloatArray
from oceanchat.sensors.base import (
    RayRequest,
    Reading,
    Sensor,
    SensorContext,
    SensorState,
    base_space,
    box,
    error_rng,
    frozen,
    unit_direction,
)
from oceanchat.sensors.config import DVLSpec, RangeFinderSpec
from oceanchat.world.raycast import RayHits

NO_HIT = -1.0
"""What a range reads when nothing was hit within range or the beam dropped out (HoloOcean's -1)."""

# read-only constants that readings share (readings are values: their arrays are never written)
_ZEROS3 = frozen(np.zeros(3))
_ONE_I8 = frozen(np.ones(1, dtype=np.int8))
_ZERO_I8 = frozen(np.zeros(1, dtype=np.int8))


@dataclass(frozen=True)
class RangeReading(Reading):
    """Laser ranges. ``values`` (N,) metres along each beam, -1 for no hit / dropout; ``valid`` (N,) int8;
    ``origins_ned_m`` (N, 3) and ``directions_ned`` (N, 3, unit) the world-frame beams at measurement
    time, so hits can be mapped (``origin + value * direction``) and beams drawn."""

    valid: np.ndarray
    origins_ned_m: np.ndarray
    directions_ned: np.ndarray
    max_range_m: np.ndarray
    """(N,) each beam's maximum range (m): a beam that reads -1 without dropout saw free water that far."""


class RangeFinder(Sensor):
    """N single-beam lasers sharing one mount. Beam directions are precomputed in the body frame."""

    kind = "RangeFinderSensor"

    def __init__(self, name: str, spec: RangeFinderSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        beams = spec.beam_list()
        self.beam_names: tuple[str, ...] = tuple(b.name for b in beams)
        az = np.radians([b.azimuth_deg for b in beams])
        el = np.radians([b.elevation_deg for b in beams])
        self.directions_body: FloatArray = unit_direction(az, el) @ self.mount.sensor_to_body.T
        self.max_range_m = float(spec.max_range_m)
        self.noise_sigma_m = float(spec.noise_sigma_m)
        self.dropout_probability = float(spec.dropout_probability)
        self._max_range = frozen(np.full(len(beams), self.max_range_m))
        self._n_beams = n = len(beams)
        # the scalars of measure_hits as arrays of one per beam: the same elementwise operations, without
        # numpy's conversion of a Python scalar at each call
        self._sigma_n = np.full(n, self.noise_sigma_m)
        self._dropout_n = np.full(n, self.dropout_probability)
        self._no_hit_n = np.full(n, NO_HIT)

    @property
    def n_beams(self) -> int:
        return self._n_beams

    uses_rays = True

    def ray_request(self, ctx: SensorContext) -> RayRequest:
        r = ctx.rotation
        return RayRequest(self.mount.origin_ned_m(ctx.state, r), self.directions_body @ r.T, self.max_range_m,
                          surface=False)

    def measure_hits(self, ctx: SensorContext, st: SensorState, req: RayRequest, hits: RayHits) -> RangeReading:
        origin, dirs = req.origins_ned_m, req.directions_ned
        n = self._n_beams
        rng = st.rng
        noise = rng.standard_normal(n)
        noise *= self._sigma_n
        u = rng.random(n)
        # u in [0, 1): with no dropout every beam is kept (u >= 0.0), the draws are made all the same
        valid = hits.hit & (u >= self._dropout_n) if self.dropout_probability > 0.0 else hits.hit
        # (scalar bounds: numpy clips -0.0 to -0.0 with those, to 0.0 with arrays of bounds)
        ranges = np.where(valid, (hits.distance_m + noise).clip(0.0, self.max_range_m), self._no_hit_n)
        origins = np.empty((n, 3))
        origins[...] = origin  # origin (3,) on every row, as np.repeat(origin[None, :], n, axis=0)
        return RangeReading.make(
            fresh=True,
            time_s=float(ctx.time_s),
            values=frozen(ranges),
            valid=frozen(valid.astype(np.int8)),
            origins_ned_m=frozen(origins),
            directions_ned=frozen(np.ascontiguousarray(dirs)),
            max_range_m=self._max_range,
        )

    def empty(self) -> RangeReading:
        n = self.n_beams
        return RangeReading(
            fresh=False,
            time_s=-1.0,
            values=frozen(np.full(n, NO_HIT)),
            valid=frozen(np.zeros(n, dtype=np.int8)),
            origins_ned_m=frozen(np.zeros((n, 3))),
            directions_ned=frozen(np.zeros((n, 3))),
            max_range_m=self._max_range,
        )

    def space(self) -> spaces.Dict:
        n = self.n_beams
        d: dict[str, Any] = base_space()
        d["values"] = box((n,), NO_HIT, self.max_range_m)
        d["valid"] = spaces.MultiBinary(n)
        d["origins_ned_m"] = box((n, 3))
        d["directions_ned"] = box((n, 3), -1.0, 1.0)
        d["max_range_m"] = box((n,), 0.0, np.inf)
        return spaces.Dict(d)


@dataclass(frozen=True)
class DVLReading(Reading):
    """DVL output, all in the **body** frame.

    ``values`` (3,): bottom-track velocity over ground (m/s) of the sensor point, zeros when
    ``bottom_valid`` is 0. ``altitude_m`` (1,): mean vertical height above the bottom of the valid beams'
    footprints (m), -1 when none. ``beam_ranges_m`` (4,) slant ranges, -1 where the beam saw nothing.
    ``water_track_m_s`` (3,): velocity relative to the water (over ground minus current), always valid;
    for a vehicle at rest it is minus the current, so it measures the current.
    """

    bottom_valid: np.ndarray
    altitude_m: np.ndarray
    beam_ranges_m: np.ndarray
    beam_valid: np.ndarray
    water_track_m_s: np.ndarray

    @property
    def velocity_body_m_s(self) -> np.ndarray:
        """Bottom-track velocity (same array as ``values``)."""
        return self.values

    @property
    def velocity_valid(self) -> bool:
        return bool(self.bottom_valid[0])

    @property
    def altitude_valid(self) -> bool:
        return bool(self.altitude_m[0] >= 0.0)


class DVL(Sensor):
    """Four Janus beams at ``beam_angle_deg`` from the sensor's down axis, azimuths 45/135/225/315 deg.

    The error model (off by default): bottom track reads ``(1 + k) v + b + noise`` with the scale-factor
    error ``k`` and the body-axis bias ``b`` drawn once per run (``st.extra["scale_factor_error"]``,
    ``["velocity_bias_m_s"]``: ground truth, never for planners); bottom lock (velocity, altitude and
    beam ranges) is lost above ``bottom_lock_max_altitude_m`` and, at random, in a share
    ``dropout_probability`` of the samples. Water track is kept in both cases. With the model off nothing
    is drawn and the readings are those of a DVL without it."""

    kind = "DVLSensor"

    def __init__(self, name: str, spec: DVLSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        az = np.radians([45.0, 135.0, 225.0, 315.0])
        el = np.full(4, np.pi / 2 - np.radians(spec.beam_angle_deg))
        self.directions_body: FloatArray = unit_direction(az, el) @ self.mount.sensor_to_body.T
        self.s: DVLSpec = spec
        self._lever_m = tuple(float(x) for x in self.mount.position_body_m)
        # the sigma of each of the 10 normals of a sample: range (4), velocity (3), water track (3)
        self._sigmas = np.array([spec.range_sigma_m] * 4 + [spec.velocity_sigma_m_s] * 3
                                + [spec.water_track_sigma_m_s] * 3)
        self._min_valid_beams = int(spec.min_valid_beams)
        self._down_min = np.full(4, 1e-6)  # a beam looks down if its NED z component is above this
        self._no_hit4 = np.full(4, NO_HIT)
        self.has_error_model = bool(spec.scale_factor_error or spec.scale_factor_sigma
                                    or spec.velocity_bias_sigma_m_s or spec.dropout_probability
                                    or spec.bottom_lock_max_altitude_m is not None)

    def init_state(self, rng: np.random.Generator) -> SensorState:
        st = super().init_state(rng)
        if self.has_error_model:
            g = error_rng(st)
            s = self.s
            st.extra["scale_factor_error"] = float(s.scale_factor_error + s.scale_factor_sigma * g.standard_normal())
            st.extra["velocity_bias_m_s"] = frozen(s.velocity_bias_sigma_m_s * g.standard_normal(3))
        return st

    uses_rays = True

    def ray_request(self, ctx: SensorContext) -> RayRequest:
        r = ctx.rotation
        return RayRequest(self.mount.origin_ned_m(ctx.state, r), self.directions_body @ r.T, self.s.max_range_m, r,
                          surface=False)

    def measure_hits(self, ctx: SensorContext, st: SensorState, req: RayRequest, hits: RayHits) -> DVLReading:
        state = ctx.state
        r = req.extra
        dz = req.directions_ned[:, 2]
        # one draw of 10 normals is the same stream as three draws: range (4), velocity (3), water track
        # (3); each scaled by its own sigma (an elementwise product: the same floats as one per draw)
        noise = st.rng.standard_normal(10) * self._sigmas
        beam_valid = hits.hit & (dz > self._down_min)
        slant = np.where(beam_valid, np.maximum(hits.distance_m + noise[0:4], 0.0), self._no_hit4)
        n_valid = int(np.count_nonzero(beam_valid))
        if n_valid:
            # np.mean of the valid beams' heights is their np.add.reduce over their number (all four:
            # the same elements in the same order as picking them)
            heights = slant * dz if n_valid == 4 else slant[beam_valid] * dz[beam_valid]
            altitude = float(np.add.reduce(heights) / n_valid)
        else:
            altitude = NO_HIT
        bottom_ok = n_valid >= self._min_valid_beams
        if self.has_error_model:
            s = self.s
            lost = (s.bottom_lock_max_altitude_m is not None and altitude > s.bottom_lock_max_altitude_m) or (
                s.dropout_probability > 0.0 and float(error_rng(st).random()) < s.dropout_probability)
            if lost:
                bottom_ok = False
                altitude = NO_HIT
                beam_valid = np.zeros(4, dtype=bool)
                slant = self._no_hit4
        # Velocity of the sensor point (lever arm), body frame.
        # omega x lever arm, term by term as np.cross computes it (the same products and differences)
        o0, o1, o2 = np.asarray(state.angular_velocity_body_rad_s, dtype=float).tolist()
        p0, p1, p2 = self._lever_m
        lever_v = np.array([o1 * p2 - o2 * p1, o2 * p0 - o0 * p2, o0 * p1 - o1 * p0])
        v_body = np.asarray(state.velocity_body_m_s, dtype=float) + lever_v
        current_body = r.T @ np.asarray(ctx.water_velocity_ned_m_s, dtype=float)
        if bottom_ok and self.has_error_model:
            bottom = (1.0 + st.extra["scale_factor_error"]) * v_body + st.extra["velocity_bias_m_s"] + noise[4:7]
        else:
            bottom = v_body + noise[4:7]
        return DVLReading.make(
            fresh=True,
            time_s=float(ctx.time_s),
            values=frozen(bottom) if bottom_ok else _ZEROS3,
            bottom_valid=_ONE_I8 if bottom_ok else _ZERO_I8,
            altitude_m=frozen(np.array([altitude])),
            beam_ranges_m=frozen(slant),
            beam_valid=frozen(beam_valid.astype(np.int8)),
            water_track_m_s=frozen(v_body - current_body + noise[7:10]),
        )

    def empty(self) -> DVLReading:
        return DVLReading(
            fresh=False,
            time_s=-1.0,
            values=frozen(np.zeros(3)),
            bottom_valid=frozen(np.zeros(1, dtype=np.int8)),
            altitude_m=frozen(np.array([NO_HIT])),
            beam_ranges_m=frozen(np.full(4, NO_HIT)),
            beam_valid=frozen(np.zeros(4, dtype=np.int8)),
            water_track_m_s=frozen(np.zeros(3)),
        )

    def space(self) -> spaces.Dict:
        d: dict[str, Any] = base_space()
        d["values"] = box((3,))
        d["bottom_valid"] = spaces.MultiBinary(1)
        d["altitude_m"] = box((1,), NO_HIT, np.inf)
        d["beam_ranges_m"] = box((4,), NO_HIT, np.inf)
        d["beam_valid"] = spaces.MultiBinary(4)
        d["water_track_m_s"] = box((3,))
        return spaces.Dict(d)
