"""A user's own site: a DEM file plus a scenario TOML, through the CLI and the simulator."""

import numpy as np

from oceanchat.cli import main
from oceanchat.sim import Simulator
from oceanchat.vehicle import AutopilotSetpoint


def _write_site(tmp_path, dem_bytes=None):
    n = np.arange(0, 600, 5.0)
    e = np.arange(-200, 200, 5.0)
    depth = 40.0 + 0.02 * np.abs(e)[None, :] + 0.0 * n[:, None]  # a gentle valley along north
    dem = tmp_path / "site.npz"
    if dem_bytes is None:
        np.savez(dem, north_m=n, east_m=e, depth_m=depth)
    else:
        dem.write_bytes(dem_bytes)
    toml = tmp_path / "my-site.toml"
    toml.write_text(
        'id = "my-site-v0"\n'
        'description = "my own DEM"\n'
        '[world]\nkind = "dem_file"\npath = "site.npz"\noperating_depth_m = 20.0\n'
        "entry_ne_m = [20.0, 0.0]\nexit_ne_m = [560.0, 0.0]\n"
    )
    return toml


def test_user_dem_scenario_flies(tmp_path):
    toml = _write_site(tmp_path)
    sim = Simulator(str(toml), seed=0)
    assert sim.spec.id == "my-site-v0"
    assert sim.world.bathymetry.seabed_depth_at(100.0, 0.0) == 40.0
    for _ in range(100):
        r = sim.step(AutopilotSetpoint(heading_rad=0.0, depth_m=20.0, speed_m_s=1.0))
        assert not r.terminated
    assert sim.vehicle.eta[0] > 25.0


def test_plot_a_user_scenario(tmp_path, capsys):
    toml = _write_site(tmp_path)
    out = tmp_path / "site.png"
    assert main(["plot", str(toml), "--out", str(out)]) == 0
    assert out.stat().st_size > 5000


def test_unreadable_dem_is_a_one_line_error(tmp_path, capsys):
    toml = _write_site(tmp_path, dem_bytes=b"this is not a DEM")
    assert main(["simulate", str(toml), "--json", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "site.npz" in err[0], err


def test_malformed_scenario_file_is_a_one_line_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('id = "bad-v0"\n[world]\nkind = "procedural_canyon"\nmin_width_m = 20\n')
    assert main(["plot", str(bad), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "min_width_m" in err and len(err.strip().splitlines()) == 1
