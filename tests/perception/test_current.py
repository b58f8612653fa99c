import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from oceanchat.perception.current import CurrentEstimate, current_from_dvl


@given(st.floats(-3, 3), st.floats(-1, 1), st.floats(-1, 1), st.floats(0.5, 2.0))
def test_current_from_dvl_recovers_a_known_current(yaw, cn, ce, speed):
    # vehicle moves through the water at `speed` along its heading; the current adds to it over ground
    current = np.array([cn, ce])
    c, s = np.cos(yaw), np.sin(yaw)
    r = np.array([[c, -s], [s, c]])  # body -> NE
    water_body = np.array([speed, 0.0, 0.0])
    ground_ne = r @ water_body[:2] + current
    ground_body = np.r_[r.T @ ground_ne, 0.0]
    assert np.allclose(current_from_dvl(ground_body, water_body, yaw), current, atol=1e-9)


def test_estimate_is_local_and_falls_back_to_the_mean():
    est = CurrentEstimate(length_scale_m=50.0, prior_weight=0.1)
    assert np.allclose(est.velocity_ne_m_s([[0, 0]]), 0.0)
    for x in np.linspace(0, 100, 20):
        est.add([x, 0.0], [0.5, 0.0])  # northward current near east = 0
        est.add([x, 1000.0], [0.0, -0.3])  # westward current far east
    near_a = est.velocity_ne_m_s([[50.0, 0.0]])[0]
    near_b = est.velocity_ne_m_s([[50.0, 1000.0]])[0]
    assert near_a == pytest.approx([0.5, 0.0], abs=0.02)
    assert near_b == pytest.approx([0.0, -0.3], abs=0.02)
    far = est.velocity_ne_m_s([[5000.0, 5000.0]])[0]
    assert far == pytest.approx(est.mean_ne_m_s(), abs=1e-6)


def test_non_finite_samples_are_ignored():
    est = CurrentEstimate()
    est.add([0, 0], [np.nan, 0])
    assert est.n_samples == 0
