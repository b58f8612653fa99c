"""The run-in course of an inspection's photo pass (``run_in_course``): line-of-sight guidance onto the
line in from the pass's bearing, so that each photo of the cloverleaf sees its own side of the object."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.frames import wrap_to_pi
from oceanchat.executive.pilots.geometry import run_in_course

LOOKAHEAD_M, NEAR_M = 15.0, 4.0
bearings = st.floats(-math.pi, math.pi, allow_nan=False)


def _point(centre: np.ndarray, bearing: float, along_m: float, cross_m: float) -> np.ndarray:
    """``along_m`` out from the centre on ``bearing``, ``cross_m`` to the right of the inbound line."""
    inbound = bearing + math.pi
    right = np.array([math.cos(inbound + math.pi / 2), math.sin(inbound + math.pi / 2)])
    return centre + along_m * np.array([math.cos(bearing), math.sin(bearing)]) + cross_m * right


@given(b=bearings, along=st.floats(5.0, 200.0), cx=st.floats(-500.0, 500.0), cy=st.floats(-500.0, 500.0))
def test_on_the_line_the_course_is_the_inbound_one(b, along, cx, cy):
    c = np.array([cx, cy])
    course = run_in_course(_point(c, b, along, 0.0), c, b, LOOKAHEAD_M, NEAR_M)
    assert abs(float(wrap_to_pi(course - (b + math.pi)))) < 1e-6


@given(b=bearings, along=st.floats(5.0, 200.0), cross=st.floats(0.5, 100.0), side=st.sampled_from([1.0, -1.0]))
def test_off_the_line_it_steers_back_toward_it_never_away(b, along, cross, side):
    c = np.zeros(2)
    course = run_in_course(_point(c, b, along, side * cross), c, b, LOOKAHEAD_M, NEAR_M)
    turn = float(wrap_to_pi(course - (b + math.pi)))
    # right of the line: a course to the left of the inbound one (and vice versa), less than square to it
    assert -side * turn > 0.0 and abs(turn) < math.pi / 2, (turn, side)


@given(b=bearings, along=st.floats(-50.0, NEAR_M), cross=st.floats(-30.0, 30.0))
def test_near_or_past_the_centre_it_aims_at_the_centre(b, along, cross):
    c = np.array([10.0, -20.0])
    p = _point(c, b, along, cross)
    if float(np.hypot(*(p - c))) < 1e-6:
        return
    course = run_in_course(p, c, b, LOOKAHEAD_M, NEAR_M)
    assert abs(float(wrap_to_pi(course - math.atan2(c[1] - p[1], c[0] - p[0])))) < 1e-9


@settings(max_examples=60, deadline=None)
@given(b=bearings, cross=st.floats(-25.0, 25.0), heading_off=st.floats(-math.radians(45.0), math.radians(45.0)))
def test_a_turning_vehicle_comes_in_along_the_line(b, cross, heading_off):
    """A unicycle at 1 m/s turning at most 6 deg/s (a 10 m radius), starting 60 m out, up to 25 m off the line
    and 45 deg off its course (what the pass's alignment at the run-in point allows), passes within 4 m of
    the centre on a course within 20 deg of the inbound one: the side its photo sees is the pass's."""
    c = np.zeros(2)
    p = _point(c, b, 60.0, cross)
    inbound = b + math.pi
    yaw = inbound + heading_off
    dt, v, rate = 0.1, 1.0, math.radians(6.0)
    closest = math.inf
    yaw_at_closest = yaw
    for _ in range(2000):
        course = run_in_course(p, c, b, LOOKAHEAD_M, NEAR_M)
        yaw += max(-rate * dt, min(rate * dt, float(wrap_to_pi(course - yaw))))
        p = p + v * dt * np.array([math.cos(yaw), math.sin(yaw)])
        h = float(np.hypot(*p))
        if h < closest:
            closest, yaw_at_closest = h, yaw
        elif h > closest + 5.0:
            break
    assert closest <= NEAR_M, closest
    assert abs(float(wrap_to_pi(yaw_at_closest - inbound))) <= math.radians(20.0), math.degrees(yaw_at_closest - inbound)
