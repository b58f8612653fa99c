"""Shared pieces of the sensors layer: the context a sensor reads, readings, mounts, per-sensor state.

A *sensor* (subclass of :class:`Sensor`) is a static definition built once from its spec: its rate,
its mount and any precomputed geometry (beam or pixel directions in the body frame). The changing part,
the sensor's own random generator, its last reading and any bias, lives in a :class:`SensorState`
that :class:`~oceanchat.sensors.suite.SensorSuite` owns.
"""

from __future__ import annotations

import dataclasses
import zlib
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, ClassVar, Self

import numpy as np
from gymnasium import spaces

from oceanchat.core.frames import FloatArray, rotation_body_to_ned
from oceanchat.core.state import RigidBodyState
from oceanchat.world.raycast import RayCaster, RayHits


@dataclass(frozen=True)
class SensorContext:
    """Everything a sensor may look at, at one physics step.

    ``water_velocity_ned_m_s`` is the current at the vehicle (NED, m/s); ``water_type`` the Jerlov type
    (``"I"`` ... ``"9C"``); ``sun_elevation_deg`` the solar elevation above the horizon, in air.
    """

    time_s: float
    state: RigidBodyState
    water_velocity_ned_m_s: FloatArray
    raycaster: RayCaster
    water_type: str = "II"
    sun_elevation_deg: float = 60.0

    @cached_property
    def rotation(self) -> FloatArray:
        """``state.rotation()`` (body to NED), computed once per context: every sensor due at this step
        shares it (read-only)."""
        return frozen(self.state.rotation())


@dataclass(frozen=True)
class Reading:
    """One sensor's output. ``fresh`` is True only on the step it was measured; ``time_s`` is when it
    was measured (-1.0 if never). ``values`` is the main fixed-shape array; subclasses add fields.
    Arrays are read-only."""

    fresh: bool
    time_s: float
    values: np.ndarray

    def as_arrays(self) -> dict[str, np.ndarray]:
        """All fields as numpy arrays (``fresh`` as int8 (1,), ``time_s`` as float64 (1,))."""
        out: dict[str, np.ndarray] = {
            "fresh": np.array([1 if self.fresh else 0], dtype=np.int8),
            "time_s": np.array([self.time_s], dtype=np.float64),
        }
        for f in dataclasses.fields(self):
            if f.name in ("fresh", "time_s"):
                continue
            out[f.name] = getattr(self, f.name)
        return out

    @classmethod
    def make(cls, **fields: Any) -> Self:
        """``cls(**fields)`` without running the frozen dataclass ``__init__`` field by field (readings
        define no ``__post_init__``; the suite makes one per measurement). ``fields`` must give every
        field, by name."""
        out = object.__new__(cls)
        out.__dict__.update(fields)
        return out

    def stale(self) -> Reading:
        """The same reading, marked not fresh (the same field values, ``fresh=False``)."""
        if not self.fresh:
            return self
        # what dataclasses.replace(self, fresh=False) gives, without re-running __init__ field by field
        # (readings define no __post_init__; this runs for every reading the suite measures)
        out = object.__new__(type(self))
        out.__dict__.update(self.__dict__)
        out.__dict__["fresh"] = False
        return out


def frozen(a: np.ndarray) -> np.ndarray:
    """Mark an array read-only (readings are values) and return it."""
    a.setflags(write=False)
    return a


def base_space() -> dict[str, spaces.Space[Any]]:
    return {
        "fresh": spaces.MultiBinary(1),
        "time_s": spaces.Box(-1.0, np.inf, shape=(1,), dtype=np.float64),
    }


def box(shape: tuple[int, ...], low: float = -np.inf, high: float = np.inf, dtype: Any = np.float64) -> spaces.Box:
    return spaces.Box(low, high, shape=shape, dtype=dtype)


@dataclass(frozen=True)
class Mount:
    """Pose of a sensor frame in the body frame: position (m) and rotation ``sensor_to_body``."""

    position_body_m: FloatArray
    sensor_to_body: FloatArray

    @classmethod
    def from_spec(cls, position_body_m: tuple[float, float, float], orientation_deg: tuple[float, float, float]) -> Mount:
        r, p, y = np.radians(np.asarray(orientation_deg, dtype=float))
        return cls(np.asarray(position_body_m, dtype=float), rotation_body_to_ned(float(r), float(p), float(y)))

    def origin_ned_m(self, state: RigidBodyState, r_body_to_ned: FloatArray) -> FloatArray:
        return np.asarray(state.position_ned_m, dtype=float) + r_body_to_ned @ self.position_body_m


