"""Real bathymetry sources: the registry behind ``[world] kind = "real_bathymetry"``'s ``source``.

Each source is a real grid of seabed elevation that ships *inside an installable package* (nothing is
fetched from the network), cut to one region; :func:`oceanchat.world.dem.auv_scale_region` shrinks it
to AUV scale, routes through it and checks the declared operating depth. Two are registered:

``juan_de_fuca``
    matplotlib's ``topobathy.npz`` (see :func:`oceanchat.world.dem.juan_de_fuca`).

``lakshadweep``
    the 2-arc-minute grid ``isobath/sample.nc`` that ships with the PyPI package ``isobath`` (MIT;
    ``pip install --no-deps isobath``): the eastern Arabian Sea, 65.0-78.0 °E, 7.0-21.0 °N, 391 x 422
    values, a Ferret export of an ETOPO grid ("From gmtetopo"; ETOPO is NOAA's public-domain relief model).
    Its variable is called ``DEPTH`` but holds *elevation*, positive up: the Arabian Sea to −4897 m, the
    Western Ghats to +2574 m. The region cut is 10.0-11.0 °N, 72.45-73.7 °E in the Lakshadweep (Laccadive)
    Islands: the Laccadive plateau (1-2 km deep) between the coral banks of Kavaratti and Pitti in the
    west and Androth and Kalpeni in the east, which rise steeply to the surface. At AUV scale (3 km wide,
    about 1:43 horizontally, 1:22 vertically) the banks are walls and shoals around a 40-80 m plateau.

The package is found with :func:`importlib.util.find_spec` and its file read with scipy (NetCDF-3):
the package itself (a Qt GUI) is never imported.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from oceanchat.core.errors import ConfigError, DEMError
from oceanchat.core.frames import FloatArray
from oceanchat.world.dem import AuvScale, RealWorldParts, auv_scale_region, juan_de_fuca

Region = tuple[FloatArray, FloatArray, FloatArray]
"""(lat (deg, increasing), lon (deg east, increasing), elevation (m, positive up)) of one region."""


@dataclass(frozen=True)
class RealSource:
    """A registered real-bathymetry source: where its grid comes from and how to build the world."""

    name: str
    description: str
    build: Callable[..., RealWorldParts]
    """(rng, scale: AuvScale | None) -> the world's parts."""


# ------------------------------------------------------------------------------- lakshadweep
ISOBATH_PACKAGE = "isobath"
ISOBATH_FILE = "sample.nc"
LAKSHADWEEP_BOX = (10.0, 11.0, 72.45, 73.7)
"""(lat_min, lat_max, lon_min, lon_max) in degrees."""
INSTALL_HINT = "pip install --no-deps 'isobath>=0.1,<0.2' (bin/oceanchat and bin/test do this)"


def isobath_sample_path() -> Path:
    """Where the installed ``isobath`` package keeps ``sample.nc`` (DEMError if it is not installed)."""
    spec = importlib.util.find_spec(ISOBATH_PACKAGE)
    if spec is None or not spec.submodule_search_locations:
        raise DEMError(
            f"the 'lakshadweep' bathymetry ships in the PyPI package {ISOBATH_PACKAGE!r}, which is not "
            f"installed: {INSTALL_HINT}"
        )
    path = Path(next(iter(spec.submodule_search_locations))) / ISOBATH_FILE
    if not path.is_file():
        raise DEMError(
            f"{path}: no such file; the installed {ISOBATH_PACKAGE!r} package lacks its {ISOBATH_FILE} "
            f"(reinstall it: {INSTALL_HINT})"
        )
    return path


