"""Navigation with EcoMapper-class sensor errors: dead reckoning drifts as the error models say, GPS
fixes calibrate it, and aided navigation (surfacing for fixes) lands closer than dead reckoning alone."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError
from oceanchat.executive.navigation import (
    FLOOR_DRIFT_FRACTION,
    DeadReckoning,
    NavDatasheet,
)
from oceanchat.perception.current import CurrentEstimate
from oceanchat.sensors.config import parse_suite_config
from oceanchat.sim.simulator import Simulator
from oceanchat.vehicle import AutopilotSetpoint
from oceanchat.world.scenario import get_scenario, parse_scenario

OPEN_WATER = {
    "id": "straight-leg-v0", "mission": "a straight leg",
    "world": {"kind": "open_water", "seabed_depth_m": 40.0, "extent_north_m": 1600.0, "extent_east_m": 1600.0,
              "resolution_m": 8.0, "operating_depth_m": 10.0},
    "vehicle": {"start": [-700.0, 0.0, 10.0], "heading": 0.0},
}


def _leg(compass: dict, dvl: dict, seconds: float = 700.0, seed: int = 0, heading_rad: float = 0.0,
         datasheet: NavDatasheet | None = None):
    """Fly a straight leg on a constant compass heading; returns (dead reckoning, true start, true end)."""
    sensors = {"compass": {"type": "CompassSensor", **compass}, "dvl": {"type": "DVLSensor", **dvl},
               "depth": {"type": "DepthSensor"}}
    sim = Simulator(parse_scenario(dict(OPEN_WATER), "straight-leg"), seed, sensors=sensors)
    start = sim.vehicle.eta[:3].copy()
    nav = DeadReckoning(start, heading_rad, calibrate=True, min_baseline_m=100.0, datasheet=datasheet)
    current = CurrentEstimate()
    nav.update(sim.observation, current)
    while sim.time_s < seconds:
        r = sim.step(AutopilotSetpoint(heading_rad=heading_rad, depth_m=10.0, speed_m_s=1.5))
        nav.update(r.observation, current)
    return nav, start, sim.vehicle.eta[:3].copy(), sim


def test_dead_reckoning_drift_over_a_straight_km_falls_in_the_band():
    # a fixed 1.5 deg compass bias turns the track by 1.5 deg: sin(1.5 deg) = 2.6 % of the distance
    nav, start, end, _ = _leg({"bias_deg": 1.5}, {"scale_factor_error": 0.003})
    flown = float(np.hypot(*(end - start)[:2]))
    assert flown > 950.0
    err = float(np.hypot(*(nav.position_ned_m - end)[:2]))
    expected = flown * math.hypot(math.sin(math.radians(1.5)), 0.003)
    assert err == pytest.approx(expected, rel=0.15)
    assert 0.005 < err / flown < 0.03  # the 0.5-3 % of unaided EcoMapper-class vehicles
    # the vehicle truly flew the compass heading minus the bias (its autopilot steers on the compass)
    course = math.degrees(math.atan2(end[1] - start[1], end[0] - start[0]))
    assert course == pytest.approx(-1.5, abs=0.2)


def test_ideal_sensors_drift_far_less():
    nav, start, end, _ = _leg({}, {})
    flown = float(np.hypot(*(end - start)[:2]))
    assert float(np.hypot(*(nav.position_ned_m - end)[:2])) / flown < 0.002


def test_scale_factor_and_heading_error_are_recovered_from_a_leg_between_fixes():
    nav, start, end, _ = _leg({"bias_deg": 2.0, "sigma_deg": 0.5}, {"scale_factor_error": 0.01}, seconds=500.0)
    raw_ratio = nav.distance_m / float(np.hypot(*(end - start)[:2]))
    assert raw_ratio == pytest.approx(1.01, abs=0.002)  # the DVL reads 1 % long
    nav.reset_to_fix(end)  # a fix at the end of the leg (the launch position was the first)
    assert nav.calibrations == 1
    assert math.degrees(nav.heading_correction_rad) == pytest.approx(-2.0, abs=0.1)
    assert nav.speed_scale == pytest.approx(1 / 1.01, abs=0.001)


def test_datasheet_drift_fraction():
    ideal = parse_suite_config(None)
    assert NavDatasheet.from_specs(ideal).drift_fraction == FLOOR_DRIFT_FRACTION
    nav_suite = parse_suite_config(get_scenario("canyon-nav-v0").sensors)
    sheet = NavDatasheet.from_specs(nav_suite)
    # compass 1.0 / 1.0 / 0.5 deg root-sum-square = 1.5 deg; DVL 0.3 % + 0.002 m/s at 1.5 m/s
    assert math.degrees(sheet.heading_sigma_rad) == pytest.approx(1.5)
    assert sheet.drift_fraction == pytest.approx(math.hypot(math.sin(math.radians(1.5)), 0.003 + 0.002 / 1.5))


def _short_canyon_with_nav_errors():
    """canyon-short-v0 with canyon-nav-v0's sensors, the compass bias fixed at 2 deg (3.5 % of drift)."""
    spec = get_scenario("canyon-short-v0")
    sensors = {k: dict(v) for k, v in (get_scenario("canyon-nav-v0").sensors or {}).items()}
    sensors["compass"] = {**sensors["compass"], "bias_deg": 2.0, "bias_sigma_deg": 0.0}
    return spec.model_copy(update={"id": "canyon-short-nav-v0", "sensors": sensors})


