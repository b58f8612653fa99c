"""Visibility range per Jerlov water type: the contrast of a black target falls to the threshold there."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError
from oceanchat.sensors.config import WATER_TYPES
from oceanchat.sensors.optics import visibility_range_m, water_optics

# The table in visibility_range_m's docstring (m, contrast threshold 0.02).
TABLE_M = {"I": 65.7, "IA": 61.9, "IB": 33.3, "II": 8.56, "III": 3.48,
           "1C": 8.09, "3C": 3.22, "5C": 2.57, "7C": 1.54, "9C": 1.19}


def test_table_covers_every_water_type_and_matches():
    assert set(TABLE_M) == set(WATER_TYPES)
    got = {wt: visibility_range_m(wt) for wt in WATER_TYPES}
    print("\n".join(f"{wt:>4}: {z:6.2f} m" for wt, z in got.items()))
    for wt, z in got.items():
        assert z == pytest.approx(TABLE_M[wt], rel=0.01), wt


def test_contrast_of_a_black_target_is_the_threshold_at_that_range():
    for wt in ("I", "1C", "9C"):
        z = visibility_range_m(wt, 0.05)
        beta = float(np.mean(water_optics(wt).beta_d_per_m))
        assert math.exp(-beta * z) == pytest.approx(0.05)


def test_clearer_water_and_lower_threshold_see_further():
    assert visibility_range_m("I") > visibility_range_m("IB") > visibility_range_m("II") > visibility_range_m("III")
    assert visibility_range_m("1C") > visibility_range_m("3C") > visibility_range_m("5C") > visibility_range_m("9C")
    assert visibility_range_m("1C", 0.01) > visibility_range_m("1C", 0.02)
    # ln(1/eps) scaling: halving the threshold adds ln 2 / beta
    beta = float(np.mean(water_optics("1C").beta_d_per_m))
    assert visibility_range_m("1C", 0.01) - visibility_range_m("1C") == pytest.approx(math.log(2.0) / beta)


@pytest.mark.parametrize("bad", [0.0, 1.0, -0.1, 2.0])
def test_threshold_outside_unit_interval_is_refused(bad):
    with pytest.raises(ConfigError, match="contrast_threshold"):
        visibility_range_m("1C", bad)


def test_unknown_water_type_is_refused():
    with pytest.raises(ConfigError, match="water_type"):
        visibility_range_m("XIV")
