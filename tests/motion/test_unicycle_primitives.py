"""The unicycle model (exact arcs, identified from the vehicle model) and the motion primitives."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.motion import (
    MOVE_FORWARD,
    TURN_LEFT,
    TURN_RIGHT,
    PrimitiveSet,
    UnicycleModel,
    integrate_arc,
    move_forward,
    turn_left,
    turn_right,
)


def _euler(pose: np.ndarray, v: float, w: float, t: float, n: int = 20_000) -> np.ndarray:
    dt = t / n
    x, y, th = (float(p) for p in pose)
    ts = (np.arange(n) + 0.5) * dt  # midpoint rule on the heading
    th_k = th + w * ts
    return np.array([x + v * dt * np.cos(th_k).sum(), y + v * dt * np.sin(th_k).sum(), th + w * t])


@given(
    v=st.floats(0.2, 3.0),
    w=st.floats(-0.2, 0.2),
    t=st.floats(0.1, 60.0),
    psi0=st.floats(-math.pi, math.pi),
)
@settings(max_examples=30, deadline=None)
def test_exact_arc_matches_fine_numerical_integration(v: float, w: float, t: float, psi0: float) -> None:
    pose = np.array([3.0, -2.0, psi0])
    exact = integrate_arc(pose, v, w, [t])[0]
    approx = _euler(pose, v, w, t)
    assert np.allclose(exact[:2], approx[:2], atol=1e-6 * max(1.0, v * t))
    assert exact[2] == pytest.approx(psi0 + w * t)


def test_ned_convention_north_then_east() -> None:
    # heading 0 moves north, heading +90 deg moves east; a positive yaw rate turns to starboard
    p = integrate_arc([0, 0, 0], 1.0, 0.0, [10.0])[0]
    assert p[:2] == pytest.approx([10.0, 0.0])
    p = integrate_arc([0, 0, math.pi / 2], 1.0, 0.0, [10.0])[0]
    assert p[:2] == pytest.approx([0.0, 10.0], abs=1e-12)
    q = integrate_arc([0, 0, 0], 1.0, 0.1, [5.0])[0]
    assert q[1] > 0  # starboard = east when facing north


def test_model_from_vehicle_identifies_speed_and_radius() -> None:
    from oceanchat.vehicle.maneuver import identify_planning_model

    m = UnicycleModel.from_vehicle("ecomapper")
    pm = identify_planning_model("ecomapper")
    assert m.speed_m_s == pytest.approx(pm.cruise_speed_m_s)
    assert m.min_turn_radius_m == pytest.approx(pm.min_turn_radius_m)
    # EcoMapper cruise is about 1.3 m/s (YSI); an AUV of this class turns on tens of metres
    assert 0.8 < m.speed_m_s < 2.0
    assert 5.0 < m.min_turn_radius_m < 60.0
    assert m.max_yaw_rate_rad_s == pytest.approx(m.speed_m_s / m.min_turn_radius_m)


def test_model_rejects_bad_values_and_too_fast_turns() -> None:
    with pytest.raises(ParameterRangeError, match="speed_m_s"):
        UnicycleModel(0.0, 10.0)
    with pytest.raises(ParameterRangeError, match="min_turn_radius_m"):
        UnicycleModel(1.0, -1.0)
    m = UnicycleModel(1.0, 10.0)
    with pytest.raises(ParameterRangeError, match="yaw_rate_rad_s"):
        m.step([0, 0, 0], 0.2, 1.0)
    traj = m.rollout([0, 0, 0], [0.1] * 10, 1.0)
    assert traj.shape == (11, 3)
    # rolling out step by step equals one exact arc
    assert traj[-1] == pytest.approx(integrate_arc([0, 0, 0], 1.0, 0.1, [10.0])[0])
    with pytest.raises(ConfigError, match="pose"):
        m.step([0, math.nan, 0], 0.0, 1.0)


@given(angle=st.floats(0.05, math.pi), radius=st.floats(2.0, 80.0), spacing=st.floats(0.3, 3.0))
@settings(max_examples=40, deadline=None)
def test_turn_primitives_are_arcs_that_advance(angle: float, radius: float, spacing: float) -> None:
    left = turn_left(angle, radius, spacing)
    right = turn_right(angle, radius, spacing)
    assert left.name == TURN_LEFT and right.name == TURN_RIGHT
    assert left.delta_heading_rad == pytest.approx(-angle) and right.delta_heading_rad == pytest.approx(angle)
    assert left.length_m == pytest.approx(radius * angle)
    # samples at most `spacing` apart, ending at the end pose, all on the circle of the turn
    for p in (left, right):
        pts = np.vstack([[0.0, 0.0], p.samples_body[:, :2]])
        assert np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) <= spacing + 1e-9
        centre_y = radius if p is right else -radius
        assert np.allclose(np.hypot(pts[:, 0], pts[:, 1] - centre_y), radius)
        assert p.samples_body[-1] == pytest.approx(p.end_body)
        # the vehicle cannot turn on the spot: the turn moves it
        assert np.hypot(*p.end_body[:2]) > 0.5 * radius * min(angle, 1.0)
    # matches the unicycle flown at yaw rate v / R for R * angle / v seconds
    v = 1.3
    end_world = right.end_pose([10.0, 5.0, 0.3])
    ref = integrate_arc([10.0, 5.0, 0.3], v, v / radius, [radius * angle / v])[0]
    assert end_world[:2] == pytest.approx(ref[:2], abs=1e-9)
    assert math.cos(end_world[2] - ref[2]) == pytest.approx(1.0)


def test_move_forward_and_swept_path_in_world() -> None:
    f = move_forward(10.0, 1.0)
    assert f.name == MOVE_FORWARD and f.samples_body.shape == (10, 3)
    path = f.swept_path_ne([0.0, 0.0, math.pi / 2])
    assert path[-1] == pytest.approx([0.0, 10.0], abs=1e-12)
    assert np.allclose(path[:, 0], 0.0, atol=1e-12)
    with pytest.raises(ParameterRangeError, match="distance_m"):
        move_forward(0.0)
    with pytest.raises(ParameterRangeError, match="angle_rad"):
        turn_left(-0.1, 10.0)


def test_primitive_set_configurable_and_validated() -> None:
    m = UnicycleModel(1.3, 20.0)
    ps = PrimitiveSet.from_model(m, [math.radians(30)], [5.0, 10.0], turn_radii_m=[20.0, 40.0])
    names = [p.as_tuple() for p in ps]
    assert len(ps) == 2 * 2 + 2
    assert ("move_forward", 5.0) in names and ("turn_left", pytest.approx(math.radians(30))) in names
    assert ps.stacked_samples_body.shape[0] == sum(p.samples_body.shape[0] for p in ps)
    with pytest.raises(ConfigError, match="empty"):
        PrimitiveSet.from_model(m, [], [])
    with pytest.raises(ConfigError, match="empty"):
        PrimitiveSet(())
    with pytest.raises(ParameterRangeError, match="turn_radii_m"):
        PrimitiveSet.from_model(m, [0.3], [5.0], turn_radii_m=[10.0])  # tighter than the vehicle can turn
