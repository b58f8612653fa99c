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
    frozen,
    unit_direction,
)
from oceanchat.sensors.config import DVLSpec, RangeFinderSpec
from oceanchat.world.raycast import RayHits

NO_HIT = -1.0
"""What a range reads when nothing was hit within range or the beam dropped out (HoloOcean's -1)."""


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

    @property
    def n_beams(self) -> int:
        return len(self.beam_names)

    uses_rays = True

    def ray_request(self, ctx: SensorContext) -> RayRequest:
        r = ctx.rotation
        return RayRequest(self.mount.origin_ned_m(ctx.state, r), self.directions_body @ r.T, self.max_range_m)

    def measure_hits(self, ctx: SensorContext, st: SensorState, req: RayRequest, hits: RayHits) -> RangeReading:
        origin, dirs = req.origins_ned_m, req.directions_ned
        n = self.n_beams
        noise = st.rng.standard_normal(n) * self.noise_sigma_m
        keep = st.rng.random(n) >= self.dropout_probability
        valid = hits.hit & keep
        ranges = np.where(valid, np.clip(hits.distance_m + noise, 0.0, self.max_range_m), NO_HIT)
        return RangeReading(
            fresh=True,
            time_s=float(ctx.time_s),
            values=frozen(ranges),
            valid=frozen(valid.astype(np.int8)),
            origins_ned_m=frozen(np.repeat(origin[None, :], n, axis=0)),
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
    """Four Janus beams at ``beam_angle_deg`` from the sensor's down axis, azimuths 45/135/225/315 deg."""

    kind = "DVLSensor"

    def __init__(self, name: str, spec: DVLSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        az = np.radians([45.0, 135.0, 225.0, 315.0])
        el = np.full(4, np.pi / 2 - np.radians(spec.beam_angle_deg))
        self.directions_body: FloatArray = unit_direction(az, el) @ self.mount.sensor_to_body.T
        self.s: DVLSpec = spec
        self._lever_m = tuple(float(x) for x in self.mount.position_body_m)

    uses_rays = True

    def ray_request(self, ctx: SensorContext) -> RayRequest:
        r = ctx.rotation
        return RayRequest(self.mount.origin_ned_m(ctx.state, r), self.directions_body @ r.T, self.s.max_range_m, r)

    def measure_hits(self, ctx: SensorContext, st: SensorState, req: RayRequest, hits: RayHits) -> DVLReading:
        s = self.s
        state = ctx.state
        r = req.extra
        dirs = req.directions_ned
        # one draw of 10 normals is the same stream as three draws: range (4), velocity (3), water track (3)
        z = st.rng.standard_normal(10)
        range_noise = z[0:4] * s.range_sigma_m
        vel_noise = z[4:7] * s.velocity_sigma_m_s
        wt_noise = z[7:10] * s.water_track_sigma_m_s
        beam_valid = hits.hit & (dirs[:, 2] > 1e-6)
        slant = np.where(beam_valid, np.maximum(hits.distance_m + range_noise, 0.0), NO_HIT)
        n_valid = int(beam_valid.sum())
        altitude = float(np.mean(slant[beam_valid] * dirs[beam_valid, 2])) if n_valid else NO_HIT
        bottom_ok = n_valid >= s.min_valid_beams
        # Velocity of the sensor point (lever arm), body frame.
        # omega x lever arm, term by term as np.cross computes it (the same products and differences)
        o0, o1, o2 = (float(x) for x in state.angular_velocity_body_rad_s)
        p0, p1, p2 = self._lever_m
        lever_v = np.array([o1 * p2 - o2 * p1, o2 * p0 - o0 * p2, o0 * p1 - o1 * p0])
        v_body = np.asarray(state.velocity_body_m_s, dtype=float) + lever_v
        current_body = r.T @ np.asarray(ctx.water_velocity_ned_m_s, dtype=float)
        bottom = v_body + vel_noise if bottom_ok else np.zeros(3)
        return DVLReading(
            fresh=True,
            time_s=float(ctx.time_s),
            values=frozen(bottom),
            bottom_valid=frozen(np.array([1 if bottom_ok else 0], dtype=np.int8)),
            altitude_m=frozen(np.array([altitude])),
            beam_ranges_m=frozen(slant),
            beam_valid=frozen(beam_valid.astype(np.int8)),
            water_track_m_s=frozen(v_body - current_body + wt_noise),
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
