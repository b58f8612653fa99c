import math

import pytest

from oceanchat.core.errors import ConfigError, ParameterRangeError, ScenarioNotFoundError, check_range


def test_check_range_names_field_and_range():
    with pytest.raises(ParameterRangeError) as e:
        check_range("vehicle.rpm", 2000, 0, 1525, "rpm")
    msg = str(e.value)
    assert "vehicle.rpm" in msg and "2000" in msg and "[0, 1525] rpm" in msg
    assert isinstance(e.value, ValueError)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_check_range_rejects_non_finite(bad):
    with pytest.raises(ConfigError, match="finite"):
        check_range("x", bad, 0, 1)


def test_check_range_passes_values_inside():
    assert check_range("x", 3, 0, None) == 3.0


def test_scenario_not_found_lists_known_ids():
    e = ScenarioNotFoundError("canyon-v9", ["canyon-v0", "reef-survey-v0"])
    assert "canyon-v9" in str(e) and "canyon-v0" in str(e)
    assert isinstance(e, KeyError)