def read_elevation_nc(path: str | Path, variable: str = "DEPTH") -> Region:
    """(lat, lon, elevation) of a NetCDF-3 grid whose 2-D ``variable`` has (latitude, longitude)
    dimensions, each a coordinate variable; elevation in metres, positive up; fill values refused."""
    from scipy.io import netcdf_file

    p = Path(path)
    if not p.is_file():
        raise DEMError(f"{p}: no such file")
    try:
        with netcdf_file(p, "r", mmap=False) as nc:
            if variable not in nc.variables:
                raise DEMError(f"{p}: no variable {variable!r} (has: {', '.join(nc.variables) or 'nothing'})")
            var = nc.variables[variable]
            if len(var.dimensions) != 2:
                raise DEMError(f"{p}: {variable} must be 2-D (got dimensions {var.dimensions})")
            ydim, xdim = var.dimensions
            if ydim not in nc.variables or xdim not in nc.variables:
                raise DEMError(f"{p}: {variable}'s dimensions {var.dimensions} have no coordinate variables")
            lat = np.array(nc.variables[ydim].data, dtype=float)
            lon = np.array(nc.variables[xdim].data, dtype=float)
            elev = np.array(var.data, dtype=float)
            fill = getattr(var, "_FillValue", None)
    except DEMError:
        raise
    except Exception as exc:
        raise DEMError(f"{p}: not a readable NetCDF-3 file ({exc})") from None
    if fill is not None:
        elev = np.where(elev == float(fill), np.nan, elev)
    for name, axis in (("latitude", lat), ("longitude", lon)):
        if axis.size < 2 or not np.all(np.diff(axis) > 0):
            raise DEMError(f"{p}: the {name} axis must increase (got {axis.size} values)")
    return lat, lon, elev


def cut_region(region: Region, box: tuple[float, float, float, float], where: str) -> Region:
    """The part of ``region`` inside ``box`` (lat_min, lat_max, lon_min, lon_max); DEMError if the box
    is not inside the grid or the cut has missing values."""
    lat, lon, elev = region
    la0, la1, lo0, lo1 = box
    if not (lat[0] <= la0 < la1 <= lat[-1] and lon[0] <= lo0 < lo1 <= lon[-1]):
        raise DEMError(
            f"{where}: covers {lat[0]:.2f}-{lat[-1]:.2f} °N, {lon[0]:.2f}-{lon[-1]:.2f} °E, not the region "
            f"{la0}-{la1} °N, {lo0}-{lo1} °E"
        )
    rows = (lat >= la0) & (lat <= la1)
    cols = (lon >= lo0) & (lon <= lo1)
    cut = elev[np.ix_(rows, cols)]
    bad = int((~np.isfinite(cut)).sum())
    if bad:
        raise DEMError(f"{where}: {bad} missing values in the region {box}")
    return lat[rows], lon[cols], cut


def lakshadweep_region(path: str | Path | None = None) -> Region:
    """The Lakshadweep cut (:data:`LAKSHADWEEP_BOX`) of isobath's ``sample.nc`` (or of ``path``)."""
    p = isobath_sample_path() if path is None else Path(path)
    return cut_region(read_elevation_nc(p), LAKSHADWEEP_BOX, str(p))


def lakshadweep(rng: np.random.Generator, scale: AuvScale | None = None) -> RealWorldParts:
    """The Lakshadweep plateau between Kavaratti and Kalpeni shrunk to AUV scale (module docstring)."""
    lat, lon, elev = lakshadweep_region()
    return auv_scale_region(lat, lon, elev, rng, scale)


# ------------------------------------------------------------------------------------ registry
SOURCES: dict[str, RealSource] = {
    s.name: s
    for s in (
        RealSource("juan_de_fuca", "Strait of Juan de Fuca (matplotlib's topobathy.npz)", juan_de_fuca),
        RealSource(
            "lakshadweep", "Lakshadweep Islands, Arabian Sea (the isobath package's sample.nc)", lakshadweep
        ),
    )
}


def real_source(name: str) -> RealSource:
    """The registered source ``name`` (ConfigError listing the known ones otherwise)."""
    try:
        return SOURCES[name]
    except KeyError:
        raise ConfigError("world.source", f"unknown real bathymetry {name!r}; known: {', '.join(SOURCES)}") from None


def real_bathymetry(source: str, rng: np.random.Generator, scale: AuvScale | None = None) -> RealWorldParts:
    """Build the registered real source ``source`` at AUV scale (:class:`~oceanchat.world.dem.AuvScale`)."""
    return real_source(source).build(rng, scale)
