"""Round 16 of issue #12: the classes that robust_heldout16.jsonl (written blind, scored before these fixes)
showed. Each class is tested with phrasings that are not in the split."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.language.backends import interpret
from oceanchat.language.goal import Goal
from oceanchat.language.scene import SceneSummary


def _goal(command: str, sc: SceneSummary) -> Goal:
    goal = interpret(command, sc).goal
    assert goal is not None
    return goal


def _tasks(goal: Goal) -> list[dict[str, Any]]:
    return [t.model_dump(exclude_none=True) for t in goal.tasks]


def _go(lm: str, depth: float | None = None) -> dict[str, Any]:
    t: dict[str, Any] = {"action": "go_to_landmark", "landmark_id": lm}
    if depth is not None:
        t["depth_m"] = depth
    return t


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
    goal = _goal(command, scene)
    assert goal.kind.value == "goal", goal.question or goal.reason
    assert _tasks(goal) == [_go("rock_1")]


@pytest.mark.parametrize(("command", "depth"), [
    ("descend to three five metres", 35.0),
    ("dive to four zero m", 40.0),
    ("go to the wreck at two five metres", 25.0),
])
def test_radio_digits_said_one_by_one(scene: SceneSummary, command: str, depth: float) -> None:
    goal = _goal(command, scene)
    assert goal.kind.value == "goal"
    assert goal.tasks[-1].depth_m == depth  # type: ignore[union-attr]


def test_radio_heading_digit_by_digit(scene: SceneSummary) -> None:
    goal = _goal("come left to heading two seven zero", scene)
    assert _tasks(goal) == [{"action": "turn_left", "angle_deg": 90.0}]


@pytest.mark.parametrize(("command", "turn"), [
    ("turn left onto heading 300", {"action": "turn_left", "angle_deg": 60.0}),
    ("come right to course 045", {"action": "turn_right", "angle_deg": 45.0}),
    ("swing right to heading 315", {"action": "turn_right", "angle_deg": 315.0}),  # the long way, as said
])
def test_a_side_and_a_heading_turn_that_way_onto_it(scene: SceneSummary, command: str, turn: dict[str, Any]) -> None:
    assert _tasks(_goal(command, scene)) == [turn]


def test_two_number_words_without_a_unit_stay_two_numbers(scene: SceneSummary) -> None:
    # "reef two three times" is reef 2, three turns (not 23 of anything)
    goal = _goal("orbit reef two three times", scene)
    assert _tasks(goal) == [{"action": "circle", "landmark_id": "reef_2", "turns": 3}]


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(tens=st.integers(min_value=1, max_value=9), units=st.integers(min_value=0, max_value=9))
def test_radio_depth_property(scene: SceneSummary, tens: int, units: int) -> None:
    words = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "niner"]
    goal = _goal(f"OceanChat, ops, descend to {words[tens]} {words[units]} metres, over", scene)
    assert _tasks(goal) == [{"action": "change_depth", "depth_m": float(10 * tens + units)}]


def test_report_back_is_not_an_order(scene: SceneSummary) -> None:
    goal = _goal("survey the wreck and report back", scene)
    assert [t["action"] for t in _tasks(goal)] == ["survey_area"]
