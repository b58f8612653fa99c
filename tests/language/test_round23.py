"""Round 23 of issue #12: the classes that robust_heldout23.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 23."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.scene import SceneSummary

from .conftest import go_to, goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))


# --- filler_politeness: a greeting before the vehicle's name ('hey oceanchat, ...') is part of the call ----


@pytest.mark.parametrize(("command", "task"), [
    ("hey oceanchat, head to the buoy", go_to("buoy_1")),
    ("hi there oceanchat, inspect the rock", {"action": "inspect_object", "landmark_id": "rock_1"}),
    ("hello ocean chat. survey reef 1",
     {"action": "survey_area", "target_id": "reef_1", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}),
    ("okay oceanchat, dive to 12 m", {"action": "change_depth", "depth_m": 12.0}),
    ("yo auv, circle the pipeline twice", {"action": "circle", "landmark_id": "pipeline_1", "turns": 2}),
])
def test_a_greeting_before_the_vehicles_name_is_dropped(scene: SceneSummary, command: str,
                                                       task: dict[str, object]) -> None:
    """'hey oceanchat,' had been left as a segment of its own and asked about ('I did not understand the part
    'hey oceanchat''), where 'oceanchat,' alone and 'hey,' alone were already dropped."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [task]


@pytest.mark.parametrize("command", ["auv, surface", "oceanchat, surface", "hey vehicle, surface."])
def test_a_one_word_order_after_the_call_is_the_order(scene: SceneSummary, command: str) -> None:
    """'surface' is also a caller's name ('surface control'); said alone after the call, last, it is the order
    (it had been dropped as the caller, leaving 'oceanchat' to be asked about)."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [{"action": "surface"}]


def test_the_caller_named_surface_control_is_still_dropped(scene: SceneSummary) -> None:
    g = goal_of("oceanchat, surface control, proceed to the wreck", scene)
    assert task_dicts(g) == [go_to("wreck_1")]
