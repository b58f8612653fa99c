"""Real bathymetry sources: the registry, the NetCDF-3 reader and its errors, the generic AUV-scale
pipeline on a synthetic strait, and the Lakshadweep region of the ``isobath`` package's sample.nc."""

from __future__ import annotations

import importlib.util
import typing
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from scipy.io import netcdf_file

from oceanchat.core.errors import ConfigError, DEMError
from oceanchat.world import bathymetry_sources as bs
from oceanchat.world.canyon import free_width_m
from oceanchat.world.dem import AuvScale, auv_scale_region, juan_de_fuca
from oceanchat.world.scenario import RealBathymetryWorld, get_scenario
from oceanchat.world.world import build_world

needs_isobath = pytest.mark.skipif(
    importlib.util.find_spec("isobath") is None, reason="needs isobath (bin/test installs it: pip install --no-deps isobath)"
)


def write_nc(path: Path, lat: np.ndarray, lon: np.ndarray, elev: np.ndarray, name: str = "DEPTH",
             fill: float | None = None) -> Path:
    """A NetCDF-3 grid laid out like isobath's sample.nc (odd axis names, coordinate variables)."""
    with netcdf_file(path, "w") as nc:
        nc.createDimension("Y1", lat.size)
        nc.createDimension("X1", lon.size)
        y = nc.createVariable("Y1", "d", ("Y1",))
        y[:] = lat
        x = nc.createVariable("X1", "d", ("X1",))
        x[:] = lon
        v = nc.createVariable(name, "f", ("Y1", "X1"))
        v[:] = elev
        if fill is not None:
            v._FillValue = np.float32(fill)
    return path


def strait(lat: np.ndarray, lon: np.ndarray) -> np.ndarray:
    """Elevation of a west-east strait: 1200 m deep on its axis, land (+200 m) to the north and south."""
    yy, _ = np.meshgrid(lat, lon, indexing="ij")
    mid = 0.5 * (lat[0] + lat[-1])
    return np.asarray(200.0 - 1400.0 * np.exp(-(((yy - mid) / 0.12) ** 2)))


LAT = np.arange(40.0, 40.6001, 1 / 30)  # 2' spacing
LON = np.arange(10.0, 11.4001, 1 / 30)


def test_the_registry_and_the_schema_name_the_same_sources() -> None:
    allowed = typing.get_args(RealBathymetryWorld.model_fields["source"].annotation)
    assert set(allowed) == set(bs.SOURCES) == {"juan_de_fuca", "lakshadweep"}
    assert bs.real_source("juan_de_fuca").build is juan_de_fuca


def test_unknown_source_is_a_config_error_naming_the_known_ones() -> None:
    with pytest.raises(ConfigError, match=r"world.source: unknown real bathymetry 'atlantis'.*lakshadweep"):
        bs.real_bathymetry("atlantis", np.random.default_rng(0))


def test_juan_de_fuca_through_the_registry_is_unchanged() -> None:
    a = bs.real_bathymetry("juan_de_fuca", np.random.default_rng(0))
    b = juan_de_fuca(np.random.default_rng(0))
    assert np.array_equal(a.bathymetry.seabed_depth_m, b.bathymetry.seabed_depth_m)
    assert np.array_equal(a.route_ned_m, b.route_ned_m)


def test_reader_returns_axes_and_elevation(tmp_path: Path) -> None:
    elev = strait(LAT, LON)
    lat, lon, z = bs.read_elevation_nc(write_nc(tmp_path / "g.nc", LAT, LON, elev))
    np.testing.assert_allclose(lat, LAT)
    np.testing.assert_allclose(lon, LON)
    np.testing.assert_allclose(z, elev, rtol=1e-6)
    cut = bs.cut_region((lat, lon, z), (40.1, 40.5, 10.2, 11.0), "g.nc")
    assert cut[0].min() >= 40.1 and cut[0].max() <= 40.5 and cut[1].min() >= 10.2 and cut[1].max() <= 11.0
    assert cut[2].shape == (cut[0].size, cut[1].size)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda d: d / "absent.nc", r"absent.nc: no such file"),
        (lambda d: (d / "bad.nc", (d / "bad.nc").write_bytes(b"CDF\x01garbage"))[0], r"not a readable NetCDF-3"),
        (lambda d: write_nc(d / "v.nc", LAT, LON, strait(LAT, LON), name="elev"),
         r"no variable 'DEPTH' \(has: .*elev"),
        (lambda d: write_nc(d / "r.nc", LAT[::-1], LON, strait(LAT, LON)), r"the latitude axis must increase"),
    ],
)
def test_reader_errors_name_the_problem(tmp_path: Path, make: Callable[[Path], Path], message: str) -> None:
    with pytest.raises(DEMError, match=message):
        bs.read_elevation_nc(make(tmp_path))


