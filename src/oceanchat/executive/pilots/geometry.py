"""Mission geometry the executive computes from its belief and the scene summary: standoff points, orbit
paths and lawnmower coverage paths whose turns fit the vehicle's turning radius (Dubins curves).

Angles in radians, yaw / course clockwise from north; points are (north, east) metres.
"""

from __future__ import annotations

import math

import numpy as np

from oceanchat.core.frames import FloatArray, wrap_to_pi


def standoff_point(centre_ne_m: FloatArray, from_ne_m: FloatArray, distance_m: float) -> FloatArray:
    """The point ``distance_m`` from ``centre_ne_m`` on the line toward ``from_ne_m``."""
    c = np.asarray(centre_ne_m, float)[:2]
    d = np.asarray(from_ne_m, float)[:2] - c
    n = float(np.hypot(d[0], d[1]))
    u = d / n if n > 1e-6 else np.array([-1.0, 0.0])
    return c + distance_m * u


def run_in_course(position_ne_m: FloatArray, centre_ne_m: FloatArray, from_bearing_rad: float,
                  lookahead_m: float, near_m: float) -> float:
    """Course (rad) onto and along the line into ``centre_ne_m`` from the bearing ``from_bearing_rad`` (the
    bearing from the centre out to where the run-in starts): line-of-sight guidance aiming
    ``lookahead_m`` along the line (less when nearer the centre). Within ``near_m`` of the centre along
    the line, or past it, straight at the centre."""
    p = np.asarray(position_ne_m, float)[:2]
    c = np.asarray(centre_ne_m, float)[:2]
    rel = p - c
    b = float(from_bearing_rad)
    along = float(rel[0] * math.cos(b) + rel[1] * math.sin(b))
    if along <= near_m:
        return float(math.atan2(-rel[1], -rel[0]))
    inbound = b + math.pi
    cross = float(-rel[0] * math.sin(inbound) + rel[1] * math.cos(inbound))  # > 0: right of the line
    return float(wrap_to_pi(inbound - math.atan2(cross, min(lookahead_m, along))))


def orbit_path(centre_ne_m: FloatArray, radius_m: float, start_angle_rad: float, sweep_rad: float,
               spacing_m: float = 3.0) -> FloatArray:
    """Points of a clockwise (seen from above: north to east) orbit of ``radius_m`` around the centre,
    from the polar angle ``start_angle_rad`` (atan2(east, north) of the start point) over ``sweep_rad``."""
    c = np.asarray(centre_ne_m, float)[:2]
    n = max(8, math.ceil(radius_m * abs(sweep_rad) / spacing_m))
    a = start_angle_rad + np.linspace(0.0, sweep_rad, n + 1)
    return np.column_stack([c[0] + radius_m * np.cos(a), c[1] + radius_m * np.sin(a)])


# ------------------------------------------------------------------ Dubins curves
def _mod2pi(x: float) -> float:
    return x % (2.0 * math.pi)


