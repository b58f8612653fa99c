"""A literal run forward over a seabed rising faster than the vehicle can climb flying on stops and climbs in place
(``GoalPilot._climb_over_rise``), and the pilot's own dive back to the cruise depth ends at the terrain floor.

On juan-de-fuca-v0 the banks rise at up to 0.9 m per m: "head 300 m east" had run into one at its operating depth
and been aborted by the safety envelope (min_altitude) with 2 m of water under it."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.executive.pilots.manoeuvres import LEVEL_TOLERANCE_M, RISE_WINDOW_M, SeabedRise
from oceanchat.harness.mission import MissionConfig, run_mission


def _ctx(s_m: float, depth_m: float, altitude_m: float, operating_depth_m: float) -> SimpleNamespace:
    nav = SimpleNamespace(distance_m=s_m, position_ned_m=np.array([0.0, 0.0, depth_m]), altitude_m=altitude_m)
    return SimpleNamespace(nav=nav, operating_depth_m=operating_depth_m)


@settings(max_examples=60, deadline=None)
@given(slope=st.floats(-1.0, 1.0), seabed0=st.floats(20.0, 200.0), depth=st.floats(5.0, 15.0))
def test_the_rise_is_the_seabeds_slope_per_metre_flown(slope: float, seabed0: float, depth: float) -> None:
    rise = SeabedRise()
    for s in np.arange(0.0, 30.0, 0.5):
        rise.note(_ctx(float(s), depth, seabed0 - slope * float(s) - depth, depth))
    got = rise.rise()
    assert got is not None and got == pytest.approx(slope, abs=1e-6)
    assert rise.s_m[-1] - rise.s_m[0] <= RISE_WINDOW_M  # only the last window


def test_the_rise_is_not_read_off_a_climb_or_without_the_seabed() -> None:
    rise = SeabedRise()
    for s in np.arange(0.0, 10.0, 0.5):
        rise.note(_ctx(float(s), 30.0, 20.0, 30.0))
    assert rise.rise() == pytest.approx(0.0, abs=1e-9)
    # climbing to a new operating depth: the DVL lags the depth sensor, so nothing is read until it holds again
    rise.note(_ctx(10.5, 30.0 - 2 * LEVEL_TOLERANCE_M, 21.0, 20.0))
    assert rise.rise() is None and not rise.s_m
    rise.note(_ctx(11.0, 20.0, float("nan"), 20.0))  # no bottom lock
    assert rise.rise() is None
    for s in np.arange(11.5, 14.0, 0.5):  # under half a window since it held again
        rise.note(_ctx(float(s), 20.0, 30.0, 20.0))
    assert rise.rise() is None


def _decisions(run_dir: str, kind: str) -> list[dict]:
    with open(f"{run_dir}/events.jsonl") as f:
        return [r for r in map(json.loads, f) if r.get("kind") == kind]


@pytest.mark.slow
def test_a_run_forward_climbs_over_a_steep_bank_instead_of_being_aborted(tmp_path) -> None:
    res = run_mission(MissionConfig(scenario="juan-de-fuca-v0", seed=16, pipeline="ltm",
                                    command="head 300 m east then surface", run_dir=tmp_path / "run"))
    s = res.summary
    assert s["success"], s["reason"]  # it had been aborted at 94 s: "safety envelope: min_altitude"
    assert s["collisions"] == 0 and s["min_clearance_m"] > 1.0
    climbs = _decisions(str(tmp_path / "run"), "climb_in_place")
    assert climbs and all(c["rise_m_per_m"] > 0.15 and c["to_depth_m"] < c["from_depth_m"] for c in climbs)
    fwd = s["tasks"][1]
    assert fwd["action"] == "move_forward" and fwd["verified"]
    assert fwd["evidence"]["distance_m"] == pytest.approx(300.0, abs=2.0)  # the circles are not counted as the run


@pytest.mark.slow
def test_the_dive_back_to_the_cruise_depth_ends_at_the_terrain_floor(tmp_path) -> None:
    s = run_mission(MissionConfig(scenario="juan-de-fuca-v0", seed=3, pipeline="ltm",
                                  command="head 200 m north, then come back")).summary
    assert s["success"], s["reason"]
    home = s["tasks"][2]
    assert home["action"] == "return_home" and home["status"] == "done" and home["verified"], home
    # the pilot's own dive back to 43 m met the bank: it went on at the floor instead of failing the task
    assert home["evidence"]["depth_m"] < 40.0 and "held_off_the_bottom_m" in home["evidence"]
