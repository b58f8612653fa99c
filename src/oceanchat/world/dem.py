"""Real bathymetry: the Juan de Fuca strait at AUV scale, and a loader for user DEMs.

``juan_de_fuca()`` uses the 2-arc-minute topography/bathymetry grid of the Juan de Fuca region that
ships with matplotlib (``topobathy.npz``: keys ``topo`` (elevation, m, positive up), ``latitude``,
``longitude``; −1437 m to +2205 m). What it does, in order:

1. cut the sub-region 48.15–48.60 °N, 124.95–123.60 °W: the Strait of Juan de Fuca between Vancouver
   Island and the Olympic Peninsula, open to the Pacific in the west;
2. convert to local metres (equirectangular about the region's centre) and **shrink it to AUV scale**:
   horizontally by a factor chosen so that the region is ``extent_east_m`` wide (about 1:33 for 3 km),
   vertically so that the 99th percentile of water depth becomes ``max_depth_m`` (EcoMapper rating
   100 m); land is clipped to 10 m above sea level. The relative vertical exaggeration is about 10x:
   the shape of the strait is real, its size is not;
3. resample with bicubic interpolation to ``resolution_m`` and add seeded fractal detail (metres of
   relief that the 2' grid cannot resolve) in the water;
4. follow the strait's axis with a shortest path that prefers deep water (Dijkstra on a 20 m graph,
   cost = length x (1 + 20 (1 − depth/max)²)), smooth it and choose entry and exit on it 150 m from the
   map edges;
5. pick the operating depth: the deepest whole metre at which the free width along the whole route is
   at least ``min_width_m`` and the seabed under the route is at least 8 m deeper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from scipy import ndimage, sparse
from scipy.sparse.csgraph import dijkstra

from oceanchat.core.errors import ConfigError, DEMError, check_range
from oceanchat.core.frames import FloatArray
from oceanchat.world.bathymetry import Bathymetry
from oceanchat.world.canyon import free_width_m
from oceanchat.world.noise import fractal_noise

EARTH_RADIUS_M = 6_371_000.0
DEPTH_NAMES = ("seabed_depth_m", "depth", "depth_m", "bathymetry")  # positive down
ELEVATION_NAMES = ("elevation", "topo", "z", "band_data", "Band1", "altitude", "height")  # positive up
NORTH_NAMES = ("north_m", "y", "lat", "latitude")
EAST_NAMES = ("east_m", "x", "lon", "longitude")


@dataclass(frozen=True)
class RealWorldParts:
    """What :func:`juan_de_fuca` returns (same fields as a procedural canyon's parts)."""

    bathymetry: Bathymetry
    route_ned_m: FloatArray
    entry_ned_m: FloatArray
    exit_ned_m: FloatArray
    operating_depth_m: float
    horizontal_scale: float
    """Real metres per model metre."""
    vertical_scale: float
    """Real metres of depth per model metre."""


@dataclass(frozen=True)
class AuvScale:
    """How a real region is shrunk to AUV scale (steps 2-5 of the module docstring).

    ``extent_east_m``: the model's west-east extent (m). ``resolution_m``: its grid spacing (m).
    ``max_depth_m``: the model depth of the region's 99th-percentile water depth (m).
    ``detail_amplitude_m``: fractal detail added to the wet cells (m). ``min_width_m``: the free width
    the operating depth must leave along the route (m). ``operating_depth_m``: the depth the scenario
    declares for the transit (what the planners are told); it must leave ``min_width_m`` of free width
    and 8 m above the seabed along the route, or a DEMError names the deepest depth that does. None:
    that deepest depth (a suggestion for a scenario's author; the scenario files declare theirs)."""

    extent_east_m: float = 3000.0
    resolution_m: float = 4.0
    max_depth_m: float = 90.0
    detail_amplitude_m: float = 1.0
    min_width_m: float = 60.0
    operating_depth_m: float | None = None

    def __post_init__(self) -> None:
        check_range("extent_east_m", self.extent_east_m, 1000.0, 6000.0, "m")
        check_range("resolution_m", self.resolution_m, 2.0, 10.0, "m")
        check_range("max_depth_m", self.max_depth_m, 20.0, 100.0, "m")
        check_range("detail_amplitude_m", self.detail_amplitude_m, 0.0, 5.0, "m")
        check_range("min_width_m", self.min_width_m, 60.0, 300.0, "m")
        if self.operating_depth_m is not None:
            check_range("operating_depth_m", self.operating_depth_m, 1.0, 100.0, "m")


def juan_de_fuca(rng: np.random.Generator, scale: AuvScale | None = None) -> RealWorldParts:
    """The Strait of Juan de Fuca shrunk to AUV scale (see the module docstring for every step, and
    :class:`AuvScale` for ``scale``; None: the defaults)."""
    from matplotlib import cbook

    data: Any = cbook.get_sample_data("topobathy.npz")
    lat = np.asarray(data["latitude"], dtype=float)
    lon = np.asarray(data["longitude"], dtype=float)
    lon = np.where(lon > 180.0, lon - 360.0, lon)
    topo = np.asarray(data["topo"], dtype=float)
    rows = (lat >= 48.15) & (lat <= 48.60)
    cols = (lon >= -124.95) & (lon <= -123.60)
    return auv_scale_region(lat[rows], lon[cols], topo[np.ix_(rows, cols)], rng, scale)


def auv_scale_region(
    lat: FloatArray,
    lon: FloatArray,
    elevation_m: FloatArray,
    rng: np.random.Generator,
    scale: AuvScale | None = None,
) -> RealWorldParts:
    """Steps 2-5 of the module docstring for any real region: ``lat`` (deg, increasing, evenly spaced),
    ``lon`` (deg east, increasing, evenly spaced), ``elevation_m`` (len(lat), len(lon)) in metres,
    positive up (the seabed below sea level is negative), shrunk as ``scale`` says (None: the
    :class:`AuvScale` defaults). :func:`juan_de_fuca` is this applied to its cut of ``topobathy.npz``;
    :mod:`oceanchat.world.bathymetry_sources` registers other regions."""
    sc = AuvScale() if scale is None else scale
    extent_east_m, resolution_m, max_depth_m = sc.extent_east_m, sc.resolution_m, sc.max_depth_m
    detail_amplitude_m, min_width_m, operating_depth_m = sc.detail_amplitude_m, sc.min_width_m, sc.operating_depth_m
    lat = np.asarray(lat, dtype=float)
    lon = np.asarray(lon, dtype=float)
    depth_real = -np.asarray(elevation_m, dtype=float)
    lat0 = math.radians(float(lat.mean()))
    north_real = EARTH_RADIUS_M * np.radians(lat - lat.mean())
    east_real = EARTH_RADIUS_M * math.cos(lat0) * np.radians(lon - lon.mean())
    h_scale = float(east_real[-1] - east_real[0]) / extent_east_m
    water = depth_real[depth_real > 0]
    v_scale = float(np.percentile(water, 99)) / max_depth_m
    model = np.maximum(depth_real / v_scale, -10.0)

    # Bicubic resampling onto the AUV-scale grid.
    n_m = (north_real - north_real[0]) / h_scale
    e_m = (east_real - east_real[0]) / h_scale
    north = np.arange(0.0, n_m[-1] + 1e-9, resolution_m)
    east = np.arange(0.0, e_m[-1] + 1e-9, resolution_m)
    fi = north / (n_m[-1] / (n_m.size - 1))
    fj = east / (e_m[-1] / (e_m.size - 1))
    ii, jj = np.meshgrid(fi, fj, indexing="ij")
    coeffs = ndimage.spline_filter(model, order=3, mode="nearest")
    depth = ndimage.map_coordinates(coeffs, [ii, jj], order=3, mode="nearest", prefilter=False)
    nn, ee = np.meshgrid(north, east, indexing="ij")
    if detail_amplitude_m > 0:
        wet = np.clip(depth / 10.0, 0.0, 1.0)
        depth = depth + wet * detail_amplitude_m * fractal_noise(nn, ee, rng, 4, 40.0)
    bathy = Bathymetry(north, east, depth)

    route = _deep_path(bathy, stride_m=20.0)
    deepest_ok = _choose_operating_depth(bathy, route, min_width_m, floor_clearance_m=8.0)
    op = deepest_ok
    if operating_depth_m is not None:
        op = float(operating_depth_m)
        if op > deepest_ok:
            raise DEMError(
                f"world.operating_depth_m = {op:g} m leaves less than {min_width_m:g} m of free width or 8 m "
                f"above the seabed somewhere along the route; at most {deepest_ok:g} m does"
            )
    route = np.column_stack([route[:, :2], np.full(route.shape[0], op)])
    return RealWorldParts(
        bathymetry=bathy,
        route_ned_m=route,
        entry_ned_m=route[0].copy(),
        exit_ned_m=route[-1].copy(),
        operating_depth_m=op,
        horizontal_scale=h_scale,
        vertical_scale=v_scale,
    )


def _deep_path(bathy: Bathymetry, stride_m: float, trim_m: float = 150.0) -> FloatArray:
    """West-to-east path that prefers deep water, smoothed and resampled every 5 m, (M,3) with z=0."""
    step = max(1, round(stride_m / bathy.resolution_m))
    d = bathy.seabed_depth_m[::step, ::step]
    north = bathy.north_m[::step]
    east = bathy.east_m[::step]
    nx, ny = d.shape
    dmax = float(d.max())
    passable = d > 10.0
    node_cost = 1.0 + 20.0 * (1.0 - np.clip(d / dmax, 0.0, 1.0)) ** 2
    idx = np.arange(nx * ny).reshape(nx, ny)
    rows_l, cols_l, w_l = [], [], []
    for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
        a = idx[max(0, -di) : nx - max(0, di), max(0, -dj) : ny - max(0, dj)]
        b = idx[max(0, di) : nx + min(0, di) or None, max(0, dj) : ny + min(0, dj) or None]
        a, b = a.ravel(), b.ravel()
        ok = passable.ravel()[a] & passable.ravel()[b]
        length = math.hypot(di, dj) * stride_m
        w = 0.5 * (node_cost.ravel()[a] + node_cost.ravel()[b]) * length
        rows_l += [a[ok], b[ok]]
        cols_l += [b[ok], a[ok]]
        w_l += [w[ok], w[ok]]
    graph = sparse.csr_matrix(
        (np.concatenate(w_l), (np.concatenate(rows_l), np.concatenate(cols_l))), shape=(nx * ny, nx * ny)
    )
    edge = max(2, ny // 40)
    west = np.where(passable[:, :edge], d[:, :edge], -np.inf)
    east_side = np.where(passable[:, -edge:], d[:, -edge:], -np.inf)
    if not np.isfinite(west.max()) or not np.isfinite(east_side.max()):
        raise DEMError("no water at the west or east edge of the region: cannot route through it")
    src = idx[np.unravel_index(np.argmax(west), west.shape)]
    i_e, j_e = np.unravel_index(np.argmax(east_side), east_side.shape)
    dst = idx[i_e, ny - edge + j_e]
    dist, pred = dijkstra(graph, indices=int(src), return_predecessors=True)
    if not np.isfinite(dist[dst]):
        raise DEMError("no water path joins the west and east edges of the region")
    path = [int(dst)]
    while path[-1] != src:
        path.append(int(pred[path[-1]]))
    path.reverse()
    pi, pj = np.unravel_index(np.asarray(path), (nx, ny))
    pts = np.column_stack([north[pi], east[pj]])
    # Smooth (about 200 m window), then resample every 5 m by arc length.
    win = max(3, round(200.0 / stride_m))
    pts = ndimage.uniform_filter1d(pts, size=win, axis=0, mode="nearest")
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s_new = np.arange(trim_m, s[-1] - trim_m, 5.0)
    if s_new.size < 2:
        raise DEMError("the route through the region is too short")
    out = np.column_stack(
        [np.interp(s_new, s, pts[:, 0]), np.interp(s_new, s, pts[:, 1]), np.zeros(s_new.size)]
    )
    return out


def _choose_operating_depth(
    bathy: Bathymetry, route: FloatArray, min_width_m: float, floor_clearance_m: float
) -> float:
    floor = float(np.min(bathy.seabed_depth_at(route[:, 0], route[:, 1])))
    deepest = math.floor(floor - floor_clearance_m)
    for z in range(deepest, 4, -1):
        w = free_width_m(bathy, route, float(z), max_half_width_m=min_width_m, step_m=1.0)
        if float(w.min()) >= min_width_m:
            return float(z)
    raise DEMError(
        f"no operating depth between 5 m and {deepest} m leaves {min_width_m:g} m of free width along the route"
    )


# ------------------------------------------------------------------------------------- loading
def load_dem(
    source: str | Path | ArrayLike,
    resolution_m: float | None = None,
    *,
    spacing_m: float | tuple[float, float] | None = None,
    positive: Literal["up", "down"] | None = None,
    variable: str | None = None,
) -> Bathymetry:
    """Load a DEM as a :class:`Bathymetry`.

    ``source`` is a 2-D array (axis 0 = north, increasing; axis 1 = east), a ``.npy`` file holding one,
    a ``.npz`` (an elevation/depth array and optionally axes), a NetCDF file (``.nc``, needs the
    optional extra ``pip install 'oceanchat[dem]'``) or a GeoTIFF (``.tif``/``.tiff``, same extra).
    ``spacing_m`` (one value or (north, east)) is required when the source carries no axes.
    Values are elevations (positive up) unless the variable is named like a depth; ``positive``
    overrides that. Latitude/longitude axes are converted to local metres (equirectangular).
    ``resolution_m`` resamples the grid (bicubic) to that spacing.
    Any problem raises :class:`~oceanchat.core.errors.DEMError` naming it.
    """
    return _read_grid(source, variable).to_bathymetry(resolution_m, spacing_m, positive)


def dem_bounds(
    source: str | Path | ArrayLike,
    resolution_m: float | None = None,
    *,
    spacing_m: float | tuple[float, float] | None = None,
    variable: str | None = None,
) -> tuple[float, float, float, float]:
    """(n_min, n_max, e_min, e_max) in metres of the grid :func:`load_dem` would build from ``source``
    (with the same arguments), found without building or resampling the bathymetry."""
    north, east, _ = _read_grid(source, variable).axes(spacing_m)
    n0, n1, e0, e1 = float(north[0]), float(north[-1]), float(east[0]), float(east[-1])
    if resolution_m is not None:  # resample's grid: n0, n0 + r, ... up to n1
        r = check_range("resolution_m", resolution_m, 0.1, 1e5, "m")
        n1 = float(np.arange(n0, n1 + 1e-9, r)[-1])
        e1 = float(np.arange(e0, e1 + 1e-9, r)[-1])
    return (n0, n1, e0, e1)


def check_points_in_dem(
    source: str | Path | ArrayLike,
    points_ne_m: dict[str, Any],
    resolution_m: float | None = None,
    *,
    spacing_m: float | tuple[float, float] | None = None,
    variable: str | None = None,
) -> None:
    """Raise :class:`~oceanchat.core.errors.ConfigError` naming the first of ``points_ne_m`` (field name
    -> [north, east, ...] in metres, None skipped) that lies outside the DEM ``source``. Cheap: meant to
    run before the slow part of a mission (resampling, meshing, compiling the planners), so that a
    mistyped entry point is reported at once rather than after a minute."""
    n0, n1, e0, e1 = dem_bounds(source, resolution_m, spacing_m=spacing_m, variable=variable)
    for name, pt in points_ne_m.items():
        if pt is None:
            continue
        n, e = float(pt[0]), float(pt[1])
        if not (n0 <= n <= n1 and e0 <= e <= e1):
            raise ConfigError(name, f"{[float(x) for x in pt]} is outside the DEM {(n0, n1, e0, e1)}: "
                                    "give a point inside the grid")


def _read_grid(source: str | Path | ArrayLike, variable: str | None) -> _Grid:
    if isinstance(source, str | Path):
        path = Path(source)
        if not path.exists():
            raise DEMError(f"{path}: no such file")
        suffix = path.suffix.lower()
        if suffix == ".npy":
            try:
                arr = np.load(path, allow_pickle=False)
            except Exception as exc:
                raise DEMError(f"{path}: not a readable .npy file ({exc})") from None
            grid = _Grid(np.asarray(arr), None, None, False, "array", str(path))
        elif suffix == ".npz":
            grid = _from_mapping(_read_npz(path), variable, str(path))
        elif suffix in (".nc", ".nc4", ".netcdf"):
            grid = _from_mapping(_read_netcdf(path), variable, str(path))
        elif suffix in (".tif", ".tiff"):
            grid = _from_mapping(_read_geotiff(path), variable, str(path))
        else:
            raise DEMError(f"{path}: unknown DEM format {suffix!r}; use .npy, .npz, .nc or .tif")
    else:
        grid = _Grid(np.asarray(source), None, None, False, "array", "array")
    return grid


@dataclass
class _Grid:
    values: np.ndarray
    north: np.ndarray | None
    east: np.ndarray | None
    geographic: bool
    name: str
    where: str

    def axes(self, spacing_m: float | tuple[float, float] | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(north, east, values) in metres, both axes increasing (values flipped to match)."""
        v = self.values
        if v.ndim == 3 and v.shape[0] == 1:
            v = v[0]
        if v.ndim != 2:
            raise DEMError(f"{self.where}: {self.name} must be 2-D (got shape {v.shape})")
        if not np.issubdtype(v.dtype, np.number):
            raise DEMError(f"{self.where}: {self.name} is not numeric (dtype {v.dtype})")
        if v.shape[0] < 2 or v.shape[1] < 2:
            raise DEMError(f"{self.where}: {self.name} needs at least 2x2 values (got {v.shape})")
        if self.north is None or self.east is None:
            if spacing_m is None:
                raise DEMError(
                    f"{self.where}: no axes in the source; pass spacing_m (grid spacing in metres)"
                )
            sp = np.broadcast_to(np.asarray(spacing_m, dtype=float).reshape(-1), (2,))
            dn = check_range("spacing_m", float(sp[0]), 1e-3, 1e5, "m")
            de = check_range("spacing_m", float(sp[1]), 1e-3, 1e5, "m")
            north = np.arange(v.shape[0]) * dn
            east = np.arange(v.shape[1]) * de
        else:
            north = np.asarray(self.north, dtype=float)
            east = np.asarray(self.east, dtype=float)
            if north.shape != (v.shape[0],) or east.shape != (v.shape[1],):
                raise DEMError(
                    f"{self.where}: axes of length ({north.size}, {east.size}) do not match {self.name} {v.shape}"
                )
            if north.size > 1 and north[0] > north[-1]:
                north, v = north[::-1], v[::-1]
            if east.size > 1 and east[0] > east[-1]:
                east, v = east[:, ...][::-1], v[:, ::-1]
            if self.geographic:
                lat0 = math.radians(float(north.mean()))
                north = EARTH_RADIUS_M * np.radians(north - north[0])
                east = EARTH_RADIUS_M * math.cos(lat0) * np.radians(east - east[0])
        return north, east, v

    def to_bathymetry(
        self,
        resolution_m: float | None,
        spacing_m: float | tuple[float, float] | None,
        positive: Literal["up", "down"] | None,
    ) -> Bathymetry:
        north, east, v = self.axes(spacing_m)
        v = v.astype(float)
        if positive is None:
            positive = "down" if self.name.lower() in DEPTH_NAMES else "up"
        depth = -v if positive == "up" else v
        if not np.all(np.isfinite(depth)):
            raise DEMError(f"{self.where}: {self.name} has {int((~np.isfinite(depth)).sum())} nan/inf values")
        bathy = Bathymetry(north, east, depth)
        if resolution_m is not None:
            check_range("resolution_m", resolution_m, 0.1, 1e5, "m")
            bathy = resample(bathy, resolution_m)
        return bathy


def resample(bathy: Bathymetry, resolution_m: float) -> Bathymetry:
    """Bicubic resampling of a bathymetry onto a grid of spacing ``resolution_m`` over the same area."""
    n0, n1, e0, e1 = bathy.bounds
    north = np.arange(n0, n1 + 1e-9, resolution_m)
    east = np.arange(e0, e1 + 1e-9, resolution_m)
    if north.size < 2 or east.size < 2:
        raise DEMError(f"resolution_m {resolution_m:g} m leaves fewer than 2x2 grid points")
    dn, de = bathy.spacing_m
    ii, jj = np.meshgrid((north - n0) / dn, (east - e0) / de, indexing="ij")
    z = ndimage.map_coordinates(bathy.seabed_depth_m, [ii, jj], order=3, mode="nearest")
    return Bathymetry(north, east, z)


def _pick(keys: list[str], names: tuple[str, ...]) -> str | None:
    low = {k.lower(): k for k in keys}
    for n in names:
        if n.lower() in low:
            return low[n.lower()]
    return None


def _from_mapping(data: dict[str, Any], variable: str | None, where: str) -> _Grid:
    keys = list(data)
    if variable is not None:
        if variable not in data:
            raise DEMError(f"{where}: no variable {variable!r} (has: {', '.join(keys) or 'nothing'})")
        name: str | None = variable
    else:
        name = _pick(keys, DEPTH_NAMES + ELEVATION_NAMES)
        if name is None:
            twod = [k for k in keys if np.ndim(data[k]) == 2]
            name = twod[0] if len(twod) == 1 else None
    if name is None:
        raise DEMError(
            f"{where}: no elevation or depth variable (looked for {', '.join(DEPTH_NAMES + ELEVATION_NAMES)}; "
            f"has: {', '.join(keys) or 'nothing'}); pass variable="
        )
    nk = _pick(keys, NORTH_NAMES)
    ek = _pick(keys, EAST_NAMES)
    geographic = nk is not None and nk.lower().startswith("lat")
    north = np.asarray(data[nk]) if nk else None
    east = np.asarray(data[ek]) if ek else None
    if (north is None) != (east is None):
        raise DEMError(f"{where}: has only one of the north/east axes ({nk or ek})")
    return _Grid(np.asarray(data[name]), north, east, geographic, name, where)


def _read_npz(path: Path) -> dict[str, Any]:
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except Exception as exc:
        raise DEMError(f"{path}: not a readable .npz file ({exc})") from None


def _missing_extra(path: Path, what: str) -> DEMError:
    return DEMError(f"{path}: reading {what} needs the optional extra: pip install 'oceanchat[dem]'")


def _read_netcdf(path: Path) -> dict[str, Any]:
    """NetCDF through xarray (the optional extra) or, for classic NetCDF-3 files, through scipy."""
    try:
        import xarray as xr
    except ImportError:
        return _read_netcdf3_scipy(path)
    try:
        ds = xr.open_dataset(path)
    except Exception as exc:
        raise DEMError(f"{path}: not a readable NetCDF file ({exc})") from None
    with ds:
        out: dict[str, Any] = {str(k): np.asarray(ds[k].values) for k in ds.data_vars}
        for k in ds.coords:
            out[str(k)] = np.asarray(ds[k].values)
        return out


def _read_netcdf3_scipy(path: Path) -> dict[str, Any]:
    with open(path, "rb") as fh:
        magic = fh.read(4)
    if magic[:3] != b"CDF":
        raise _missing_extra(path, "NetCDF-4/HDF5")
    from scipy.io import netcdf_file

    try:
        with netcdf_file(path, "r", mmap=False) as nc:
            out: dict[str, Any] = {}
            for name, var in nc.variables.items():
                data = np.array(var.data, dtype=float)
                scale = getattr(var, "scale_factor", 1.0)
                offset = getattr(var, "add_offset", 0.0)
                fill = getattr(var, "_FillValue", None)
                if fill is not None:
                    data = np.where(data == fill, np.nan, data)
                out[name] = data * scale + offset
            return out
    except Exception as exc:
        raise DEMError(f"{path}: not a readable NetCDF-3 file ({exc})") from None


def _read_geotiff(path: Path) -> dict[str, Any]:
    try:
        import rioxarray
    except ImportError:
        raise _missing_extra(path, "GeoTIFF") from None
    try:
        da = rioxarray.open_rasterio(path)
    except Exception as exc:
        raise DEMError(f"{path}: not a readable GeoTIFF ({exc})") from None
    values = np.asarray(da.values)
    crs = getattr(da.rio, "crs", None)
    geographic = bool(crs is not None and crs.is_geographic)
    ykey, xkey = ("latitude", "longitude") if geographic else ("y", "x")
    return {"elevation": values, ykey: np.asarray(da["y"].values), xkey: np.asarray(da["x"].values)}