def unit_direction(azimuth_rad: FloatArray, elevation_rad: FloatArray) -> FloatArray:
    """Unit vectors (N, 3) from azimuth (to starboard +) and elevation (down +), in the frame they refer to."""
    az = np.asarray(azimuth_rad, dtype=float)
    el = np.asarray(elevation_rad, dtype=float)
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1)


@dataclass
class SensorState:
    """Changing state of one sensor: its generator, last reading and sensor-specific extras.

    ``last_stale`` is ``last.stale()``, made when first asked for after ``last`` changed (most readings
    are replaced before anyone sees their stale copy)."""

    rng: np.random.Generator
    last: Reading
    extra: dict[str, Any] = field(default_factory=dict)
    _stale: Reading | None = field(default=None, repr=False, compare=False)
    _stale_of: Reading | None = field(default=None, repr=False, compare=False)

    @property
    def last_stale(self) -> Reading:
        """The last reading marked not fresh (one object per reading, made once)."""
        last = self.last
        stale = self._stale
        if stale is None or self._stale_of is not last:
            stale = self._stale = last.stale()
            self._stale_of = last
        return stale


def error_rng(st: SensorState) -> np.random.Generator:
    """The generator of a sensor's error model (its per-run constants and dropouts): a child of the
    sensor's own generator, so the noise stream is the same with the error model on or off."""
    g = st.extra.get("error_rng")
    if g is None:
        g = st.extra["error_rng"] = st.rng.spawn(1)[0]
    return g


def sensor_rng(entropy: int, name: str) -> np.random.Generator:
    """A generator for sensor ``name``, independent of which other sensors exist."""
    ss = np.random.SeedSequence(entropy=entropy, spawn_key=(zlib.crc32(name.encode("utf-8")),))
    return np.random.Generator(np.random.PCG64(ss))


@dataclass(frozen=True)
class RayRequest:
    """Rays a sensor wants cast at this step: origins (N, 3) or (3,), unit directions (N, 3), NED.

    ``surface`` False says that the sensor reads only ``distance_m`` and ``hit`` of the hits it gets:
    cast in a batch with longer-ranged rays (:func:`cast_batched`), only those two are then masked to
    ``max_range_m``, and its ``normal_ned``, ``albedo_rgb`` and ``object_index`` are the batch's, which
    may describe a surface beyond the range (not to be read)."""

    origins_ned_m: FloatArray
    directions_ned: FloatArray
    max_range_m: float
    extra: Any = None
    surface: bool = True

    @property
    def n_rays(self) -> int:
        return int(self.directions_ned.shape[0])


def slice_hits(hits: RayHits, start: int, stop: int, max_range_m: float, surface: bool = True) -> RayHits:
    """Rays ``start:stop`` of a batched cast, with hits beyond ``max_range_m`` turned into misses
    (``surface`` False: in ``distance_m`` and ``hit`` only, see :class:`RayRequest`).

    Only rays that hit can lie beyond: a miss already reads as one (``inf``, ``False``, zero normal
    and albedo, index -2, the :class:`~oceanchat.world.raycast.RayHits` contract), so masking it again
    changes no bit, and the slices are returned as they are unless some hit is too far.
    """
    dist = hits.distance_m[start:stop]
    hit = hits.hit[start:stop]
    far = dist > max_range_m
    far &= hit
    if not far.any():
        return RayHits(dist, hit, hits.normal_ned[start:stop], hits.albedo_rgb[start:stop],
                       hits.object_index[start:stop])
    if not surface:
        # far is a subset of hit: hit ^ far is hit & ~far
        return RayHits(np.where(far, np.inf, dist), hit ^ far, hits.normal_ned[start:stop],
                       hits.albedo_rgb[start:stop], hits.object_index[start:stop])
    keep = ~far
    return RayHits(
        np.where(far, np.inf, dist),
        hit & keep,
        hits.normal_ned[start:stop] * keep[:, None],
        hits.albedo_rgb[start:stop] * keep[:, None],
        np.where(far, -2, hits.object_index[start:stop]),
    )


