"""Vehicle presets: ``remus100`` and ``ecomapper``.

remus100 — Fossen (2021), *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed.,
§8.4.2 (the REMUS 100 example), propeller data from Allen, Vorus & Prestero (2000).

================================  ============  =====================================================
parameter                         value         source
================================  ============  =====================================================
length, diameter                  1.6 m, 0.19 m Fossen 2021 (REMUS 100)
mass, inertia                     31.0 kg       prolate spheroid, rho = 1026 (Fossen 2021)
CG below CO (z_g), CB             0.02 m, 0     Fossen 2021
added mass                        Lamb k-factors spheroid; roll 0.3 Ix (Fossen 2021)
damping T_surge/T_sway/T_heave    20 s          Fossen 2021
T_yaw                             1 s           Fossen 2021 (Python Vehicle Simulator value)
zeta_roll, zeta_pitch             0.3, 0.8      Fossen 2021
linear-damping fade               exp(-3 U_r)   Fossen 2021 (surge, sway)
hull Cd (frontal)                 0.42          Allen et al. 2000
lift area S                       0.7 L D       Fossen 2021
cross-flow Cd (2-D)               1.2           Hoerner, circular section (Fossen's curve: 1.198)
cross-flow strips                 21 x L/20     Fossen 2021 MSS crossFlowDrag (stations -L/2..L/2)
fins: area, CL, x                 2 x 0.00665   Fossen 2021; CL_r 0.5, CL_s 0.7, x = -L/2
fin limit, time constant          15 deg, 0.1 s Fossen 2021
fin rate limit                    60 deg/s      ASSUMED (typical small-AUV servo; not in Fossen)
max rpm, rpm time constant        1525, 1 s     Fossen 2021
rpm rate limit                    3000 rpm/s    ASSUMED (inactive for T_n = 1 s steps)
propeller D, t, w                 0.14 m, 0.1,  Allen et al. 2000 (5.5 in, 3 blades, BAR 0.718)
                                  0.056
KT/KQ at J=0 and J=0.6632         .4566/.0700,  Wageningen B3 fit used by Fossen
                                  .1798/.0312
roll torque scale                 0.1           Fossen 2021 (scaled to match experiments)
cruise 1.5 m/s at 896 rpm         -             REMUS 100 typical speed; rpm from the model's map
================================  ============  =====================================================

Differences from Fossen's code, on purpose: the advance speed uses the relative surge u_r (Fossen
uses the ground speed U; equal in still water and a straight run). Nothing was retuned: the model
reproduces the published steady speeds (1.34 m/s at 800 rpm, 2.55 m/s at 1525 rpm) and the ~41 m
turning circle (15 deg rudder, 1000 rpm) within 3 % (tests/vehicle/test_remus100.py). Note that the
turning circle depends on the cross-flow strip layout: a midpoint rule over exactly L (20 strips)
gives 37.9 m instead of 40.6 m, because Fossen's 21 stations of width L/20 integrate over 1.05 L
(+15 % on the r|r| yaw damping); we keep Fossen's layout (``crossflow_length_factor = 1.05``).

ecomapper — YSI EcoMapper on the OceanServer Iver2 hull. Its model was identified by Wang, Zhang and
Schaefer, "Dynamic modeling of an autonomous underwater vehicle", J. Marine Science and Technology
20 (2015) 199-212 (CFD, strip theory and open-water tests). That paper's coefficient tables are NOT
reproduced here (we could not check them); the preset follows the paper's *structure* (slender
cylinder, 2 horizontal + 2 vertical fins, two-blade propeller) with Fossen's REMUS procedure scaled
to the EcoMapper geometry, and a propeller tuned to the datasheet speeds.

================================  ============  =====================================================
parameter                         value         source
================================  ============  =====================================================
length, diameter                  1.5 m,0.147 m datasheet (YSI EcoMapper / Iver2)
depth rating                      100 m         datasheet
cruise / max speed                1.3 / 2.0 m/s datasheet (2.5 kn cruise, ~4 kn max)
mass                              ~21 kg        ASSUMED neutrally buoyant: displaced volume of the
                                                1.5 x 0.147 m cylinder x prismatic coeff. 0.8
inertia, added mass               spheroid      scaled from REMUS (spheroid formulas, Lamb k-factors)
z_g                               0.015 m       scaled from REMUS (0.02 m x D ratio)
damping time constants/ratios     as REMUS      scaled from REMUS (time constants scale-free)
hull Cd, S, cross-flow Cd         as REMUS      scaled from REMUS (same hull shape)
fin area                          2 x 0.0050 m2 ASSUMED: REMUS fin area x (D ratio)^2 x 1.25 (Iver2
                                                fins are relatively larger than REMUS's)
fin CL, x, limit, servo           as REMUS      scaled from REMUS (x = -L/2, 15 deg, 0.1 s)
propeller diameter                0.11 m        scaled from REMUS (0.14 m x D ratio)
KT/KQ curve                       as REMUS      scaled from REMUS (two-blade prop is not B3: the
                                                open-water curve of the paper would replace it)
max rpm                           1545          TUNED: steady 2.0 m/s at max rpm
cruise rpm                        1005          TUNED: steady 1.3 m/s (tests check within 3 %)
================================  ============  =====================================================
"""

