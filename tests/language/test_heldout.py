"""A held-out set written after the parser, by someone who had not read its rules; and regressions
found with it. The parser must not be tuned on this file: add new phrasings to commands.jsonl instead."""

from importlib import resources

import pytest

from oceanchat.language.backends import interpret
from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import load_scene_json


@pytest.fixture(scope="module")
def scene():
    return load_scene_json(resources.files("oceanchat.language") / "data" / "scene.json")


def test_heldout_exact_match_stays_high():
    report = run_language_eval(resources.files("oceanchat.language") / "data" / "heldout.jsonl")
    assert report["n"] == 50
    assert report["exact_match"] >= 0.9, report["failures"]


@pytest.mark.parametrize(
    ("command", "tasks"),
    [
        ("move forward half a kilometre", [{"action": "move_forward", "distance_m": 500.0}]),
        ("please steer left by 45 degrees", [{"action": "turn_left", "angle_deg": 45.0}]),
        ("steer right", [{"action": "turn_right", "angle_deg": 90.0}]),
    ],
)
def test_regressions(scene, command, tasks):
    goal = interpret(command, scene).goal
    assert goal.kind == "goal"
    assert [t.model_dump(exclude_none=True) for t in goal.tasks] == tasks
