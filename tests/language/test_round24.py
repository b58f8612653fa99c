"""Round 24 of issue #12: the classes that robust_heldout24.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 24."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import SceneSummary

from .conftest import ISSUE12_CLASSES, goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))


def test_split_24_stays_above_its_floor() -> None:
    """Split 24 (184 commands in issue 12's own classes, written blind): first look 90.8 % (167 of 184) with its
    blind labels, 97.8 % after review (13 labels were wrong by the project's conventions: a survey of a landmark,
    and a depth change after one, end at that landmark); 100 % after these fixes; the floor sits just under that
    (one failure), so that a regression shows."""
    report = run_language_eval(DATA / "robust_heldout24.jsonl")
    assert report["n"] == 184
    assert set(report["per_category"]) == ISSUE12_CLASSES
    assert report["exact_match"] >= 0.99, report["failures"]


def _survey(target: str, width: float, length: float) -> dict[str, object]:
    return {"action": "survey_area", "target_id": target, "width_m": width, "length_m": length,
            "track_spacing_m": 10.0}


# --- reference: an area said with its size and centred on a pronoun ('a 100 m square around it') ----------


@pytest.mark.parametrize(("command", "survey"), [
    ("go to the pinnacle, then survey an 80 m box around it", _survey("rock_1", 80.0, 80.0)),
    ("head to the buoy and survey a 40 by 30 m area around it", _survey("buoy_1", 40.0, 30.0)),
    ("go to reef two then survey a 70 m square centred on it", _survey("reef_2", 70.0, 70.0)),
    ("go to the pipeline, survey a 120 m grid over it", _survey("pipeline_1", 120.0, 120.0)),
])
def test_a_sized_area_around_a_pronoun_is_centred_on_its_place(scene: SceneSummary, command: str,
                                                             survey: dict[str, object]) -> None:
    """'survey a 1e2 m square around it' after 'circle the reef' had been an area centred on the vehicle's start:
    the area noun ('square', 'box') was read before the pronoun, and the place was dropped."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g)[-1] == survey


def test_a_sized_area_around_a_pronoun_with_nothing_named_is_asked_about(scene: SceneSummary) -> None:
    g = goal_of("survey a 60 m box around it", scene)
    assert g.kind.value == "clarification", g
    assert "'it'" in (g.question or "")


def test_an_area_with_no_place_is_still_centred_on_the_start(scene: SceneSummary) -> None:
    g = goal_of("survey a 60 m box", scene)
    assert task_dicts(g) == [{"action": "survey_area", "width_m": 60.0, "length_m": 60.0, "track_spacing_m": 10.0}]


# --- filler_politeness: "(just) a quick one" announcing a request ------------------------------------------


@pytest.mark.parametrize(("command", "task"), [
    ("ok, quick one: surface", {"action": "surface"}),
    ("okay, just a quick one - inspect the rock", {"action": "inspect_object", "landmark_id": "rock_1"}),
    ("hey there, a quick one. circle the buoy twice", {"action": "circle", "landmark_id": "buoy_1", "turns": 2}),
    ("quick one, climb to 5 m please", {"action": "change_depth", "depth_m": 5.0}),
])
def test_a_quick_one_before_the_request_is_dropped(scene: SceneSummary, command: str,
                                                  task: dict[str, object]) -> None:
    """'yo, quick one, dive to 30' had been asked about ('I did not understand the part quick 1')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [task]


def test_a_quick_one_after_a_step_word_is_not_dropped_as_filler(scene: SceneSummary) -> None:
    """'then a quick one' names a step (a short orbit? a short leg?): it stays, and is asked about."""
    g = goal_of("circle the buoy, then a quick one", scene)
    assert g.kind.value == "clarification", g


# --- unit_consumed: a slow move said by its manner ('creep forward 25 m') is a move, its distance used -----


@pytest.mark.parametrize(("command", "tasks"), [
    ("inch ahead 4 m", [{"action": "move_forward", "distance_m": 4.0}]),
    ("edge forwards 12 metres then surface", [{"action": "move_forward", "distance_m": 12.0}, {"action": "surface"}]),
    ("ease forward 20 ft", [{"action": "move_forward", "distance_m": 6.096}]),
    ("crawl forward 10 m and take a photo", [{"action": "move_forward", "distance_m": 10.0}, {"action": "take_photo"}]),
    ("nose ahead fifteen metres", [{"action": "move_forward", "distance_m": 15.0}]),
])
def test_a_slow_move_said_by_its_manner_is_a_move(scene: SceneSummary, command: str,
                                                 tasks: list[dict[str, object]]) -> None:
    """'drop 5 metres then creep forward 25 metres' had been asked about ('what should creep mean here?')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks


@pytest.mark.parametrize("command", ["move 10 inches forward", "move forward 10 inches"])
def test_inches_stay_a_length_asked_about(scene: SceneSummary, command: str) -> None:
    """'inches forward' after a number is a length in inches (asked about), not the verb 'inch'."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert "inch" in (g.question or "")


# --- bare_reference: 'the left one' with nothing named to pick from is asked about --------------------------


@pytest.mark.parametrize(("command", "pick"), [
    ("head to the right one", "the right one"),
    ("go over to the second one please", "the second one"),
    ("circle the northern one twice", "the northern one"),
    ("take a picture of the left one", "the left one"),
])
def test_a_pick_with_nothing_named_is_asked_about(scene: SceneSummary, command: str, pick: str) -> None:
    """'drive to the left one' had been 'go left 1': a turn to port and a 1 m leg, flown without a word."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert pick in (g.question or "")


def test_a_pick_after_its_noun_is_still_resolved(scene: SceneSummary) -> None:
    """With the noun said ('the reef, the right one'), the resolver picks as before (the web answer path)."""
    g = goal_of("go to the reef, the right one", scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "reef_2"}]
