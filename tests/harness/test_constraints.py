"""The operator's limits (goal.constraints) are flown and verified: the evaluator checks each one on the true
trajectory (``summary["constraints"]``) and a run that broke one is not a success; the belief map makes the
no-go zones walls, so the planning pipelines go round them while the open-loop baseline flies through."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest

from oceanchat.harness.mission import MissionConfig, run_mission
from oceanchat.harness.verify import NO_GO_MARGIN_M, SPEED_TOLERANCE_M_S, verify_constraints
from oceanchat.language.backends import interpret
from oceanchat.language.goal import Constraints
from oceanchat.language.scene import scene_from_scenario
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid
from oceanchat.world import build_world, get_scenario


class _Goal:
    def __init__(self, **limits: object) -> None:
        self.constraints = Constraints(**limits)


@pytest.fixture(scope="module")
def reef_world():
    return build_world(get_scenario("reef-survey-v0"), 3)


def _track(*points: tuple[float, float, float], n: int = 51) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    return np.concatenate([np.linspace(a, b, n) for a, b in itertools.pairwise(p)])


def test_a_depth_limit_is_judged_from_the_first_moment_inside_it(reef_world) -> None:
    goal = _Goal(max_depth_m=40.0)
    started_deeper = _track((0, 0, 45), (50, 0, 40), (200, 0, 40.5))
    (c,) = verify_constraints(reef_world, goal, started_deeper)
    assert c["constraint"] == "max_depth_m" and c["verified"], c
    dipped = _track((0, 0, 30), (100, 0, 38), (150, 0, 43), (200, 0, 38))
    (c,) = verify_constraints(reef_world, goal, dipped)
    assert not c["verified"] and c["true_max_depth_m"] == pytest.approx(43.0, abs=0.1), c
    # a short task flown on the way in: never inside, never further out than the start
    (c,) = verify_constraints(reef_world, goal, _track((0, 0, 45), (30, 0, 42)))
    assert c["verified"], c
    (c,) = verify_constraints(reef_world, goal, _track((0, 0, 45), (30, 0, 48)))
    assert not c["verified"], c
    (c,) = verify_constraints(reef_world, _Goal(min_depth_m=20.0), _track((0, 0, 5), (50, 0, 20), (90, 0, 21)))
    assert c["verified"], c
    (c,) = verify_constraints(reef_world, _Goal(min_depth_m=20.0), _track((0, 0, 25), (50, 0, 15), (90, 0, 25)))
    assert not c["verified"], c


def test_a_no_go_object_is_kept_clear_of_by_the_margin(reef_world) -> None:
    glider = reef_world.landmark("glider")
    n, e = (float(x) for x in glider.position_ned_m[:2])
    over_it = _track((n - 100, e, 12), (n + 100, e, 12))
    (c,) = verify_constraints(reef_world, _Goal(no_go_ids=["glider"]), over_it)
    assert c["constraint"] == "no_go" and not c["verified"] and c["true_min_gap_m"] < 0, c
    wide = _track((n - 100, e + 30, 12), (n + 100, e + 30, 12))
    (c,) = verify_constraints(reef_world, _Goal(no_go_ids=["glider"]), wide)
    assert c["verified"] and c["true_min_gap_m"] > NO_GO_MARGIN_M, c
    area = {"center_ned_m": [0.0, 0.0, 0.0], "radius_m": 20.0}
    (c,) = verify_constraints(reef_world, _Goal(no_go_areas=[area]), _track((-50, 10, 5), (50, 10, 5)))
    assert c["constraint"] == "no_go_area" and not c["verified"], c
    assert verify_constraints(reef_world, _Goal(), over_it) == []


def test_min_altitude_is_read_from_the_true_seabed(reef_world) -> None:
    n, e = 0.0, 0.0
    seabed = float(reef_world.bathymetry.seabed_depth_at(n, e))
    low = _track((n, e, seabed - 12), (n + 50, e, seabed - 4), (n + 100, e, seabed - 12))
    (c,) = verify_constraints(reef_world, _Goal(min_altitude_m=10.0), low)
    assert c["constraint"] == "min_altitude_m" and not c["verified"], c
    (c,) = verify_constraints(reef_world, _Goal(min_altitude_m=3.0), low)
    assert c["verified"], c


def test_a_speed_is_judged_through_the_water_and_neither_exceeded_nor_ignored(reef_world) -> None:
    track = _track((0, 0, 10), (300, 0, 10), n=301)
    goal = _Goal(speed_m_s=0.8)

    def judge(speeds: object) -> dict:
        (c,) = verify_constraints(reef_world, goal, track, true_speed_m_s=None if speeds is None else np.asarray(speeds))
        assert c["constraint"] == "speed_m_s" and c["limit"] == 0.8
        return c

    at_it = np.r_[np.linspace(0.0, 0.8, 20), np.full(250, 0.8), np.full(31, 0.5)]  # slowing for a replan is allowed
    assert judge(at_it)["verified"]
    assert judge(at_it + 0.05)["verified"]  # within the controller's tolerance
    c = judge(np.r_[np.linspace(0.0, 1.3, 20), np.full(281, 1.3)])  # flown at the cruise speed: too fast
    assert not c["verified"] and "over it" in c["verification"] and c["true_p98_speed_m_s"] > 0.8 + SPEED_TOLERANCE_M_S
    c = judge(np.r_[np.linspace(0.0, 1.3, 20), np.full(281, 0.4)])  # asked 0.8, dawdled at 0.4
    assert not c["verified"] and "under it" in c["verification"], c
    assert not judge(None)["verified"]  # nothing recorded: not verified, never assumed
    assert not judge(np.zeros(301))["verified"]


def test_the_time_limit_is_fitted_to_the_speed_said() -> None:
    from oceanchat.executive.describe import estimate_mission_s

    scene = scene_from_scenario("reef-survey-v0")
    fast, slow = (interpret(c, scene).goal for c in ("go to the glider", "go to the glider at one knot"))
    assert slow.constraints.speed_m_s == pytest.approx(0.514, abs=1e-3)
    ratio = estimate_mission_s(slow, scene) / estimate_mission_s(fast, scene)
    assert ratio == pytest.approx(scene.envelope.cruise_speed_m_s / 0.514, rel=0.05)


def test_a_speed_said_is_flown_and_verified() -> None:
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=3, pipeline="ltm",
                                  command="go to the glider at one knot")).summary
    assert s["success"], s["reason"]
    (c,) = s["constraints"]
    assert c["constraint"] == "speed_m_s" and c["verified"], c
    assert c["true_median_speed_m_s"] == pytest.approx(0.514, abs=0.05), c


@pytest.mark.parametrize(("command", "task", "why"), [
    ("dive to 30 m, keeping above 10 m", 0, "30 m is outside the depths the operator allowed (1-10 m)"),
    ("inspect the wreck keeping above 10 m", 0, "beyond the camera's reach"),
    ("take a photo of the wreck without going deeper than 12 m", 1, "from 12 m, the deepest the operator allowed"),
])
def test_a_task_that_needs_a_depth_past_the_limit_fails_with_the_reason_and_the_limit_holds(
        command: str, task: int, why: str) -> None:
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=52, pipeline="ltm", command=command)).summary
    # they had dived on past the limit until the safety envelope aborted them, 5 m beyond it
    assert s["outcome"] == "task_failed", (s["outcome"], s["reason"])
    t = s["tasks"][task]
    assert t["status"] == "failed" and why in t["reason"], t
    (c,) = s["constraints"]
    assert c["constraint"] == "max_depth_m" and c["verified"], c


def test_keep_out_discs_read_occupied_for_good() -> None:
    g = OccupancyGrid(GridSpec.covering(0.0, 100.0, 0.0, 100.0, 2.0))
    g.set_keep_out([(25.0, 25.0, 5.0)])  # centre (50 m, 50 m), radius 10 m
    lo = g.log_odds
    clamp = g.model.clamp
    assert lo[25, 25] == clamp and lo[25, 29] == clamp and lo[25, 31] == 0.0 and lo[10, 10] == 0.0
    # the lasers seeing water there change nothing
    g.write_window(20, 20, np.full((10, 10), -clamp, dtype=np.float32))
    assert g.window(20, 30, 20, 30)[5, 5] == clamp
    assert g.log_odds_at(np.array([25, 25]), np.array([25, 40])).tolist() == [clamp, 0.0]
    assert g.copy().log_odds[25, 25] == clamp


def _replay_with_area(tmp_path: Path, centre_ne_m: tuple[float, float] = (-140.0, -20.0),
                      radius_m: float = 30.0) -> tuple[Path, str]:
    """'go to the glider' on reef-survey-v0 with a no-go disc (by default on the straight line from the start)."""
    command = "go to the glider, keeping out of the marked area"
    goal = interpret("go to the glider", scene_from_scenario("reef-survey-v0")).goal.to_json_dict()
    goal["constraints"]["no_go_areas"] = [{"center_ned_m": [*centre_ne_m, 0.0], "radius_m": radius_m}]
    path = tmp_path / "replay.jsonl"
    path.write_text(json.dumps({"command": command, "goal": goal}) + "\n")
    return path, command


@pytest.mark.slow
def test_a_no_go_area_is_flown_round_and_the_open_loop_baseline_is_caught(tmp_path: Path) -> None:
    replay, command = _replay_with_area(tmp_path)

    def fly(pipeline: str) -> dict:
        return run_mission(MissionConfig(scenario="reef-survey-v0", seed=3, pipeline=pipeline, backend="replay",
                                         replay_path=replay, command=command)).summary

    s = fly("ltm")
    assert s["success"], s["reason"]
    (c,) = s["constraints"]
    assert c["constraint"] == "no_go_area" and c["verified"] and c["true_min_gap_m"] >= 0.0, c
    s = fly("llm")  # the straight line crosses the disc
    assert s["outcome"] == "constraint_violated" and not s["success"], s["outcome"]
    assert all(t["verified"] for t in s["tasks"]) and not s["constraints"][0]["verified"]
    assert "no_go_area" in s["reason"]


def test_a_minimum_depth_is_flown(tmp_path: Path) -> None:
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=3, pipeline="ltm",
                                  command="go to the glider without going shallower than 20 m")).summary
    assert s["success"], s["reason"]
    (c,) = s["constraints"]
    assert c["constraint"] == "min_depth_m" and c["verified"] and c["true_min_depth_m"] >= 18.5, c


def test_a_minimum_altitude_is_flown_and_a_dive_past_it_fails_with_the_reason() -> None:
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=4, pipeline="ltm",
                                  command="go to the wreck keeping at least 25 m off the bottom")).summary
    assert s["success"], s["reason"]  # the dive to the cruise depth stops at the floor (it had circled until timeout)
    (c,) = s["constraints"]
    assert c["constraint"] == "min_altitude_m" and c["verified"] and c["true_min_altitude_m"] >= 23.5, c
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=4, pipeline="ltm",
                                  command="dive to 33 m, staying at least 10 m above the seabed")).summary
    assert s["outcome"] == "task_failed" and s["tasks"][0]["status"] == "failed", s
    assert "out of reach 10 m off the bottom" in s["tasks"][0]["reason"]
    assert s["constraints"][0]["verified"]


def test_a_place_inside_a_no_go_zone_is_refused_before_motion(tmp_path: Path) -> None:
    replay, command = _replay_with_area(tmp_path, (20.0, -40.0), 20.0)  # the glider is in the middle of it
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=3, pipeline="ltm", backend="replay",
                                  replay_path=replay, command=command)).summary
    assert s["outcome"] == "infeasible" and s["mission_time_s"] == 0.0, s  # it had circled until the time limit
    assert "inside a no-go zone" in s["reason"] and "glider" in s["reason"]


def test_a_vehicle_deployed_inside_a_no_go_zone_leaves_it_and_is_judged_from_then(tmp_path: Path) -> None:
    replay, command = _replay_with_area(tmp_path, (-300.0, 0.0), 20.0)  # the start
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=3, pipeline="ltm", backend="replay",
                                  replay_path=replay, command=command)).summary
    assert s["success"], s["reason"]
    assert s["constraints"][0]["verified"] and s["constraints"][0]["true_min_gap_m"] >= 0.0


@pytest.mark.parametrize(("command", "mode"), [
    ("survey the wreck, staying between 10 and 30 m deep", "dead-reckoning"),  # no surfacing for GPS fixes
    ("survey the wreck", "aided"),
])
def test_a_minimum_depth_rules_out_surfacing_for_fixes(command: str, mode: str) -> None:
    from oceanchat.harness.mission import Mission

    mission = Mission(MissionConfig(scenario="reef-nav-v0", seed=6, pipeline="ltm", command=command))
    mission.interpret()
    assert mission.begin() is None
    assert mission.navigation_mode == mode
    nav = next(r for r in mission.log.records if r.get("kind") == "navigation")
    assert ("no_surfacing" in nav) == (mode == "dead-reckoning"), nav
