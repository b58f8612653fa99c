"""Issue 10: every goal is flown task by task, and the summary's outcome is honest.

Two halves:

* real missions on ``reef-survey-v0`` (``@pytest.mark.slow``, 10-40 s each): one module-scoped result per
  command, shared by several asserts;
* the evaluator's refusals, without flying (fast): :func:`oceanchat.harness.verify.verify_tasks` on
  constructed task records and true trajectories over the real world, each with a positive control so
  that the checks can fail both ways.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from oceanchat.harness.mission import MissionConfig, run_mission
from oceanchat.harness.verify import verify_tasks
from oceanchat.language.goal import ChangeDepth, Circle, ReturnHome, Surface, TakePhoto
from oceanchat.language.goal import SurveyArea as SurveyTask
from oceanchat.sensors.swath import SurveySwath
from oceanchat.world import build_world, get_scenario

SCENARIO = "reef-survey-v0"

# --------------------------------------------------------------------------------------------- missions

_RUNS: dict[tuple[str, int, str], Any] = {}


def _mission(tmp_path_factory: pytest.TempPathFactory, command: str, seed: int = 0, pipeline: str = "ltm") -> Any:
    key = (command, seed, pipeline)
    if key not in _RUNS:
        run_dir = tmp_path_factory.mktemp("mission")
        _RUNS[key] = run_mission(MissionConfig(scenario=SCENARIO, seed=seed, pipeline=pipeline, command=command,
                                               run_dir=run_dir))
    return _RUNS[key]


def _tasks(result: Any) -> list[dict[str, Any]]:
    return result.summary["tasks"]


def _honest(result: Any) -> None:
    """``success`` is claimed exactly when every task is done and verified; ``failed_task`` points at
    the first that is not."""
    s = result.summary
    tasks = s["tasks"]
    assert tasks, s
    every = all(t["status"] == "done" and t["verified"] for t in tasks)
    assert s["success"] == every, s
    assert (s["outcome"] == "success") == s["success"], s
    first_bad = next((k for k, t in enumerate(tasks) if not (t["status"] == "done" and t["verified"])), None)
    assert s["failed_task"] == first_bad, s
    for t in tasks:
        assert t["status"] in ("done", "failed", "skipped"), t
        assert isinstance(t["verified"], bool), t
        if t["status"] != "done":
            assert t["verified"] is False, t


def _by_action(result: Any, action: str) -> dict[str, Any]:
    hits = [t for t in _tasks(result) if t["action"] == action]
    assert hits, [t["action"] for t in _tasks(result)]
    return hits[0]


@pytest.fixture(scope="module")
def wreck_and_home(tmp_path_factory):
    return _mission(tmp_path_factory, "photograph the shipwreck then come home", seed=1)


@pytest.fixture(scope="module")
def glider_sequence(tmp_path_factory):
    return _mission(tmp_path_factory, "go to the glider, take a photo of it, then return home", seed=2)


@pytest.fixture(scope="module")
def circle_glider(tmp_path_factory):
    return _mission(tmp_path_factory, "circle the glider twice")


@pytest.fixture(scope="module")
def survey_north(tmp_path_factory):
    return _mission(tmp_path_factory, "survey the northern coral reef")


@pytest.fixture(scope="module")
def dive_surface(tmp_path_factory):
    return _mission(tmp_path_factory, "dive to 20 m then surface")


@pytest.fixture(scope="module")
def turn_move(tmp_path_factory):
    return _mission(tmp_path_factory, "turn right 90 degrees and move forward 30 metres")


@pytest.fixture(scope="module")
def wreck_and_home_llm(tmp_path_factory):
    return _mission(tmp_path_factory, "photograph the shipwreck then come home", seed=1, pipeline="llm")


@pytest.mark.slow
def test_photograph_the_wreck_then_come_home_succeeds(wreck_and_home):
    s = wreck_and_home.summary
    tasks = _tasks(wreck_and_home)
    assert [t["action"] for t in tasks] == ["go_to_landmark", "take_photo", "return_home"], tasks
    assert all(t["status"] == "done" and t["verified"] for t in tasks), tasks
    assert s["success"] is True and s["outcome"] == "success" and s["failed_task"] is None, s
    assert s["final_distance_to_start_m"] < 25.0, s


@pytest.mark.slow
def test_the_wrecks_photo_is_a_png_in_the_run_folder(wreck_and_home):
    s = wreck_and_home.summary
    run_dir = Path(wreck_and_home.run_dir)
    assert s["photos"], s
    for name in s["photos"]:
        p = run_dir / name
        assert p.is_file() and p.suffix == ".png", p
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    photo = _by_action(wreck_and_home, "take_photo")
    assert photo["evidence"]["photo"] in s["photos"], photo
    assert (run_dir / photo["evidence"]["photo"]).is_file()


@pytest.mark.slow
def test_wreck_and_home_is_honest(wreck_and_home):
    _honest(wreck_and_home)


@pytest.mark.slow
def test_a_sequence_of_three_tasks_reports_each(glider_sequence):
    tasks = _tasks(glider_sequence)
    assert len(tasks) == 3, tasks
    assert [t["action"] for t in tasks] == ["go_to_landmark", "take_photo", "return_home"], tasks
    for t in tasks:
        assert t["status"] in ("done", "failed", "skipped"), t
        assert isinstance(t["verified"], bool), t
        assert "verification" in t and "evidence" in t, t
    _honest(glider_sequence)


@pytest.mark.slow
def test_a_photo_begun_close_to_a_mid_water_object_is_shot_at_its_photo_depth(tmp_path_factory):
    """The glider floats mid-water; arriving 12 m from it at the cruise depth, the photo pass used to hold
    off with a turn it could not make that close, crossed the glider at its own depth, shot it, and the
    turn home swept within the safety clearance (seed 5 aborted). Now it goes out to the run-in point,
    settles at the photo depth there, and runs in over the glider: every sample of the photo task within
    the hold-off distance is at the photo depth, the mission succeeds, and nothing came within 2 m."""
    from oceanchat.executive.pilots.photos import PASS_DEPTH_TOLERANCE_M, PASS_HOLD_OFF_M

    result = _mission(tmp_path_factory, "photograph the warship, then the glider, then go home", seed=5)
    s = result.summary
    assert [t["action"] for t in _tasks(result)] == ["go_to_landmark", "take_photo", "go_to_landmark",
                                                     "take_photo", "return_home"], _tasks(result)
    assert s["success"] is True and s["collisions"] == 0, s
    assert s["min_clearance_m"] >= 2.0, s
    _honest(result)
    run_dir = Path(result.run_dir)
    events = [json.loads(line) for line in (run_dir / "events.jsonl").read_text().splitlines()]
    begin = next(e["time_s"] for e in events if e["kind"] == "task_begin" and e["index"] == 3)
    end = next(e["time_s"] for e in events if e["kind"] == "task_end" and e["index"] == 3)
    world = build_world(get_scenario(SCENARIO), seed=5)
    glider = next(lm for lm in world.landmarks if lm.id == "glider")
    centre = np.asarray(glider.position_ned_m, float)
    top_m = float(centre[2]) - 0.5 * float(glider.size_m[2])
    near = []
    for line in (run_dir / "trajectory.jsonl").read_text().splitlines():
        r = json.loads(line)
        if begin <= r["time_s"] <= end:
            nav = np.asarray(r["nav_position_ned_m"], float)
            if float(np.hypot(*(nav[:2] - centre[:2]))) < float(glider.bounding_radius_m) + PASS_HOLD_OFF_M:
                near.append(float(nav[2]))
    assert near, "the photo pass never came near the glider"
    # this near, the vehicle is above the glider (at the photo depth) or below it (arriving at the cruise
    # depth), by the safety clearance at least: it never crosses the glider's own depth this close
    bottom_m = top_m + float(glider.size_m[2])
    inside = [z for z in near if top_m - 2.0 < z < bottom_m + 2.0]
    assert not inside, (inside[:5], top_m, bottom_m)
    assert min(near) <= top_m - 4.0 + PASS_DEPTH_TOLERANCE_M, (min(near), top_m)  # it was shot from above


@pytest.mark.slow
def test_each_pass_of_an_inspection_sees_its_own_side(tmp_path_factory):
    """The cloverleaf over the mid-water glider: each pass circles at its run-in point onto its line and
    comes in along it, so that the side each photo sees is within 30 deg of the pass's bearing (seed 8 used
    to come in up to 65 deg off after settling at the photo depth, and two photos saw the same side)."""
    from oceanchat.harness.evaluator import photo_bearings_deg
    from oceanchat.harness.photos import PhotoRecord

    result = _mission(tmp_path_factory, "inspect the glider", seed=8)
    s = result.summary
    task = _by_action(result, "inspect_object")
    assert s["success"] is True and task["verified"] is True, task
    planned = task["evidence"]["pass_bearings_deg"]
    run_dir = Path(result.run_dir)
    records = [PhotoRecord(**{k: tuple(v) if isinstance(v, list) else v for k, v in json.loads(line).items()})
               for line in (run_dir / "photos.jsonl").read_text().splitlines()]
    world = build_world(get_scenario(SCENARIO), seed=8)
    seen = photo_bearings_deg(world, records, "glider", run_dir=run_dir)
    assert len(seen) == len(planned) == 4, (seen, planned)
    for want, got in zip(planned, seen, strict=True):
        assert abs((got - want + 180.0) % 360.0 - 180.0) <= 30.0, (planned, seen)


@pytest.mark.slow
def test_circle_the_glider_twice(circle_glider):
    t = _by_action(circle_glider, "circle")
    assert t["status"] == "done" and t["verified"] is True, t
    assert t["evidence"]["true_swept_deg"] >= 690.0, t
    _honest(circle_glider)


@pytest.mark.slow
def test_survey_the_northern_reef(survey_north):
    t = _by_action(survey_north, "survey_area")
    assert t["status"] == "done" and t["verified"] is True, t
    assert t["evidence"]["coverage"] >= 0.9, t
    _honest(survey_north)


@pytest.mark.slow
def test_dive_to_20_m_then_surface(dive_surface):
    dive = _by_action(dive_surface, "change_depth")
    up = _by_action(dive_surface, "surface")
    assert dive["status"] == "done" and dive["verified"] is True, dive
    assert abs(dive["evidence"]["true_depth_m"] - 20.0) <= 1.0, dive
    assert up["status"] == "done" and up["verified"] is True, up
    assert "fix_ne_m" in up["evidence"], up
    assert up["evidence"]["true_depth_m"] <= 0.5, up
    _honest(dive_surface)


@pytest.mark.slow
def test_turn_right_and_move_forward(turn_move):
    turn = _by_action(turn_move, "turn_right")
    fwd = _by_action(turn_move, "move_forward")
    assert turn["status"] == "done" and turn["verified"] is True, turn
    assert fwd["status"] == "done" and fwd["verified"] is True, fwd
    _honest(turn_move)


@pytest.mark.slow
def test_llm_pipeline_never_claims_more_than_verified(wreck_and_home_llm):
    s = wreck_and_home_llm.summary
    tasks = s["tasks"]
    assert s["success"] == all(t["status"] == "done" and t["verified"] for t in tasks), s
    _honest(wreck_and_home_llm)


@pytest.mark.slow
def test_a_depth_said_for_a_task_is_flown_and_verified(tmp_path_factory):
    """"at 12 m depth" attaches to the go-to (language layer) and the vehicle flies it there (executive);
    the evaluator checks the true depth too."""
    res = _mission(tmp_path_factory, "go to the glider at 12 m depth, then come home", seed=4)
    _honest(res)
    tasks = _tasks(res)
    assert [t["action"] for t in tasks] == ["go_to_landmark", "return_home"]
    assert res.summary["success"], res.summary
    assert "of the 12 m asked" in tasks[0]["verification"]
    assert tasks[0]["evidence"]["true_task_depth_m"] == pytest.approx(12.0, abs=2.0)


@pytest.mark.slow
def test_back_through_the_canyon_to_its_entrance(tmp_path: Path) -> None:
    """After the transit the way back to the entrance lies through the canyon just flown, not across the
    basin beside its exit: the ltm vehicle follows the belief route back (seed 1 used to turn into the
    basin at the exit and hit the geofence)."""
    import json

    res = run_mission(MissionConfig(scenario="canyon-short-v0", seed=1, pipeline="ltm", run_dir=tmp_path / "run",
                                    command="navigate through the canyon, then go to the canyon entrance"))
    _honest(res)
    s = res.summary
    assert s["success"], s
    assert [t["action"] for t in s["tasks"]] == ["transit_canyon", "go_to_position"]
    assert s["final_distance_to_start_m"] < 25.0
    events = [json.loads(line) for line in (tmp_path / "run" / "events.jsonl").read_text().splitlines()]
    routes = [e for e in events if e.get("kind") == "route"]
    assert routes and routes[0]["status"] == "following", routes
    # the route is the canyon: barely longer than the straight line back
    assert routes[0]["length_m"] < 1.3 * routes[0]["straight_m"]


# ------------------------------------------------------------------------- verification without flying


@pytest.fixture(scope="module")
def world():
    return build_world(get_scenario(SCENARIO), seed=0)


def _done(t_end: float, **evidence: Any) -> dict[str, Any]:
    return {"status": "done", "reason": None, "started_s": 0.0, "ended_s": t_end, "evidence": evidence}


def _verify(world, task, track_ned_m, evidence=None, photos=(), record=None, run_dir=None) -> dict[str, Any]:
    track = np.asarray(track_ned_m, dtype=float)
    times = np.arange(len(track), dtype=float)
    rec = record if record is not None else _done(float(times[-1]), **(evidence or {}))
    out = verify_tasks(world, SimpleNamespace(tasks=[task]), [rec], list(photos), track, times, run_dir=run_dir)
    assert len(out) == 1
    return out[0]


def _line(a_ne, b_ne, depth_m: float, n: int = 200) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)[:, None]
    ne = (1.0 - s) * np.asarray(a_ne, float) + s * np.asarray(b_ne, float)
    return np.column_stack([ne, np.full(n, depth_m)])


def test_return_home_200_m_from_the_start_is_refused(world):
    start = np.asarray(world.start_position_ned_m, float)
    away = start[:2] + np.array([200.0, 0.0])
    v = _verify(world, ReturnHome(), _line(away + np.array([50.0, 0.0]), away, 10.0))
    assert v["status"] == "done" and v["verified"] is False, v
    assert v["evidence"]["distance_m"] == pytest.approx(200.0, abs=0.5)


def test_return_home_at_the_start_is_verified(world):
    start = np.asarray(world.start_position_ned_m, float)
    v = _verify(world, ReturnHome(), _line(start[:2] + np.array([200.0, 0.0]), start[:2] + np.array([3.0, 0.0]), 10.0))
    assert v["verified"] is True, v


def test_a_task_said_at_12_m_but_flown_at_20_m_is_refused(world):
    """"Come home at 12 m": arriving home is not enough when the vehicle was truly at 20 m."""
    start = np.asarray(world.start_position_ned_m, float)
    track = _line(start[:2] + np.array([200.0, 0.0]), start[:2] + np.array([3.0, 0.0]), 20.0)
    v = _verify(world, ReturnHome(depth_m=12.0), track)
    assert v["verified"] is False and "more than 2 m off" in v["verification"], v
    assert v["evidence"]["true_task_depth_m"] == pytest.approx(20.0)
    track[:, 2] = 12.4  # the positive control: home, at the depth asked
    assert _verify(world, ReturnHome(depth_m=12.0), track)["verified"] is True


def test_a_task_not_done_is_never_verified(world):
    start = np.asarray(world.start_position_ned_m, float)
    rec = {"status": "failed", "reason": "gave up", "evidence": {}}
    v = _verify(world, ReturnHome(), _line(start[:2], start[:2], 10.0), record=rec)
    assert v["status"] == "failed" and v["verified"] is False, v


def _arc(world, landmark_id: str, radius_m: float, sweep_deg: float, depth_m: float = 10.0, n: int = 400):
    c = np.asarray(world.landmark(landmark_id).position_ned_m, float)
    th = np.radians(np.linspace(0.0, sweep_deg, n))
    return np.column_stack([c[0] + radius_m * np.cos(th), c[1] + radius_m * np.sin(th), np.full(n, depth_m)])


def test_a_circle_of_only_180_deg_is_refused(world):
    v = _verify(world, Circle(landmark_id="glider", turns=1), _arc(world, "glider", 15.0, 180.0))
    assert v["verified"] is False, v
    assert v["evidence"]["true_swept_deg"] == pytest.approx(180.0, abs=1.0)


def test_a_full_circle_is_verified_and_two_turns_need_two(world):
    one = _verify(world, Circle(landmark_id="glider", turns=1), _arc(world, "glider", 15.0, 360.0))
    assert one["verified"] is True, one
    two = _verify(world, Circle(landmark_id="glider", turns=2), _arc(world, "glider", 15.0, 360.0))
    assert two["verified"] is False, two
    two_ok = _verify(world, Circle(landmark_id="glider", turns=2), _arc(world, "glider", 15.0, 720.0, n=800))
    assert two_ok["verified"] is True and two_ok["evidence"]["true_swept_deg"] >= 690.0, two_ok


SURVEY_CENTRE_NE = (0.0, 0.0)
SURVEY_SIDE_M = 60.0
SURVEY_ALTITUDE_M = 8.0


def _lawnmower(world, n_tracks_flown: int | None = None) -> np.ndarray:
    """A north-south lawnmower over the survey square at a constant true altitude; only the first
    ``n_tracks_flown`` tracks (west first) when given."""
    swath = float(SurveySwath().width_m(SURVEY_ALTITUDE_M))
    assert swath > 1.0
    spacing = 0.7 * swath
    half = 0.5 * SURVEY_SIDE_M
    easts = np.arange(-half + 0.5 * spacing, half + 0.5 * spacing, spacing)
    easts = np.append(easts[easts < half], half - 0.25 * spacing)
    if n_tracks_flown is not None:
        easts = easts[:n_tracks_flown]
    pts = []
    for k, e in enumerate(easts):
        ns = np.linspace(-half - 2.0, half + 2.0, 120)
        if k % 2:
            ns = ns[::-1]
        pts.append(np.column_stack([SURVEY_CENTRE_NE[0] + ns, np.full_like(ns, SURVEY_CENTRE_NE[1] + e)]))
    ne = np.vstack(pts)
    z = world.bathymetry.seabed_depth_at(ne[:, 0], ne[:, 1], outside="nan") - SURVEY_ALTITUDE_M
    assert np.isfinite(z).all()
    return np.column_stack([ne, z])


def _survey_evidence() -> dict[str, Any]:
    return {"area": {"centre_ne_m": list(SURVEY_CENTRE_NE), "width_m": SURVEY_SIDE_M, "length_m": SURVEY_SIDE_M,
                     "yaw_rad": 0.0}}


def test_a_survey_over_half_the_area_is_refused(world):
    full = _lawnmower(world)
    n_tracks = len(np.unique(np.round(full[:, 1], 6)))
    half = _lawnmower(world, n_tracks // 2)
    v = _verify(world, SurveyTask(width_m=SURVEY_SIDE_M, length_m=SURVEY_SIDE_M), half, evidence=_survey_evidence())
    assert v["verified"] is False, v
    assert 0.3 < v["evidence"]["coverage"] < 0.75, v


def test_a_full_survey_is_verified(world):
    v = _verify(world, SurveyTask(width_m=SURVEY_SIDE_M, length_m=SURVEY_SIDE_M), _lawnmower(world),
                evidence=_survey_evidence())
    assert v["verified"] is True and v["evidence"]["coverage"] >= 0.9, v


def test_a_survey_without_a_recorded_area_is_refused(world):
    v = _verify(world, SurveyTask(), _lawnmower(world))
    assert v["verified"] is False, v


def test_a_depth_change_5_m_off_is_refused(world):
    start = np.asarray(world.start_position_ned_m, float)[:2]
    v = _verify(world, ChangeDepth(depth_m=20.0), _line(start, start + np.array([30.0, 0.0]), 25.0, n=60))
    assert v["verified"] is False, v
    assert v["evidence"]["true_depth_m"] == pytest.approx(25.0)


def test_a_depth_change_held_is_verified(world):
    start = np.asarray(world.start_position_ned_m, float)[:2]
    track = _line(start, start + np.array([30.0, 0.0]), 20.0, n=60)
    track[:, 2] += 0.3 * np.sin(np.arange(len(track)))  # within the +-1 m band
    v = _verify(world, ChangeDepth(depth_m=20.0), track)
    assert v["verified"] is True, v


def test_surfacing_at_3_m_is_refused_even_with_a_fix(world):
    start = np.asarray(world.start_position_ned_m, float)[:2]
    track = _line(start, start + np.array([10.0, 0.0]), 3.0, n=30)
    v = _verify(world, Surface(), track, evidence={"fix_ne_m": [float(start[0]) + 10.0, float(start[1])]})
    assert v["verified"] is False, v
    assert v["evidence"]["true_depth_m"] == pytest.approx(3.0)


def test_surfacing_needs_the_surface_and_a_fix(world):
    start = np.asarray(world.start_position_ned_m, float)[:2]
    track = _line(start, start + np.array([10.0, 0.0]), 0.2, n=30)
    with_fix = _verify(world, Surface(), track, evidence={"fix_ne_m": [float(start[0]) + 10.0, float(start[1])]})
    assert with_fix["verified"] is True, with_fix
    without = _verify(world, Surface(), track)
    assert without["verified"] is False, without


def test_a_photo_facing_away_from_the_wreck_is_refused(reef):
    reef.face("wreck", 6.0, math.radians(125.0))
    away, _ = reef.photo("wreck", pan_rad=math.pi)
    pos = np.asarray(reef.sim.vehicle.eta[:3], float)
    v = _verify(reef.sim.world, TakePhoto(landmark_id="wreck"), np.vstack([pos, pos]), photos=[away])
    assert v["verified"] is False, v


def test_a_photo_facing_the_wreck_is_verified(reef):
    reef.face("wreck", 6.0, math.radians(125.0))
    ahead, _ = reef.photo("wreck", pan_rad=0.0)
    pos = np.asarray(reef.sim.vehicle.eta[:3], float)
    v = _verify(reef.sim.world, TakePhoto(landmark_id="wreck"), np.vstack([pos, pos]), photos=[ahead])
    assert v["verified"] is True, v


def test_a_photo_task_without_a_photo_is_refused(world):
    start = np.asarray(world.start_position_ned_m, float)
    v = _verify(world, TakePhoto(landmark_id="wreck"), np.vstack([start, start]))
    assert v["verified"] is False, v


def test_a_photo_whose_file_is_missing_is_refused(reef, tmp_path):
    reef.face("wreck", 6.0, math.radians(125.0))
    ahead, _ = reef.photo("wreck", pan_rad=0.0)  # no run folder: no file written
    pos = np.asarray(reef.sim.vehicle.eta[:3], float)
    v = _verify(reef.sim.world, TakePhoto(landmark_id="wreck"), np.vstack([pos, pos]), photos=[ahead],
                run_dir=tmp_path)
    assert v["verified"] is False, v


# --- the remaining kinds: a claim the truth does not back is refused, one it backs verified ------------------
def test_go_to_landmark_far_from_it_is_refused_and_near_it_verified(world):
    from oceanchat.language.goal import GoToLandmark

    c = np.asarray(world.landmark("wreck").position_ned_m, float)[:2]
    far = _verify(world, GoToLandmark(landmark_id="wreck"), _line(c + np.array([300.0, 0.0]), c + np.array([150.0, 0.0]), 15.0))
    near = _verify(world, GoToLandmark(landmark_id="wreck"), _line(c + np.array([300.0, 0.0]), c + np.array([30.0, 0.0]), 15.0))
    assert far["verified"] is False and near["verified"] is True, (far, near)


def test_go_to_position_and_transit_are_judged_by_the_true_end(world):
    from oceanchat.language.goal import GoToPosition

    goal_p = np.array([100.0, 50.0])
    off = _verify(world, GoToPosition(position_ned_m=[100.0, 50.0, 15.0]), _line(goal_p - 200, goal_p + np.array([40.0, 0.0]), 15.0))
    on = _verify(world, GoToPosition(position_ned_m=[100.0, 50.0, 15.0]), _line(goal_p - 200, goal_p + np.array([5.0, 0.0]), 15.0))
    assert off["verified"] is False and on["verified"] is True, (off, on)


def test_a_move_forward_not_flown_is_refused(world):
    from oceanchat.language.goal import MoveForward

    short = _verify(world, MoveForward(distance_m=30.0), _line([0.0, 0.0], [10.0, 0.0], 15.0))
    full = _verify(world, MoveForward(distance_m=30.0), _line([0.0, 0.0], [30.5, 0.0], 15.0))
    assert short["verified"] is False and full["verified"] is True, (short, full)
    # 60 m flown, but two circles in place: it got 10 m from where it began
    theta = np.linspace(0.0, 4.0 * np.pi, 200)
    circles = np.column_stack([4.0 * np.sin(theta), 4.0 * (1.0 - np.cos(theta)), np.full(200, 15.0)])
    looped = _verify(world, MoveForward(distance_m=30.0), np.vstack([circles, _line([0.0, 0.0], [10.0, 0.0], 15.0)]))
    assert looped["verified"] is False and looped["evidence"]["true_distance_flown_m"] > 30.0, looped


def test_a_turn_to_the_wrong_side_is_refused(world):
    from oceanchat.language.goal import TurnLeft, TurnRight

    th = np.radians(np.linspace(0.0, 90.0, 200))  # a quarter circle turning clockwise (to starboard) from north
    track = np.column_stack([25.0 * np.sin(th), 25.0 * (1 - np.cos(th)), np.full(200, 15.0)])
    assert _verify(world, TurnRight(angle_deg=90.0), track)["verified"] is True
    assert _verify(world, TurnLeft(angle_deg=90.0), track)["verified"] is False


def test_an_inspection_without_four_bearings_is_refused(reef):
    """Photos that show the wreck but all from one side do not make an inspection (distinct bearings);
    the same four from four sides do."""
    from oceanchat.language.goal import InspectObject

    w = reef.sim.world
    c = np.asarray(w.landmark("wreck").position_ned_m, float)
    track = _line(c[:2] - [60.0, 0.0], c[:2], 20.0)
    one_side, four_sides = [], []
    for k in range(4):
        reef.face("wreck", 6.0, math.radians(125.0))
        one_side.append(reef.photo("wreck", index=k, label=f"same-{k}")[0])
        reef.face("wreck", 6.0, math.radians(125.0 + 90.0 * k))
        four_sides.append(reef.photo("wreck", index=4 + k, label=f"side-{k}")[0])
    ev = {"mode": "passes"}
    bad = _verify(w, InspectObject(landmark_id="wreck"), track, evidence=ev, photos=one_side)
    good = _verify(w, InspectObject(landmark_id="wreck"), track, evidence=ev, photos=four_sides)
    assert bad["verified"] is False and bad["evidence"]["distinct_bearings"] == 1, bad
    assert good["verified"] is True and good["evidence"]["distinct_bearings"] == 4, good
