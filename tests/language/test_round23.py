"""Round 23 of issue #12: the classes that robust_heldout23.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 23."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import SceneSummary

from .conftest import ISSUE12_CLASSES, go_to, goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))



def test_split_23_stays_above_its_floor() -> None:
    """Split 23 (178 commands in issue 12's own classes, written blind): first look 98.3 % (175 of 178) with its
    blind labels, 98.9 % after review (one label was wrong: 'head north-east' is a turn and a leg forward); 100 %
    after these fixes; the floor sits just under that (one failure), so that a regression shows."""
    report = run_language_eval(DATA / "robust_heldout23.jsonl")
    assert report["n"] == 178
    assert set(report["per_category"]) == ISSUE12_CLASSES
    assert report["exact_match"] >= 0.99, report["failures"]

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


# --- unit_consumed: a number said with a word the interpreter does not know is asked about -----------------


@pytest.mark.parametrize(("command", "said"), [
    ("advance 15 furlongs", "15 furlongs"),
    ("descend to 12 leagues", "12 leagues"),
    ("go to the rock at 30 smoots", "30 smoots"),
    ("move ahead two boat lengths then surface", "2 boat lengths"),
    ("survey reef 1 with lanes 4 spans apart", "4 spans"),
])
def test_a_number_with_an_unknown_unit_is_asked_about(scene: SceneSummary, command: str, said: str) -> None:
    """The unknown word had been dropped and the number read as metres ('descend to 12 leagues': 12 m) or
    lost ('at 30 smoots'); the question names the part."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert g.question is not None and said in g.question


@pytest.mark.parametrize(("command", "tasks"), [
    ("circle the wreck 3x", [{"action": "circle", "landmark_id": "wreck_1", "turns": 3}]),
    ("go to reef 2 please", [go_to("reef_2")]),
    ("go ahead 20 m, then turn left 30 degrees",
     [{"action": "move_forward", "distance_m": 20.0}, {"action": "turn_left", "angle_deg": 30.0}]),
])
def test_known_words_after_a_number_still_parse(scene: SceneSummary, command: str,
                                                tasks: list[dict[str, object]]) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks
