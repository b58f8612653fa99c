"""Presets and the static parameter object."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.vehicle import VehicleParams, list_presets, load_preset
from oceanchat.vehicle.params import P_SIZE, spheroid_properties


def test_list_and_load_presets() -> None:
    assert list_presets() == ["ecomapper", "remus100"]
    for name in list_presets():
        p = load_preset(name)
        assert isinstance(p, VehicleParams)
        assert p.name == name
        assert p.hull_radius_m == pytest.approx(p.diameter_m / 2)
        assert p.max_fin_rad == pytest.approx(math.radians(15.0))
        assert p.metacentric_height_m > 0
        packed = p.packed()
        assert packed.shape == (P_SIZE,) and np.all(np.isfinite(packed))
        assert not packed.flags.writeable


def test_remus100_published_geometry() -> None:
    p = load_preset("remus100")
    assert (p.length_m, p.diameter_m, p.max_rpm) == (1.6, 0.19, 1525.0)
    assert p.mass_kg == pytest.approx(31.0, abs=0.5)  # Fossen: prolate spheroid, rho 1026
    assert p.depth_rating_m == 100.0


def test_ecomapper_datasheet_geometry() -> None:
    p = load_preset("ecomapper")
    assert p.length_m == pytest.approx(1.5)
    assert p.diameter_m == pytest.approx(0.147)
    assert p.depth_rating_m == 100.0
    assert p.cruise_speed_m_s == pytest.approx(1.3)
    assert p.max_speed_m_s == pytest.approx(2.0)
    assert 15.0 < p.mass_kg < 30.0


def test_unknown_preset_lists_known() -> None:
    with pytest.raises(ConfigError) as exc:
        load_preset("nautilus")
    msg = str(exc.value)
    assert "nautilus" in msg and "remus100" in msg and "ecomapper" in msg
    assert load_preset("  REMUS100 ").name == "remus100"


def test_spheroid_properties_limits() -> None:
    sp = spheroid_properties(1.6, 0.19, 1026.0)
    # slender body: small axial added mass, lateral close to the displaced mass (k2 -> 1)
    assert 0.0 < sp["k1"] < 0.1
    assert 0.9 < sp["k2"] < 1.0
    assert 0.0 < sp["k_prime"] < 1.0
    assert sp["iyy_kg_m2"] > sp["ixx_kg_m2"]
    with pytest.raises(ConfigError):
        spheroid_properties(0.2, 0.3, 1026.0)


def test_bad_params_raise_typed_errors() -> None:
    p = load_preset("remus100")
    with pytest.raises(ParameterRangeError, match="length_m"):
        dataclasses.replace(p, length_m=-1.0)
    with pytest.raises(ParameterRangeError, match="cruise_rpm"):
        dataclasses.replace(p, cruise_rpm=5000.0)
    with pytest.raises(ConfigError, match="r_bg_m"):
        dataclasses.replace(p, r_bg_m=(0.0, 0.0, -0.01))
    with pytest.raises(ConfigError, match="added_mass"):
        dataclasses.replace(p, added_mass=(1.0, 2.0))  # type: ignore[arg-type]


def test_mass_matrix_is_symmetric_positive_definite() -> None:
    for name in list_presets():
        m = load_preset(name).mass_matrix()
        np.testing.assert_allclose(m, m.T, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(m) > 0)


def test_speed_map_is_monotone_and_inverse() -> None:
    p = load_preset("remus100")
    speeds = [p.steady_surge_m_s(r) for r in np.linspace(0, p.max_rpm, 12)]
    assert speeds[0] == 0.0
    assert all(b > a for a, b in itertools.pairwise(speeds))
    for s in (0.5, 1.0, 1.5, 2.0):
        assert p.steady_surge_m_s(p.rpm_for_speed(s)) == pytest.approx(s, rel=1e-6)
    assert p.rpm_for_speed(10.0) == p.max_rpm
    with pytest.raises(ParameterRangeError, match="rpm"):
        p.steady_surge_m_s(p.max_rpm + 1)
