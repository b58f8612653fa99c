"""The ground-truth world of a scenario: seabed, landmarks, currents, water, start pose and route.

Only ``world`` and ``sim`` may read a :class:`World`: planners see observations, plus the entry and
exit that the operator gives them. Frames: NED metres, yaw clockwise from north in radians.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError, DEMError, OutOfMapError
from oceanchat.core.frames import FloatArray
from oceanchat.world._clearance import landmarks_within, terrain_clearance
from oceanchat.world.bathymetry import Bathymetry
from oceanchat.world.bathymetry_sources import real_bathymetry
from oceanchat.world.canyon import generate_canyon
from oceanchat.world.currents import (
    CurrentComponent,
    CurrentField,
    DoubleGyre,
    GaussMarkovTurbulence,
    LambOseenVortex,
    MeanderingJet,
    StratifiedCurrent,
    UniformCurrent,
)
from oceanchat.world.dem import load_dem
from oceanchat.world.landmarks import Landmark, make_landmark
from oceanchat.world.noise import fractal_noise
from oceanchat.world.raycast import TERRAIN_INDEX, MeshPart, RayCaster
from oceanchat.world.scenario import (
    CurrentSpec,
    DemFileWorld,
    DoubleGyreSpec,
    LandmarkSpec,
    MeanderingJetSpec,
    OpenWaterWorld,
    ProceduralCanyonWorld,
    RealBathymetryWorld,
    ScenarioSpec,
    StratifiedSpec,
    TurbulenceSpec,
    UniformSpec,
    VortexSpec,
)

SAND_RGB = (0.76, 0.70, 0.52)
ROCK_RGB = (0.36, 0.34, 0.31)
# Horizontal rays of the neighbourhood search used by hull_clearance_m (radii in metres).
_CLEARANCE_RADII_M = (0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0)
_CLEARANCE_DIRECTIONS = 16
_CLEARANCE_RADII = np.asarray(_CLEARANCE_RADII_M)
# Landmarks nearer than their bounding radius plus this get their exact signed distance (m).
_NEAR_LANDMARK_M = 20.0


def _empty_route() -> FloatArray:
    return np.zeros((0, 3))


@dataclass(frozen=True, eq=False)
class World:
    """Immutable static description of a scenario's ground truth (build with :func:`build_world`).

    ``entry_ned_m`` / ``exit_ned_m`` are None in open water, where ``route_ned_m`` is empty (0,3).
    ``route_ned_m`` is the true centreline at the operating depth: for demos and the oracle only.
    """

    scenario_id: str
    seed: int
    bathymetry: Bathymetry
    landmarks: tuple[Landmark, ...]
    current: CurrentField
    water_type: str
    entry_ned_m: FloatArray | None
    exit_ned_m: FloatArray | None
    operating_depth_m: float
    start_position_ned_m: FloatArray
    start_yaw_rad: float
    route_ned_m: FloatArray = field(default_factory=_empty_route)
    spec: ScenarioSpec | None = None

    @cached_property
    def raycaster(self) -> RayCaster:
        """Ray caster over the terrain (object index -1, albedo from sand when flat to rock when steep)
        and every landmark (object index i, its albedo). Built on first use, then cached."""
        terrain = self.bathymetry.to_mesh()
        up = np.abs(np.asarray(terrain.face_normals)[:, 2])  # 1 flat, 0 vertical
        rock = np.clip((0.95 - up) / (0.95 - 0.7), 0.0, 1.0)[:, None]  # fully rock beyond ~45 deg
        albedo = (1.0 - rock) * np.asarray(SAND_RGB) + rock * np.asarray(ROCK_RGB)
        parts = [MeshPart(terrain, TERRAIN_INDEX, albedo)]
        parts += [MeshPart(lm.to_mesh(), i, lm.albedo_rgb) for i, lm in enumerate(self.landmarks)]
        return RayCaster(parts)

    def terrain_clearance_m(self, points_ned_m: ArrayLike) -> FloatArray:
        """Approximate signed distance (N,) [m] from points to the seabed (negative below it).

        The vertical gap is shortened by the local slope (distance to the tangent plane) and by a
        search on rings of 16 directions out to 32 m: where the seabed at horizontal distance h rises
        to the point's depth or above, a wall lies within h; elsewhere the seabed point itself bounds
        the distance. So a point beside a vertical wall reports about its horizontal distance to it
        (an upper bound within the ring spacing). Points outside the map: +inf. Numba kernel.
        """
        p = np.ascontiguousarray(np.atleast_2d(np.asarray(points_ned_m, dtype=float)))
        b = self.bathymetry
        n0, _, e0, _ = b.bounds
        dn, de = b.spacing_m
        return np.asarray(
            terrain_clearance(b.seabed_depth_m, n0, e0, dn, de, p, _CLEARANCE_RADII, _CLEARANCE_DIRECTIONS)
        )

    def hull_clearance_m(self, points_ned_m: ArrayLike) -> FloatArray:
        """Signed distance (N,) [m] from points (N,3 or 3) NED to the nearest solid: the seabed (see
        :meth:`terrain_clearance_m`) or a landmark (exact). Negative means inside."""
        p = np.atleast_2d(np.asarray(points_ned_m, dtype=float))
        d = self.terrain_clearance_m(p)
        if not self.landmarks or not p.shape[0]:
            return d
        centres, reach = self._landmark_reach
        # only the landmarks within reach of the points' bounding box can be near any point (the
        # kernel's slack keeps every one the exact test below might find)
        for i in landmarks_within(np.ascontiguousarray(p), centres, reach):
            lm = self.landmarks[i]
            near = np.linalg.norm(p - lm.position_ned_m, axis=1) < lm.bounding_radius_m + _NEAR_LANDMARK_M
            if near.any():
                d[near] = np.minimum(d[near], lm.signed_distance(p[near]))
        return d

    @cached_property
    def _landmark_reach(self) -> tuple[FloatArray, FloatArray]:
        """The landmarks' centres (L,3) and the distance (L,) within which hull_clearance_m computes
        their exact signed distance (their bounding radius + 20 m, and a micrometre of slack)."""
        centres = np.array([lm.position_ned_m for lm in self.landmarks], dtype=float).reshape(-1, 3)
        reach = np.array(
            [lm.bounding_radius_m + _NEAR_LANDMARK_M + 1e-6 for lm in self.landmarks], dtype=float
        )
        return centres, reach

    def landmark(self, landmark_id: str) -> Landmark:
        for lm in self.landmarks:
            if lm.id == landmark_id:
                return lm
        raise ConfigError(
            "landmark", f"no landmark {landmark_id!r}; known: {', '.join(x.id for x in self.landmarks)}"
        )


# -------------------------------------------------------------------------------------- building
# The worlds built last in this process, by (the scenario's JSON, seed): a World is immutable and the
# same spec and seed build the same one, so a sweep's runs of one scenario and seed (one per mission
# and pipeline) share one, ray caster included. DEM-file worlds are keyed by the file's size and
# modification time as well.
WORLD_CACHE_SIZE = 3
_WORLD_CACHE: OrderedDict[tuple[str, int, tuple[int, int] | None], World] = OrderedDict()


def _world_key(spec: ScenarioSpec, seed: int) -> tuple[str, int, tuple[int, int] | None]:
    w = spec.world
    stamp = None
    if isinstance(w, DemFileWorld):
        st = Path(w.path).stat()
        stamp = (st.st_size, st.st_mtime_ns)
    return spec.model_dump_json(), int(seed), stamp


def build_world(spec: ScenarioSpec, seed: int) -> World:
    """Build the ground truth of ``spec``; the same spec and seed give the same world (the last
    :data:`WORLD_CACHE_SIZE` built in this process are kept and handed out again: call
    :func:`clear_world_cache` to drop them)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ConfigError("seed", f"must be a non-negative integer (got {seed!r})")
    if isinstance(spec.world, DemFileWorld) and not Path(spec.world.path).exists():
        raise DEMError(f"{spec.world.path}: no such file (world.path of scenario {spec.id})")
    key = _world_key(spec, int(seed))
    world = _WORLD_CACHE.get(key)
    if world is None:
        world = _build_world(spec, int(seed))
        _WORLD_CACHE[key] = world
        while len(_WORLD_CACHE) > WORLD_CACHE_SIZE:
            _WORLD_CACHE.popitem(last=False)
    else:
        _WORLD_CACHE.move_to_end(key)
    return world


