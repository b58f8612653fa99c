"""The unicycle model of the paper, at constant depth, in the NED horizontal plane.

State ``(n, e, psi)``: north and east in metres, heading ``psi`` in radians clockwise from north.
With x = north, y = east and theta = psi the paper's model (Yang et al., OceanChat, eq. 1)

    n_dot = v cos(psi),   e_dot = v sin(psi),   psi_dot = omega

holds unchanged: a positive ``omega`` turns to starboard (clockwise seen from above). The model is
integrated exactly for piecewise-constant inputs (straight segments and circular arcs), so the
discretisation ``x_{k+1} = f(x_k, u_k)`` has no integration error.

``v`` and the minimum turning radius are not hand-set: :meth:`UnicycleModel.from_vehicle` identifies
them from the 6-DOF vehicle model with a straight run and a full-rudder turn
(:func:`oceanchat.vehicle.maneuver.identify_planning_model`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray

_OMEGA_EPS_RAD_S = 1e-12


def _pose(pose: ArrayLike, field: str = "pose") -> FloatArray:
    p = np.asarray(pose, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ConfigError(field, f"must be three finite numbers (north_m, east_m, yaw_rad); got {pose!r}")
    return p


def integrate_arc(pose: ArrayLike, speed_m_s: float, yaw_rate_rad_s: float, times_s: ArrayLike) -> FloatArray:
    """Exact solution of the unicycle from ``pose`` (n, e, psi) with constant ``speed_m_s`` and
    ``yaw_rate_rad_s`` at each time in ``times_s`` (s, any shape (K,)). Returns (K, 3) poses in NED
    metres / radians (heading not wrapped)."""
    p = _pose(pose)
    t = np.atleast_1d(np.asarray(times_s, dtype=float))
    n0, e0, psi0 = p
    psi = psi0 + yaw_rate_rad_s * t
    if abs(yaw_rate_rad_s) < _OMEGA_EPS_RAD_S:
        n = n0 + speed_m_s * t * math.cos(psi0)
        e = e0 + speed_m_s * t * math.sin(psi0)
    else:
        r = speed_m_s / yaw_rate_rad_s
        n = n0 + r * (np.sin(psi) - math.sin(psi0))
        e = e0 - r * (np.cos(psi) - math.cos(psi0))
    return np.stack([n, e, psi], axis=1)


def arc_offsets_body(length_m: float, curvature_1_m: float, s_m: ArrayLike) -> FloatArray:
    """Body-frame offsets (forward x, starboard y, heading change) after travelling arc length ``s_m``
    (M,) along a path of constant signed ``curvature_1_m`` (positive: to starboard) from the origin
    facing +x. ``length_m`` is only checked (s must lie in [0, length_m]). Returns (M, 3)."""
    s = np.atleast_1d(np.asarray(s_m, dtype=float))
    if s.size and (s.min() < -1e-9 or s.max() > length_m + 1e-9):
        raise ConfigError("s_m", f"arc-length samples must lie in [0, {length_m:g}] m")
    dpsi = curvature_1_m * s
    if abs(curvature_1_m) < 1e-15:
        return np.stack([s, np.zeros_like(s), np.zeros_like(s)], axis=1)
    r = 1.0 / curvature_1_m
    return np.stack([r * np.sin(dpsi), r * (1.0 - np.cos(dpsi)), dpsi], axis=1)


@dataclass(frozen=True)
class UnicycleModel:
    """Constant-speed unicycle (static description; immutable).

    ``speed_m_s``: forward speed through water (m/s, > 0). ``min_turn_radius_m``: the tightest
    steady turning radius the vehicle can fly (m, > 0); the maximum yaw rate follows as v / R.
    """

    speed_m_s: float
    min_turn_radius_m: float
    preset: str = ""
    rpm: float | None = None

    def __post_init__(self) -> None:
        check_range("speed_m_s", self.speed_m_s, 1e-3, 20.0, "m/s")
        check_range("min_turn_radius_m", self.min_turn_radius_m, 1e-2, 1e4, "m")

    @classmethod
    def from_vehicle(cls, preset: str, rpm: float | None = None) -> UnicycleModel:
        """Identify v and the minimum turning radius of vehicle ``preset`` (e.g. ``"ecomapper"``) at
        propeller speed ``rpm`` (default: the preset's cruise rpm) by simulating the 6-DOF model
        (a straight run and a full-rudder turn; about a second of CPU)."""
        from oceanchat.vehicle.maneuver import identify_planning_model

        pm = identify_planning_model(preset, rpm)
        return cls(
            speed_m_s=float(pm.cruise_speed_m_s),
            min_turn_radius_m=float(pm.min_turn_radius_m),
            preset=str(getattr(pm, "preset", preset)),
            rpm=float(pm.rpm),
        )

    @property
    def max_yaw_rate_rad_s(self) -> float:
        """Largest yaw rate of the model, v / R_min (rad/s)."""
        return self.speed_m_s / self.min_turn_radius_m

    def step(self, pose: ArrayLike, yaw_rate_rad_s: float, dt_s: float) -> FloatArray:
        """One exact step ``x_{k+1} = f(x_k, u_k)`` with ``u = (v, omega)`` held for ``dt_s`` seconds.
        ``|omega|`` must not exceed :attr:`max_yaw_rate_rad_s` (ParameterRangeError)."""
        w = self._check_rate(yaw_rate_rad_s)
        check_range("dt_s", dt_s, 0.0, None, "s")
        return integrate_arc(pose, self.speed_m_s, w, [dt_s])[0]

    def rollout(
        self, pose: ArrayLike, yaw_rates_rad_s: ArrayLike, dt_s: float
    ) -> FloatArray:
        """Discrete rollout for a sequence of K yaw-rate inputs, each held for ``dt_s``: (K+1, 3)
        poses including the start."""
        check_range("dt_s", dt_s, 1e-9, None, "s")
        rates = np.atleast_1d(np.asarray(yaw_rates_rad_s, dtype=float))
        out = np.empty((rates.size + 1, 3))
        out[0] = _pose(pose)
        for k, w in enumerate(rates):
            out[k + 1] = integrate_arc(out[k], self.speed_m_s, self._check_rate(float(w)), [dt_s])[0]
        return out

    def _check_rate(self, yaw_rate_rad_s: float) -> float:
        lim = self.max_yaw_rate_rad_s * (1.0 + 1e-9)
        return check_range("yaw_rate_rad_s", yaw_rate_rad_s, -lim, lim, "rad/s")
