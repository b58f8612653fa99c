"""build_world keeps the last worlds it built: the same (spec, seed) is handed out again, nothing a
caller holds can change it, and a DEM file that changed on disk is read again."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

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


def _brute_hull_clearance(w, p: np.ndarray) -> np.ndarray:
    d = w.terrain_clearance_m(p)
    for lm in w.landmarks:
        near = np.linalg.norm(p - lm.position_ned_m, axis=1) < lm.bounding_radius_m + 20.0
        if near.any():
            d[near] = np.minimum(d[near], lm.signed_distance(p[near]))
    return d


@settings(max_examples=60, deadline=None)
@given(
    st.integers(0, 3),
    st.floats(-60.0, 60.0),
    st.floats(-60.0, 60.0),
    st.floats(-10.0, 10.0),
    st.floats(0.0, 2.0),
)
def test_hull_clearance_near_landmarks_is_every_landmarks_exact_distance(k, dn, de, dz, spread) -> None:
    # hull_clearance_m skips the landmarks out of reach of the points' bounding box: around each of
    # reef-survey-v0's landmarks, it gives what checking every landmark at every point gives
    w = build_world(resolve_scenario("reef-survey-v0"), 0)
    lm = w.landmarks[k % len(w.landmarks)]
    centre = lm.position_ned_m + np.array([dn, de, dz])
    p = centre + np.linspace(-spread, spread, 5)[:, None] * np.array([1.0, 0.5, 0.0])
    np.testing.assert_array_equal(w.hull_clearance_m(p), _brute_hull_clearance(w, p))


def test_a_point_on_the_map_edge_is_inside_whether_asked_as_floats_or_arrays() -> None:
    b = build_world(resolve_scenario("reef-survey-v0"), 0).bathymetry
    n0, n1, e0, e1 = b.bounds
    for n, e, inside in ((n0, e0, True), (n1, e1, True), (n1 + 1e-9, e0, False), (math.nan, e0, False)):
        assert bool(b.contains(n, e)) is inside
        assert bool(b.contains(np.array(n), np.array(e))) is inside
        assert b.contains(n, e).shape == ()