@pytest.mark.slow
def test_aided_navigation_beats_dead_reckoning_on_a_seeded_run():
    from oceanchat.harness.mission import MissionConfig, run_mission

    scen = _short_canyon_with_nav_errors()
    dr = run_mission(MissionConfig(scenario=scen, seed=2, navigation="dead-reckoning")).summary
    aided = run_mission(MissionConfig(scenario=scen, seed=2, navigation="auto")).summary
    assert dr["navigation_mode"] == "dead-reckoning" and dr["navigation_fixes"] == 0
    assert aided["navigation"] == "auto" and aided["navigation_mode"] == "aided" and aided["navigation_fixes"] >= 1
    assert aided["navigation_error_m"] < 0.5 * dr["navigation_error_m"]
    assert aided["collisions"] == 0


def test_v0_scenarios_stay_on_dead_reckoning():
    from oceanchat.harness.mission import Mission, MissionConfig

    m = Mission(MissionConfig(scenario="canyon-short-v0", seed=0))
    m.interpret()
    m.begin()
    assert m.navigation_mode == "dead-reckoning" and not m.ctx.aided_navigation


def test_bad_navigation_mode_is_refused():
    from oceanchat.harness.mission import MissionConfig

    with pytest.raises(ConfigError) as exc:
        MissionConfig(navigation="magic")
    assert exc.value.field == "navigation"
    r = subprocess.run([sys.executable, "-m", "oceanchat", "pilot", "--navigation", "magic"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "--navigation" in r.stderr and "dead-reckoning" in r.stderr and "Traceback" not in r.stderr


def _legs(compass: dict, headings_deg: list[float], seconds_per_leg: float, *, seed: int = 0, tilt: bool = False,
          datasheet: NavDatasheet | None = None):
    """Fly straight legs on the given compass headings, with a (true, noise-free) fix at the end of each:
    returns the dead reckoning and the simulator."""
    sensors = {"compass": {"type": "CompassSensor", "sigma_deg": 0.5, **compass}, "dvl": {"type": "DVLSensor"},
               "depth": {"type": "DepthSensor"}, "imu": {"type": "IMUSensor"}}
    scen = dict(OPEN_WATER, vehicle={"start": [0.0, 0.0, 10.0], "heading": 0.0})
    sim = Simulator(parse_scenario(scen, "legs"), seed, sensors=sensors)
    nav = DeadReckoning(sim.vehicle.eta[:3].copy(), 0.0, calibrate=True, min_baseline_m=100.0, datasheet=datasheet,
                        tilt=tilt)
    nav.update(sim.observation)
    for h in headings_deg:
        end_s = sim.time_s + seconds_per_leg
        while sim.time_s < end_s:
            r = sim.step(AutopilotSetpoint(heading_rad=math.radians(h), depth_m=10.0, speed_m_s=1.5))
            nav.update(r.observation)
        nav.reset_to_fix(sim.vehicle.eta[:3].copy())
    return nav, sim


def test_a_heading_dependent_deviation_is_learnt_from_legs_on_several_headings():
    # bias 1.5 deg, a 2 deg one-cycle and a 1 deg two-cycle deviation: the error swings from about -1 to
    # +4 deg with the heading, so no single correction fits every heading
    nav, sim = _legs({"bias_deg": 1.5, "deviation_deg": 2.0, "quadrantal_deviation_deg": 1.0},
                     [0.0, 90.0, 180.0, 270.0, 45.0, 225.0], 150.0)
    assert nav.calibrations == 6
    worst = 0.0
    for h in range(0, 360, 30):
        true = sim.sensors.heading_error_rad(math.radians(h))
        compass = math.radians(h) + true
        worst = max(worst, abs(math.degrees(nav.compass_error_rad(compass) - true)))
    assert worst < 0.6, worst
    swing = [math.degrees(sim.sensors.heading_error_rad(math.radians(h))) for h in range(0, 360, 30)]
    assert max(swing) - min(swing) > 3.0  # the test means something: a constant would be 1.5+ deg off


def test_one_leg_is_not_taken_for_every_heading_when_the_datasheet_names_a_deviation():
    # the datasheet of an EcoMapper-class compass: a leg due north says little of the error flying south
    specs = parse_suite_config({"compass": {"type": "CompassSensor", "bias_sigma_deg": 1.0, "deviation_deg": 1.0,
                                            "quadrantal_deviation_deg": 0.5}})
    sheet = NavDatasheet.from_specs(specs)
    assert sheet.modelled and math.degrees(sheet.deviation1_rad) == pytest.approx(1.0)
    nav, sim = _legs({"bias_deg": 0.0, "deviation_deg": 2.0}, [0.0], 400.0, datasheet=sheet)
    north = sim.sensors.heading_error_rad(0.0)
    assert math.degrees(nav.compass_error_rad(north)) == pytest.approx(math.degrees(north), abs=0.5)
    # flying south the one-cycle term has the opposite sign: the fit does not carry north's error over whole
    assert abs(nav.compass_error_rad(math.pi) - north) > 0.5 * abs(north)


def test_tilt_levels_the_dvl_velocity_on_a_climb():
    """A vehicle diving 40 m over a leg pitches nose down; the DVL's body-axis speed then overstates the
    horizontal speed by 1/cos(pitch). Levelled by the IMU's pitch, the dead reckoning keeps the distance."""
    sensors = {"compass": {"type": "CompassSensor", "sigma_deg": 0.0}, "dvl": {"type": "DVLSensor"},
               "depth": {"type": "DepthSensor"}, "imu": {"type": "IMUSensor"}}
    errors = {}
    for tilt in (False, True):
        sim = Simulator(parse_scenario(dict(OPEN_WATER), "dive-leg"), 0, sensors=sensors)
        start = sim.vehicle.eta[:3].copy()
        nav = DeadReckoning(start, 0.0, tilt=tilt)
        nav.update(sim.observation)
        pitches = []
        while sim.time_s < 120.0:
            r = sim.step(AutopilotSetpoint(heading_rad=0.0, depth_m=35.0, speed_m_s=1.5))
            nav.update(r.observation)
            pitches.append(abs(nav.pitch_rad))
        end = sim.vehicle.eta[:3]
        flown = float(np.hypot(*(end - start)[:2]))
        errors[tilt] = float(np.hypot(*(nav.position_ned_m - end)[:2])) / flown
        if tilt:
            assert math.degrees(max(pitches)) > 8.0  # it did pitch
    assert errors[True] < 0.3 * errors[False], errors
    assert errors[True] < 0.004, errors


def test_the_bound_follows_the_measured_drift_on_legs_that_go_back_and_forth():
    """A survey's lanes go back and forth: the legs between its fixes span little net distance. The bound's
    rate still follows what those legs measured (it had stayed at the datasheet's 2.7 % for a whole
    reef-nav-v0 survey, a fix every 330 m of lane, until the mission ran out of time)."""
    sheet = NavDatasheet.from_specs(parse_suite_config(get_scenario("reef-nav-v0").sensors))
    nav, _ = _legs({"bias_deg": 0.5}, [0.0, 180.0, 0.0, 180.0], 60.0, datasheet=sheet)
    assert nav.calibrations == 0  # no leg spans the 100 m baseline
    assert nav.absolute_drift_fraction < 0.5 * sheet.drift_fraction