def cast_batched(raycaster: RayCaster, requests: list[RayRequest]) -> list[RayHits]:
    """Cast several sensors' rays in one call (one Embree query instead of one per sensor).

    The rays are cast to the longest of the requests' ranges; a request with a shorter range gets
    its hits beyond it turned into misses (:func:`slice_hits`, in the fields it reads), one with the
    longest gets its slice as it is (no hit can lie beyond the range the batch was cast to).
    """
    if len(requests) == 1:
        q = requests[0]
        return [raycaster.cast(q.origins_ned_m, q.directions_ned, q.max_range_m)]
    stops = []
    stop = 0
    for q in requests:
        stop += q.directions_ned.shape[0]
        stops.append(stop)
    # one origin row per ray (each request's origin broadcast over its rays) and the directions,
    # written into one array each: the values np.concatenate of the broadcasts would give
    origins = np.empty((stop, 3))
    dirs = np.empty((stop, 3))
    start = 0
    for q, stop in zip(requests, stops, strict=True):
        origins[start:stop] = q.origins_ned_m
        dirs[start:stop] = q.directions_ned
        start = stop
    max_range_m = max(q.max_range_m for q in requests)
    hits = raycaster.cast(origins, dirs, max_range_m)
    out = []
    start = 0
    for q, stop in zip(requests, stops, strict=True):
        if q.max_range_m >= max_range_m:
            out.append(RayHits(hits.distance_m[start:stop], hits.hit[start:stop], hits.normal_ned[start:stop],
                               hits.albedo_rgb[start:stop], hits.object_index[start:stop]))
        else:
            out.append(slice_hits(hits, start, stop, q.max_range_m, q.surface))
        start = stop
    return out


class Sensor(ABC):
    """Static definition of one sensor. Subclasses implement :meth:`measure`, :meth:`empty`, :meth:`space`."""

    kind: ClassVar[str] = "sensor"

    def __init__(self, name: str, spec: Any, period_steps: int, physics_hz: float) -> None:
        self.name = name
        self.spec = spec
        self.period_steps = int(period_steps)
        self.period_s = self.period_steps / float(physics_hz)
        self.mount = Mount.from_spec(spec.position_body_m, spec.orientation_deg)

    def due(self, step_index: int) -> bool:
        return step_index % self.period_steps == 0

    def init_state(self, rng: np.random.Generator) -> SensorState:
        return SensorState(rng=rng, last=self.empty())

    uses_rays: ClassVar[bool] = False
    """Ray-casting sensors implement :meth:`ray_request` and :meth:`measure_hits`; the suite casts the
    rays of all such sensors due at one step together."""

    def measure(self, ctx: SensorContext, st: SensorState) -> Reading:
        """Compute a reading now. Usually fresh; a sensor with nothing new (GPS without fix) returns a
        non-fresh one."""
        req = self.ray_request(ctx)
        hits = ctx.raycaster.cast(req.origins_ned_m, req.directions_ned, req.max_range_m)
        return self.measure_hits(ctx, st, req, hits)

    deferrable: ClassVar[bool] = False
    """A deferrable sensor splits :meth:`measure` into :meth:`advance` (the random draws and state
    updates, no context needed) and :meth:`materialize` (the reading from them, in the context):
    ``measure(ctx, st) == materialize(ctx, st, advance(st))``. The suite advances it without
    materializing at steps whose reading is replaced before anyone sees it (see
    :meth:`~oceanchat.sensors.suite.SensorSuite.advance`)."""

    def advance(self, st: SensorState) -> Any:
        """Advance ``st`` as a measurement would; returns what :meth:`materialize` needs."""
        raise NotImplementedError(f"{type(self).__name__} is not deferrable")

    def materialize(self, ctx: SensorContext, st: SensorState, token: Any) -> Reading:
        """The reading of the measurement :meth:`advance` began (``token``), in ``ctx``."""
        raise NotImplementedError(f"{type(self).__name__} is not deferrable")

    def ray_request(self, ctx: SensorContext) -> RayRequest:
        raise NotImplementedError(f"{type(self).__name__} casts no rays")

    def measure_hits(self, ctx: SensorContext, st: SensorState, req: RayRequest, hits: RayHits) -> Reading:
        raise NotImplementedError(f"{type(self).__name__} casts no rays")

    @abstractmethod
    def empty(self) -> Reading:
        """The reading before the first measurement (flags false, time -1)."""

    @abstractmethod
    def space(self) -> spaces.Dict:
        """gymnasium space of :meth:`Reading.as_arrays`."""