def _dubins_words(alpha: float, beta: float, d: float) -> list[tuple[str, float, float, float]]:
    """The six Dubins words (standard normalised form, unit radius): (word, t, p, q) where defined."""
    sa, sb, ca, cb, cab = math.sin(alpha), math.sin(beta), math.cos(alpha), math.cos(beta), math.cos(alpha - beta)
    out = []
    p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb)
    if p2 >= 0:
        tmp = math.atan2(cb - ca, d + sa - sb)
        out.append(("LSL", _mod2pi(-alpha + tmp), math.sqrt(p2), _mod2pi(beta - tmp)))
    p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa)
    if p2 >= 0:
        tmp = math.atan2(ca - cb, d - sa + sb)
        out.append(("RSR", _mod2pi(alpha - tmp), math.sqrt(p2), _mod2pi(-beta + tmp)))
    p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        out.append(("LSR", _mod2pi(-alpha + tmp), p, _mod2pi(-_mod2pi(beta) + tmp)))
    p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        out.append(("RSL", _mod2pi(alpha - tmp), p, _mod2pi(beta - tmp)))
    tmp = (6.0 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8.0
    if abs(tmp) <= 1:
        p = _mod2pi(2 * math.pi - math.acos(tmp))
        t = _mod2pi(alpha - math.atan2(ca - cb, d - sa + sb) + p / 2.0)
        out.append(("RLR", t, p, _mod2pi(alpha - beta - t + p)))
    tmp = (6.0 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8.0
    if abs(tmp) <= 1:
        p = _mod2pi(2 * math.pi - math.acos(tmp))
        t = _mod2pi(-alpha + math.atan2(-ca + cb, d + sa - sb) + p / 2.0)
        out.append(("LRL", t, p, _mod2pi(beta - alpha + t + p)))
    return out


def dubins_path(start: FloatArray, goal: FloatArray, radius_m: float, spacing_m: float = 2.0) -> FloatArray:
    """The shortest Dubins path (turns of ``radius_m``) from pose ``start`` to pose ``goal``, each
    (north, east, course_rad), as points every ~``spacing_m`` (both ends included).

    Computed in a planar frame x = east, y = north, heading theta = pi/2 - course (counter-clockwise
    from east), where the textbook formulas hold (L = counter-clockwise = a turn to port)."""
    x0, y0, th0 = float(start[1]), float(start[0]), math.pi / 2 - float(start[2])
    x1, y1, th1 = float(goal[1]), float(goal[0]), math.pi / 2 - float(goal[2])
    dx, dy = x1 - x0, y1 - y0
    d = math.hypot(dx, dy) / radius_m
    phi = math.atan2(dy, dx)
    alpha, beta = _mod2pi(th0 - phi), _mod2pi(th1 - phi)
    words = _dubins_words(alpha, beta, d)
    word, t, p, q = min(words, key=lambda w: w[1] + w[2] + w[3])
    pts = [(x0, y0)]
    x, y, th = x0, y0, th0
    for seg, length in zip(word, (t, p, q), strict=True):
        n = max(1, math.ceil(length * radius_m / spacing_m))
        for k in range(1, n + 1):
            s = length * k / n
            if seg == "S":
                px, py = x + s * radius_m * math.cos(th), y + s * radius_m * math.sin(th)
            else:
                sign = 1.0 if seg == "L" else -1.0
                ang = th + sign * s
                px = x + sign * radius_m * (math.sin(ang) - math.sin(th))
                py = y - sign * radius_m * (math.cos(ang) - math.cos(th))
            pts.append((px, py))
        if seg == "S":
            x, y = x + length * radius_m * math.cos(th), y + length * radius_m * math.sin(th)
        else:
            sign = 1.0 if seg == "L" else -1.0
            nth = th + sign * length
            x, y = x + sign * radius_m * (math.sin(nth) - math.sin(th)), y - sign * radius_m * (math.cos(nth) - math.cos(th))
            th = nth
    arr = np.asarray(pts)
    return np.column_stack([arr[:, 1], arr[:, 0]])


# ------------------------------------------------------------------ lawnmower
def lawnmower(centre_ne_m: FloatArray, width_m: float, length_m: float, yaw_rad: float, n_lanes: int,
              turn_radius_m: float, run_in_m: float = 10.0, spacing_m: float = 2.0) -> tuple[FloatArray, FloatArray]:
    """A boustrophedon coverage path over the rectangle (``length_m`` along ``yaw_rad``, ``width_m``
    across it) with ``n_lanes`` lanes spread evenly across the width, each extended by ``run_in_m`` at
    both ends, joined by Dubins turns of ``turn_radius_m`` (a bulb turn where the lanes are closer than
    two turning radii). Returns the path points (M, 2) and the lane ends (2 * n_lanes, 2) in flying order."""
    c = np.asarray(centre_ne_m, float)[:2]
    u = np.array([math.cos(yaw_rad), math.sin(yaw_rad)])  # along the lanes
    v = np.array([-math.sin(yaw_rad), math.cos(yaw_rad)])  # across (to starboard of u)
    offs = np.linspace(-width_m / 2, width_m / 2, n_lanes) if n_lanes > 1 else np.zeros(1)
    half = length_m / 2 + run_in_m
    ends = []
    for k, o in enumerate(offs):
        a, b = c + o * v - half * u, c + o * v + half * u
        ends += [a, b] if k % 2 == 0 else [b, a]
    pts: list[FloatArray] = []
    for k in range(n_lanes):
        a, b = ends[2 * k], ends[2 * k + 1]
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / spacing_m))
        lane = a[None, :] + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a)[None, :]
        pts.append(lane if not pts else lane[1:])
        if k + 1 < n_lanes:
            h0 = math.atan2(*(b - a)[::-1])
            nb = ends[2 * k + 3] - ends[2 * k + 2]
            h1 = math.atan2(nb[1], nb[0])
            turn = dubins_path(np.array([b[0], b[1], h0]), np.array([ends[2 * k + 2][0], ends[2 * k + 2][1], h1]),
                               turn_radius_m, spacing_m)
            pts.append(turn[1:-1])
    path = np.vstack(pts)
    return path, np.asarray(ends)


def heading_change_rad(a: float, b: float) -> float:
    """The signed change from heading ``a`` to ``b`` in (-pi, pi]."""
    return float(wrap_to_pi(b - a))
