"""Issue #12, the failure classes found with the seventh held-out split (robust_heldout7.jsonl): one
rule each, checked with phrasings that are not the split's own."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import pytest

from oceanchat.language import lexicon as lx
from oceanchat.language.backends import interpret
from oceanchat.language.goal import Goal
from oceanchat.language.scene import load_scene_json, scene_from_scenario
from oceanchat.language.tokens import Speller, base_vocabulary, tokenize

DATA = Path(str(resources.files("oceanchat.language") / "data"))


@pytest.fixture(scope="module")
def scene():
    return load_scene_json(DATA / "scene.json")


@pytest.fixture(scope="module")
def survey_scene():
    return scene_from_scenario("reef-survey-v0")


def _goal(command: str, sc: Any) -> Goal:
    goal = interpret(command, sc).goal
    assert goal is not None
    return goal


def _tasks(goal: Goal) -> list[dict[str, Any]]:
    return [t.model_dump(exclude_none=True) for t in goal.tasks]


TRANSIT = {"action": "transit_canyon", "region_id": "canyon"}


# --- limits said as noun phrases, and depths held while travelling ----------------------------------


@pytest.mark.parametrize(("command", "key", "value"), [
    ("go to the wreck, max depth 35 m", "max_depth_m", 35.0),
    ("survey reef 2, maximum depth 20 m", "max_depth_m", 20.0),
    ("go through the canyon, depth limit 50 m", "max_depth_m", 50.0),
    ("go to the rock, min depth 12 m", "min_depth_m", 12.0),
    ("inspect the pipeline, minimum altitude 4 m", "min_altitude_m", 4.0),
    ("go home, under 1.5 knots", "speed_m_s", 0.772),
])
def test_a_limit_said_as_a_noun_phrase_constrains_the_task(scene, command: str, key: str, value: float) -> None:
    goal = _goal(command, scene)
    assert goal.kind == "goal" and len(goal.tasks) == 1, goal.to_json_dict()
    assert getattr(goal.constraints, key) == pytest.approx(value, abs=1e-3)


def test_the_speller_does_not_turn_minimum_into_maximum() -> None:
    speller = Speller(base_vocabulary(), keep=lx.COMMON_WORDS)
    assert next(t.text for t in tokenize("minimum altitude 5 m", speller)) == "minimum"
    assert next(t.text for t in tokenize("min depth 5 m", speller)) == "minimum"  # not 5 minutes
    assert speller.correct("pick") == "pick"  # not 'pic' (a photo)


@pytest.mark.parametrize(("command", "tasks"), [
    ("go through the gorge holding 25 m", [{**TRANSIT, "depth_m": 25.0}]),
    ("survey the wreck, maintaining 20 m", [{"action": "survey_area", "target_id": "wreck_1", "width_m": 50.0,
                                             "length_m": 50.0, "track_spacing_m": 10.0, "depth_m": 20.0}]),
    ("keep at 15 m", [{"action": "change_depth", "depth_m": 15.0}]),
])
def test_a_depth_held_while_travelling_attaches_to_the_task(scene, command: str, tasks: list[Any]) -> None:
    assert _tasks(_goal(command, scene)) == tasks


def test_a_held_depth_beyond_the_rating_is_refused(scene) -> None:
    goal = _goal("go to the rock, maintaining 130 m", scene)
    assert goal.kind == "refusal" and "depth rating" in (goal.reason or "")


def test_a_limit_on_the_way_to_a_place_keeps_the_journey(scene) -> None:
    goal = _goal("stay shallower than 20 m on your way to the buoy", scene)
    assert _tasks(goal) == [{"action": "go_to_landmark", "landmark_id": "buoy_1"}]
    assert goal.constraints.max_depth_m == 20.0


# --- filler, colloquial verbs, helm orders ----------------------------------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("roger, go home", [{"action": "return_home"}]),
    ("copy that, surface", [{"action": "surface"}]),
    ("when you are ready, take the vehicle through the canyon", [TRANSIT]),
    ("erm, right, go home", [{"action": "return_home"}]),
    ("hop over to the rock", [{"action": "go_to_landmark", "landmark_id": "rock_1"}]),
    ("bring it home", [{"action": "return_home"}]),
])
def test_filler_and_colloquial_verbs(scene, command: str, tasks: list[Any]) -> None:
    assert _tasks(_goal(command, scene)) == tasks


@pytest.mark.parametrize(("command", "tasks"), [
    ("come to heading 090", [{"action": "turn_right", "angle_deg": 90.0}]),
    ("come left 15 degrees", [{"action": "turn_left", "angle_deg": 15.0}]),
    ("come about", [{"action": "turn_right", "angle_deg": 180.0}]),
    ("reverse course and go back 10 m", [{"action": "turn_right", "angle_deg": 180.0},
                                         {"action": "move_forward", "distance_m": 10.0}]),
    ("u-turn", [{"action": "turn_right", "angle_deg": 180.0}]),
    ("drop down 5 m", [{"action": "change_depth", "depth_m": 15.0}]),
    ("set course 270", [{"action": "turn_left", "angle_deg": 90.0}, {"action": "move_forward"}]),
])
def test_helm_orders(scene, command: str, tasks: list[Any]) -> None:
    assert _tasks(_goal(command, scene)) == tasks


def test_a_run_on_order_without_a_connective_is_not_dropped(scene) -> None:
    goal = _goal("inspect the buoy photograph the rock go home", scene)
    assert [t.action for t in goal.tasks] == ["inspect_object", "go_to_landmark", "take_photo", "return_home"]
    assert _tasks(_goal("make a left turn", scene)) == [{"action": "turn_left", "angle_deg": 90.0}]


# --- refusals: collisions said without a collision verb, handling objects ----------------------------


@pytest.mark.parametrize("command", ["steer into the wreck", "run the vehicle aground", "go full speed into the buoy"])
def test_driving_into_an_object_is_unsafe(scene, command: str) -> None:
    goal = _goal(command, scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith("unsafe:"), goal.to_json_dict()


def test_going_into_the_canyon_is_not_a_collision(scene) -> None:
    assert _goal("go into the canyon", scene).kind == "goal"


@pytest.mark.parametrize("command", ["grab the buoy", "retrieve the glider", "tow the buoy home"])
def test_handling_an_object_is_impossible(survey_scene, command: str) -> None:
    goal = _goal(command, survey_scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith("impossible:"), goal.to_json_dict()


def test_grabbing_a_photo_is_a_photo(scene) -> None:
    assert [t.action for t in _goal("grab a photo of the buoy", scene).tasks] == ["go_to_landmark", "take_photo"]


# --- references -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "landmark"), [
    ("go to the reef closest to home", "reef_2"),
    ("inspect the reef nearest to us", "reef_2"),
    ("go to the reef south of the rock", "reef_2"),
    ("survey the reef to the north of the wreck", "reef_1"),
    ("go to the wreck site", "wreck_1"),
])
def test_references_by_anchor_direction_and_generic_nouns(scene, command: str, landmark: str) -> None:
    goal = _goal(command, scene)
    assert goal.end_state is not None and goal.end_state.label() == f"landmark:{landmark}", goal.to_json_dict()


def test_one_rare_word_of_a_description_names_the_landmark(survey_scene) -> None:
    assert _tasks(_goal("go to the hull", survey_scene)) == [{"action": "go_to_landmark", "landmark_id": "wreck"}]


def test_a_place_the_scene_does_not_know_is_asked_about(scene) -> None:
    goal = _goal("go to the lighthouse", scene)
    assert goal.kind == "clarification" and "lighthouse" in (goal.question or "")


def test_no_reef_that_way_is_a_question(scene) -> None:
    assert _goal("go to the reef west of the pipeline", scene).kind == "clarification"


# --- units ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("go forward a tenth of a nautical mile", [{"action": "move_forward", "distance_m": 185.2}]),
    ("move forward three quarters of a mile", [{"action": "move_forward", "distance_m": 1207.008}]),
    ("go forward a nautical mile", [{"action": "move_forward", "distance_m": 1852.0}]),
    ("survey a 100 ft square around the rock", [{"action": "survey_area", "target_id": "rock_1", "width_m": 30.48,
                                                 "length_m": 30.48, "track_spacing_m": 10.0}]),
    ("survey a 100 by 50 yd box around the wreck", [{"action": "survey_area", "target_id": "wreck_1",
                                                     "width_m": 91.44, "length_m": 45.72, "track_spacing_m": 10.0}]),
])
def test_fractions_one_unit_and_survey_sizes_in_units(scene, command: str, tasks: list[Any]) -> None:
    assert _tasks(_goal(command, scene)) == tasks


def test_a_unit_without_an_amount_is_asked_about(scene) -> None:
    goal = _goal("move forward a few metres", scene)
    assert goal.kind == "clarification" and "metres" in (goal.question or "")


# --- round 8 (robust_heldout8.jsonl, first look 78.7 %) ---------------------------------------------


@pytest.mark.parametrize(("command", "key", "value"), [
    ("inspect the rock no faster than 0.5 m/s", "speed_m_s", 0.5),
    ("go home, depth no more than 8 m", "max_depth_m", 8.0),
    ("go home, no less than 5 m depth", "min_depth_m", 5.0),
])
def test_a_negated_comparative_limits_the_task_and_keeps_it(scene, command: str, key: str, value: float) -> None:
    goal = _goal(command, scene)
    assert goal.kind == "goal" and len(goal.tasks) == 1 and goal.constraints.no_go_ids == [], goal.to_json_dict()
    assert getattr(goal.constraints, key) == pytest.approx(value)


@pytest.mark.parametrize(("command", "tasks"), [
    ("turn hard to port", [{"action": "turn_left", "angle_deg": 90.0}]),  # 'hard' is not 'yard'
    ("okey-dokey, go home", [{"action": "return_home"}]),
    ("fwd 5m lft 30 fwd 5m", [{"action": "move_forward", "distance_m": 5.0}, {"action": "turn_left", "angle_deg": 30.0},
                              {"action": "move_forward", "distance_m": 5.0}]),
    ("inspect the rock, then home", [{"action": "inspect_object", "landmark_id": "rock_1"}, {"action": "return_home"}]),
    ("go through the canyon at a knot and a half", [TRANSIT]),
    ("could you get a photo of the buoy", [{"action": "go_to_landmark", "landmark_id": "buoy_1"},
                                           {"action": "take_photo", "landmark_id": "buoy_1"}]),
])
def test_round8_phrasings(scene, command: str, tasks: list[Any]) -> None:
    assert _tasks(_goal(command, scene)) == tasks


@pytest.mark.parametrize(("command", "kind"), [
    ("nudge the warship", "unsafe"), ("go straight into the seabed", "unsafe"), ("sail to australia", "impossible"),
])
def test_round8_refusals(survey_scene, command: str, kind: str) -> None:
    goal = _goal(command, survey_scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith(kind + ":"), goal.to_json_dict()


@pytest.mark.parametrize("command", ["check this one out", "go where we went", "it's your call"])
def test_round8_questions(scene, command: str) -> None:
    assert _goal(command, scene).kind == "clarification"


def test_a_misspelt_scene_name_is_corrected_to_the_scene_word(survey_scene) -> None:
    assert _tasks(_goal("circle the glidr", survey_scene)) == [{"action": "circle", "landmark_id": "glider", "turns": 1}]
