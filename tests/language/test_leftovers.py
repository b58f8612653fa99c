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
