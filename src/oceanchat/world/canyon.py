"""Procedural submarine canyons that an AUV of the EcoMapper / REMUS 100 class can transit.

The canyon is a channel cut into a plateau (seabed at ``rim_depth_m``) down to a floor at
``floor_depth_m``. Its centreline runs roughly north from ``(0, 0)``; the heading along it is a
smooth random function whose curvature never exceeds ``1 / min_bend_radius_m`` (an AUV of this class
turns on a circle of about 41 m diameter at full rudder: Fossen, *Handbook of Marine Craft
Hydrodynamics*, 2nd ed., REMUS 100 model). At the operating depth the walls are
``width(s)`` apart, with ``min_width_m <= width(s) <= max_width_m``; below and above it they slope
at ``wall_slope_deg``. Fractal roughness, floor boulders and wall outcrops are added, and a final
corridor pass guarantees the navigability invariant:

    along the whole centreline, at the operating depth, the free width (wall to wall, boulders and
    outcrops included, with 1 m vertical clearance) is at least ``min_width_m``.

Beyond both ends of the canyon the map extends by ``lead_m`` of open water at the floor depth, so a
vehicle can start outside. Frames: NED, metres; depths positive down.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, ParameterRangeError, check_range
from oceanchat.core.frames import FloatArray
from oceanchat.world.bathymetry import Bathymetry
from oceanchat.world.noise import fractal_noise

MAX_GRID_CELLS = 500_000  # two triangles per cell: keeps the terrain mesh under ~1 M triangles
CORRIDOR_VERTICAL_CLEARANCE_M = 2.0  # seabed kept at least this far below the operating depth
NAVIGABLE_CLEARANCE_M = 1.0  # a point is free at depth z if the seabed is deeper than z + this


@dataclass(frozen=True)
class CanyonParams:
    """Parameters of a procedural canyon (validated on construction; ParameterRangeError names the
    field and its range). Lengths in metres, angles in degrees (configuration edge)."""

    length_m: float = 2000.0
    """Centreline length of the canyon from mouth to mouth, 500–5000 m."""
    min_width_m: float = 70.0
    """Narrowest wall-to-wall width at the operating depth, >= 60 m (about 1.5 turning circles)."""
    max_width_m: float = 120.0
    """Widest nominal wall-to-wall width at the operating depth."""
    max_heading_deviation_deg: float = 35.0
    """Sinuosity: largest deviation of the centreline heading from its mean, 0–70 deg."""
    min_bend_radius_m: float = 150.0
    """Smallest radius of curvature of the centreline, >= 40 m."""
    wall_slope_deg: float = 60.0
    """Slope of the walls from the horizontal, 20–85 deg."""
    roughness_amplitude_m: float = 1.5
    """Standard deviation of the fractal depth noise, 0–10 m."""
    roughness_octaves: int = 4
    """Octaves of fractal noise, 0–8."""
    roughness_wavelength_m: float = 60.0
    """Wavelength of the first (largest) noise octave, 10–500 m."""
    floor_depth_m: float = 70.0
    """Depth of the canyon floor, 15–100 m (EcoMapper depth rating 100 m)."""
    rim_depth_m: float = 20.0
    """Depth of the plateau the canyon is cut into, 1–85 m."""
    operating_depth_m: float | None = None
    """Depth at which the vehicle transits; default halfway between rim and floor."""
    n_boulders: int = 40
    """Boulders on the floor and lower walls, 0–2000."""
    boulder_size_m: float = 4.0
    """Typical boulder diameter, 0.5–20 m."""
    n_outcrops: int = 6
    """Rock outcrops jutting from the walls into the passage at the operating depth, 0–200."""
    outcrop_size_m: float = 25.0
    """Diameter of an outcrop at the operating depth, 5–100 m."""
    resolution_m: float = 3.0
    """Grid spacing, 2–5 m."""
    lead_m: float = 150.0
    """Open water beyond each end of the canyon, 50–500 m."""

    def __post_init__(self) -> None:
        check_range("length_m", self.length_m, 500.0, 5000.0, "m")
        check_range("min_width_m", self.min_width_m, 60.0, 400.0, "m")
        check_range("max_width_m", self.max_width_m, self.min_width_m, 500.0, "m")
        check_range("max_heading_deviation_deg", self.max_heading_deviation_deg, 0.0, 70.0, "deg")
        check_range("min_bend_radius_m", self.min_bend_radius_m, 40.0, 5000.0, "m")
        check_range("wall_slope_deg", self.wall_slope_deg, 20.0, 85.0, "deg")
        check_range("roughness_amplitude_m", self.roughness_amplitude_m, 0.0, 10.0, "m")
        _check_int("roughness_octaves", self.roughness_octaves, 0, 8)
        check_range("roughness_wavelength_m", self.roughness_wavelength_m, 10.0, 500.0, "m")
        check_range("floor_depth_m", self.floor_depth_m, 15.0, 100.0, "m")
        check_range("rim_depth_m", self.rim_depth_m, 1.0, self.floor_depth_m - 10.0, "m")
        if self.operating_depth_m is not None:
            check_range(
                "operating_depth_m",
                self.operating_depth_m,
                self.rim_depth_m + 3.0,
                self.floor_depth_m - 8.0,
                "m",
            )
        _check_int("n_boulders", self.n_boulders, 0, 2000)
        check_range("boulder_size_m", self.boulder_size_m, 0.5, 20.0, "m")
        _check_int("n_outcrops", self.n_outcrops, 0, 200)
        check_range("outcrop_size_m", self.outcrop_size_m, 5.0, 100.0, "m")
        check_range("resolution_m", self.resolution_m, 2.0, 5.0, "m")
        check_range("lead_m", self.lead_m, 50.0, 500.0, "m")

    @property
    def operating_depth(self) -> float:
        """The operating depth in metres (the default if none was given)."""
        if self.operating_depth_m is not None:
            return float(self.operating_depth_m)
        return 0.5 * (self.rim_depth_m + self.floor_depth_m)

    def with_overrides(self, **overrides: Any) -> CanyonParams:
        """A copy with some fields replaced (unknown names raise ConfigError)."""
        known = {f.name for f in fields(self)}
        for key in overrides:
            if key not in known:
                raise ConfigError(key, f"unknown canyon parameter; known: {', '.join(sorted(known))}")
        return replace(self, **overrides)


def _check_int(field: str, value: Any, low: int, high: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ConfigError(field, f"must be an integer (got {value!r})")
    if not low <= int(value) <= high:
        raise ParameterRangeError(field, float(value), low, high)


CANYON_PRESETS: Mapping[str, CanyonParams] = MappingProxyType(
    {
        "easy": CanyonParams(
            min_width_m=100.0, max_width_m=160.0, max_heading_deviation_deg=20.0, min_bend_radius_m=300.0,
            wall_slope_deg=45.0, roughness_amplitude_m=1.0, roughness_octaves=3, floor_depth_m=60.0,
            rim_depth_m=20.0, n_boulders=20, n_outcrops=0, resolution_m=4.0,
        ),
        "medium": CanyonParams(),
        "hard": CanyonParams(
            min_width_m=60.0, max_width_m=95.0, max_heading_deviation_deg=55.0, min_bend_radius_m=70.0,
            wall_slope_deg=75.0, roughness_amplitude_m=2.5, roughness_octaves=5, floor_depth_m=80.0,
            rim_depth_m=15.0, n_boulders=80, n_outcrops=14, boulder_size_m=5.0, resolution_m=3.0,
        ),
    }
)  # fmt: skip


def canyon_preset(name: str) -> CanyonParams:
    """The preset ``easy``, ``medium`` or ``hard`` (ConfigError otherwise)."""
    try:
        return CANYON_PRESETS[name]
    except KeyError:
        raise ConfigError(
            "preset", f"unknown canyon preset {name!r}; known: {', '.join(CANYON_PRESETS)}"
        ) from None


@dataclass(frozen=True)
class CanyonWorldParts:
    """What :func:`generate_canyon` returns: the true seabed and the canyon's ground-truth route.

    ``route_ned_m`` (M,3) samples the centreline every ~5 m from entry to exit at the operating depth.
    """

    params: CanyonParams
    bathymetry: Bathymetry
    route_ned_m: FloatArray
    entry_ned_m: FloatArray
    exit_ned_m: FloatArray
    operating_depth_m: float

    @property
    def sinuosity(self) -> float:
        """Centreline length divided by the entry-to-exit distance (1 for a straight canyon)."""
        seg = np.linalg.norm(np.diff(self.route_ned_m[:, :2], axis=0), axis=1)
        return float(seg.sum() / np.linalg.norm(self.exit_ned_m[:2] - self.entry_ned_m[:2]))


def _smooth_random(
    s: FloatArray, rng: np.random.Generator, wl_low: float, wl_high: float, k: int
) -> FloatArray:
    """Sum of ``k`` sinusoids with random wavelengths and phases, scaled into [-1, 1]."""
    wl = rng.uniform(wl_low, wl_high, size=k)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=k)
    amp = rng.uniform(0.5, 1.0, size=k)
    g = (amp[:, None] * np.sin(2.0 * np.pi * s[None, :] / wl[:, None] + phase[:, None])).sum(axis=0)
    return np.asarray(g / amp.sum())


def _centreline(p: CanyonParams, rng: np.random.Generator, ds: float) -> tuple[FloatArray, FloatArray]:
    """Dense centreline samples (K,2) [north, east] and headings (K,) for s in [0, length]."""
    s = np.arange(0.0, p.length_m + 0.5 * ds, ds)
    theta_max = math.radians(p.max_heading_deviation_deg)
    wl0 = max(200.0, 0.7 * 2.0 * np.pi * theta_max * p.min_bend_radius_m)
    g = _smooth_random(s, rng, wl0, 2.5 * wl0, 3)
    theta = g - g.mean()
    peak = float(np.max(np.abs(theta)))
    theta = theta * (theta_max / peak if peak > 0 else 0.0)
    kappa = float(np.max(np.abs(np.gradient(theta, s)))) if theta_max > 0 else 0.0
    if kappa > 0.98 / p.min_bend_radius_m:
        theta *= 0.98 / p.min_bend_radius_m / kappa
    dn = np.cos(theta) * ds
    de = np.sin(theta) * ds
    pts = np.zeros((s.size, 2))
    pts[1:, 0] = np.cumsum(0.5 * (dn[1:] + dn[:-1]))
    pts[1:, 1] = np.cumsum(0.5 * (de[1:] + de[:-1]))
    return pts, theta


def _softplus(x: FloatArray, k: float) -> FloatArray:
    return np.asarray(k * np.logaddexp(0.0, x / k))


def generate_canyon(params: CanyonParams, rng: np.random.Generator) -> CanyonWorldParts:
    """Generate a canyon from ``params`` with randomness drawn only from ``rng``.

    Same params and same generator state give the same canyon bit for bit. Raises ConfigError
    (field ``resolution_m``) if the grid would exceed :data:`MAX_GRID_CELLS`.
    """
    p = params
    res = p.resolution_m
    op = p.operating_depth
    ds = min(1.0, res / 2.0)
    core, theta = _centreline(p, rng, ds)
    s_core = np.arange(core.shape[0]) * ds
    # Straight extensions beyond both ends (open water) so every grid point has a nearest sample.
    ext_len = p.lead_m + 200.0
    t = np.arange(ds, ext_len + ds, ds)
    head0 = np.array([math.cos(theta[0]), math.sin(theta[0])])
    head1 = np.array([math.cos(theta[-1]), math.sin(theta[-1])])
    before = core[0] - t[::-1, None] * head0
    after = core[-1] + t[:, None] * head1
    line = np.vstack([before, core, after])
    s_line: FloatArray = np.concatenate([-t[::-1], s_core, s_core[-1] + t]).astype(np.float64)
    tangent = np.gradient(line, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)

    # Width at the operating depth along s, and the horizontal run of a wall from rim to floor.
    width = p.min_width_m + (p.max_width_m - p.min_width_m) * 0.5 * (
        1.0 + _smooth_random(s_line, rng, 200, 600, 3)
    )
    tan_a = math.tan(math.radians(p.wall_slope_deg))
    rough_margin = 2.0 * p.roughness_amplitude_m / tan_a
    half = 0.5 * width + rough_margin  # nominal wall position at the operating depth
    wall_run = (p.floor_depth_m - p.rim_depth_m) / tan_a

    # Grid covering the canyon, its walls, some plateau and the lead-in water.
    margin = float(half.max()) + wall_run + 60.0
    n_lo, n_hi = core[:, 0].min() - p.lead_m, core[:, 0].max() + p.lead_m
    e_lo, e_hi = core[:, 1].min() - margin, core[:, 1].max() + margin
    north = np.arange(math.floor(n_lo / res) * res, n_hi + res, res)
    east = np.arange(math.floor(e_lo / res) * res, e_hi + res, res)
    cells = north.size * east.size
    if cells > MAX_GRID_CELLS:
        suggest = res * math.sqrt(cells / MAX_GRID_CELLS)
        raise ConfigError(
            "resolution_m",
            f"a {p.length_m:g} m canyon at {res:g} m needs {cells} grid cells (> {MAX_GRID_CELLS}); "
            f"use resolution_m >= {math.ceil(suggest * 10) / 10:g} or a shorter canyon",
        )
    nn, ee = np.meshgrid(north, east, indexing="ij")
    q = np.column_stack([nn.ravel(), ee.ravel()])
    from scipy.spatial import cKDTree

    dist, k = cKDTree(line).query(q)
    s_near = s_line[k]

    # Beyond the ends the walls flare out and the seabed deepens to the floor: open water.
    past = np.maximum(-s_near, 0.0) + np.maximum(s_near - p.length_m, 0.0)
    hw = half[k] + past**2 / 60.0
    z_lin = op - (dist - hw) * tan_a
    depth = p.floor_depth_m - _softplus(p.floor_depth_m - z_lin, 2.0)
    depth = p.rim_depth_m + _softplus(depth - p.rim_depth_m, 2.0)
    blend = np.clip(past / 60.0, 0.0, 1.0)
    blend = blend * blend * (3.0 - 2.0 * blend)
    depth = (1.0 - blend) * depth + blend * p.floor_depth_m
    depth = depth.reshape(nn.shape)

    # Outcrops: rock cones standing against a wall, jutting into the passage at the operating depth
    # but never into the guaranteed corridor.
    corridor = 0.5 * p.min_width_m + 1.5 * res + 0.5
    # Outcrops and boulders stay 60 m inside the ends, so the water beyond the mouths stays open.
    n_core = core.shape[0]
    off = before.shape[0]
    end_margin = min(round(60.0 / ds), n_core // 4)
    lo_i, hi_i = off + end_margin, off + n_core - end_margin
    for _ in range(p.n_outcrops):
        ic = int(rng.integers(lo_i, hi_i))
        sd = 1.0 if rng.random() < 0.5 else -1.0
        radius = 0.5 * p.outcrop_size_m * rng.uniform(0.7, 1.3)
        room = half[ic] - corridor - 1.0
        protrude = max(0.0, room) * rng.uniform(0.5, 1.0)
        normal = np.array([-tangent[ic, 1], tangent[ic, 0]]) * sd
        centre = line[ic] + normal * (half[ic] + radius - protrude)
        top = p.rim_depth_m - rng.uniform(0.0, 0.5) * (op - p.rim_depth_m)
        _apply_cone(depth, north, east, centre, radius, top, op)

    # Boulders: domes on the floor and lower walls.
    for _ in range(p.n_boulders):
        ic = int(rng.integers(lo_i, hi_i))
        lateral = rng.uniform(-1.3, 1.3) * half[ic]
        normal = np.array([-tangent[ic, 1], tangent[ic, 0]])
        centre = line[ic] + normal * lateral
        r = 0.5 * p.boulder_size_m * rng.uniform(0.5, 1.5)
        h = r * rng.uniform(0.6, 1.0)
        _apply_dome(depth, north, east, centre, r, h)

    if p.roughness_octaves > 0 and p.roughness_amplitude_m > 0:
        depth = depth + p.roughness_amplitude_m * fractal_noise(
            nn, ee, rng, p.roughness_octaves, p.roughness_wavelength_m
        )

    # Guarantee: inside the corridor around the canyon's centreline the seabed stays below op + 2 m.
    in_corridor = (dist.reshape(nn.shape) < corridor) & (s_near.reshape(nn.shape) > -p.lead_m)
    depth = np.where(in_corridor, np.maximum(depth, op + CORRIDOR_VERTICAL_CLEARANCE_M), depth)

    bathy = Bathymetry(north, east, depth)
    m = max(2, round(p.length_m / 5.0) + 1)
    idx = np.round(np.linspace(0, n_core - 1, m)).astype(int)
    route = np.column_stack([core[idx], np.full(m, op)])
    return CanyonWorldParts(
        params=p,
        bathymetry=bathy,
        route_ned_m=route,
        entry_ned_m=route[0].copy(),
        exit_ned_m=route[-1].copy(),
        operating_depth_m=op,
    )


def _window(north: FloatArray, east: FloatArray, centre: FloatArray, r: float) -> tuple[slice, slice]:
    i0 = int(np.searchsorted(north, centre[0] - r))
    i1 = int(np.searchsorted(north, centre[0] + r, side="right"))
    j0 = int(np.searchsorted(east, centre[1] - r))
    j1 = int(np.searchsorted(east, centre[1] + r, side="right"))
    return slice(i0, i1), slice(j0, j1)


def _apply_cone(
    depth: FloatArray,
    north: FloatArray,
    east: FloatArray,
    centre: FloatArray,
    radius: float,
    top: float,
    op: float,
) -> None:
    """Raise the seabed to a cone whose top is at ``top`` and which is ``radius`` wide at depth ``op``."""
    slope = (op - top) / radius  # metres of depth per metre of radius
    reach = (depth.max() - top) / slope
    si, sj = _window(north, east, centre, reach)
    if si.start >= si.stop or sj.start >= sj.stop:
        return
    r = np.hypot(north[si, None] - centre[0], east[None, sj] - centre[1])
    depth[si, sj] = np.minimum(depth[si, sj], top + slope * r)


def _apply_dome(
    depth: FloatArray, north: FloatArray, east: FloatArray, centre: FloatArray, radius: float, height: float
) -> None:
    si, sj = _window(north, east, centre, radius)
    if si.start >= si.stop or sj.start >= sj.stop:
        return
    r = np.hypot(north[si, None] - centre[0], east[None, sj] - centre[1])
    depth[si, sj] -= height * np.sqrt(np.clip(1.0 - (r / radius) ** 2, 0.0, None))


def route_tangents(route_ned_m: FloatArray) -> FloatArray:
    """Unit horizontal tangents (M,2) [north, east] of a polyline route."""
    t = np.gradient(np.asarray(route_ned_m, dtype=float)[:, :2], axis=0)
    return np.asarray(t / np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12))


def free_width_m(
    bathymetry: Bathymetry,
    route_ned_m: FloatArray,
    depth_m: float,
    clearance_m: float = NAVIGABLE_CLEARANCE_M,
    max_half_width_m: float = 300.0,
    step_m: float = 0.5,
) -> FloatArray:
    """Free width (M,) [m] across the route at ``depth_m``: the distance between the first solid points
    found going port and starboard, perpendicular to the route, where solid means the seabed is
    shallower than ``depth_m + clearance_m``. Leaving the map or ``max_half_width_m`` ends a search.
    A route point that is itself in rock has width 0."""
    r = np.asarray(route_ned_m, dtype=float)
    tang = route_tangents(r)
    normal = np.column_stack([-tang[:, 1], tang[:, 0]])
    offs = np.arange(0.0, max_half_width_m + step_m, step_m)
    total = np.zeros(r.shape[0])
    for sign in (1.0, -1.0):
        pts = r[:, None, :2] + sign * offs[None, :, None] * normal[:, None, :]
        z = bathymetry.seabed_depth_at(pts[..., 0], pts[..., 1], outside="nan")
        solid = z < depth_m + clearance_m  # nan (outside the map) compares False: not solid
        first = np.where(solid.any(axis=1), np.argmax(solid, axis=1), offs.size - 1)
        total += offs[first]
    return total
