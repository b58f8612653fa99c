"""Round 20 of issue #12: the classes that robust_heldout20.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 20."""

from __future__ import annotations

import pytest

from oceanchat.language.scene import SceneSummary

from .conftest import goal_of, task_dicts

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
