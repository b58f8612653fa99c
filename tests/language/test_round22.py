"""Round 22 of issue #12: the classes that robust_heldout22.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 22."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from oceanchat.language.bench import run_language_eval
from oceanchat.language.scene import SceneSummary

from .conftest import ISSUE12_CLASSES, go_to, goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))


def test_split_22_stays_above_its_floor() -> None:
    """Split 22 (184 commands in issue 12's own classes, written blind): first look 97.3 % (179 of 184), with its
    blind labels and after review alike (no label was wrong); 100 % after these fixes; the floor sits just under
    that (one failure), so that a regression shows."""
    report = run_language_eval(DATA / "robust_heldout22.jsonl")
    assert report["n"] == 184
    assert set(report["per_category"]) == ISSUE12_CLASSES
    assert report["exact_match"] >= 0.99, report["failures"]

# --- refusal_reason: a request for verse, prose or a song is off-topic, even about the sea -----------------


@pytest.mark.parametrize("command", [
    "compose a limerick about the sea",
    "sing me a sea shanty",
    "could you write a sonnet about the ocean for me",
    "pen a few lines of verse about jellyfish",
    "give me a short poem about octopus",
])
def test_a_request_for_verse_or_a_song_is_out_of_domain(scene: SceneSummary, command: str) -> None:
    """The sea creature or the 'ocean' in it had made it a question about the vehicle ('I did not understand
    ...'); it is nothing the vehicle does."""
    g = goal_of(command, scene)
    assert g.kind.value == "refusal", g
    assert g.reason is not None and g.reason.startswith("out of domain")


@pytest.mark.parametrize("command", ["go to the wreck and write down what you see", "circle the buoy and sing"])
def test_a_vehicle_order_with_such_a_word_is_not_refused(scene: SceneSummary, command: str) -> None:
    """A vehicle verb in the command: the unknown part is asked about, as before."""
    assert goal_of(command, scene).kind.value == "clarification"


# --- filler_politeness: thanks said with an idiom ('in advance', 'a million', 'much obliged') -------------


@pytest.mark.parametrize(("command", "task"), [
    ("inspect the pipeline, many thanks in advance", {"action": "inspect_object", "landmark_id": "pipeline_1"}),
    ("circle the rock. thank you in advance!", {"action": "circle", "landmark_id": "rock_1", "turns": 1}),
    ("head to the buoy, thanks a million", {"action": "go_to_landmark", "landmark_id": "buoy_1"}),
    ("go to the wreck, cheers a thousand times", {"action": "go_to_landmark", "landmark_id": "wreck_1"}),
    ("survey the small reef, much obliged",
     {"action": "survey_area", "target_id": "reef_2", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}),
    ("go to the pinnacle, grateful as always", {"action": "go_to_landmark", "landmark_id": "rock_1"}),
])
def test_thanks_idioms_are_padding(scene: SceneSummary, command: str, task: dict[str, object]) -> None:
    """'thanks in advance' had added a step forward ('advance'), 'thanks a million' had been refused as a 1,000 km
    journey, 'a thousand times' as a repeat, and 'much obliged' asked about."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [task]


def test_advance_as_an_order_after_thanks_is_still_a_step(scene: SceneSummary) -> None:
    g = goal_of("go to the wreck, thanks, then advance 20 m", scene)
    assert task_dicts(g) == [go_to("wreck_1"), {"action": "move_forward", "distance_m": 20.0}]


# --- bare_reference: 'before' with nothing after it is a time earlier, a place only memory holds ---------


@pytest.mark.parametrize("command", [
    "go to the place we visited before",
    "head to the spot from before, then surface",
    "go back to the location from before and take a photo",
    "inspect the wreck, then the place we surveyed before",
])
def test_a_place_from_before_is_asked_about(scene: SceneSummary, command: str) -> None:
    """It had been 'X before Y' with no Y: a default step forward, or 'go back' alone, flown home."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert g.question is not None and "before" in g.question


def test_before_with_an_order_after_it_still_orders_the_steps(scene: SceneSummary) -> None:
    g = goal_of("inspect the pipeline before you come home", scene)
    assert task_dicts(g) == [{"action": "inspect_object", "landmark_id": "pipeline_1"}, {"action": "return_home"}]


# --- unit_consumed: a number with a unit of a quantity no task takes is asked about, naming it -----------


@pytest.mark.parametrize(("command", "said"), [
    ("inspect the pinnacle at 2 bar", "2 bar"),
    ("dive to 5 bar", "5 bar"),
    ("head to the buoy at 80 percent power", "80 percent"),
    ("survey the wreck at 1200 rpm", "1200 rpm"),
    ("go to the small reef carrying 3 kg", "3 kg"),
    ("circle the rock where the water is 14 degrees celsius", "14 degrees celsius"),
    ("go forward 20 m, then hold 24 volts", "24 volts"),
])
def test_a_number_with_a_unit_no_task_takes_is_asked_about(scene: SceneSummary, command: str, said: str) -> None:
    """'go to the wreck at 4 bar' had flown to the wreck with the pressure dropped, 'dive to 3 bar' to 3 m, and
    'percent' had been spelt into 'perfect'."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert g.question is not None and f"'{said}'" in g.question


def test_a_depth_beyond_the_rating_is_still_refused_beside_such_a_unit(scene: SceneSummary) -> None:
    g = goal_of("dive to 140 m at 4 bar", scene)
    assert g.kind.value == "refusal"
    assert g.reason is not None and g.reason.startswith("impossible")


# --- unit_consumed: 'going' as a journey in a clause of its own ('while going forward 50 m') ---------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("snap photos while going forward 30 m",
     [{"action": "take_photo"}, {"action": "move_forward", "distance_m": 30.0}]),
    ("circle the buoy, then going to the wreck",
     [{"action": "circle", "landmark_id": "buoy_1", "turns": 1}, {"action": "go_to_landmark", "landmark_id": "wreck_1"}]),
])
def test_going_is_the_gerund_of_go(scene: SceneSummary, command: str, tasks: list[dict[str, object]]) -> None:
    """'going' is kept as written (an ordinary word), and a clause that began with it had been asked about
    ('what should 'going' mean here?')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks


def test_an_interval_beside_going_is_the_part_asked_about(scene: SceneSummary) -> None:
    """The question names the quantity no task takes, not the journey beside it."""
    g = goal_of("snap a photo every 15 m while going forward 60 m", scene)
    assert g.kind.value == "clarification"
    assert g.question is not None and "15 m" in g.question


# --- unit_consumed: 'lanes every 5 m' is the survey's track spacing (found probing the class) -------------


@pytest.mark.parametrize(("command", "target", "width", "spacing"), [
    ("survey the pinnacle with lines every 4 m", "rock_1", 50.0, 4.0),
    ("survey a 90 m square around the buoy, tracks every 15 m", "buoy_1", 90.0, 15.0),
    ("survey the small reef, a line every 6 m", "reef_2", 50.0, 6.0),
])
def test_lanes_every_n_metres_is_the_track_spacing(scene: SceneSummary, command: str, target: str, width: float,
                                                   spacing: float) -> None:
    """It had silently become the survey's size (a 5 x 5 m survey at the default spacing)."""
    g = goal_of(command, scene)
    assert task_dicts(g) == [{"action": "survey_area", "target_id": target, "width_m": width, "length_m": width,
                              "track_spacing_m": spacing}]
