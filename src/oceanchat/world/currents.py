"""Ocean current fields: velocity of the water over ground, in NED [m/s], as a function of position
(NED [m]) and time [s].

A :class:`CurrentField` is the static description: a sum of components. Deterministic components
(uniform, depth-stratified, Lamb–Oseen vortex, double gyre, meandering jet) are pure functions of
position and time. :class:`GaussMarkovTurbulence` is stochastic: its value lives in a
:class:`CurrentState` that the simulator owns and advances::

    cstate = field.initial_state(rng)
    cstate = field.advance(cstate, dt_s, rng)
    v = field.velocity_ned_m_s(position_ned_m, time_s, cstate)   # (3,) or (N,3)

All horizontal 2-D components are divergence-free (vortex, gyre and jet come from stream functions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray

# Lamb–Oseen: v(r) = G/(2 pi r) (1 - exp(-r^2/rc^2)) peaks at r* = 1.12091 rc (root of
# 1 + 2 x^2 = exp(x^2), x = r/rc), where v = 0.638 G / (2 pi rc).
_LO_XPEAK = 1.1209059099
_LO_VPEAK_FACTOR = (1.0 - math.exp(-(_LO_XPEAK**2))) / _LO_XPEAK


def _points(position_ned_m: ArrayLike) -> tuple[FloatArray, bool]:
    p = np.asarray(position_ned_m, dtype=float)
    single = p.ndim == 1
    p2 = np.atleast_2d(p)
    if p2.shape[-1] != 3:
        raise ConfigError("position_ned_m", f"must have shape (3,) or (N, 3) (got {p.shape})")
    return p2, single


@runtime_checkable
class CurrentComponent(Protocol):
    """One additive part of a current field."""

    def velocity(self, points_ned_m: FloatArray, time_s: float, state: FloatArray | None) -> FloatArray:
        """Velocity (N,3) NED [m/s] at points (N,3)."""
        ...


@dataclass(frozen=True)
class UniformCurrent:
    """The same velocity everywhere (NED, m/s)."""

    velocity_ned_m_s: tuple[float, float, float]

    def __post_init__(self) -> None:
        v = tuple(float(x) for x in self.velocity_ned_m_s)
        if len(v) != 3:
            raise ConfigError(
                "uniform.velocity_ned_m_s", f"must be 3 numbers (got {self.velocity_ned_m_s!r})"
            )
        for name, x in zip("ned", v, strict=True):
            check_range(f"uniform.velocity_ned_m_s.{name}", x, -5.0, 5.0, "m/s")
        object.__setattr__(self, "velocity_ned_m_s", v)

    @cached_property
    def _array(self) -> FloatArray:
        """The velocity as a read-only (3,) array (kept: the dataclass is frozen)."""
        v = np.asarray(self.velocity_ned_m_s)
        v.setflags(write=False)
        return v

    def velocity(self, points_ned_m: FloatArray, time_s: float, state: FloatArray | None) -> FloatArray:
        return np.broadcast_to(self._array, points_ned_m.shape).copy()


@dataclass(frozen=True)
class StratifiedCurrent:
    """Horizontal current that varies with depth only: a profile of (depth, north, east) knots,
    interpolated linearly in depth and held constant above the first and below the last knot."""

    depths_m: tuple[float, ...]
    velocities_ne_m_s: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        d = np.asarray(self.depths_m, dtype=float)
        v = np.asarray(self.velocities_ne_m_s, dtype=float)
        if d.ndim != 1 or d.size < 1 or v.shape != (d.size, 2):
            raise ConfigError(
                "stratified", f"need K depths and K (north, east) velocities (got {d.shape} and {v.shape})"
            )
        if np.any(np.diff(d) <= 0):
            raise ConfigError("stratified.depths_m", f"must be strictly increasing (got {d.tolist()})")
        for k, x in enumerate(v.ravel()):
            check_range(f"stratified.velocities_ne_m_s[{k // 2}]", float(x), -5.0, 5.0, "m/s")
        object.__setattr__(self, "depths_m", tuple(d.tolist()))
        object.__setattr__(self, "velocities_ne_m_s", tuple(map(tuple, v.tolist())))

    def velocity(self, points_ned_m: FloatArray, time_s: float, state: FloatArray | None) -> FloatArray:
        d = np.asarray(self.depths_m)
        v = np.asarray(self.velocities_ne_m_s)
        z = points_ned_m[:, 2]
        out = np.zeros_like(points_ned_m)
        out[:, 0] = np.interp(z, d, v[:, 0])
        out[:, 1] = np.interp(z, d, v[:, 1])
        return out


@dataclass(frozen=True)
class LambOseenVortex:
    """A Lamb–Oseen vortex with a vertical axis at ``centre_ne_m``: tangential speed
    v(r) = Γ / (2π r) · (1 − exp(−r² / r_c²)), peak ``peak_speed_m_s`` at r ≈ 1.121 r_c
    (Lamb, *Hydrodynamics*, 1932; Oseen 1912). ``clockwise`` is seen from above (north towards east,
    the sense of positive yaw)."""

    centre_ne_m: tuple[float, float]
    core_radius_m: float
    peak_speed_m_s: float
    clockwise: bool = True

    def __post_init__(self) -> None:
        check_range("vortex.core_radius_m", self.core_radius_m, 1.0, 1e5, "m")
        check_range("vortex.peak_speed_m_s", self.peak_speed_m_s, 0.0, 5.0, "m/s")
        if len(self.centre_ne_m) != 2:
            raise ConfigError("vortex.centre_ne_m", f"must be (north, east) (got {self.centre_ne_m!r})")
        object.__setattr__(self, "centre_ne_m", (float(self.centre_ne_m[0]), float(self.centre_ne_m[1])))

    @property
    def circulation_m2_s(self) -> float:
        """Γ [m²/s], positive clockwise seen from above."""
        return self._circulation

    @cached_property
    def _circulation(self) -> float:
        g = self.peak_speed_m_s * 2.0 * math.pi * self.core_radius_m / _LO_VPEAK_FACTOR
        return g if self.clockwise else -g

    def tangential_speed_m_s(self, r_m: ArrayLike) -> FloatArray:
        """Signed tangential speed at radius ``r_m`` (positive clockwise seen from above)."""
        r = np.asarray(r_m, dtype=float)
        rc = self.core_radius_m
        safe = np.where(r > 0, r, 1.0)
        v = self.circulation_m2_s / (2.0 * math.pi * safe) * -np.expm1(-((safe / rc) ** 2))
        return np.asarray(np.where(r > 0, v, 0.0))

    def velocity(self, points_ned_m: FloatArray, time_s: float, state: FloatArray | None) -> FloatArray:
        dn = points_ned_m[:, 0] - self.centre_ne_m[0]
        de = points_ned_m[:, 1] - self.centre_ne_m[1]
        r = np.hypot(dn, de)
        vt = self.tangential_speed_m_s(r)
        safe = np.where(r > 0, r, 1.0)
        out = np.zeros_like(points_ned_m)
        out[:, 0] = -vt * de / safe  # clockwise: a point north of the centre moves east
        out[:, 1] = vt * dn / safe
        return out

    def _velocity_at_point(self, north_m: float, east_m: float) -> FloatArray:
        """``velocity`` of one point, (3,): the same operations on the same values. The two
        transcendental functions run as numpy ufuncs on fresh contiguous 1-element arrays, as in
        ``velocity`` (numpy may pick a different implementation for other layouts); the rest is
        IEEE arithmetic (+ - * /, and x * x for numpy's x ** 2), identical on Python floats."""
        dn = north_m - self.centre_ne_m[0]
        de = east_m - self.centre_ne_m[1]
        r = float(np.hypot(np.array([dn]), np.array([de]))[0])
        if r > 0:
            q = r / self.core_radius_m
            em = float(np.expm1(np.array([-(q * q)]))[0])
            vt = self._circulation / (2.0 * math.pi * r) * -em
            safe = r
        else:
            vt = 0.0
            safe = 1.0
        return np.array([-vt * de / safe, vt * dn / safe, 0.0])


@dataclass(frozen=True)
class DoubleGyre:
    """The time-periodic double gyre of Shadden, Lekien & Marsden (Physica D 212, 2005), scaled to
    metres: two counter-rotating gyres in the rectangle east ∈ [e0, e0 + 2L], north ∈ [n0, n0 + L]
    (x = (e − e0)/L, y = (n − n0)/L), stream function ψ = (U L / π) sin(π f(x, t)) sin(π y) with
    f = ε sin(ωt) x² + (1 − 2ε sin(ωt)) x, ω = 2π / period. Peak speed about ``peak_speed_m_s``.
    Outside the rectangle the formula continues periodically."""

    origin_ne_m: tuple[float, float]
    length_scale_m: float
    peak_speed_m_s: float
    epsilon: float = 0.25
    period_s: float = 600.0

    def __post_init__(self) -> None:
        check_range("double_gyre.length_scale_m", self.length_scale_m, 1.0, 1e6, "m")
        check_range("double_gyre.peak_speed_m_s", self.peak_speed_m_s, 0.0, 5.0, "m/s")
        check_range("double_gyre.epsilon", self.epsilon, 0.0, 0.5)
        check_range("double_gyre.period_s", self.period_s, 1.0, 1e7, "s")

    def stream_function(self, points_ned_m: FloatArray, time_s: float) -> FloatArray:
        """ψ [m²/s] with v_north = ∂ψ/∂e and u_east = −∂ψ/∂n."""
        L = self.length_scale_m
        x = (points_ned_m[:, 1] - self.origin_ne_m[1]) / L
        y = (points_ned_m[:, 0] - self.origin_ne_m[0]) / L
        a = self.epsilon * math.sin(2 * math.pi * time_s / self.period_s)
        f = a * x * x + (1 - 2 * a) * x
        return np.asarray(self.peak_speed_m_s * L / math.pi * np.sin(np.pi * f) * np.sin(np.pi * y))

    def velocity(self, points_ned_m: FloatArray, time_s: float, state: FloatArray | None) -> FloatArray:
        L = self.length_scale_m
        x = (points_ned_m[:, 1] - self.origin_ne_m[1]) / L
        y = (points_ned_m[:, 0] - self.origin_ne_m[0]) / L
        a = self.epsilon * math.sin(2 * math.pi * time_s / self.period_s)
        f = a * x * x + (1 - 2 * a) * x
        dfdx = 2 * a * x + (1 - 2 * a)
        u = self.peak_speed_m_s
        out = np.zeros_like(points_ned_m)
        out[:, 1] = -u * np.sin(np.pi * f) * np.cos(np.pi * y)  # east = -dψ/dn
        out[:, 0] = u * np.cos(np.pi * f) * np.sin(np.pi * y) * dfdx  # north = dψ/de
        return out


@dataclass(frozen=True)
class MeanderingJet:
    """Bower's (J. Phys. Oceanogr. 21, 1991) kinematic meandering jet: along-jet coordinate x (axis at
    ``heading_rad`` through ``origin_ne_m``), cross-jet y (to starboard), centre line
    B(x, t) = A cos(k (x − c t)), stream function ψ = U λ tanh((y − B) / (λ √(1 + B′²))), so the
    core speed is ``peak_speed_m_s`` along +x and the half-width is about λ."""

    origin_ne_m: tuple[float, float]
    heading_rad: float
    peak_speed_m_s: float
    half_width_m: float
    meander_amplitude_m: float
    wavelength_m: float
    phase_speed_m_s: float = 0.0

    def __post_init__(self) -> None:
        check_range("jet.peak_speed_m_s", self.peak_speed_m_s, 0.0, 5.0, "m/s")
        check_range("jet.half_width_m", self.half_width_m, 1.0, 1e6, "m")
        check_range("jet.meander_amplitude_m", self.meander_amplitude_m, 0.0, 1e6, "m")
        check_range("jet.wavelength_m", self.wavelength_m, 1.0, 1e7, "m")
        check_range("jet.phase_speed_m_s", self.phase_speed_m_s, -5.0, 5.0, "m/s")

    def _local(self, points_ned_m: FloatArray) -> tuple[FloatArray, FloatArray, float, float]:
        c, s = math.cos(self.heading_rad), math.sin(self.heading_rad)
        dn = points_ned_m[:, 0] - self.origin_ne_m[0]
        de = points_ned_m[:, 1] - self.origin_ne_m[1]
        return dn * c + de * s, -dn * s + de * c, c, s

    def stream_function(self, points_ned_m: FloatArray, time_s: float) -> FloatArray:
        x, y, _, _ = self._local(points_ned_m)
        k = 2 * math.pi / self.wavelength_m
        ph = k * (x - self.phase_speed_m_s * time_s)
        b = self.meander_amplitude_m * np.cos(ph)
        b1 = -self.meander_amplitude_m * k * np.sin(ph)
        lam = self.half_width_m
        return np.asarray(self.peak_speed_m_s * lam * np.tanh((y - b) / (lam * np.sqrt(1 + b1 * b1))))

    def velocity(self, points_ned_m: FloatArray, time_s: float, state: FloatArray | None) -> FloatArray:
        x, y, c, s = self._local(points_ned_m)
        k = 2 * math.pi / self.wavelength_m
        ph = k * (x - self.phase_speed_m_s * time_s)
        amp = self.meander_amplitude_m
        b = amp * np.cos(ph)
        b1 = -amp * k * np.sin(ph)
        b2 = -amp * k * k * np.cos(ph)
        lam = self.half_width_m
        sq = np.sqrt(1 + b1 * b1)
        eta = (y - b) / (lam * sq)
        sech2 = 1.0 / np.cosh(eta) ** 2
        # (x along the jet, y to its starboard) has the handedness of (north, east), so as for
        # (north, east): u_x = dψ/dy, u_y = -dψ/dx.
        dpsi_dy = self.peak_speed_m_s * sech2 / sq
        deta_dx = (-b1 * sq - (y - b) * b1 * b2 / sq) / (lam * sq * sq)
        dpsi_dx = self.peak_speed_m_s * lam * sech2 * deta_dx
        ux = dpsi_dy
        uy = -dpsi_dx
        out = np.zeros_like(points_ned_m)
        out[:, 0] = ux * c - uy * s
        out[:, 1] = ux * s + uy * c
        return out


@dataclass(frozen=True)
class GaussMarkovTurbulence:
    """Spatially uniform first-order Gauss–Markov (Ornstein–Uhlenbeck) velocity per NED axis:
    dv = −v/τ dt + σ √(2/τ) dW, stationary standard deviation ``sigma_ned_m_s``, correlation time
    ``correlation_time_s`` (Fossen 2011, §8.1 models slowly varying currents this way). Advanced
    with the exact discretisation v_{k+1} = e^{−Δt/τ} v_k + σ √(1 − e^{−2Δt/τ}) w_k."""

    sigma_ned_m_s: tuple[float, float, float]
    correlation_time_s: float = 30.0

    def __post_init__(self) -> None:
        sig = tuple(float(x) for x in self.sigma_ned_m_s)
        if len(sig) != 3:
            raise ConfigError("turbulence.sigma_ned_m_s", f"must be 3 numbers (got {self.sigma_ned_m_s!r})")
        for name, x in zip("ned", sig, strict=True):
            check_range(f"turbulence.sigma_ned_m_s.{name}", x, 0.0, 2.0, "m/s")
        check_range("turbulence.correlation_time_s", self.correlation_time_s, 0.01, 1e6, "s")
        object.__setattr__(self, "sigma_ned_m_s", sig)

    def initial(self, rng: np.random.Generator) -> FloatArray:
        """A draw from the stationary distribution."""
        return np.asarray(self.sigma_ned_m_s) * rng.standard_normal(3)

    @cached_property
    def _sigma(self) -> FloatArray:
        """``sigma_ned_m_s`` as a read-only (3,) array (kept: the dataclass is frozen)."""
        s = np.asarray(self.sigma_ned_m_s)
        s.setflags(write=False)
        return s

    def advance(self, v: FloatArray, dt_s: float, rng: np.random.Generator) -> FloatArray:
        a = math.exp(-dt_s / self.correlation_time_s)
        return np.asarray(a * v + self._sigma * math.sqrt(1 - a * a) * rng.standard_normal(3))

    def velocity(self, points_ned_m: FloatArray, time_s: float, state: FloatArray | None) -> FloatArray:
        if state is None:
            raise ConfigError("current_state", "turbulence needs the state from CurrentField.initial_state()")
        return np.broadcast_to(state, points_ned_m.shape).copy()


@dataclass(frozen=True)
class CurrentState:
    """The changing part of a current field: one entry per component (None if deterministic)."""

    components: tuple[FloatArray | None, ...]


@dataclass(frozen=True)
class CurrentField:
    """A current field: the sum of its components (static description)."""

    components: tuple[CurrentComponent, ...] = ()

    def __add__(self, other: CurrentField) -> CurrentField:
        return CurrentField(self.components + other.components)

    @property
    def is_still(self) -> bool:
        return not self.components

    def initial_state(self, rng: np.random.Generator) -> CurrentState:
        return CurrentState(
            tuple(c.initial(rng) if isinstance(c, GaussMarkovTurbulence) else None for c in self.components)
        )

    @cached_property
    def _stochastic(self) -> bool:
        """Whether any component has a changing state (kept: the dataclass is frozen)."""
        return any(isinstance(c, GaussMarkovTurbulence) for c in self.components)

    def advance(self, state: CurrentState, dt_s: float, rng: np.random.Generator) -> CurrentState:
        """Advance the stochastic components by ``dt_s`` seconds (exact Gauss–Markov update).

        A field without stochastic components returns ``state`` itself (nothing in it changes)."""
        if type(dt_s) is not float or not 0.0 <= dt_s < math.inf:
            check_range("dt_s", dt_s, 0.0, None, "s")
        if len(state.components) != len(self.components):
            self._check(state)
        if not self._stochastic:
            return state
        return CurrentState(
            tuple(
                c.advance(s, dt_s, rng) if isinstance(c, GaussMarkovTurbulence) and s is not None else s
                for c, s in zip(self.components, state.components, strict=True)
            )
        )

    def velocity_ned_m_s(
        self, position_ned_m: ArrayLike, time_s: float, state: CurrentState | None = None
    ) -> FloatArray:
        """Water velocity NED [m/s] at ``position_ned_m`` ((3,) -> (3,), (N,3) -> (N,3)).

        A single point given as a float64 (3,) array (the simulator's case) takes a shorter path with
        the same arithmetic, bit for bit: uniform and turbulence components add their vector
        directly, a vortex is evaluated on scalars (``LambOseenVortex._velocity_at_point``), any other
        component on the same (1,3) view as the general path."""
        if (
            type(position_ned_m) is np.ndarray
            and position_ned_m.shape == (3,)
            and position_ned_m.dtype == np.float64
        ):
            return self._velocity_at_point(position_ned_m, time_s, state)
        p, single = _points(position_ned_m)
        if state is None:
            state = CurrentState((None,) * len(self.components))
        self._check(state)
        out = np.zeros_like(p)
        for c, s in zip(self.components, state.components, strict=True):
            out += c.velocity(p, float(time_s), s)
        return out[0] if single else out

    def _velocity_at_point(self, point: FloatArray, time_s: float, state: CurrentState | None) -> FloatArray:
        """:meth:`velocity_ned_m_s` of one float64 (3,) point: the same sum, in the same order, of the
        same component values (0 + v_1 + v_2 + ...), without the general path's reshaping."""
        components = self.components
        if state is None:
            states: tuple[FloatArray | None, ...] = (None,) * len(components)
        else:
            states = state.components
            if len(states) != len(components):
                self._check(state)
        out = np.zeros(3)
        if not components:
            return out
        t = float(time_s)
        p = point[np.newaxis, :]  # what np.atleast_2d gives for a 1-D array
        for c, s in zip(components, states, strict=True):
            if type(c) is UniformCurrent:
                out += c._array
            elif type(c) is LambOseenVortex:
                out += c._velocity_at_point(float(point[0]), float(point[1]))
            elif type(c) is GaussMarkovTurbulence and type(s) is np.ndarray and s.shape == (3,):
                out += s
            else:
                out += c.velocity(p, t, s)[0]
        return out

    def _check(self, state: CurrentState) -> None:
        if len(state.components) != len(self.components):
            raise ConfigError(
                "current_state",
                f"has {len(state.components)} components, the field has {len(self.components)}",
            )
