"""Leftover failure classes of the offline interpreter, each tested with the phrasing that found it and with
others of the same class."""

from __future__ import annotations

import pytest

from oceanchat.language.scene import SceneSummary

from .conftest import goal_of, task_dicts

# --- an off-topic question about the weather, the news, sport or a joke is refused ---------------------------


@pytest.mark.parametrize("command", [
    "what's the weather looking like tomorrow?",
    "how does the weather look for tomorrow?",
    "what do the forecasts look like?",
    "looks like rain tomorrow, doesn't it?",
    "what's the weather like up top?",
    "tell me the football scores",
    "give me the latest headlines",
    "what's the news looking like today?",
    "know any good riddles?",
    "see any good jokes lately?",
])
def test_offtopic_subject_is_refused(command: str, scene: SceneSummary) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "refusal", g
    assert g.reason is not None and g.reason.startswith("out of domain: "), g.reason


@pytest.mark.parametrize(("command", "action"), [
    ("look around", "perception"),
    ("what do you see?", "perception"),
    ("have a look around and tell me what you see", "perception"),
    ("take a look at the wreck", "inspect_object"),
    ("take a photo of the buoy", "take_photo"),
])
def test_looking_stays_a_vehicle_task(command: str, action: str, scene: SceneSummary) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert action in [t["action"] for t in task_dicts(g)]


def test_weather_permitting_is_still_a_condition(scene: SceneSummary) -> None:
    g = goal_of("weather permitting, go to the wreck", scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "wreck_1"}]


# --- a nearest-to relation whose anchor is 'it' / 'that' / 'there' is the place named last ----------------------


@pytest.mark.parametrize(("command", "first", "reef"), [
    ("go to the glider, then the reef nearest it", "glider", "reef-north"),
    ("go to the glider, then the reef closest to it", "glider", "reef-north"),
    ("go to the glider and then the nearest reef to it", "glider", "reef-north"),
    ("go to the glider, then go to the reef nearest there", "glider", "reef-north"),
    ("go to the warship, then the reef closest to it", "warship", "reef-east"),
    ("go to the wreck and then to the reef nearest to that", "wreck", "reef-east"),
    ("circle the glider twice and then go to the reef farthest from it", "glider", "reef-east"),
])
def test_relation_to_it_is_the_place_named_last(command: str, first: str, reef: str,
                                                survey_scene: SceneSummary) -> None:
    g = goal_of(command, survey_scene)
    assert g.kind.value == "goal", g
    tasks = task_dicts(g)
    assert tasks[0]["landmark_id"] == first
    assert tasks[-1] == {"action": "go_to_landmark", "landmark_id": reef}


def test_relation_before_its_noun(survey_scene: SceneSummary) -> None:
    """'the nearest reef to the glider': nearest to the glider, not the glider itself."""
    for command, reef in (("go to the nearest reef to the glider", "reef-north"),
                          ("go to the farthest reef from the glider", "reef-east")):
        assert task_dicts(goal_of(command, survey_scene)) == [{"action": "go_to_landmark", "landmark_id": reef}]


@pytest.mark.parametrize("command", ["go to the reef nearest it", "go to the reef closest to that",
                                     "survey the reef nearest there"])
def test_relation_to_it_with_nothing_named_is_asked(command: str, survey_scene: SceneSummary) -> None:
    assert goal_of(command, survey_scene).kind.value == "clarification"


def test_relation_from_here_is_from_the_vehicle(scene: SceneSummary) -> None:
    g = goal_of("go to the landmark furthest from here", scene)
    assert g.kind.value == "goal", g
