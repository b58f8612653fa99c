"""A depth limit shallower than where the vehicle starts ("without going deeper than 40 m", said to a vehicle at
45 m): it rises into the limit first instead of aborting at once, and the envelope still aborts a vehicle that
goes deeper than it started."""

from __future__ import annotations

import json

import numpy as np

from oceanchat.harness.mission import Mission, MissionConfig, run_mission
from oceanchat.vehicle.dynamics import VehicleState

COMMAND = "move forward 30 m without going deeper than 40 m"  # canyon-short-v0 starts at 45 m


def test_a_limit_above_the_start_is_risen_into_not_aborted(tmp_path) -> None:
    res = run_mission(MissionConfig(scenario="canyon-short-v0", command=COMMAND, pipeline="ltm", run_dir=tmp_path))
    s = res.summary
    assert s["outcome"] == "success" and s["success"], s
    run = tmp_path
    events = [json.loads(line) for line in (run / "events.jsonl").read_text().splitlines()]
    rise = [e for e in events if e.get("kind") == "rise_into_depth_limit"]
    assert rise and rise[0]["start_depth_m"] == 45.0 and rise[0]["operating_depth_m"] == 40.0
    assert not any(e.get("kind") == "safety_max_depth" for e in events)
    depths = [json.loads(line)["position_ned_m"][2] for line in (run / "trajectory.jsonl").read_text().splitlines()]
    assert max(depths) < 46.0 and depths[-1] < depths[0]  # never deeper than it started; on its way up


def test_deeper_than_the_start_still_aborts() -> None:
    mission = Mission(MissionConfig(scenario="canyon-short-v0", command=COMMAND, pipeline="ltm"))
    mission.interpret()
    assert mission.begin() is None
    for _ in range(5):
        assert mission.step()
    # a fault planted in the simulator: the vehicle is suddenly 3 m deeper than it started
    v = mission.sim.vehicle
    eta = v.eta.copy()
    eta[2] = 48.0
    mission.sim.vehicle = VehicleState(eta, v.nu, v.rudder_rad, v.stern_rad, v.rpm, v.time_s)
    steps = 0
    while mission.step():
        steps += 1
        assert steps < 50, "the envelope did not abort"
    s = mission.finish().summary
    assert s["outcome"] == "aborted" and "max_depth" in s["reason"], s


def test_no_allowance_when_the_start_is_inside_the_limit() -> None:
    mission = Mission(MissionConfig(scenario="canyon-short-v0", command="move forward 30 m without going deeper "
                                    "than 60 m", pipeline="ltm"))
    mission.interpret()
    assert mission.begin() is None
    assert mission._start_depth_allowance_m is None
    assert np.isclose(mission.ctx.safety.max_depth_m, 65.0)