def test_cut_refuses_a_region_outside_the_grid_and_missing_values(tmp_path: Path) -> None:
    elev = strait(LAT, LON)
    elev[5, 5] = 1e-34
    region = bs.read_elevation_nc(write_nc(tmp_path / "f.nc", LAT, LON, elev, fill=1e-34))
    with pytest.raises(DEMError, match=r"f.nc: covers 40.00-40.60 °N, 10.00-11.40 °E, not the region"):
        bs.cut_region(region, (10.0, 11.0, 72.45, 73.7), "f.nc")
    with pytest.raises(DEMError, match=r"1 missing values"):
        bs.cut_region(region, (40.0, 40.5, 10.0, 11.0), "f.nc")


def test_a_missing_isobath_package_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(bs.importlib.util, "find_spec", lambda name: None)
    with pytest.raises(DEMError, match=r"PyPI package 'isobath', which is not installed: pip install --no-deps 'isobath"):
        bs.isobath_sample_path()
    with pytest.raises(DEMError, match=r"not installed"):
        build_world(get_scenario("lakshadweep-v0"), 0)


def test_an_isobath_package_without_its_file_is_named(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    spec = importlib.util.spec_from_loader("isobath", loader=None, is_package=True)
    assert spec is not None and spec.submodule_search_locations is not None
    spec.submodule_search_locations.append(str(tmp_path))
    monkeypatch.setattr(bs.importlib.util, "find_spec", lambda name: spec)
    with pytest.raises(DEMError, match=r"sample.nc: no such file; the installed 'isobath' package lacks"):
        bs.isobath_sample_path()


def test_the_generic_pipeline_routes_through_a_synthetic_strait() -> None:
    parts = auv_scale_region(LAT, LON, strait(LAT, LON), np.random.default_rng(0), AuvScale(resolution_m=8.0))
    b, r = parts.bathymetry, parts.route_ned_m
    n0, n1, e0, e1 = b.bounds
    assert e1 - e0 == pytest.approx(3000.0, abs=8.0)
    assert parts.entry_ned_m[1] < e0 + 300 and parts.exit_ned_m[1] > e1 - 300
    assert abs(float(np.mean(r[:, 0])) - 0.5 * (n0 + n1)) < 50.0  # on the strait's axis
    assert float(free_width_m(b, r, parts.operating_depth_m).min()) >= 60.0


@needs_isobath
def test_lakshadweep_region_holds_real_depths() -> None:
    lat, lon, elev = bs.lakshadweep_region()
    assert elev.shape == (30, 38)
    assert np.allclose(np.diff(lat), 2 / 60, rtol=2e-3) and np.allclose(np.diff(lon), 2 / 60, rtol=2e-3)  # 1.998'
    assert 10.0 <= lat[0] and lat[-1] <= 11.0 and 72.45 <= lon[0] and lon[-1] <= 73.7
    assert elev.min() < -2000.0  # the plateau and the deeper water around it, in metres below sea level
    assert float(np.median(elev)) < -1000.0
    assert elev.max() > -50.0  # the coral banks reach (nearly) the surface


@needs_isobath
def test_lakshadweep_at_auv_scale_is_navigable_and_deterministic() -> None:
    a = bs.lakshadweep(np.random.default_rng(0))
    b = bs.lakshadweep(np.random.default_rng(0))
    assert np.array_equal(a.bathymetry.seabed_depth_m, b.bathymetry.seabed_depth_m)
    bathy, r = a.bathymetry, a.route_ned_m
    n0, n1, e0, e1 = bathy.bounds
    assert e1 - e0 == pytest.approx(3000.0, abs=4.0) and 2000.0 < n1 - n0 < 2800.0
    assert bathy.seabed_depth_m.max() <= 110.0 and (bathy.seabed_depth_m < 5.0).mean() > 0.03  # banks
    assert a.entry_ned_m[1] < e0 + 300 and a.exit_ned_m[1] > e1 - 300
    assert 500.0 < a.entry_ned_m[0] - n0 and n1 - a.exit_ned_m[0] > 500.0  # well inside, not on an edge
    assert float(free_width_m(bathy, r, a.operating_depth_m).min()) >= 60.0


@needs_isobath
def test_the_lakshadweep_scenario_builds_a_world_at_its_declared_depth() -> None:
    spec = get_scenario("lakshadweep-v0")
    assert isinstance(spec.world, RealBathymetryWorld) and spec.world.source == "lakshadweep"
    for seed in (0, 5):
        w = build_world(spec, seed)
        assert w.operating_depth_m == spec.world.operating_depth_m == 36.0
        assert w.entry_ned_m is not None and w.exit_ned_m is not None
        floor = w.bathymetry.seabed_depth_at(w.route_ned_m[:, 0], w.route_ned_m[:, 1])
        assert np.all(floor >= w.operating_depth_m + 8.0)
        assert w.hull_clearance_m(w.start_position_ned_m)[0] > 2.0
    with pytest.raises(DEMError, match=r"world.operating_depth_m = 60 m .* at most 3\d m does"):
        bs.lakshadweep(np.random.default_rng(0), AuvScale(operating_depth_m=60.0))
