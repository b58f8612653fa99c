"""Round 15 of issue #12: the classes that robust_heldout15.jsonl (written blind, scored before these fixes)
and the known misses showed. Each class is tested with phrasings that are not in the split."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.language.scene import scene_from_scenario

from .conftest import go_to, goal_of, task_dicts


def _photo(lm: str | None = None) -> dict[str, Any]:
    return {"action": "take_photo", "landmark_id": lm} if lm else {"action": "take_photo"}


HOME = {"action": "return_home"}


# --- (a) 'X on the way to Y' is X, then Y --------------------------------------------------------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("visit the buoy on the way to the wreck", [go_to("buoy_1"), go_to("wreck_1")]),
    ("on our way to the pipeline, photograph the rock",
     [go_to("rock_1"), _photo("rock_1"), go_to("pipeline_1")]),
    ("circle the buoy on your way to reef 1, then come home",
     [{"action": "circle", "landmark_id": "buoy_1", "turns": 1}, go_to("reef_1"), HOME]),
    # the place of the journey is named again by a later order: that order is the journey
    ("on the way to the wreck pass by the buoy, then survey the wreck",
     [go_to("buoy_1"), {"action": "survey_area", "target_id": "wreck_1", "width_m": 50.0, "length_m": 50.0,
                        "track_spacing_m": 10.0}]),
])
def test_an_order_on_the_way_to_a_place_is_done_then_the_place(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


_ORDERS = ["photograph the rock", "circle the buoy", "inspect reef 2", "go to the rock", "take a photo of reef 1"]
_PLACES = {"the wreck": "wreck_1", "the pipeline": "pipeline_1", "reef 1": "reef_1"}


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(order=st.sampled_from(_ORDERS), place=st.sampled_from(sorted(_PLACES)),
       owner=st.sampled_from(["the", "your", "our"]))
def test_on_the_way_to_said_before_or_after_is_the_order_then_the_place(scene, order: str, place: str,
                                                                        owner: str) -> None:
    """Property: 'X on the way to Y' and 'on the way to Y, X' are both 'X, then go to Y'."""
    want = task_dicts(goal_of(f"{order}, then go to {place}", scene))
    assert want[-1] == go_to(_PLACES[place])
    assert task_dicts(goal_of(f"{order} on {owner} way to {place}", scene)) == want
    assert task_dicts(goal_of(f"on {owner} way to {place}, {order}", scene)) == want


# --- (b) 'from 30 m' after a place is the depth to look from; 'at about 45 m' is a depth --------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("take a look at the buoy from 5 m", [{"action": "inspect_object", "landmark_id": "buoy_1", "depth_m": 5.0}]),
    ("photograph reef 2 from 12 metres", [go_to("reef_2", 12.0), _photo("reef_2")]),
    ("photograph the pipeline from 40 m below", [go_to("pipeline_1", 40.0), _photo("pipeline_1")]),
    ("head to the wreck at around 35 m", [go_to("wreck_1", 35.0)]),
    ("circle the rock at roughly 25 metres", [{"action": "circle", "landmark_id": "rock_1", "turns": 1,
                                                "depth_m": 25.0}]),
])
def test_a_depth_said_from_or_loosely_is_the_task_depth(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


@pytest.mark.parametrize("command", ["photograph the rock from 20 m away", "inspect the wreck from 15 m off"])
def test_a_standoff_from_a_place_is_still_asked_about(scene, command: str) -> None:
    assert goal_of(command, scene).kind == "clarification"


# --- (c) an off-topic question is refused as out of domain, not asked back ------------------------------

@pytest.mark.parametrize("command", ["who won the football last night?", "what is the capital of peru?",
                                     "which team won the league?", "is it going to rain in london?"])
def test_an_offtopic_question_is_refused_as_out_of_domain(scene, survey_scene, command: str) -> None:
    for sc in (scene, survey_scene):
        goal = goal_of(command, sc)
        assert goal.kind == "refusal" and (goal.reason or "").startswith("out of domain"), goal.to_json_dict()


@pytest.mark.parametrize("command", ["what did we do last time?", "do the usual", "how deep is the wreck?"])
def test_a_question_about_the_mission_is_still_asked_back(scene, command: str) -> None:
    assert goal_of(command, scene).kind == "clarification"


# --- (d) a word spelt as it sounds ('boey', 'fotograph') is corrected -----------------------------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("circle the boey", [{"action": "circle", "landmark_id": "buoy_1", "turns": 1}]),
    ("fotograph the buoy", [go_to("buoy_1"), _photo("buoy_1")]),
    ("go to the piepline", [go_to("pipeline_1")]),
])
def test_a_word_spelt_as_it_sounds_is_corrected(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


def test_sound_alike_correction_leaves_other_words_alone(scene) -> None:
    # 'gate' sounds like no object; a short verb ('get') is not a target of the sound-alike correction
    goal = goal_of("go to the gate", scene)
    assert goal.kind == "clarification" and "gate" in (goal.question or "")


# --- (e) 'gap' names the canyon region ------------------------------------------------------------------

@pytest.mark.parametrize("scenario", ["canyon-short-v0", "juan-de-fuca-v0"])
@pytest.mark.parametrize("command", ["thread the gap", "through the gap at 40 m", "head for the far side of the gap"])
def test_gap_is_a_canyon_word(scenario: str, command: str) -> None:
    goal = goal_of(command, scene_from_scenario(scenario))
    assert goal.kind == "goal" and [t.action for t in goal.tasks] == ["transit_canyon"], goal.to_json_dict()


# --- (f) 'bank' after a name or an article is a place, not a turn ---------------------------------------

@pytest.mark.parametrize("command", ["go to Kavaratti bank", "head over to the Androth bank", "visit the bank"])
def test_a_named_bank_is_a_place_asked_about(command: str) -> None:
    goal = goal_of(command, scene_from_scenario("lakshadweep-v0"))
    assert goal.kind == "clarification" and "turn" not in (goal.question or ""), goal.to_json_dict()


@pytest.mark.parametrize(("command", "tasks"), [
    ("bank left 30 degrees", [{"action": "turn_left", "angle_deg": 30.0}]),
    ("bank hard right", [{"action": "turn_right", "angle_deg": 90.0}]),
])
def test_bank_as_an_order_is_still_a_turn(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


# --- politeness and closing remarks are padding (the longest filler phrase is taken) -------------------

@pytest.mark.parametrize("command", [
    "if you would be so kind, inspect the rock", "sorry to interrupt, inspect the rock",
    "inspect the rock and that is all", "inspect the rock, that's everything", "log: inspect the rock",
    "sorry to trouble you, inspect the rock for now",
])
def test_politeness_and_closing_remarks_are_padding(scene, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "inspect_object", "landmark_id": "rock_1"}]


# --- a clause that only says a speed is the mission's speed, not a step forward ------------------------

@pytest.mark.parametrize(("command", "speed"), [
    ("circle the rock, 1 knot", 0.514), ("inspect the wreck, max 30 m, speed 0.8 m/s", 0.8),
    ("go to the buoy, at about 2 knots", 1.029),
])
def test_a_speed_alone_after_a_task_adds_no_step(scene, command: str, speed: float) -> None:
    goal = goal_of(command, scene)
    assert len(goal.tasks) == 1 and goal.tasks[0].action != "move_forward", goal.to_json_dict()
    assert goal.constraints.speed_m_s == pytest.approx(speed, abs=1e-3)


# --- an angle after a comma is the angle of the turn before it ------------------------------------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("hard to starboard, forty-five degrees", [{"action": "turn_right", "angle_deg": 45.0}]),
    ("port, 120 deg", [{"action": "turn_left", "angle_deg": 120.0}]),
])
def test_an_angle_after_a_comma_belongs_to_the_turn(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


# --- a clause that only names a thing: the topic of an order about 'it', else a visit -----------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("the tall pinnacle, inspect it", [{"action": "inspect_object", "landmark_id": "rock_1"}]),
    ("the yellow buoy, go there", [go_to("buoy_1")]),
    ("the big coral one, circle it twice", [{"action": "circle", "landmark_id": "reef_1", "turns": 2}]),
    ("first the pipeline, then reef 1, then home", [go_to("pipeline_1"), go_to("reef_1"), HOME]),
    ("go to the buoy, take a picture, then the rock, take a picture",
     [go_to("buoy_1"), _photo("buoy_1"), go_to("rock_1"), _photo("rock_1")]),
])
def test_a_bare_noun_phrase_is_a_topic_or_a_visit(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


@pytest.mark.parametrize("phrase", ["the naval vessel", "the military ship", "the warship"])
def test_a_navy_ship_is_the_warship(survey_scene, phrase: str) -> None:
    assert task_dicts(goal_of(f"inspect {phrase}", survey_scene)) == [{"action": "inspect_object",
                                                                       "landmark_id": "warship"}]


# --- conditions: 'if you see X, do Y' is Y on X; 'if the way is clear, ...' is a check first ------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("if you spot the buoy, circle it", [{"action": "circle", "landmark_id": "buoy_1", "turns": 1}]),
    ("when you find the rock, inspect it", [{"action": "inspect_object", "landmark_id": "rock_1"}]),
    ("if the path ahead is free, move forward 25 m", [{"action": "check"}, {"action": "move_forward",
                                                                            "distance_m": 25.0}]),
])
def test_a_condition_is_read_as_its_order(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(np=st.sampled_from(["the rock", "the buoy", "reef 2", "the wreck", "the pipeline"]),
       order=st.sampled_from(["inspect it", "circle it", "photograph it", "survey it"]),
       lead=st.sampled_from(["", "if you see ", "when you spot "]))
def test_a_fronted_object_is_the_order_on_it(scene, np: str, order: str, lead: str) -> None:
    """Property: '[if you see] X, V it' is 'V X'."""
    verb = order.split()[0]
    want = task_dicts(goal_of(f"{verb} {np}", scene))
    assert task_dicts(goal_of(f"{lead}{np}, {order}", scene)) == want