def clear_world_cache() -> None:
    """Forget the worlds :func:`build_world` kept (their memory is freed once nobody holds them)."""
    _WORLD_CACHE.clear()


def _build_world(spec: ScenarioSpec, seed: int) -> World:
    terrain_rng = np.random.default_rng(np.random.SeedSequence(int(seed)))
    w = spec.world
    entry: FloatArray | None = None
    exit_: FloatArray | None = None
    route = _empty_route()
    if isinstance(w, ProceduralCanyonWorld):
        parts = generate_canyon(w.canyon_params(), terrain_rng)
        bathy, route, op = parts.bathymetry, parts.route_ned_m, parts.operating_depth_m
        entry, exit_ = parts.entry_ned_m, parts.exit_ned_m
    elif isinstance(w, RealBathymetryWorld):
        real = real_bathymetry(w.source, terrain_rng, w.auv_scale())
        bathy, route, op = real.bathymetry, real.route_ned_m, real.operating_depth_m
        entry, exit_ = real.entry_ned_m, real.exit_ned_m
    elif isinstance(w, OpenWaterWorld):
        bathy = _open_water(w, terrain_rng)
        op = w.operating_depth_m
    elif isinstance(w, DemFileWorld):  # build_world checked that the file exists
        bathy = load_dem(
            w.path, w.resolution_m, spacing_m=w.spacing_m, positive=w.positive, variable=w.variable
        )
        op = w.operating_depth_m
        if w.entry_ne_m is not None and w.exit_ne_m is not None:
            a, c = np.asarray(w.entry_ne_m), np.asarray(w.exit_ne_m)
            n = max(2, int(np.linalg.norm(c - a) / 5.0) + 1)
            t = np.linspace(0.0, 1.0, n)[:, None]
            route = np.column_stack([a + t * (c - a), np.full(n, op)])
            entry, exit_ = route[0].copy(), route[-1].copy()
            for name, pt in (("entry_ne_m", a), ("exit_ne_m", c)):
                if not bathy.contains(pt[0], pt[1]):
                    raise ConfigError(f"world.{name}", f"{pt.tolist()} is outside the DEM {bathy.bounds}")
    else:  # pragma: no cover - the schema admits only the kinds above
        raise ConfigError("world.kind", f"unsupported world kind {w.kind!r}")

    landmarks = tuple(_landmark(ls, bathy) for ls in spec.landmarks)
    current = CurrentField(tuple(_component(c, route) for c in spec.current))

    v = spec.vehicle
    if v.start == "entry":
        assert entry is not None  # the schema checks that this world has an entry
        start = entry.copy()
    else:
        start = np.asarray(v.start, dtype=float)
        if not bathy.contains(start[0], start[1]):
            raise OutOfMapError(f"vehicle.start {start.tolist()} is outside the map {bathy.bounds}")
    yaw = _toward_exit(start, route) if v.heading == "toward_exit" else math.radians(float(v.heading))
    for shared in (start, route, entry, exit_):
        if shared is not None:
            shared.setflags(write=False)  # a World is shared (see build_world): nobody may change it
    return World(
        scenario_id=spec.id,
        seed=int(seed),
        bathymetry=bathy,
        landmarks=landmarks,
        current=current,
        water_type=spec.water.jerlov_type,
        entry_ned_m=entry,
        exit_ned_m=exit_,
        operating_depth_m=float(op),
        start_position_ned_m=start,
        start_yaw_rad=float(math.atan2(math.sin(yaw), math.cos(yaw))),
        route_ned_m=route,
        spec=spec,
    )


def _open_water(w: OpenWaterWorld, rng: np.random.Generator) -> Bathymetry:
    north = np.arange(-0.5 * w.extent_north_m, 0.5 * w.extent_north_m + 1e-9, w.resolution_m)
    east = np.arange(-0.5 * w.extent_east_m, 0.5 * w.extent_east_m + 1e-9, w.resolution_m)
    nn, ee = np.meshgrid(north, east, indexing="ij")
    depth = np.full(nn.shape, w.seabed_depth_m)
    if w.roughness_amplitude_m > 0:
        depth = depth + w.roughness_amplitude_m * fractal_noise(nn, ee, rng, 4, 80.0)
    return Bathymetry(north, east, depth)


def _landmark(ls: LandmarkSpec, bathy: Bathymetry) -> Landmark:
    proto = make_landmark(
        ls.kind, ls.id, np.zeros(3), 0.0, ls.size_m, ls.shape, ls.albedo_rgb, ls.description
    )
    if ls.position_ned_m is not None:
        pos = np.asarray(ls.position_ned_m, dtype=float)
    else:
        assert ls.position_ne_m is not None
        n, e = ls.position_ne_m
        if not bathy.contains(n, e):
            raise OutOfMapError(f"landmark {ls.id}: position_ne_m {[n, e]} is outside the map {bathy.bounds}")
        seabed = float(bathy.seabed_depth_at(n, e))
        pos = np.array([n, e, seabed - ls.altitude_m - 0.5 * float(proto.size_m[2])])
    return make_landmark(
        ls.kind, ls.id, pos, math.radians(ls.yaw_deg), ls.size_m, ls.shape, ls.albedo_rgb, ls.description
    )


def _route_point(route: FloatArray, fraction: float) -> FloatArray:
    seg = np.linalg.norm(np.diff(route[:, :2], axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    target = fraction * s[-1]
    return np.array([np.interp(target, s, route[:, 0]), np.interp(target, s, route[:, 1])])


def _component(c: CurrentSpec, route: FloatArray) -> CurrentComponent:
    if isinstance(c, UniformSpec):
        return UniformCurrent(c.velocity_ned_m_s)
    if isinstance(c, StratifiedSpec):
        return StratifiedCurrent(tuple(c.depths_m), tuple(c.velocities_ne_m_s))
    if isinstance(c, VortexSpec):
        if c.centre_ne_m is not None:
            centre = (float(c.centre_ne_m[0]), float(c.centre_ne_m[1]))
        else:
            assert c.centre_route_fraction is not None
            pt = _route_point(route, c.centre_route_fraction)
            centre = (float(pt[0]), float(pt[1]))
        return LambOseenVortex(centre, c.core_radius_m, c.peak_speed_m_s, c.clockwise)
    if isinstance(c, DoubleGyreSpec):
        return DoubleGyre(c.origin_ne_m, c.length_scale_m, c.peak_speed_m_s, c.epsilon, c.period_s)
    if isinstance(c, MeanderingJetSpec):
        return MeanderingJet(
            c.origin_ne_m, math.radians(c.heading_deg), c.peak_speed_m_s, c.half_width_m,
            c.meander_amplitude_m, c.wavelength_m, c.phase_speed_m_s,
        )  # fmt: skip
    if isinstance(c, TurbulenceSpec):
        return GaussMarkovTurbulence(c.sigma_ned_m_s, c.correlation_time_s)
    raise ConfigError("current.kind", f"unsupported current kind {c.kind!r}")  # pragma: no cover


def _toward_exit(start: FloatArray, route: FloatArray, ahead_m: float = 50.0) -> float:
    """Yaw [rad] from ``start`` toward the route point ``ahead_m`` further along the route (toward the
    exit) than the route point nearest to ``start``."""
    if route.shape[0] < 2:
        raise ConfigError("vehicle.heading", "toward_exit needs a world with a route")
    seg = np.linalg.norm(np.diff(route[:, :2], axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    k = int(np.argmin(np.linalg.norm(route[:, :2] - start[:2], axis=1)))
    target = min(s[k] + ahead_m, s[-1])
    tn = float(np.interp(target, s, route[:, 0]))
    te = float(np.interp(target, s, route[:, 1]))
    return math.atan2(te - float(start[1]), tn - float(start[0]))
