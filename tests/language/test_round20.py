"""Round 20 of issue #12: the classes that robust_heldout20.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 20."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import SceneSummary

from .conftest import ISSUE12_CLASSES, goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))


def test_split_20_stays_above_its_floor() -> None:
    """Split 20 (177 commands in issue 12's own classes, written blind): first look 96.6 % (171 of 177; kind 98.3 %),
    98.9 % (175 of 177) after these fixes; the floor sits just under that, so that a regression shows."""
    report = run_language_eval(DATA / "robust_heldout20.jsonl")
    assert report["n"] == 177
    assert set(report["per_category"]) == ISSUE12_CLASSES
    assert report["exact_match"] >= 0.98, report["failures"]

# --- filler_politeness: a greeting with its 'there' or 'again' is padding -----------------------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("hello there, circle the buoy twice", [{"action": "circle", "landmark_id": "buoy_1", "turns": 2}]),
    ("howdy there! head for the pinnacle", [{"action": "go_to_landmark", "landmark_id": "rock_1"}]),
    ("hiya again, inspect the pipeline please", [{"action": "inspect_object", "landmark_id": "pipeline_1"}]),
    ("morning there, go home", [{"action": "return_home"}]),
])
def test_greeting_there_is_padding(scene: SceneSummary, command: str, expected: list[dict[str, object]]) -> None:
    """'hello there' had been asked about ('I did not understand the part 'hello there''); 'hi there' was padding."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected


def test_there_as_a_place_is_still_asked_about(scene: SceneSummary) -> None:
    assert goal_of("go there", scene).kind.value == "clarification"
    g = goal_of("go to the rock and take a photo there", scene)
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "rock_1"},
                             {"action": "take_photo", "landmark_id": "rock_1"}]


# --- unit_consumed: a survey's size said after it, each side named by its word -------------------------------


def _survey(target: str, width: float, length: float, spacing: float = 10.0) -> dict[str, object]:
    return {"action": "survey_area", "target_id": target, "width_m": width, "length_m": length,
            "track_spacing_m": spacing}


@pytest.mark.parametrize(("command", "expected"), [
    ("survey the pinnacle, 30 m long and 70 m wide", [_survey("rock_1", 70.0, 30.0)]),
    ("survey a patch 60 m across and 120 m long over the pipeline", [_survey("pipeline_1", 60.0, 120.0)]),
    ("survey reef 2 25 m wide and 45 m long, then come home", [_survey("reef_2", 25.0, 45.0),
                                                               {"action": "return_home"}]),
    ("survey the buoy, 80 m square", [_survey("buoy_1", 80.0, 80.0)]),
    ("survey the rock, tracks 4 m apart", [_survey("rock_1", 50.0, 50.0, 4.0)]),
    ("survey the wreck 150 by 60 m and lines 8 m apart", [_survey("wreck_1", 150.0, 60.0, 8.0)]),
])
def test_survey_size_said_after_the_survey_is_its_size(scene: SceneSummary, command: str,
                                                       expected: list[dict[str, object]]) -> None:
    """'survey the wreck, 40 m wide and 90 m long': each part had been a clause of its own and asked about
    ('what should 'wide' mean here?')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected


def test_survey_size_with_its_depth_keeps_the_depth(scene: SceneSummary) -> None:
    g = goal_of("survey the pipeline, 30 m wide and 200 m long at 55 m", scene)
    assert task_dicts(g) == [{**_survey("pipeline_1", 30.0, 200.0), "depth_m": 55.0}]
    assert goal_of("survey the pipeline, 30 m wide and 200 m long at 155 m", scene).kind.value == "refusal"


def test_a_width_after_a_journey_is_still_asked_about(scene: SceneSummary) -> None:
    """Only a survey has a size: 'go to the wreck, 40 m wide' names a part no task uses."""
    assert goal_of("head to the wreck, 40 m wide", scene).kind.value == "clarification"


# --- long_mission: a next step said by its joining verb ('follow up with', 'finish off with') ----------------


@pytest.mark.parametrize(("command", "expected"), [
    ("head to the rock, follow that with a photo of it", [{"action": "go_to_landmark", "landmark_id": "rock_1"},
                                                          {"action": "take_photo", "landmark_id": "rock_1"}]),
    ("go to the buoy and finish off with a lap of it", [{"action": "go_to_landmark", "landmark_id": "buoy_1"},
                                                        {"action": "circle", "landmark_id": "buoy_1", "turns": 1}]),
    ("inspect reef 2, follow up by surveying the pinnacle",
     [{"action": "inspect_object", "landmark_id": "reef_2"},
      {"action": "survey_area", "target_id": "rock_1", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}]),
    ("go to the wreck at 35 m, wrap up with a picture, then surface",
     [{"action": "go_to_landmark", "landmark_id": "wreck_1", "depth_m": 35.0},
      {"action": "take_photo", "landmark_id": "wreck_1"}, {"action": "surface"}]),
])
def test_follow_up_with_opens_the_next_step(scene: SceneSummary, command: str,
                                            expected: list[dict[str, object]]) -> None:
    """'follow up with a survey of it' had been read as 'follow' (go to) the wreck again, the survey dropped."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == expected


def test_follow_a_thing_is_still_a_journey(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("follow the pipeline", scene)) == [{"action": "go_to_landmark",
                                                                   "landmark_id": "pipeline_1"}]


# --- manoeuvre: the order that ends the mission closes a repeated block -------------------------------------


@pytest.mark.parametrize(("command", "last"), [
    ("repeat 3 times: fwd 10 m, turn left, then come home", {"action": "return_home"}),
    ("do this twice: circle the buoy and then go to the rock, then head back home please", {"action": "return_home"}),
    ("repeat twice: go fwd 25 m then turn left 90 deg, finally surface", {"action": "surface"}),
])
def test_ending_order_after_a_repeated_block_is_done_once(scene: SceneSummary, command: str,
                                                          last: dict[str, object]) -> None:
    """'repeat twice: forward 15 m then turn right 90 deg, then surface' had surfaced inside each round."""
    tasks = task_dicts(goal_of(command, scene))
    assert tasks[-1] == last
    assert tasks.count(last) == 1, tasks
    assert len(tasks) % 2 == 1


def test_a_single_step_block_with_a_surface_still_repeats_it(scene: SceneSummary) -> None:
    """'repeat twice: dive to 20 m, then surface' is a yo-yo: both steps, twice."""
    assert task_dicts(goal_of("repeat twice: dive to 30 m, then surface", scene)) == [
        {"action": "change_depth", "depth_m": 30.0}, {"action": "surface"},
        {"action": "change_depth", "depth_m": 30.0}, {"action": "surface"}]
