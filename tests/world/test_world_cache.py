"""build_world keeps the last worlds it built: the same (spec, seed) is handed out again, nothing a
caller holds can change it, and a DEM file that changed on disk is read again."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from oceanchat.core.errors import DEMError
from oceanchat.world import build_world, clear_world_cache, load_scenario_file, resolve_scenario
from oceanchat.world import world as world_module


@pytest.fixture(autouse=True)
def _fresh_cache() -> None:
    clear_world_cache()


def test_same_spec_and_seed_give_the_same_world_and_another_seed_another() -> None:
    spec = resolve_scenario("reef-survey-v0")
    a = build_world(spec, 3)
    assert build_world(resolve_scenario("reef-survey-v0"), 3) is a  # an equal spec read again
    b = build_world(spec, 4)
    assert b is not a and b.seed == 4
    clear_world_cache()
    c = build_world(spec, 3)
    assert c is not a
    np.testing.assert_array_equal(c.bathymetry.seabed_depth_m, a.bathymetry.seabed_depth_m)
    np.testing.assert_array_equal(c.start_position_ned_m, a.start_position_ned_m)


def test_the_least_recently_used_world_is_dropped() -> None:
    spec = resolve_scenario("reef-survey-v0")
    first = build_world(spec, 0)
    for seed in range(1, world_module.WORLD_CACHE_SIZE):
        build_world(spec, seed)
    assert build_world(spec, 0) is first  # a hit makes it the most recent
    build_world(spec, world_module.WORLD_CACHE_SIZE)  # one more: seed 1 is the oldest now
    assert build_world(spec, 0) is first
    assert len(world_module._WORLD_CACHE) == world_module.WORLD_CACHE_SIZE


@pytest.mark.parametrize("scenario", ["canyon-short-v0", "reef-survey-v0"])
def test_a_shared_world_cannot_be_changed_in_place(scenario: str) -> None:
    w = build_world(resolve_scenario(scenario), 0)
    arrays = [w.start_position_ned_m, w.route_ned_m, w.bathymetry.seabed_depth_m]
    arrays += [a for a in (w.entry_ned_m, w.exit_ned_m) if a is not None]
    for a in arrays:
        with pytest.raises(ValueError, match="read-only"):
            a[...] = 0.0


def test_a_dem_file_changed_on_disk_is_read_again(tmp_path: Path) -> None:
    n = np.arange(0.0, 80.0 + 1e-9, 4.0)
    e = np.arange(0.0, 60.0 + 1e-9, 4.0)
    np.savez(tmp_path / "flat.npz", depth=np.full((n.size, e.size), 30.0), north_m=n, east_m=e)
    (tmp_path / "dem.toml").write_text(
        'id = "flat-v0"\n[world]\nkind = "dem_file"\npath = "flat.npz"\noperating_depth_m = 20.0\n'
        "entry_ne_m = [10.0, 30.0]\nexit_ne_m = [70.0, 30.0]\n"
    )
    spec = load_scenario_file(tmp_path / "dem.toml")
    a = build_world(spec, 0)
    assert build_world(spec, 0) is a
    np.savez(tmp_path / "flat.npz", depth=np.full((n.size, e.size), 45.0), north_m=n, east_m=e)
    st = os.stat(tmp_path / "flat.npz")
    os.utime(tmp_path / "flat.npz", ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000_000))
    b = build_world(spec, 0)
    assert b is not a
    assert float(b.bathymetry.seabed_depth_m.max()) == pytest.approx(45.0)
    (tmp_path / "flat.npz").unlink()
    with pytest.raises(DEMError, match="no such file"):
        build_world(spec, 0)
