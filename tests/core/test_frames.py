import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from oceanchat.core.frames import (
    body_direction_to_ned,
    euler_rate_matrix,
    heading_vector_ned,
    rotation_body_to_ned,
    wrap_to_pi,
)
from oceanchat.core.state import RigidBodyState

angles = st.floats(-3.0, 3.0, allow_nan=False)


@given(angles, st.floats(-1.4, 1.4), angles)
def test_rotation_is_orthonormal_with_unit_determinant(phi, theta, psi):
    r = rotation_body_to_ned(phi, theta, psi)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(r), 1.0)


def test_yaw_is_clockwise_from_north():
    # Yaw +90 degrees points the body x axis east.
    r = rotation_body_to_ned(0.0, 0.0, np.pi / 2)
    assert np.allclose(r @ [1, 0, 0], [0, 1, 0], atol=1e-12)
    assert np.allclose(heading_vector_ned(np.pi / 2), [0, 1, 0], atol=1e-12)
    # Positive pitch raises the nose: body x gets a negative (upward) z component.
    r = rotation_body_to_ned(0.0, 0.3, 0.0)
    assert (r @ [1, 0, 0])[2] < 0


def test_body_directions():
    down = body_direction_to_ned(0.0, np.pi / 2, 0, 0, 1.0)
    assert np.allclose(down, [0, 0, 1], atol=1e-12)
    left45 = body_direction_to_ned(-np.pi / 4, 0.0, 0, 0, 0)
    assert np.allclose(left45, [np.sqrt(0.5), -np.sqrt(0.5), 0], atol=1e-12)


@given(st.floats(-100, 100, allow_nan=False))
def test_wrap_to_pi_range_and_equivalence(a):
    w = wrap_to_pi(a)
    assert -np.pi <= w < np.pi
    assert np.isclose(np.cos(w), np.cos(a), atol=1e-9) and np.isclose(np.sin(w), np.sin(a), atol=1e-9)


def test_euler_rate_matrix_level_flight_is_identity():
    assert np.allclose(euler_rate_matrix(0.0, 0.0), np.eye(3))


def test_rigid_body_state_velocity_in_ned():
    s = RigidBodyState(0.0, np.zeros(3), np.array([0, 0, np.pi / 2]), velocity_body_m_s=np.array([2.0, 0, 0]))
    assert np.allclose(s.velocity_ned_m_s(), [0, 2, 0], atol=1e-12)
    assert s.yaw_rad == np.pi / 2


@given(angles, st.floats(-1.4, 1.4), angles)
def test_a_repeated_attitude_gives_a_fresh_equal_matrix(phi, theta, psi):
    # rotation_body_to_ned keeps the last few matrices: a caller changing its copy changes nothing
    a = rotation_body_to_ned(phi, theta, psi)
    a[0, 0] = 99.0
    b = rotation_body_to_ned(phi, theta, psi)
    assert b is not a and b.flags.writeable
    psi_s = np.sin(psi)
    assert b[1, 0] == psi_s * np.cos(theta)  # the same floats as the formula, not the changed copy


def test_signed_zeros_are_not_confused_by_the_kept_matrices():
    pos = rotation_body_to_ned(0.0, 0.3, 0.2)
    neg = rotation_body_to_ned(-0.0, 0.3, 0.2)
    assert np.signbit(pos[2, 1]) != np.signbit(neg[2, 1])  # cos(theta) * sin(phi): +0 and -0
