"""Round 16 of issue #12: the classes that robust_heldout16.jsonl (written blind, scored before these fixes)
showed. Each class is tested with phrasings that are not in the split."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.language.scene import SceneSummary

from .conftest import go_to, goal_of, task_dicts

HOME = {"action": "return_home"}
SURFACE = {"action": "surface"}


# --- radio procedure: the call, the caller and the procedure words are not orders ------------------------

@pytest.mark.parametrize("command", [
    "OceanChat, this is topside, go to the rock, over",
    "Surface control to OceanChat: go to the rock. Over.",
    "oceanchat, bridge. go to the rock, how do you copy, over",
    "Break, break. OceanChat, go to the rock, over and out",
    "OceanChat, roger, wilco, go to the rock, out",
    "AUV, this is ops, roger your last, now go to the rock, over",
])
def test_radio_call_and_prowords_are_not_orders(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert task_dicts(goal) == [go_to("rock_1")]


@pytest.mark.parametrize(("command", "depth"), [
    ("descend to three five metres", 35.0),
    ("dive to four zero m", 40.0),
    ("go to the wreck at two five metres", 25.0),
])
def test_radio_digits_said_one_by_one(scene: SceneSummary, command: str, depth: float) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal"
    assert goal.tasks[-1].depth_m == depth  # type: ignore[union-attr]


def test_radio_heading_digit_by_digit(scene: SceneSummary) -> None:
    goal = goal_of("come left to heading two seven zero", scene)
    assert task_dicts(goal) == [{"action": "turn_left", "angle_deg": 90.0}]


@pytest.mark.parametrize(("command", "turn"), [
    ("turn left onto heading 300", {"action": "turn_left", "angle_deg": 60.0}),
    ("come right to course 045", {"action": "turn_right", "angle_deg": 45.0}),
    ("swing right to heading 315", {"action": "turn_right", "angle_deg": 315.0}),  # the long way, as said
])
def test_a_side_and_a_heading_turn_that_way_onto_it(scene: SceneSummary, command: str, turn: dict[str, Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == [turn]


def test_two_number_words_without_a_unit_stay_two_numbers(scene: SceneSummary) -> None:
    # "reef two three times" is reef 2, three turns (not 23 of anything)
    goal = goal_of("orbit reef two three times", scene)
    assert task_dicts(goal) == [{"action": "circle", "landmark_id": "reef_2", "turns": 3}]


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(tens=st.integers(min_value=1, max_value=9), units=st.integers(min_value=0, max_value=9))
def test_radio_depth_property(scene: SceneSummary, tens: int, units: int) -> None:
    words = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "niner"]
    goal = goal_of(f"OceanChat, ops, descend to {words[tens]} {words[units]} metres, over", scene)
    assert task_dicts(goal) == [{"action": "change_depth", "depth_m": float(10 * tens + units)}]


def test_report_back_is_not_an_order(scene: SceneSummary) -> None:
    goal = goal_of("survey the wreck and report back", scene)
    assert [t["action"] for t in task_dicts(goal)] == ["survey_area"]


# --- a story told before the order is context, not a command -------------------------------------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("The tide was against us all morning and the crew are tired, anyway, circle the buoy twice",
     [{"action": "circle", "landmark_id": "buoy_1", "turns": 2}]),
    ("Our client rang this morning, she was worried about the gas line. Long story short: inspect the pipeline",
     [{"action": "inspect_object", "landmark_id": "pipeline_1"}]),
    ("The skipper thinks the weather will hold, so survey the wreck and then head home",
     [{"action": "survey_area", "target_id": "wreck_1", "width_m": 50.0, "length_m": 50.0,
       "track_spacing_m": 10.0}, HOME]),
    ("I have been asked by the harbour master, who is very nice, for the vehicle to go to reef 2",
     [go_to("reef_2")]),
])
def test_backstory_before_the_order_is_dropped(scene: SceneSummary, command: str, tasks: list[dict[str, Any]]) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert task_dicts(goal) == tasks


@pytest.mark.parametrize("command", [
    # a limit in the story is kept (and so is the whole story): never silently dropped
    "the harbour master says we are to stay above 20 m, anyway, go to the wreck",
    "the divers are working at 30 m today, so go to the wreck",
])
def test_a_story_with_a_limit_or_a_quantity_is_not_dropped(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    if goal.kind.value == "goal":
        assert goal.constraints.max_depth_m is not None or any(
            getattr(t, "depth_m", None) is not None for t in goal.tasks), task_dicts(goal)


def test_the_order_referring_back_into_the_story_keeps_it(scene: SceneSummary) -> None:
    # the story is not dropped when 'it' needs it: asked about (as before this round), never 'inspect it' alone
    goal = goal_of("the wreck has shifted in the storm, inspect it", scene)
    assert goal.kind.value == "clarification" or task_dicts(goal) == [{"action": "inspect_object", "landmark_id": "wreck_1"}]
    assert "it'" not in (goal.question or "")


# --- 'there' said before the place is named, and 'go there' after it ------------------------------------

def test_there_before_the_place_is_named(scene: SceneSummary) -> None:
    goal = goal_of("head over there and inspect the pipeline", scene)
    assert [t["action"] for t in task_dicts(goal)] in (["inspect_object"], ["go_to_landmark", "inspect_object"])
    assert all(t.get("landmark_id") == "pipeline_1" for t in task_dicts(goal))


def test_go_there_after_going_is_one_journey(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("go to the buoy, then go over there", scene)) == [go_to("buoy_1")]


# --- a checklist on one line: bullets, arrows, slashes, lettered and bracketed items ----------------------

SURVEY_WRECK = {"action": "survey_area", "target_id": "wreck_1", "width_m": 50.0, "length_m": 50.0,
                "track_spacing_m": 10.0}


@pytest.mark.parametrize("command", [
    "\u25aa survey the wreck \u25aa circle the buoy \u25aa home",
    "survey the wreck => circle the buoy => home",
    "survey the wreck \u2192 circle the buoy \u2192 home",
    "survey the wreck / circle the buoy / home",
    "to do: (a) survey the wreck (b) circle the buoy (c) home",
    "jobs: (1) survey the wreck (2) circle the buoy (3) home",
])
def test_one_line_checklist_items_are_orders(scene: SceneSummary, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert task_dicts(goal) == [SURVEY_WRECK, {"action": "circle", "landmark_id": "buoy_1", "turns": 1}, HOME]


def test_a_bracketed_reef_number_is_not_a_list_item() -> None:
    from oceanchat.language.tokens import normalize

    assert ";" not in normalize("go to reef 2 (the small one) then home")
    assert ";" not in normalize("survey reef 1 (a) quickly")


# --- slang: a look, going home, urging, the route taken fast ----------------------------------------------

@pytest.mark.parametrize("command", ["have a gander at the wreck", "take a dekko at the wreck",
                                     "have a shufti at the wreck"])
def test_slang_for_a_look_is_a_look(scene: SceneSummary, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "inspect_object", "landmark_id": "wreck_1"}]


@pytest.mark.parametrize("command", ["nick off home", "clear off home, we are done", "shoot through home, mate"])
def test_slang_for_going_home(scene: SceneSummary, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [HOME]


@pytest.mark.parametrize("verb", ["hit", "shoot", "run", "thread", "zip through"])
def test_a_route_taken_fast_is_a_transit(scene: SceneSummary, verb: str) -> None:
    goal = goal_of(f"{verb} the canyon, then surface", scene)
    assert task_dicts(goal) == [{"action": "transit_canyon", "region_id": "canyon"}, SURFACE]


def test_hitting_an_object_is_still_refused(scene: SceneSummary) -> None:
    assert goal_of("hit the pipeline", scene).kind.value == "refusal"


def test_a_request_said_as_a_statement_is_never_story(scene: SceneSummary) -> None:
    # "gonna need ya to X" had been dropped as story (silently: only the surface was left)
    goal = goal_of("we are gonna need you lot to transit the canyon, then surface", scene)
    assert task_dicts(goal) == [{"action": "transit_canyon", "region_id": "canyon"}, SURFACE]


# --- repeated for emphasis, not twice -----------------------------------------------------------------------

@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(n=st.integers(min_value=2, max_value=5), word=st.sampled_from(["surface", "home", "come home"]),
       sep=st.sampled_from([" ", ", ", "! "]))
def test_a_final_order_shouted_again_is_one_order(scene: SceneSummary, n: int, word: str, sep: str) -> None:
    goal = goal_of(sep.join([word.upper()] * n) + "!!", scene)
    assert len(goal.tasks) == 1


def test_other_repeats_stay(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("turn left, turn left", scene)) == [{"action": "turn_left", "angle_deg": 90.0}] * 2


# --- an elided object after an orbit is orbited ------------------------------------------------------------

def test_orbit_then_a_bare_object_is_another_orbit(scene: SceneSummary) -> None:
    goal = goal_of("orbit the wreck twice, then the buoy three times, then surface", scene)
    assert task_dicts(goal) == [{"action": "circle", "landmark_id": "wreck_1", "turns": 2},
                                {"action": "circle", "landmark_id": "buoy_1", "turns": 3}, SURFACE]


# --- the order of orders said with 'until', 'only after', 'when you get to' --------------------------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("do not surface until you have inspected the rock",
     [{"action": "inspect_object", "landmark_id": "rock_1"}, SURFACE]),
    ("come home, but only after circling the buoy", [{"action": "circle", "landmark_id": "buoy_1", "turns": 1}, HOME]),
    ("inspect the rock and only then come home", [{"action": "inspect_object", "landmark_id": "rock_1"}, HOME]),
    ("remember to take a photo once you reach the wreck",
     [go_to("wreck_1"), {"action": "take_photo", "landmark_id": "wreck_1"}]),
])
def test_sequence_said_by_until_only_after_and_arrival(scene: SceneSummary, command: str,
                                                       tasks: list[dict[str, Any]]) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert task_dicts(goal) == tasks


# --- an ordinal beyond what the scene holds is asked about; 'keep it at N knots' is the speed ---------------

@pytest.mark.parametrize("command", ["survey the second pipeline", "circle the third rock", "go to the fourth buoy"])
def test_an_ordinal_beyond_the_scene_is_asked(scene: SceneSummary, command: str) -> None:
    assert goal_of(command, scene).kind.value == "clarification"


def test_an_ordinal_within_the_scene_still_picks(scene: SceneSummary) -> None:
    assert task_dicts(goal_of("inspect the first reef", scene)) == [{"action": "inspect_object", "landmark_id": "reef_1"}]


@pytest.mark.parametrize(("command", "knots"), [("survey the wreck, keep it at 1.5 knots", 1.5),
                                                ("transit the canyon and hold her to three knots", 3.0)])
def test_keep_it_at_a_speed_is_the_speed_not_a_place(scene: SceneSummary, command: str, knots: float) -> None:
    goal = goal_of(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert len(goal.tasks) == 1
    assert goal.constraints.speed_m_s == pytest.approx(knots * 0.514444, abs=0.01)


# --- 'the one nearest X' with no head noun: among the kind the command named, not X itself ---------------

@pytest.mark.parametrize(("command", "lm"), [
    ("we have two reefs here. inspect the one closest to the rock", "reef_1"),
    ("there are 2 reefs, photograph the one nearest to the wreck", "reef_2"),
    ("there are two reefs, survey the one farthest from the rock", "reef_2"),
    ("there's a couple of reefs out there, circle the one closest to the wreck", "reef_2"),
])
def test_the_one_nearest_is_of_the_kind_named(scene: SceneSummary, command: str, lm: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal"
    assert goal.end_state is not None and goal.end_state.landmark_id == lm


@pytest.mark.parametrize(("command", "lm"), [
    ("circle the one nearest the wreck", "rock_1"),
    ("go to the one closest to the rock", "wreck_1"),
    ("inspect the one furthest from the wreck", "pipeline_1"),
])
def test_the_one_nearest_with_no_kind_is_never_the_anchor(scene: SceneSummary, command: str, lm: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal"
    assert goal.end_state is not None and goal.end_state.landmark_id == lm


@pytest.mark.parametrize("command", [
    "there are two reefs and a rock, circle the one nearest the wreck",
    "there is a wreck and a buoy, inspect the one closest to the rock",
])
def test_the_one_nearest_among_two_kinds_is_asked(scene: SceneSummary, command: str) -> None:
    assert goal_of(command, scene).kind == "clarification"
