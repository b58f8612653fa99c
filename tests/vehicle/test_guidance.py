"""LOS guidance: passes every waypoint in order, never orbits (hypothesis over random layouts)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.vehicle import Autopilot, AutopilotSetpoint, LOSGuidance, VehicleDynamics, load_preset


def test_straight_segment_geometry() -> None:
    g = LOSGuidance(np.array([[100.0, 0.0, 20.0]]), lookahead_m=10.0, acceptance_radius_m=2.0)
    heading, depth, done = g.update(np.array([0.0, 0.0, 10.0]))
    assert heading == pytest.approx(0.0) and depth == pytest.approx(10.0) and not done
    # 10 m to starboard (east) of a north-going path: steer 45 deg to port
    heading, depth, _ = g.update(np.array([50.0, 10.0, 15.0]))
    assert heading == pytest.approx(-math.pi / 4)
    assert depth == pytest.approx(15.0)  # halfway: depth interpolated 10 -> 20
    assert g.cross_track_error_m(np.array([50.0, 10.0, 15.0])) == pytest.approx(10.0)
    # port side: steer to starboard
    heading, _, _ = g.update(np.array([50.0, -10.0, 15.0]))
    assert heading == pytest.approx(math.pi / 4)


def test_switches_on_acceptance_radius_and_on_passing() -> None:
    wps = np.array([[50.0, 0.0, 10.0], [50.0, 50.0, 10.0], [0.0, 50.0, 10.0]])
    g = LOSGuidance(wps, lookahead_m=8.0, acceptance_radius_m=3.0)
    g.update(np.array([0.0, 0.0, 10.0]))
    assert g.target_index == 0
    g.update(np.array([48.0, 1.0, 10.0]))  # inside the radius
    assert g.target_index == 1
    g.update(np.array([49.0, 60.0, 10.0]))  # 10 m past wp 1 along track, outside its radius
    assert g.target_index == 2
    heading, depth, done = g.update(np.array([-5.0, 45.0, 10.0]))  # past the last waypoint
    assert done and g.done and g.target_index == 3
    assert heading == pytest.approx(math.pi)  # keeps the last segment's direction (south)
    assert depth == 10.0
    g.reset()
    assert g.target_index == 0 and not g.done


def test_bad_waypoints_raise() -> None:
    with pytest.raises(ConfigError, match="waypoints_ned_m"):
        LOSGuidance(np.zeros((3, 2)))
    with pytest.raises(ConfigError, match="waypoints_ned_m"):
        LOSGuidance(np.zeros((0, 3)))
    with pytest.raises(ConfigError, match="waypoints_ned_m"):
        LOSGuidance(np.array([[0.0, np.inf, 1.0]]))
    with pytest.raises(ParameterRangeError, match="lookahead_m"):
        LOSGuidance(np.zeros((1, 3)), lookahead_m=0.0)
    g = LOSGuidance(np.zeros((1, 3)))
    with pytest.raises(ConfigError, match="position_ned_m"):
        g.update(np.array([0.0, 0.0]))


def _layout(legs: list[tuple[float, float]], depth: float) -> np.ndarray:
    pts, p, heading = [], np.zeros(2), 0.0
    for length, turn in legs:
        heading += turn
        p = p + length * np.array([math.cos(heading), math.sin(heading)])
        pts.append([p[0], p[1], depth])
    return np.array(pts)


legs_strategy = st.lists(
    st.tuples(st.floats(4.0, 80.0), st.floats(-math.pi, math.pi)), min_size=1, max_size=6
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(legs=legs_strategy, lookahead=st.floats(4.0, 20.0), radius=st.floats(0.5, 5.0))
def test_unicycle_finishes_random_layouts_within_time_bound(
    legs: list[tuple[float, float]], lookahead: float, radius: float
) -> None:
    """A unicycle with the REMUS turning limits (1.5 m/s, 21 m radius) flies random layouts, even
    with legs far shorter than its turning circle: it must finish within a bound, i.e. never orbit."""
    wps = _layout(legs, 10.0)
    speed, r_max, dt = 1.5, 1.5 / 21.0, 0.1
    g = LOSGuidance(wps, lookahead_m=lookahead, acceptance_radius_m=radius)
    pos, psi, t = np.array([0.0, 0.0, 10.0]), 0.0, 0.0
    path_m = float(sum(length for length, _ in legs))
    bound_s = path_m / speed + len(legs) * 3.0 * (2 * math.pi * 21.0) / speed + 30.0
    visited = [0]
    done = False
    while t < bound_s:
        heading, _, done = g.update(pos)
        if done:
            break
        if g.target_index != visited[-1]:
            visited.append(g.target_index)
        err = (heading - psi + math.pi) % (2 * math.pi) - math.pi
        psi += float(np.clip(0.8 * err, -r_max, r_max)) * dt
        pos = pos + speed * dt * np.array([math.cos(psi), math.sin(psi), 0.0])
        t += dt
    assert done, f"did not finish {len(legs)} waypoints in {bound_s:.0f} s (stuck at {g.target_index})"
    assert visited == sorted(visited)  # waypoints in order


def _closed_loop(name: str, wps: np.ndarray, max_s: float) -> tuple[bool, float, float]:
    p = load_preset(name)
    dyn, ap = VehicleDynamics(p), Autopilot(p)
    g = LOSGuidance(wps, lookahead_m=10.0, acceptance_radius_m=4.0)
    s = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 10.0]), surge_m_s=p.cruise_speed_m_s)
    worst_depth_err = 0.0
    while s.time_s < max_s:
        heading, depth, done = g.update(s.position_ned_m)
        if done:
            return True, s.time_s, worst_depth_err
        cmd = ap.update(s, AutopilotSetpoint(heading, depth, p.cruise_speed_m_s), 0.1)
        s = dyn.step(s, cmd, dt_s=0.02, n_steps=5)
        if s.time_s > 40.0:
            worst_depth_err = max(worst_depth_err, abs(s.depth_m - depth))
    return False, s.time_s, worst_depth_err


def test_six_dof_vehicle_flies_a_square() -> None:
    wps = np.array([[60.0, 0.0, 15.0], [60.0, 60.0, 15.0], [0.0, 60.0, 15.0], [0.0, 0.0, 15.0]])
    done, t, depth_err = _closed_loop("ecomapper", wps, 600.0)
    assert done
    assert t < 240.0 / 1.3 + 100.0
    assert depth_err < 1.5


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    legs=st.lists(st.tuples(st.floats(10.0, 50.0), st.floats(-2.5, 2.5)), min_size=2, max_size=4),
    depth=st.floats(5.0, 30.0),
)
def test_six_dof_vehicle_never_orbits(legs: list[tuple[float, float]], depth: float) -> None:
    wps = _layout(legs, depth)
    path_m = float(sum(length for length, _ in legs))
    bound = path_m / 1.5 + len(legs) * 2.0 * (2 * math.pi * 21.0) / 1.5 + 60.0
    done, _, _ = _closed_loop("remus100", wps, bound)
    assert done
