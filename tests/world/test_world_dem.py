"""DEM loading (arrays, .npy, .npz, NetCDF when available) and the Juan de Fuca world."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from oceanchat.core.errors import DEMError
from oceanchat.world.canyon import free_width_m
from oceanchat.world.dem import AuvScale, juan_de_fuca, load_dem, resample


def ramp(nx: int = 20, ny: int = 30) -> np.ndarray:
    n, e = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return np.asarray(-(10.0 + 0.5 * n + 0.25 * e))  # elevation, positive up (all below sea level)


def test_array_with_spacing() -> None:
    elev = ramp()
    b = load_dem(elev, spacing_m=(2.0, 4.0))
    assert b.shape == elev.shape and b.spacing_m == (2.0, 4.0)
    np.testing.assert_allclose(b.seabed_depth_m, -elev)  # elevation -> depth
    assert float(b.seabed_depth_at(4.0, 8.0)) == pytest.approx(10.0 + 0.5 * 2 + 0.25 * 2)
    b_down = load_dem(-elev, spacing_m=2.0, positive="down")
    np.testing.assert_allclose(b_down.seabed_depth_m, -elev)


def test_resampling_is_exact_on_planes() -> None:
    b = load_dem(ramp(), spacing_m=4.0, resolution_m=1.0)
    assert b.resolution_m == 1.0
    n, e = 37.3, 81.9
    assert float(b.seabed_depth_at(n, e)) == pytest.approx(10.0 + 0.5 * n / 4 + 0.25 * e / 4, abs=1e-6)
    assert resample(b, 2.0).shape == (39, 59)


def test_npy_and_npz_files(tmp_path: Path) -> None:
    elev = ramp()
    np.save(tmp_path / "dem.npy", elev)
    assert load_dem(tmp_path / "dem.npy", spacing_m=3.0).shape == elev.shape
    north = 1000.0 + 5.0 * np.arange(elev.shape[0])
    east = -50.0 + 5.0 * np.arange(elev.shape[1])
    np.savez(tmp_path / "axes.npz", depth=-elev[::-1], north_m=north[::-1], east_m=east)
    b = load_dem(tmp_path / "axes.npz")
    assert b.bounds == (1000.0, north.max(), -50.0, east.max())
    np.testing.assert_allclose(b.seabed_depth_m, -elev)  # depth kept positive down, rows sorted
    np.savez(
        tmp_path / "geo.npz",
        topo=elev,
        latitude=48.0 + 0.001 * np.arange(20),
        longitude=-125 + 0.001 * np.arange(30),
    )
    g = load_dem(tmp_path / "geo.npz")
    assert g.spacing_m[0] == pytest.approx(111.19, rel=1e-3)  # 0.001 deg of latitude
    assert g.spacing_m[1] == pytest.approx(111.19 * np.cos(np.radians(48.0095)), rel=1e-3)


def test_bad_inputs_name_the_problem(tmp_path: Path) -> None:
    with pytest.raises(DEMError, match="pass spacing_m"):
        load_dem(ramp())
    with pytest.raises(DEMError, match="must be 2-D"):
        load_dem(np.zeros(10), spacing_m=1.0)
    with pytest.raises(DEMError, match="nan"):
        load_dem(np.full((3, 3), np.nan), spacing_m=1.0)
    with pytest.raises(DEMError, match="no such file"):
        load_dem(tmp_path / "missing.npz")
    (tmp_path / "x.csv").write_text("1,2\n")
    with pytest.raises(DEMError, match="unknown DEM format"):
        load_dem(tmp_path / "x.csv")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(DEMError, match=r"not a readable \.npz"):
        load_dem(tmp_path / "junk.npz")
    np.savez(tmp_path / "novar.npz", a=np.zeros((3, 3)), b=np.zeros((4, 4)))
    with pytest.raises(DEMError, match="no elevation or depth variable"):
        load_dem(tmp_path / "novar.npz", spacing_m=1.0)
    np.savez(tmp_path / "badaxes.npz", depth=np.zeros((3, 4)), north_m=np.arange(5.0), east_m=np.arange(4.0))
    with pytest.raises(DEMError, match="do not match"):
        load_dem(tmp_path / "badaxes.npz")
    with pytest.raises(DEMError, match="no variable 'elev'"):
        load_dem(tmp_path / "badaxes.npz", variable="elev")


def _write_netcdf3(path: Path, elev: np.ndarray) -> None:
    from scipy.io import netcdf_file

    with netcdf_file(path, "w") as nc:
        nc.createDimension("lat", elev.shape[0])
        nc.createDimension("lon", elev.shape[1])
        lat = nc.createVariable("lat", "f8", ("lat",))
        lon = nc.createVariable("lon", "f8", ("lon",))
        z = nc.createVariable("elevation", "f4", ("lat", "lon"))
        lat[:] = 48.0 + 0.001 * np.arange(elev.shape[0])
        lon[:] = -125.0 + 0.001 * np.arange(elev.shape[1])
        z[:] = elev


def test_netcdf3_file(tmp_path: Path) -> None:
    elev = ramp()
    _write_netcdf3(tmp_path / "dem.nc", elev)
    b = load_dem(tmp_path / "dem.nc")
    assert b.shape == elev.shape
    np.testing.assert_allclose(b.seabed_depth_m, -elev, rtol=1e-6)
    assert b.spacing_m[0] == pytest.approx(111.19, rel=1e-3)


def test_netcdf4_without_the_extra_says_how_to_install_it(tmp_path: Path) -> None:
    if importlib.util.find_spec("xarray") is not None:
        pytest.skip("xarray is installed: the 'dem' extra is present")
    path = tmp_path / "dem.nc"
    path.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 64)
    with pytest.raises(DEMError, match=r"pip install 'oceanchat\[dem\]'"):
        load_dem(path)
    (tmp_path / "dem.tif").write_bytes(b"II*\0")
    if importlib.util.find_spec("rioxarray") is None:
        with pytest.raises(DEMError, match=r"pip install 'oceanchat\[dem\]'"):
            load_dem(tmp_path / "dem.tif")


def test_wrong_netcdf_content(tmp_path: Path) -> None:
    (tmp_path / "bad.nc").write_bytes(b"CDF\x01garbage")
    with pytest.raises(DEMError, match="not a readable NetCDF"):
        load_dem(tmp_path / "bad.nc")


@pytest.fixture(scope="module")
def jdf():  # type: ignore[no-untyped-def]
    return juan_de_fuca(np.random.default_rng(0))


def test_juan_de_fuca_is_auv_scale_and_navigable(jdf) -> None:  # type: ignore[no-untyped-def]
    b = jdf.bathymetry
    n0, n1, e0, e1 = b.bounds
    assert e1 - e0 == pytest.approx(3000.0, abs=4.0) and 1000.0 < n1 - n0 < 2500.0
    assert b.resolution_m == 4.0
    assert b.seabed_depth_m.max() <= 110.0  # 100 m rated vehicle, plus fractal detail
    assert (b.seabed_depth_m < 0).mean() > 0.2  # Vancouver Island and the Olympic Peninsula
    r = jdf.route_ned_m
    assert np.all(r[:, 2] == jdf.operating_depth_m) and 5.0 <= jdf.operating_depth_m <= 90.0
    # entry in the west, exit in the east, along the strait
    assert jdf.entry_ned_m[1] < e0 + 500 and jdf.exit_ned_m[1] > e1 - 500
    w = free_width_m(b, r, jdf.operating_depth_m)
    assert w.min() >= 60.0
    floor = b.seabed_depth_at(r[:, 0], r[:, 1])
    assert np.all(floor >= jdf.operating_depth_m + 8.0)
    assert len(b.to_mesh().faces) < 1_000_000


def test_juan_de_fuca_is_deterministic(jdf) -> None:  # type: ignore[no-untyped-def]
    again = juan_de_fuca(np.random.default_rng(0))
    assert np.array_equal(jdf.bathymetry.seabed_depth_m, again.bathymetry.seabed_depth_m)
    assert np.array_equal(jdf.route_ned_m, again.route_ned_m)


def test_the_scenario_declares_the_operating_depth_and_the_world_checks_it() -> None:
    """The planners' operating depth is the scenario's declared one (read from the scene summary), the
    same whatever the seed; a declared depth the seabed does not allow is refused, naming the deepest."""
    from oceanchat.language.scene import scene_from_world
    from oceanchat.sim import Simulator
    from oceanchat.world.scenario import get_scenario

    declared = get_scenario("juan-de-fuca-v0").world.operating_depth_m  # type: ignore[union-attr]
    for seed in (0, 3):
        sim = Simulator("juan-de-fuca-v0", seed)
        assert scene_from_world(sim.world, sim.params).operating_depth_m == declared
    rng = np.random.default_rng(np.random.SeedSequence(0))
    with pytest.raises(DEMError, match=r"world.operating_depth_m = 80 m .* at most 4\d m does"):
        juan_de_fuca(rng, AuvScale(operating_depth_m=80.0))
