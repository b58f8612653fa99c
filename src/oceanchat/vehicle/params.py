"""Static description of a torpedo-shaped AUV: :class:`VehicleParams`.

Everything here is a *constant* of the vehicle (SI units, body frame x forward / y starboard / z down,
origin CO at the geometric centre of the hull). The changing state lives in
:class:`oceanchat.vehicle.dynamics.VehicleState`.

The hydrodynamic model is the one of Fossen, *Handbook of Marine Craft Hydrodynamics and Motion
Control*, 2nd ed. (Wiley 2021), §8.4.2 (the REMUS 100 example): a prolate-spheroid rigid body and
added mass (Lamb's k-factors), low-speed linear damping given as time constants / damping ratios,
quadratic hull drag and lift (Beard & McLain wing model on the hull), cross-flow drag by strip theory
(Hoerner), fin lift, and a propeller whose thrust and torque coefficients are linear in the advance
number (Wageningen B-series fit, Allen et al. 2000).

:func:`spheroid_properties` gives the spheroid formulas used by the presets.
:meth:`VehicleParams.packed` flattens everything the JIT kernel needs into one float64 array.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray

GRAVITY_M_S2 = 9.81

# ---- layout of the packed parameter array (read by oceanchat.vehicle._kernels) -----------------
P_MINV = 0  # 36: inverse of M = MRB + MA, row-major
P_MRB = 36  # 36: rigid-body mass matrix about CO, row-major
P_MA = 72  # 6: diagonal added mass
P_D = 78  # 6: diagonal linear damping (before the exp(-k U_r) fade in surge and sway)
P_DFADE = 84  # speed fade k of linear surge/sway damping, 1/(m/s)
P_W = 85  # weight, N
P_B = 86  # buoyancy, N
P_RBG = 87  # 3: CG w.r.t. CO, m
P_RBB = 90  # 3: CB w.r.t. CO, m
P_RHO = 93  # water density, kg/m^3
P_LEN = 94  # length over which the cross-flow strips are integrated, m
P_DIAM = 95  # hull diameter, m
P_S = 96  # hull lift/drag reference area, m^2
P_CD0 = 97  # hull parasitic drag coefficient (on S)
P_CLA = 98  # hull lift-curve slope, 1/rad
P_AR = 99  # hull aspect ratio b^2/S
P_OSWALD = 100  # Oswald efficiency
P_CDCF = 101  # 2-D cross-flow drag coefficient
P_NSTRIP = 102  # number of strips for the cross-flow integral
P_CLR = 103  # rudder lift coefficient (per rad)
P_AR_FIN = 104  # rudder area, m^2
P_XR = 105  # rudder x position, m
P_CLS = 106  # stern-plane lift coefficient (per rad)
P_AS_FIN = 107  # stern-plane area, m^2
P_XS = 108  # stern-plane x position, m
P_FINMAX = 109  # fin angle limit, rad
P_FINRATE = 110  # fin rate limit, rad/s
P_TFIN = 111  # fin time constant, s
P_RPMMAX = 112  # propeller rpm limit
P_RPMRATE = 113  # rpm rate limit, rpm/s
P_TRPM = 114  # propeller time constant, s
P_DPROP = 115  # propeller diameter, m
P_TDED = 116  # thrust deduction t
P_WAKE = 117  # wake fraction w (Va = (1 - w) u_r)
P_KT0 = 118  # KT at J = 0
P_KQ0 = 119  # KQ at J = 0
P_KTJ = 120  # dKT/dJ
P_KQJ = 121  # dKQ/dJ
P_KQSCALE = 122  # scale of the propeller roll torque fed to the hull
P_MUNK = 123  # scale of the added-mass Coriolis terms Fossen sets to zero (0 = Fossen)
P_MAXPITCH = 124  # divergence limit on |pitch|, rad
P_MAXSPEED = 125  # divergence limit on |u|, |v|, |w|, m/s
P_SIZE = 126


def spheroid_properties(length_m: float, diameter_m: float, rho_kg_m3: float) -> dict[str, float]:
    """Mass, principal inertias and Lamb's added-mass factors of a prolate spheroid.

    Semi-axes a = L/2, b = D/2. Mass m = 4/3 pi rho a b^2 (neutrally buoyant), Ix = 2/5 m b^2,
    Iy = Iz = 1/5 m (a^2 + b^2). Lamb's k-factors k1 (axial), k2 (lateral) and k' (rotational) from
    the eccentricity e = sqrt(1 - (b/a)^2) (Fossen 2021, §8.4.2, after Lamb 1932 / Imlay 1961).
    Returns a dict with keys mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, k1, k2, k_prime.
    """
    a = length_m / 2.0
    b = diameter_m / 2.0
    if not b < a:
        raise ConfigError("diameter_m", f"a prolate hull needs diameter < length, got {diameter_m} >= {length_m}")
    mass = 4.0 / 3.0 * math.pi * rho_kg_m3 * a * b * b
    e = math.sqrt(1.0 - (b / a) ** 2)
    log_term = math.log((1.0 + e) / (1.0 - e))
    alpha0 = 2.0 * (1.0 - e * e) / e**3 * (0.5 * log_term - e)
    beta0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e**3) * log_term
    k1 = alpha0 / (2.0 - alpha0)
    k2 = beta0 / (2.0 - beta0)
    k_prime = e**4 * (beta0 - alpha0) / ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (beta0 - alpha0)))
    return {
        "mass_kg": mass,
        "ixx_kg_m2": 0.4 * mass * b * b,
        "iyy_kg_m2": 0.2 * mass * (a * a + b * b),
        "izz_kg_m2": 0.2 * mass * (a * a + b * b),
        "k1": k1,
        "k2": k2,
        "k_prime": k_prime,
    }


def _skew(r: FloatArray) -> FloatArray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True)
class VehicleParams:
    """Constants of one AUV (SI units; body frame; origin CO at the hull centre).

    Geometry and limits
        ``length_m``, ``diameter_m``, ``depth_rating_m``, ``cruise_speed_m_s`` (through water),
        ``max_speed_m_s``, ``cruise_rpm``, ``max_rpm``, ``max_fin_rad`` (|rudder|, |stern| limit).
    Mass properties
        ``mass_kg``, ``buoyancy_kg`` (displaced mass; equal to ``mass_kg`` when neutrally buoyant),
        ``inertia_kg_m2`` (Ix, Iy, Iz about the CG), ``r_bg_m`` / ``r_bb_m`` (CG / CB from CO; the
        metacentric height is ``r_bg_m[2] - r_bb_m[2]``), ``added_mass`` (diagonal of MA in kg and
        kg m^2, i.e. -X_udot, -Y_vdot, -Z_wdot, -K_pdot, -M_qdot, -N_rdot).
    Damping (Fossen 2021 eq. 8.x, low-speed linear damping)
        ``t_surge_s``, ``t_sway_s``, ``t_heave_s``, ``t_yaw_s`` (time constants, D_ii = M_ii / T),
        ``zeta_roll``, ``zeta_pitch`` (damping ratios, D_ii = 2 zeta w_n M_ii), and
        ``linear_damping_fade_s_m``: surge and sway linear damping are multiplied by exp(-k U_r).
    Hull lift and drag
        ``hull_drag_coefficient`` (Cd on the frontal area pi D^2/4), ``lift_area_fraction`` (S = f L D),
        ``oswald_efficiency``, ``crossflow_drag_coefficient`` (2-D Hoerner), ``crossflow_strips``
        and ``crossflow_length_factor``: the strips cover ``factor * L`` centred on the CO. Fossen's
        MSS ``crossFlowDrag`` sums 21 stations from -L/2 to +L/2 spaced L/20, each of width L/20, i.e.
        strips over 1.05 L; the defaults (21, 1.05) reproduce that exactly (the extra 5 % stands for
        the lateral area of fins and tail cone).
    Fins (rudder = vertical fins, stern planes = horizontal fins)
        ``rudder_lift_coefficient``, ``rudder_area_m2``, ``rudder_x_m``, and the same for ``stern_``;
        ``fin_time_constant_s``, ``fin_rate_max_rad_s``.
    Propeller
        ``prop_diameter_m``, ``thrust_deduction``, ``wake_fraction``, ``kt0``, ``kq0`` (at J = 0),
        ``kt_jmax``, ``kq_jmax`` (at J = ``j_max``), ``prop_torque_scale``, ``rpm_time_constant_s``,
        ``rpm_rate_max_rpm_s``.
    ``munk_scale`` scales the added-mass Coriolis terms that Fossen's REMUS model sets to zero
    (0 reproduces Fossen; 1 is the full potential-flow Munk moment, unstable without more damping).
    ``sources`` maps field names to where each value comes from (documentation only).
    """

    name: str
    length_m: float
    diameter_m: float
    mass_kg: float
    buoyancy_kg: float
    inertia_kg_m2: tuple[float, float, float]
    r_bg_m: tuple[float, float, float]
    r_bb_m: tuple[float, float, float]
    added_mass: tuple[float, float, float, float, float, float]
    max_rpm: float
    cruise_rpm: float
    max_fin_rad: float
    depth_rating_m: float
    cruise_speed_m_s: float
    max_speed_m_s: float
    rho_kg_m3: float = 1026.0
    t_surge_s: float = 20.0
    t_sway_s: float = 20.0
    t_heave_s: float = 20.0
    t_yaw_s: float = 1.0
    zeta_roll: float = 0.3
    zeta_pitch: float = 0.8
    linear_damping_fade_s_m: float = 3.0
    hull_drag_coefficient: float = 0.42
    lift_area_fraction: float = 0.7
    oswald_efficiency: float = 0.7
    crossflow_drag_coefficient: float = 1.2
    crossflow_strips: int = 21
    crossflow_length_factor: float = 1.05
    rudder_lift_coefficient: float = 0.5
    rudder_area_m2: float = 0.0133
    rudder_x_m: float = -0.8
    stern_lift_coefficient: float = 0.7
    stern_area_m2: float = 0.0133
    stern_x_m: float = -0.8
    fin_time_constant_s: float = 0.1
    fin_rate_max_rad_s: float = math.radians(60.0)
    prop_diameter_m: float = 0.14
    thrust_deduction: float = 0.1
    wake_fraction: float = 0.056
    kt0: float = 0.4566
    kq0: float = 0.0700
    kt_jmax: float = 0.1798
    kq_jmax: float = 0.0312
    j_max: float = 0.6632
    prop_torque_scale: float = 0.1
    rpm_time_constant_s: float = 1.0
    rpm_rate_max_rpm_s: float = 3000.0
    munk_scale: float = 0.0
    max_pitch_rad: float = math.radians(87.0)
    divergence_speed_m_s: float = 20.0
    sources: dict[str, str] = field(default_factory=dict, compare=False, hash=False, repr=False)

    def __post_init__(self) -> None:
        check_range("length_m", self.length_m, 0.1, 20.0, "m")
        check_range("diameter_m", self.diameter_m, 0.01, self.length_m, "m")
        check_range("mass_kg", self.mass_kg, 0.1, 1e5, "kg")
        check_range("buoyancy_kg", self.buoyancy_kg, 0.1, 1e5, "kg")
        check_range("max_rpm", self.max_rpm, 1.0, 1e5, "rpm")
        check_range("cruise_rpm", self.cruise_rpm, 0.0, self.max_rpm, "rpm")
        check_range("max_fin_rad", self.max_fin_rad, 1e-3, math.radians(45.0), "rad")
        check_range("depth_rating_m", self.depth_rating_m, 0.0, 11000.0, "m")
        check_range("cruise_speed_m_s", self.cruise_speed_m_s, 0.0, self.max_speed_m_s, "m/s")
        check_range("max_speed_m_s", self.max_speed_m_s, 0.0, self.divergence_speed_m_s, "m/s")
        check_range("rho_kg_m3", self.rho_kg_m3, 900.0, 1100.0, "kg/m^3")
        for name in ("t_surge_s", "t_sway_s", "t_heave_s", "t_yaw_s", "fin_time_constant_s",
                     "rpm_time_constant_s"):
            check_range(name, getattr(self, name), 1e-3, 1e4, "s")
        for name in ("zeta_roll", "zeta_pitch"):
            check_range(name, getattr(self, name), 0.0, 10.0)
        check_range("crossflow_strips", self.crossflow_strips, 1, 1000)
        check_range("crossflow_length_factor", self.crossflow_length_factor, 0.5, 1.5)
        check_range("prop_diameter_m", self.prop_diameter_m, 0.01, self.length_m, "m")
        check_range("j_max", self.j_max, 1e-3, 5.0)
        check_range("fin_rate_max_rad_s", self.fin_rate_max_rad_s, 1e-3, 100.0, "rad/s")
        check_range("rpm_rate_max_rpm_s", self.rpm_rate_max_rpm_s, 1.0, 1e6, "rpm/s")
        if len(self.inertia_kg_m2) != 3 or len(self.r_bg_m) != 3 or len(self.r_bb_m) != 3:
            raise ConfigError("inertia_kg_m2/r_bg_m/r_bb_m", "must have 3 components each")
        if len(self.added_mass) != 6:
            raise ConfigError("added_mass", "must have 6 components (surge, sway, heave, roll, pitch, yaw)")
        if self.metacentric_height_m <= 0.0:
            raise ConfigError(
                "r_bg_m", f"the CG must be below the CB (r_bg_z - r_bb_z > 0), got {self.metacentric_height_m:g} m"
            )

    # ---- derived quantities -------------------------------------------------------------------
    @property
    def hull_radius_m(self) -> float:
        """Radius of the cylindrical hull (m), for collision checks."""
        return self.diameter_m / 2.0

    @property
    def max_fin_deg(self) -> float:
        """Fin limit in degrees, rounded to 1e-9 deg so that e.g. 15 deg round-trips exactly."""
        return round(math.degrees(self.max_fin_rad), 9)

    @property
    def weight_n(self) -> float:
        return self.mass_kg * GRAVITY_M_S2

    @property
    def buoyancy_n(self) -> float:
        return self.buoyancy_kg * GRAVITY_M_S2

    @property
    def metacentric_height_m(self) -> float:
        """Vertical distance CB above CG (m); positive means statically stable in roll and pitch."""
        return float(self.r_bg_m[2] - self.r_bb_m[2])

    def rigid_body_mass_matrix(self) -> FloatArray:
        """MRB about the CO: [[m I, -m S(r_g)], [m S(r_g), I_g - m S(r_g)^2]] (Fossen 2021, eq. 3.44).

        A new array each call (the matrix is computed once per parameter object)."""
        return self._rigid_body_mass_matrix.copy()

    def mass_matrix(self) -> FloatArray:
        """M = MRB + MA (6x6, CO). A new array each call (computed once per parameter object)."""
        return self._mass_matrix.copy()

    def linear_damping(self) -> FloatArray:
        """Diagonal of the low-speed linear damping D (N s/m, N m s/rad), before the speed fade.

        Surge, sway, heave and yaw from time constants (D_ii = M_ii / T_i); roll and pitch from damping
        ratios and the natural frequencies w_n = sqrt(W GM / M_ii) (Fossen 2021, §8.4.2). A new array
        each call (computed once per parameter object).
        """
        return self._linear_damping.copy()

    # The fields are frozen, so what depends only on them is computed on first use and kept (in the
    # instance __dict__, outside the dataclass fields: equality, hashing and repr do not see it).
    @cached_property
    def _rigid_body_mass_matrix(self) -> FloatArray:
        m = self.mass_kg
        s = _skew(np.asarray(self.r_bg_m, dtype=float))
        mrb = np.zeros((6, 6))
        mrb[:3, :3] = m * np.eye(3)
        mrb[:3, 3:] = -m * s
        mrb[3:, :3] = m * s
        mrb[3:, 3:] = np.diag(self.inertia_kg_m2) - m * s @ s
        mrb.setflags(write=False)
        return mrb

    @cached_property
    def _mass_matrix(self) -> FloatArray:
        m = self._rigid_body_mass_matrix + np.diag(self.added_mass)
        m.setflags(write=False)
        return m

    @cached_property
    def _linear_damping(self) -> FloatArray:
        m = self._mass_matrix
        gm_w = self.weight_n * self.metacentric_height_m
        w_roll = math.sqrt(gm_w / m[3, 3])
        w_pitch = math.sqrt(gm_w / m[4, 4])
        d = np.array(
            [
                m[0, 0] / self.t_surge_s,
                m[1, 1] / self.t_sway_s,
                m[2, 2] / self.t_heave_s,
                m[3, 3] * 2.0 * self.zeta_roll * w_roll,
                m[4, 4] * 2.0 * self.zeta_pitch * w_pitch,
                m[5, 5] / self.t_yaw_s,
            ]
        )
        d.setflags(write=False)
        return d

    @cached_property
    def _surge_damping_n_s_m(self) -> float:
        """D_11 (the surge entry of :meth:`linear_damping`) as a Python float."""
        return float(self._linear_damping[0])

    @property
    def lift_area_m2(self) -> float:
        """Hull reference area S = f L D used by the lift/drag model (m^2)."""
        return self.lift_area_fraction * self.length_m * self.diameter_m

    def packed(self) -> FloatArray:
        """All constants the JIT kernel needs, as one read-only float64 array (layout ``P_*``)."""
        p = np.zeros(P_SIZE)
        m = self.mass_matrix()
        p[P_MINV : P_MINV + 36] = np.linalg.inv(m).ravel()
        p[P_MRB : P_MRB + 36] = self.rigid_body_mass_matrix().ravel()
        p[P_MA : P_MA + 6] = self.added_mass
        p[P_D : P_D + 6] = self.linear_damping()
        p[P_DFADE] = self.linear_damping_fade_s_m
        p[P_W] = self.weight_n
        p[P_B] = self.buoyancy_n
        p[P_RBG : P_RBG + 3] = self.r_bg_m
        p[P_RBB : P_RBB + 3] = self.r_bb_m
        p[P_RHO] = self.rho_kg_m3
        p[P_LEN] = self.length_m * self.crossflow_length_factor
        p[P_DIAM] = self.diameter_m
        s = self.lift_area_m2
        p[P_S] = s
        b = self.diameter_m / 2.0
        # F_drag = 1/2 rho Cd (pi b^2) U^2 = 1/2 rho CD0 S U^2  (Fossen 2021, §8.4.2)
        p[P_CD0] = self.hull_drag_coefficient * math.pi * b * b / s
        aspect = self.diameter_m**2 / s
        p[P_AR] = aspect
        # lift-curve slope of a low-aspect-ratio wing (Beard & McLain 2012, eq. 4.x)
        p[P_CLA] = math.pi * aspect / (1.0 + math.sqrt(1.0 + (aspect / 2.0) ** 2))
        p[P_OSWALD] = self.oswald_efficiency
        p[P_CDCF] = self.crossflow_drag_coefficient
        p[P_NSTRIP] = float(self.crossflow_strips)
        p[P_CLR] = self.rudder_lift_coefficient
        p[P_AR_FIN] = self.rudder_area_m2
        p[P_XR] = self.rudder_x_m
        p[P_CLS] = self.stern_lift_coefficient
        p[P_AS_FIN] = self.stern_area_m2
        p[P_XS] = self.stern_x_m
        p[P_FINMAX] = self.max_fin_rad
        p[P_FINRATE] = self.fin_rate_max_rad_s
        p[P_TFIN] = self.fin_time_constant_s
        p[P_RPMMAX] = self.max_rpm
        p[P_RPMRATE] = self.rpm_rate_max_rpm_s
        p[P_TRPM] = self.rpm_time_constant_s
        p[P_DPROP] = self.prop_diameter_m
        p[P_TDED] = self.thrust_deduction
        p[P_WAKE] = self.wake_fraction
        p[P_KT0] = self.kt0
        p[P_KQ0] = self.kq0
        p[P_KTJ] = (self.kt_jmax - self.kt0) / self.j_max
        p[P_KQJ] = (self.kq_jmax - self.kq0) / self.j_max
        p[P_KQSCALE] = self.prop_torque_scale
        p[P_MUNK] = self.munk_scale
        p[P_MAXPITCH] = self.max_pitch_rad
        p[P_MAXSPEED] = self.divergence_speed_m_s
        p.setflags(write=False)
        return p

    # ---- steady straight-line surge (analytic, used by the speed autopilot) -------------------
    def _surge_force_n(self, u_m_s: float, rpm: float) -> float:
        """Net surge force (N) at steady straight motion u through still water, propeller at ``rpm``."""
        rho = self.rho_kg_m3
        n = rpm / 60.0
        dp = self.prop_diameter_m
        va = (1.0 - self.wake_fraction) * u_m_s
        ktj = (self.kt_jmax - self.kt0) / self.j_max
        if n > 0:
            thrust = rho * dp**4 * (self.kt0 * n * n + ktj * (va / dp) * n)
        else:
            thrust = rho * dp**4 * self.kt0 * abs(n) * n
        s = self.lift_area_m2
        b = self.diameter_m / 2.0
        cd0 = self.hull_drag_coefficient * math.pi * b * b / s
        drag = 0.5 * rho * u_m_s * abs(u_m_s) * s * cd0
        d_lin = self._surge_damping_n_s_m * math.exp(-self.linear_damping_fade_s_m * abs(u_m_s)) * u_m_s
        return (1.0 - self.thrust_deduction) * thrust - drag - d_lin

    def steady_surge_m_s(self, rpm: float) -> float:
        """Steady straight-line speed through still water (m/s) at ``rpm`` (bisection on the surge
        equilibrium of the model: thrust (1 - t) T(n, u) = hull drag + linear damping)."""
        rpm = check_range("rpm", rpm, 0.0, self.max_rpm, "rpm")
        if rpm == 0.0:
            return 0.0
        lo, hi = 0.0, self.divergence_speed_m_s
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            if self._surge_force_n(mid, rpm) > 0.0:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def rpm_for_speed(self, speed_m_s: float) -> float:
        """Propeller rpm giving a steady straight-line speed through water of ``speed_m_s`` (clipped
        to [0, max_rpm]); inverse of :meth:`steady_surge_m_s`."""
        speed = check_range("speed_m_s", speed_m_s, 0.0, self.divergence_speed_m_s, "m/s")
        if speed == 0.0:
            return 0.0
        lo, hi = 0.0, self.max_rpm
        if self._surge_force_n(speed, hi) <= 0.0:
            return self.max_rpm
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            if self._surge_force_n(speed, mid) > 0.0:
                hi = mid
            else:
                lo = mid
        return 0.5 * (lo + hi)
