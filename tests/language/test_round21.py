"""Round 21 of issue #12: the classes that robust_heldout21.jsonl (written blind in the issue's own classes,
scored before these fixes) found, and two failures left by round 20, tested with phrasings that are not in
split 21."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import SceneSummary

from .conftest import ISSUE12_CLASSES, goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))


def test_split_21_stays_above_its_floor() -> None:
    """Split 21 (178 commands in issue 12's own classes, written blind): first look 94.9 % with its blind labels,
    96.1 % (171 of 178) with two labels corrected; 97.8 % (174 of 178) after these fixes; the floor sits just
    under that, so that a regression shows."""
    report = run_language_eval(DATA / "robust_heldout21.jsonl")
    assert report["n"] == 178
    assert set(report["per_category"]) == ISSUE12_CLASSES
    assert report["exact_match"] >= 0.97, report["failures"]

# --- manoeuvre: a bare hold after a depth change is padding -------------------------------------------------


@pytest.mark.parametrize(("command", "depth"), [
    ("descend to 25 m and hold", 25.0),
    ("go down to 35 m, then hold there", 35.0),
    ("rise to 6 m and hold that depth", 6.0),
    ("dive to 15 m and stay at that depth please", 15.0),
    ("come up to 12 m and hold it there", 12.0),
])
def test_bare_hold_after_a_depth_change_is_padding(scene: SceneSummary, command: str, depth: float) -> None:
    """'dive to 20 m and hold' had been asked about ('I did not understand 'hold''); the vehicle holds the depth
    it has gone to anyway."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [{"action": "change_depth", "depth_m": depth}]


def test_bare_hold_then_a_next_step(scene: SceneSummary) -> None:
    g = goal_of("descend to 18 m and hold that depth, then head to the pinnacle", scene)
    assert task_dicts(g) == [{"action": "change_depth", "depth_m": 18.0},
                             {"action": "go_to_landmark", "landmark_id": "rock_1"}]


@pytest.mark.parametrize("command", [
    "descend to 25 m and hold there for 5 minutes",
    "dive to 30 m and hold for an hour",
    "go to the wreck and hold there",
])
def test_a_hold_with_a_duration_or_without_a_depth_change_is_still_asked_about(scene: SceneSummary,
                                                                                command: str) -> None:
    assert goal_of(command, scene).kind.value == "clarification"


# --- manoeuvre: a bare orbit noun after a journey circles the place just reached ----------------------------


@pytest.mark.parametrize(("command", "landmark"), [
    ("head to the pinnacle, then a loop", "rock_1"),
    ("go to the buoy and then do a circle", "buoy_1"),
    ("inspect the pipeline, then one full lap", "pipeline_1"),
    ("survey the soft coral reef, then a quick circle", "reef_2"),
])
def test_bare_orbit_noun_after_a_journey_circles_that_place(scene: SceneSummary, command: str,
                                                           landmark: str) -> None:
    """'go to the wreck, then a circle' had been a 50 m survey round the start position."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g)[-1] == {"action": "circle", "landmark_id": landmark, "turns": 1}
    assert g.end_state is not None and g.end_state.label() == f"landmark:{landmark}"


def test_bare_orbit_noun_names_its_own_object_or_counts(scene: SceneSummary) -> None:
    g = goal_of("go to the buoy, then a circle of the pinnacle", scene)
    assert task_dicts(g)[-1] == {"action": "circle", "landmark_id": "rock_1", "turns": 1}
    g = goal_of("go to the rock, then do a loop three times", scene)
    assert task_dicts(g)[-1] == {"action": "circle", "landmark_id": "rock_1", "turns": 3}


def test_bare_orbit_noun_after_no_place_is_not_an_orbit(scene: SceneSummary) -> None:
    g = goal_of("move forward 30 m, then a circle", scene)
    assert not any(t["action"] == "circle" for t in task_dicts(g))


# --- depth_speed_constraint: a motion said only with its speed after a task is that task's speed ------------


@pytest.mark.parametrize(("command", "expected", "speed"), [
    ("survey the pinnacle, moving at 2 knots",
     [{"action": "survey_area", "target_id": "rock_1", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}],
     1.029),
    ("go to the buoy at 6 m, travelling at 1.2 m/s", [{"action": "go_to_landmark", "landmark_id": "buoy_1",
                                                       "depth_m": 6.0}], 1.2),
    ("circle the wreck twice, going at 1 knot, then surface",
     [{"action": "circle", "landmark_id": "wreck_1", "turns": 2}, {"action": "surface"}], 0.514),
])
def test_moving_at_a_speed_after_a_task_is_its_speed(scene: SceneSummary, command: str,
                                                     expected: list[dict[str, object]], speed: float) -> None:
    """'inspect the wreck, moving at 1 knot' had added a default step forward (move_forward) after the inspection."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected
    assert g.constraints.speed_m_s == pytest.approx(speed, abs=1e-3)


def test_a_move_with_a_distance_and_speed_is_still_a_step(scene: SceneSummary) -> None:
    g = goal_of("go to the rock, then move 20 m at 1 knot", scene)
    assert task_dicts(g)[-1] == {"action": "move_forward", "distance_m": 20.0}


# --- constraint_clause: a band of depths ('between 10 and 40 m') is two limits ------------------------------


@pytest.mark.parametrize(("command", "expected", "lo", "hi"), [
    ("go to the pinnacle keeping between 15 and 35 m deep", [{"action": "go_to_landmark", "landmark_id": "rock_1"}],
     15.0, 35.0),
    ("transit the canyon, stay between 30 m and 12 m", [{"action": "transit_canyon", "region_id": "canyon"}],
     12.0, 30.0),
    ("survey the buoy at depths between 3 and 8 metres",
     [{"action": "survey_area", "target_id": "buoy_1", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}],
     3.0, 8.0),
    ("inspect the wreck while remaining between 50 ft and 120 ft, then surface",
     [{"action": "inspect_object", "landmark_id": "wreck_1"}, {"action": "surface"}], 15.24, 36.576),
])
def test_a_depth_band_is_a_min_and_a_max_depth(scene: SceneSummary, command: str, expected: list[dict[str, object]],
                                              lo: float, hi: float) -> None:
    """'staying between 10 and 40 m deep' had been split at its 'and': a go-to at 40 m and a dive to 10 m."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected
    assert g.constraints.min_depth_m == pytest.approx(lo)
    assert g.constraints.max_depth_m == pytest.approx(hi)


def test_between_without_a_limit_word_is_not_a_depth_band(scene: SceneSummary) -> None:
    g = goal_of("go to the rock, then forward between 10 and 20 m", scene)
    assert g.constraints.min_depth_m is None and g.constraints.max_depth_m is None


# --- units: 'N times' after a task said with its depth repeats the task with that depth ---------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("orbit the pinnacle at twelve metres, three times", [{"action": "circle", "landmark_id": "rock_1", "turns": 3,
                                                           "depth_m": 12.0}]),
    ("circle the wreck at a depth of 30 m, 2 times, then surface",
     [{"action": "circle", "landmark_id": "wreck_1", "turns": 2, "depth_m": 30.0}, {"action": "surface"}]),
])
def test_times_after_a_task_with_a_depth_keeps_the_depth(scene: SceneSummary, command: str,
                                                         expected: list[dict[str, object]]) -> None:
    """'circle the buoy at 8 m, four times' had been one orbit at 8 m and three at the operating depth."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected


def test_stop_at_the_exit_after_a_transit_at_a_depth_adds_nothing(scene: SceneSummary) -> None:
    g = goal_of("go through the gorge at 15 m, stop at the far end, then surface", scene)
    assert task_dicts(g) == [{"action": "transit_canyon", "region_id": "canyon", "depth_m": 15.0},
                             {"action": "surface"}]