from __future__ import annotations

import math

from oceanchat.core.errors import ConfigError
from oceanchat.vehicle.params import VehicleParams, spheroid_properties

RHO_SEAWATER_KG_M3 = 1026.0


def _remus100() -> VehicleParams:
    length, diam = 1.6, 0.19
    sp = spheroid_properties(length, diam, RHO_SEAWATER_KG_M3)
    m = sp["mass_kg"]
    iy = sp["iyy_kg_m2"]
    fin_area = 0.00665
    return VehicleParams(
        name="remus100",
        length_m=length,
        diameter_m=diam,
        mass_kg=m,
        buoyancy_kg=m,
        inertia_kg_m2=(sp["ixx_kg_m2"], sp["iyy_kg_m2"], sp["izz_kg_m2"]),
        r_bg_m=(0.0, 0.0, 0.02),
        r_bb_m=(0.0, 0.0, 0.0),
        added_mass=(m * sp["k1"], m * sp["k2"], m * sp["k2"], 0.3 * sp["ixx_kg_m2"],
                    sp["k_prime"] * iy, sp["k_prime"] * iy),
        max_rpm=1525.0,
        cruise_rpm=896.0,
        max_fin_rad=math.radians(15.0),
        depth_rating_m=100.0,
        cruise_speed_m_s=1.5,
        max_speed_m_s=2.6,
        rho_kg_m3=RHO_SEAWATER_KG_M3,
        rudder_area_m2=2 * fin_area,
        rudder_x_m=-length / 2,
        stern_area_m2=2 * fin_area,
        stern_x_m=-length / 2,
        prop_diameter_m=0.14,
        sources={"all": "Fossen 2021 §8.4.2; Allen et al. 2000 (see vehicle/presets.py table)"},
    )


def _ecomapper() -> VehicleParams:
    length, diam = 1.5, 0.147
    ratio = diam / 0.19
    sp = spheroid_properties(length, diam, RHO_SEAWATER_KG_M3)
    cylinder_volume = math.pi * (diam / 2) ** 2 * length
    m = 0.8 * cylinder_volume * RHO_SEAWATER_KG_M3
    scale = m / sp["mass_kg"]  # spheroid inertias scaled to the assumed mass
    ix, iy = sp["ixx_kg_m2"] * scale, sp["iyy_kg_m2"] * scale
    fin_area = 0.00665 * ratio**2 * 1.25
    return VehicleParams(
        name="ecomapper",
        length_m=length,
        diameter_m=diam,
        mass_kg=m,
        buoyancy_kg=m,
        inertia_kg_m2=(ix, iy, iy),
        r_bg_m=(0.0, 0.0, 0.02 * ratio),
        r_bb_m=(0.0, 0.0, 0.0),
        added_mass=(m * sp["k1"], m * sp["k2"], m * sp["k2"], 0.3 * ix, sp["k_prime"] * iy, sp["k_prime"] * iy),
        max_rpm=1545.0,
        cruise_rpm=1005.0,
        max_fin_rad=math.radians(15.0),
        depth_rating_m=100.0,
        cruise_speed_m_s=1.3,
        max_speed_m_s=2.0,
        rho_kg_m3=RHO_SEAWATER_KG_M3,
        rudder_area_m2=2 * fin_area,
        rudder_x_m=-length / 2,
        stern_area_m2=2 * fin_area,
        stern_x_m=-length / 2,
        prop_diameter_m=0.14 * ratio,
        sources={
            "geometry": "YSI EcoMapper / Iver2 datasheet",
            "model": "Fossen 2021 REMUS procedure scaled; Wang, Zhang & Schaefer 2015 for structure",
        },
    )


_PRESETS = {"remus100": _remus100, "ecomapper": _ecomapper}


def list_presets() -> list[str]:
    """Names of the built-in vehicle presets, sorted."""
    return sorted(_PRESETS)


def load_preset(name: str) -> VehicleParams:
    """The :class:`VehicleParams` of a built-in preset; unknown names raise ConfigError listing the known ones."""
    key = str(name).strip().lower()
    try:
        factory = _PRESETS[key]
    except KeyError:
        raise ConfigError("preset", f"unknown vehicle preset {name!r}; known presets: {', '.join(list_presets())}") from None
    return factory()
