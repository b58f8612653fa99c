"""Round 19 of issue #12: the classes that robust_heldout19.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 19."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import SceneSummary

from .conftest import goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))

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
