"""Round 19 of issue #12: the classes that robust_heldout19.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 19."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import SceneSummary

from .conftest import ISSUE12_CLASSES, goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))


def test_split_19_stays_above_its_floor() -> None:
    """Split 19 (180 commands in issue 12's own classes, written blind): first look 96.7 % (174 of 180; kind 97.2 %),
    100 % after these fixes; the floor sits just under that, so that a regression shows."""
    report = run_language_eval(DATA / "robust_heldout19.jsonl")
    assert report["n"] == 180
    assert set(report["per_category"]) == ISSUE12_CLASSES
    assert report["exact_match"] >= 0.99, report["failures"]

# --- the spelling corrector: a closer base word beats a scene word that only sounds alike -----------


@pytest.mark.parametrize(("command", "expected"), [
    ("cirle the wreck", [{"action": "circle", "landmark_id": "wreck_1", "turns": 1}]),
    ("cirle the pinnacle three times", [{"action": "circle", "landmark_id": "rock_1", "turns": 3}]),
])
def test_one_letter_typo_of_a_verb_is_not_a_sound_alike_scene_noun(scene: SceneSummary, command: str,
                                                                   expected: list[dict[str, object]]) -> None:
    """'cirle' is one letter from 'circle'; it had become the scene's 'coral' (same consonants, two letters off)."""
    assert task_dicts(goal_of(command, scene)) == expected


def test_scene_noun_typo_still_goes_to_the_scene_word(scene: SceneSummary) -> None:
    g = goal_of("head to the pinacle", scene)
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "rock_1"}]


# --- constraint_clause: a limit said as 'no <descent> beyond N m', joined by 'with' or by nothing ------------


@pytest.mark.parametrize(("command", "action", "limit"), [
    ("go to the wreck with no descent below 30 m", "go_to_landmark", 30.0),
    ("survey the pinnacle, no dives below 38 m", "survey_area", 38.0),
    ("inspect the pipeline no going past 55 m", "inspect_object", 55.0),
])
def test_no_descent_beyond_is_a_depth_limit_on_the_task(scene: SceneSummary, command: str, action: str,
                                                        limit: float) -> None:
    """The whole clause had been read as a negated constraint, and the task dropped ('What should the vehicle do?')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert [t["action"] for t in task_dicts(g)] == [action]
    assert g.constraints.max_depth_m == limit


def test_with_no_speed_over_is_a_speed_limit(scene: SceneSummary) -> None:
    g = goal_of("head to the buoy with no speed over 1 knot", scene)
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "buoy_1"}]
    assert g.constraints.speed_m_s == pytest.approx(0.514, abs=1e-3)


# --- filler_politeness: a verdict on the request ('that would be great') is padding -------------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("survey the pinnacle, that'd be brilliant",
     [{"action": "survey_area", "target_id": "rock_1", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}]),
    ("it'd be great if you could inspect the wreck", [{"action": "inspect_object", "landmark_id": "wreck_1"}]),
    ("descend to 12 m which would be super helpful", [{"action": "change_depth", "depth_m": 12.0}]),
    ("go to the buoy, that would be nice, then surface",
     [{"action": "go_to_landmark", "landmark_id": "buoy_1"}, {"action": "surface"}]),
])
def test_that_would_be_great_is_padding(scene: SceneSummary, command: str, expected: list[dict[str, object]]) -> None:
    """'that would be great' after a depth had been read as a reference ('Where do you mean by that?')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected


# --- come up / bring her up: to the surface; a bare 'go up' is asked about, never a move forward -------------


