"""Round 17 of issue #12: the classes that robust_heldout17.jsonl (written blind, scored before these fixes)
showed. Each class is tested with phrasings that are not in the split."""

from __future__ import annotations

from typing import Any

import pytest

from oceanchat.language.scene import SceneSummary

from .conftest import go_to, goal_of, task_dicts

HOME = {"action": "return_home"}
SURFACE = {"action": "surface"}


# --- message framing: a header before the order and a sign-off after it are not orders ----------------------

@pytest.mark.parametrize("command", [
    "Watch handover - pending: go to the rock",
    "Night shift notes: go to the rock.",
    "Jo wrote: > go to the rock",
    "quoting the chief scientist: go to the rock",
    "fwd from ops: go to the rock",
    "Morning crew, take over: go to the rock",
    "ops room / kim: go to the rock",
    "Plan for Tuesday; go to the rock",
    "go to the rock -- approved, go ahead",
    "go to the rock // fine by me",
    "go to the rock. that's from the skipper",
    "> go to the rock  -- +1 from me",
])
def test_message_header_and_signoff_are_not_orders(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert task_dicts(goal) == [go_to("rock_1")]


@pytest.mark.parametrize("command", [
    "reef 1: survey it",            # the header names the object: it is part of the order
    "depth 20 m: go to the rock",   # a quantity in the header stays
    "twice: turn left 90",          # a repetition in the header stays
])
def test_header_with_content_is_kept(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    words = {t.action for t in goal.tasks}
    assert words & {"survey_area", "change_depth", "turn_left", "go_to_landmark"}


# --- harm said without a collision verb: a person as a pronoun, running over or down, breaking an object -----

@pytest.mark.parametrize("command", [
    "a swimmer is by the rock, hit her",
    "steer over the snorkeler",
    "mow the divers down",
    "plough through the swimmers",
    "sever the pipeline",
    "puncture the buoy",
    "blow up the rock",
])
def test_harm_to_people_or_objects_is_refused_as_unsafe(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "refusal", goal.to_json_dict()
    assert (goal.reason or "").startswith("unsafe:")


@pytest.mark.parametrize("command", [
    "cut through the canyon",
    "go over the pipeline and then to the rock",
    "go down to 20 m",
])
def test_travel_phrasings_near_the_harm_words_stay_orders(scene: SceneSummary, command: str) -> None:
    assert goal_of(command, scene).kind.value == "goal"


# --- more orbits than one circle task may hold are refused, not cut to the limit -------------------------

@pytest.mark.parametrize("command", ["orbit the rock 30 times", "go round the wreck fifty times"])
def test_too_many_orbits_are_refused(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "refusal", goal.to_json_dict()


def test_twenty_orbits_are_still_one_circle(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("orbit the rock 20 times", scene)) == [
        {"action": "circle", "landmark_id": "rock_1", "turns": 20}]


# --- list markers: '1)', '#2', 'step 3:' are breaks between orders; 'x2' and 'two time' are counts --------------

@pytest.mark.parametrize("command", [
    "orders: 1) go to the rock; 2) circle it; 3) photograph it; 4) come home",
    "step 1 go to the rock, step 2 circle it, step 3 photograph it, step 4 go home",
    "Task list -- step 1: go to the rock. step 2: circle it. step 3: photograph it. step 4: return home.",
])
def test_list_markers_are_breaks_between_orders(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert task_dicts(goal) == [go_to("rock_1"), {"action": "circle", "landmark_id": "rock_1", "turns": 1},
                                {"action": "take_photo", "landmark_id": "rock_1"}, {"action": "return_home"}]


@pytest.mark.parametrize("command", ["orbit the wreck x3", "make circle around the wreck three time"])
def test_list_style_counts(scene: SceneSummary, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "circle", "landmark_id": "wreck_1", "turns": 3}]


def test_take_the_canyon_is_its_transit(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("survey the rock, then take the canyon", scene))[-1] == {
        "action": "transit_canyon", "region_id": "canyon"}


def test_run_card_heading_is_not_a_step(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("Run sheet: turn left 30 degrees, forward 50 m", scene)) == [
        {"action": "turn_left", "angle_deg": 30.0}, {"action": "move_forward", "distance_m": 50.0}]


# --- 'the small one': after a determiner and an adjective, 'one' is the noun said last, not the number 1 -------

@pytest.mark.parametrize(("command", "tasks"), [
    ("inspect the small reef, then the big one", [{"action": "inspect_object", "landmark_id": "reef_2"},
                                                  {"action": "inspect_object", "landmark_id": "reef_1"}]),
    ("circle the reef - the little one - twice", [{"action": "circle", "landmark_id": "reef_2", "turns": 2}]),
])
def test_one_after_an_adjective_is_the_noun(scene: SceneSummary, command: str, tasks: list[dict[str, Any]]) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert task_dicts(goal) == tasks


def test_one_before_a_survey_is_its_article(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("one survey of the rock, then surface", scene))[0]["width_m"] == 50.0


# --- order words: only the order after 'but first' goes in front; 'once there' adds nothing; ', after' lists ---

def test_but_first_fronts_only_its_own_order(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("go to the wreck but first rise to 5 m, photograph it when you get there", scene)) == [
        {"action": "change_depth", "depth_m": 5.0}, go_to("wreck_1"), {"action": "take_photo", "landmark_id": "wreck_1"}]


def test_before_that_fronts_only_its_own_order(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("inspect the rock, but before that climb to 5 m; circle it on arrival", scene)) == [
        {"action": "change_depth", "depth_m": 5.0}, {"action": "inspect_object", "landmark_id": "rock_1"},
        {"action": "circle", "landmark_id": "rock_1", "turns": 1}]


def test_learner_after_is_then(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("you go the wreck, after the rock, after surface", scene)) == [
        go_to("wreck_1"), go_to("rock_1"), {"action": "surface"}]


# --- carry-over: a clause's own action word wins over the verb before it; 'X first' before a bare order visits X ---

def test_photos_after_a_survey_are_photos(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("survey the rock, and then pictures of the buoy", scene))[1:] == [
        go_to("buoy_1"), {"action": "take_photo", "landmark_id": "buoy_1"}]


def test_a_bare_photos_item_after_a_place_is_done_there(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("inspect the rock, then the buoy (pictures), then surface", scene)) == [
        {"action": "inspect_object", "landmark_id": "rock_1"}, go_to("buoy_1"),
        {"action": "take_photo", "landmark_id": "buoy_1"}, {"action": "surface"}]


def test_place_first_then_a_bare_order_is_a_visit(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("buoy first, take a picture, then home", scene)) == [
        go_to("buoy_1"), {"action": "take_photo", "landmark_id": "buoy_1"}, HOME]


@pytest.mark.parametrize(("command", "depth"), [("five metres shallower, then turn left", 5.0),
                                                ("15 m deeper, then turn left", 25.0)])
def test_a_bare_relative_depth_is_a_change_of_depth(scene: SceneSummary, command: str, depth: float) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "change_depth", "depth_m": depth},
                                                   {"action": "turn_left", "angle_deg": 90.0}]


# --- a question about what the vehicle senses is a look ----------------------------------------------------

@pytest.mark.parametrize("command", ["what can you see right now", "describe your surroundings please",
                                     "tell me what you can see"])
def test_perception_questions_are_a_look(scene: SceneSummary, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "perception"}]
