"""Procedural canyons: validation, determinism, navigability, difficulty ordering, size and speed."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.world.canyon import (
    NAVIGABLE_CLEARANCE_M,
    CanyonParams,
    canyon_preset,
    free_width_m,
    generate_canyon,
    route_tangents,
)


def test_params_validation_names_the_field() -> None:
    with pytest.raises(
        ParameterRangeError, match=r"min_width_m: got 20 m; must be at least 60|min_width_m.*\[60"
    ):
        CanyonParams(min_width_m=20.0)
    with pytest.raises(ParameterRangeError, match="max_width_m"):
        CanyonParams(min_width_m=100.0, max_width_m=80.0)
    with pytest.raises(ParameterRangeError, match="resolution_m"):
        CanyonParams(resolution_m=10.0)
    with pytest.raises(ParameterRangeError, match="operating_depth_m"):
        CanyonParams(operating_depth_m=69.0)  # floor 70: less than 8 m above it
    with pytest.raises(ConfigError, match="n_boulders: must be an integer"):
        CanyonParams(n_boulders=2.5)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="unknown canyon parameter"):
        CanyonParams().with_overrides(width=3)
    with pytest.raises(ConfigError, match="unknown canyon preset"):
        canyon_preset("insane")


def test_grid_size_limit_is_a_config_error() -> None:
    p = CanyonParams(length_m=5000.0, resolution_m=2.0, max_width_m=300.0)
    with pytest.raises(ConfigError, match=r"resolution_m: .* grid cells"):
        generate_canyon(p, np.random.default_rng(0))


def test_same_seed_same_canyon_bit_for_bit() -> None:
    p = canyon_preset("medium")
    a = generate_canyon(p, np.random.default_rng(123))
    b = generate_canyon(p, np.random.default_rng(123))
    c = generate_canyon(p, np.random.default_rng(124))
    assert np.array_equal(a.bathymetry.seabed_depth_m, b.bathymetry.seabed_depth_m)
    assert np.array_equal(a.route_ned_m, b.route_ned_m)
    assert not np.array_equal(a.route_ned_m, c.route_ned_m)


def test_entry_exit_route_and_open_water_beyond_the_ends() -> None:
    parts = generate_canyon(canyon_preset("medium"), np.random.default_rng(5))
    p = parts.params
    r = parts.route_ned_m
    assert r.shape[1] == 3 and np.all(r[:, 2] == parts.operating_depth_m)
    np.testing.assert_array_equal(parts.entry_ned_m, r[0])
    np.testing.assert_array_equal(parts.exit_ned_m, r[-1])
    length = np.linalg.norm(np.diff(r[:, :2], axis=0), axis=1).sum()
    assert length == pytest.approx(p.length_m, rel=0.01)
    # Curvature of the route never tighter than the minimum bend radius (discrete estimate).
    t = np.unwrap(np.arctan2(np.diff(r[:, 1]), np.diff(r[:, 0])))
    ds = np.linalg.norm(np.diff(r[:, :2], axis=0), axis=1)
    kappa = np.abs(np.diff(t)) / ds[1:]
    assert kappa.max() <= 1.0 / p.min_bend_radius_m * 1.05
    # The map extends past both ends, where the water is open at the operating depth.
    b = parts.bathymetry
    n0, n1, _, _ = b.bounds
    assert n0 < parts.entry_ned_m[0] - 100 and n1 > parts.exit_ned_m[0] + 100
    tang = route_tangents(r)
    for end, axis in ((parts.entry_ned_m, -tang[0]), (parts.exit_ned_m, tang[-1])):
        normal = np.array([-axis[1], axis[0]])
        ahead = np.arange(5.0, 100.0, 5.0)
        for lateral in (-40.0, 0.0, 40.0):
            pts = end[:2] + ahead[:, None] * axis + lateral * normal
            z = b.seabed_depth_at(pts[:, 0], pts[:, 1])
            assert np.all(z > parts.operating_depth_m + NAVIGABLE_CLEARANCE_M)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), preset=st.sampled_from(["easy", "medium", "hard"]))
def test_navigable_everywhere_along_the_centreline(seed: int, preset: str) -> None:
    parts = generate_canyon(canyon_preset(preset), np.random.default_rng(seed))
    w = free_width_m(parts.bathymetry, parts.route_ned_m, parts.operating_depth_m)
    assert w.min() >= parts.params.min_width_m, f"narrowest {w.min():.1f} m at {np.argmin(w)}"
    # and the canyon is a canyon: walls exist at the operating depth (not open water everywhere)
    assert np.median(w) <= parts.params.max_width_m + 30.0


def test_outcrops_narrow_the_passage_but_not_below_minimum() -> None:
    p = canyon_preset("hard")
    with_rocks = generate_canyon(p, np.random.default_rng(9))
    without = generate_canyon(p.with_overrides(n_outcrops=0, n_boulders=0), np.random.default_rng(9))
    # Same centreline (drawn first), so the widths compare point by point.
    np.testing.assert_array_equal(with_rocks.route_ned_m, without.route_ned_m)
    w1 = free_width_m(with_rocks.bathymetry, with_rocks.route_ned_m, with_rocks.operating_depth_m)
    w0 = free_width_m(without.bathymetry, without.route_ned_m, without.operating_depth_m)
    assert np.sum(w1 < w0 - 5.0) > 5  # outcrops really jut into the passage somewhere
    assert w1.min() >= p.min_width_m


def test_hard_is_narrower_and_more_sinuous_than_easy() -> None:
    for seed in range(3):
        easy = generate_canyon(canyon_preset("easy"), np.random.default_rng(seed))
        hard = generate_canyon(canyon_preset("hard"), np.random.default_rng(seed))
        we = free_width_m(easy.bathymetry, easy.route_ned_m, easy.operating_depth_m)
        wh = free_width_m(hard.bathymetry, hard.route_ned_m, hard.operating_depth_m)
        assert wh.mean() < we.mean() - 20.0
        assert hard.sinuosity > easy.sinuosity


def test_mesh_size_of_a_2km_medium_canyon() -> None:
    # generation time is a benchmark figure (oceanchat bench sim reports the world build), not a test
    p = canyon_preset("medium")
    assert p.length_m == 2000.0
    parts = generate_canyon(p, np.random.default_rng(0))
    mesh = parts.bathymetry.to_mesh()
    assert len(mesh.faces) < 1_000_000
    assert 2.0 <= parts.bathymetry.resolution_m <= 4.0