@pytest.mark.parametrize(("command", "expected"), [
    ("inspect the pinnacle and come back up", ["inspect_object", "surface"]),
    ("bring her up", ["surface"]),
    ("come up, then head home", ["surface", "return_home"]),
])
def test_come_up_is_to_the_surface(scene: SceneSummary, command: str, expected: list[str]) -> None:
    """As 'pop up' is: it had been asked about ('To what depth?') or, alone, refused as off-topic."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert [t["action"] for t in task_dicts(g)] == expected


@pytest.mark.parametrize(("command", "depth"), [("come up 3 m", 7.0), ("come up to 6 m", 6.0)])
def test_come_up_by_or_to_a_depth_stays_a_rise(scene: SceneSummary, command: str, depth: float) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "change_depth", "depth_m": depth}]


@pytest.mark.parametrize("command", ["go up", "swim back up a bit", "move straight up"])
def test_bare_go_up_is_asked_about_not_a_move_forward(scene: SceneSummary, command: str) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert "depth" in (g.question or "")


def test_go_up_to_a_place_is_still_a_journey(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("go up to the wreck", scene)) == [{"action": "go_to_landmark", "landmark_id": "wreck_1"}]


# --- 'go there' where the vehicle already is adds nothing, after any task at that place --------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("inspect the rock, then go there", [{"action": "inspect_object", "landmark_id": "rock_1"}]),
    ("orbit the buoy, snap a photo, then head over there",
     [{"action": "circle", "landmark_id": "buoy_1", "turns": 1}, {"action": "take_photo", "landmark_id": "buoy_1"}]),
])
def test_there_where_the_vehicle_already_is_adds_nothing(scene: SceneSummary, command: str,
                                                         expected: list[dict[str, object]]) -> None:
    """As after a journey there ('go to the buoy, then go over there'); it had added a second journey."""
    assert task_dicts(goal_of(command, scene)) == expected


def test_there_after_moving_away_goes_back(scene: SceneSummary) -> None:
    g = goal_of("go to the wreck, move forward 20 m, then go there", scene)
    assert [t["action"] for t in task_dicts(g)] == ["go_to_landmark", "move_forward", "go_to_landmark"]


# --- bare_reference: 'the spot', 'the place' with nothing saying which is asked about ------------------------


@pytest.mark.parametrize("command", ["survey the spot", "go to the spot", "move to the point please"])
def test_the_spot_with_nothing_saying_which_is_asked_about(scene: SceneSummary, command: str) -> None:
    """They had been a survey round the vehicle and a default step forward."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert "Which" in (g.question or "")


@pytest.mark.parametrize(("command", "expected"), [
    ("survey the area", [{"action": "survey_area", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}]),
    ("head to the spot by the pipeline", [{"action": "go_to_landmark", "landmark_id": "pipeline_1"}]),
])
def test_an_area_or_a_spot_said_where_stays_a_task(scene: SceneSummary, command: str,
                                                   expected: list[dict[str, object]]) -> None:
    assert task_dicts(goal_of(command, scene)) == expected


# --- manoeuvre: a relative depth change counts from the depth the task before it held ------------------------


@pytest.mark.parametrize(("command", "depth"), [
    ("head to the pinnacle at fifteen metres then rise 5 m", 10.0),
    ("orbit the buoy at 8 m, then descend 4 m", 12.0),
    ("go to the wreck then descend 5 m", 15.0),  # no depth said for the journey: from the start depth (10 m)
])
def test_relative_depth_after_a_held_depth(scene: SceneSummary, command: str, depth: float) -> None:
    """It had counted from the start depth (10 m) even after 'at 15 m', silently wrong."""
    assert task_dicts(goal_of(command, scene))[-1] == {"action": "change_depth", "depth_m": depth}


def test_relative_depth_beyond_the_rating_after_a_held_depth_is_refused(scene: SceneSummary) -> None:
    g = goal_of("go to the wreck at 90 m then descend 20 m", scene)
    assert g.kind.value == "refusal" and "impossible" in (g.reason or ""), g


# --- refusal_reason: 'blow X up' (the particle after its object) is unsafe, as 'blow up X' is ---------------


@pytest.mark.parametrize("command", ["blow the pipeline up", "survey the reef_1, then blow the wreck up"])
def test_blow_the_thing_up_is_unsafe(scene: SceneSummary, command: str) -> None:
    """It had been asked about ('I did not understand ...'), not refused for safety."""
    g = goal_of(command, scene)
    assert g.kind.value == "refusal" and "unsafe" in (g.reason or ""), g


# --- filler_politeness: 'with no delay', 'without fuss' are padding; 'come up top' is to the surface ---------


@pytest.mark.parametrize(("command", "expected"), [
    ("inspect the rock with no delay", [{"action": "inspect_object", "landmark_id": "rock_1"}]),
    ("head to the buoy without fuss, at 6 m", [{"action": "go_to_landmark", "landmark_id": "buoy_1", "depth_m": 6.0}]),
    ("circle the wreck then come back up top",
     [{"action": "circle", "landmark_id": "wreck_1", "turns": 1}, {"action": "surface"}]),
])
def test_padding_of_haste_and_come_up_top(scene: SceneSummary, command: str,
                                          expected: list[dict[str, object]]) -> None:
    """'with no fuss' had been a negated clause (the wreck avoided, or the task dropped); 'come up top' off-topic."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected
    assert not g.constraints.no_go_ids
