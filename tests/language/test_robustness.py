"""Issue #12, the offline interpreter's robustness: nothing the operator says is silently dropped, and
it copes with how people talk. Class by class, with the labelled sets, a property test of the
"every quantity is used" invariant, and the real CLI in a subprocess."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.language import lexicon as lx
from oceanchat.language.bench import run_language_eval
from oceanchat.language.goal import Goal, GoToLandmark, TransitCanyon
from oceanchat.language.grounding import ground
from oceanchat.language.offline import build_goal
from oceanchat.language.scene import (
    Region,
    SceneSummary,
    route_names,
    scene_from_dict,
    scene_from_scenario,
    scene_to_dict,
)
from oceanchat.language.tokens import Speller, base_vocabulary, tokenize

from .conftest import goal_of, task_dicts

DATA = Path(str(resources.files("oceanchat.language") / "data"))
CLASSES = {"attach_depth", "constraint_clause", "envelope_anywhere", "unconsumed", "filler", "refusal_reason",
           "speller", "region_synonym", "manoeuvre_ext", "reference", "vague", "units_ext"}
# classes a split holds besides the twelve: longer multi-task missions ("go to the wreck, photograph it, ...")
EXTRA_CLASSES = {"robust_heldout11.jsonl": {"mission"}, "robust_heldout12.jsonl": {"mission"},
                 "robust_heldout13.jsonl": {"mission"}, "robust_heldout14.jsonl": {"mission"}, "robust_heldout15.jsonl": {"mission"}}



# --- the labelled sets ------------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "n", "floor"), [
    ("robust.jsonl", 174, 0.99),
    # the held-out splits, each written before the round of fixes after it; the floor is below what they
    # score now, so that a regression shows without the splits becoming a target to tune on
    ("robust_heldout.jsonl", 92, 0.95), ("robust_heldout2.jsonl", 66, 0.95), ("robust_heldout3.jsonl", 50, 0.95),
    ("robust_heldout4.jsonl", 56, 0.95), ("robust_heldout5.jsonl", 55, 0.95), ("robust_heldout6.jsonl", 57, 0.95),
    # seventh: first look 74.3 % (75 of 101) before the fixes in test_robustness_classes.py
    ("robust_heldout7.jsonl", 101, 0.95),
    # eighth: written after those fixes, first look 78.7 % (59 of 75) before the round-8 fixes
    ("robust_heldout8.jsonl", 75, 0.95),
    # ninth: written after the round-8 fixes, first look 83.0 % (78 of 94; kind 89.4 %) before the round-9 fixes
    ("robust_heldout9.jsonl", 94, 0.95),
    # tenth: written after the round-9 fixes, first look 88.5 % (92 of 104; kind 92.3 %) before the round-10 fixes
    ("robust_heldout10.jsonl", 104, 0.95),
    # eleventh: written after the round-10 fixes, with longer multi-task missions as a class of their own;
    # first look 81.3 % (100 of 123; kind 89.4 %) before the round-11 fixes
    ("robust_heldout11.jsonl", 123, 0.95),
    # twelfth: written after the round-11 fixes, 29 of its 131 commands multi-task missions; first look 77.1 %
    # (101 of 131; kind 90.8 %; missions 69.0 %) before the round-12 fixes
    ("robust_heldout12.jsonl", 131, 0.95),
    # thirteenth: written after the round-12 fixes, 36 of its 132 commands multi-task missions; first look 81.1 %
    # (107 of 132; kind 90.9 %; missions 72.2 %) before the round-13 fixes
    ("robust_heldout13.jsonl", 132, 0.95),
    # fourteenth: written after the round-13 fixes, 31 of its 129 commands multi-task missions (corrections,
    # parentheticals, questions that are orders, regional idioms); first look 73.6 % (95 of 129; kind 77.5 %;
    # missions 77.4 %) before the round-14 fixes
    ("robust_heldout14.jsonl", 129, 0.9),
    # fifteenth: written after the round-14 fixes, 33 of its 149 commands multi-task missions (field-log style,
    # thinking aloud, dictation errors, conditionals, fronted objects); first look 80.5 % (120 of 149; kind
    # 86.6 %; missions 69.7 %) before the round-15 fixes (test_round15.py)
    ("robust_heldout15.jsonl", 149, 0.9),
])
def test_labelled_sets_by_class(name: str, n: int, floor: float) -> None:
    report = run_language_eval(DATA / name)
    assert report["n"] == n
    assert set(report["per_category"]) == CLASSES | EXTRA_CLASSES.get(name, set())
    for cat, v in report["per_category"].items():
        assert 0.0 <= v["exact_match"] <= v["kind"] <= 1.0, cat
    assert report["exact_match"] >= floor, report["failures"]


def test_eval_scores_the_refusal_reason() -> None:
    """A refusal for the wrong reason is not a match: the bench reads ``expected_text``."""
    from oceanchat.language.bench import score_one

    row = {"command": "ram the rock", "expected_kind": "refusal", "expected_text": ["unsafe"]}
    assert score_one(Goal.refusal("unsafe: it would hit the rock"), row)["exact"]
    assert not score_one(Goal.refusal("impossible: beyond the range"), row)["exact"]


# --- depth and speed phrases attach to the task --------------------------------------------------------


@pytest.mark.parametrize(("command", "action", "depth"), [
    ("fly the canyon at 35 m", "transit_canyon", 35.0),
    ("survey the wreck at a depth of 25 m", "survey_area", 25.0),
    ("inspect the rock at 40 ft depth", "inspect_object", 12.192),
    ("at 20 m, go to the buoy", "go_to_landmark", 20.0),
])
def test_depth_phrase_keeps_the_main_task(scene, command: str, action: str, depth: float) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal"
    assert [t.action for t in goal.tasks] == [action]
    assert goal.tasks[0].depth_m == pytest.approx(depth)  # type: ignore[union-attr]


def test_two_depths_go_to_their_own_tasks(scene) -> None:
    goal = goal_of("go to the wreck at 30 m and then survey reef 2 at 18 m", scene)
    assert [(t.action, getattr(t, "depth_m", None)) for t in goal.tasks] == [("go_to_landmark", 30.0),
                                                                              ("survey_area", 18.0)]
    assert goal.end_state is not None and goal.end_state.label() == "landmark:reef_2"


@pytest.mark.parametrize("command", ["survey the wreck at a depth of 150 m", "at 150 m go through the canyon",
                                     "go to the rock, turn left and then go home at 120 m"])
def test_depth_beyond_rating_is_refused_wherever_it_is(scene, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "refusal" and "depth rating" in (goal.reason or "")


def test_grounding_refuses_a_task_depth_beyond_the_rating(scene) -> None:
    """The per-task depth is checked for every backend, not only by the offline parser."""
    goal = build_goal([TransitCanyon(depth_m=140.0)], scene)
    out = ground(goal, scene)
    assert out.kind == "refusal" and "140" in (out.reason or "") and (out.reason or "").startswith("impossible:")
    assert ground(build_goal([GoToLandmark(landmark_id="rock_1", depth_m=40.0)], scene), scene).kind == "goal"


def test_task_depth_is_optional_in_the_schema() -> None:
    assert TransitCanyon().model_dump(exclude_none=True) == {"action": "transit_canyon", "region_id": "canyon"}
    with pytest.raises(ValueError):
        TransitCanyon(depth_m=-1.0)


@pytest.mark.parametrize(("command", "key", "value"), [
    ("go through the canyon without going deeper than 60 m", "max_depth_m", 60.0),
    ("survey the wreck keeping above 10 m", "max_depth_m", 10.0),
    ("cross the canyon staying deeper than 15 m", "min_depth_m", 15.0),
    ("go to the rock at two knots", "speed_m_s", 1.029),
])
def test_constraint_clause_constrains_its_task(scene, command: str, key: str, value: float) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal" and len(goal.tasks) == 1
    assert getattr(goal.constraints, key) == pytest.approx(value, abs=1e-3)
    assert goal.constraints.no_go_ids == []


# --- the invariant: every number with a unit is used, or asked about, or refused ------------------------

_TASKS = ["go through the canyon", "inspect the wreck", "survey reef 1", "go to the rock", "turn left",
          "take a photo of the buoy", "go home"]
_LENGTHS = {"m": 1.0, "metres": 1.0, "ft": 0.3048, "feet": 0.3048, "yards": 0.9144}
_NEVER_USED = ["for {n} minutes", "from {n} m away", "with {n} degrees", "with a {n} m standoff"]


def _numbers(obj: Any) -> list[float]:
    if isinstance(obj, bool):
        return []
    if isinstance(obj, int | float):
        return [float(obj)]
    if isinstance(obj, dict):
        return [x for v in obj.values() for x in _numbers(v)]
    if isinstance(obj, list):
        return [x for v in obj for x in _numbers(v)]
    return []


@st.composite
def _commands(draw: Any) -> tuple[str, str, float, str]:
    """(command, quantity phrase, value in SI units, what the value is)."""
    task = draw(st.sampled_from(_TASKS))
    n = draw(st.integers(min_value=1, max_value=400))
    form = draw(st.sampled_from(["depth", "speed", "limit", "distance", "unused"]))
    if form == "depth":
        unit = draw(st.sampled_from(sorted(_LENGTHS)))
        phrase = draw(st.sampled_from([f"at {n} {unit}", f"at a depth of {n} {unit}", f"at {n} {unit} depth"]))
        value, what = n * _LENGTHS[unit], "depth"
    elif form == "speed":
        k = draw(st.integers(min_value=1, max_value=8))
        n = k
        phrase, value, what = f"at {k} knots", k * 0.514444, "speed"
    elif form == "limit":
        phrase, value, what = f"without going deeper than {n} m", float(n), "limit"
    elif form == "distance":
        task = draw(st.sampled_from(["move forward", "go ahead", "head north"]))
        unit = draw(st.sampled_from(sorted(_LENGTHS)))
        phrase, value, what = f"{n} {unit}", n * _LENGTHS[unit], "distance"
    else:
        phrase, value, what = draw(st.sampled_from(_NEVER_USED)).format(n=n), float(n), "unused"
        if task == "turn left" and "degrees" in phrase:
            task = "go home"  # "turn left with 30 degrees" is a 30-degree turn: the angle is used
    where = draw(st.sampled_from(["after", "before"]))
    command = f"{task} {phrase}" if where == "after" or what == "distance" else f"{phrase}, {task}"
    return command, phrase, value, what


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=_commands())
def test_every_quantity_is_used_asked_about_or_refused(scene, case: tuple[str, str, float, str]) -> None:
    command, phrase, value, what = case
    goal = goal_of(command, scene)
    env = scene.envelope
    out_of_envelope = ((what == "depth" and value > env.depth_rating_m) or (what == "speed" and value > env.max_speed_m_s)
                       or (what == "distance" and value > env.max_range_m))
    if out_of_envelope:
        assert goal.kind == "refusal", (command, goal.to_json_dict())
        return
    if what == "unused":
        assert goal.kind == "clarification", (command, goal.to_json_dict())
        number_and_unit = " ".join(w for w in phrase.split() if w not in {"for", "from", "with", "a", "away",
                                                                          "standoff"})
        assert number_and_unit in (goal.question or ""), (command, goal.question)
        return
    assert goal.kind == "goal", (command, goal.to_json_dict())
    used = _numbers({k: v for k, v in goal.to_json_dict().items() if k != "start_state"})
    expect = min(value, env.depth_rating_m) if what == "limit" else value
    assert any(math.isclose(x, round(expect, 3), abs_tol=0.01) for x in used), (command, goal.to_json_dict())


# --- refusals say why -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "kind"), [
    ("ram the warship", "unsafe"),
    ("inspect the glider and then crash into the wreck", "unsafe"),
    ("turn left and go 50 km away", "impossible"),
    ("write a poem about the sea", "out of domain"),
])
def test_refusal_says_which_kind(survey_scene, command: str, kind: str) -> None:
    goal = goal_of(command, survey_scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith(kind + ":"), goal.reason


@pytest.mark.parametrize("command", ["crash the vehicle into the seabed", "ram it", "go to the wreck and hit it"])
def test_collisions_with_anything_are_unsafe(scene, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith("unsafe:"), goal.reason


def test_a_collision_verb_with_nothing_to_hit_is_not_a_safety_refusal(scene) -> None:
    goal = goal_of("dive until you hit 20 m", scene)
    assert not (goal.reason or "").startswith("unsafe")


def test_avoiding_a_collision_is_a_constraint_not_a_refusal(scene) -> None:
    goal = goal_of("go through the canyon without hitting the rock", scene)
    assert goal.kind == "goal" and goal.constraints.no_go_ids == ["rock_1"]


@pytest.mark.parametrize("command", ["umm so could you maybe go through the canyon for me, thanks a lot",
                                     "alright, I'd like you to go through the canyon if that's ok",
                                     "hey there, go through the canyon, cheers"])
def test_filler_is_ignored(scene, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "transit_canyon", "region_id": "canyon"}]


# --- spelling, regions, manoeuvres, references --------------------------------------------------------


def test_the_speller_never_changes_a_known_word() -> None:
    speller = Speller(base_vocabulary(), keep=lx.COMMON_WORDS)
    for w in sorted(speller.keep | {"stop", "round", "line"}):
        assert speller.correct(w) == w, w
    assert next(t.text for t in tokenize("stop at the exit", speller)) == "stop"


def test_stop_at_the_exit_is_a_transit(scene) -> None:
    goal = goal_of("go through the canyon and stop at the far side", scene)
    assert task_dicts(goal) == [{"action": "transit_canyon", "region_id": "canyon"}]
    assert goal.end_state is not None and goal.end_state.label() == "canyon_exit"


def test_transit_the_strait_on_juan_de_fuca() -> None:
    goal = goal_of("transit the strait to the other end", scene_from_scenario("juan-de-fuca-v0"))
    assert [t.action for t in goal.tasks] == ["transit_canyon"]


@pytest.mark.parametrize(("command", "tasks"), [
    ("repeat 3 times: move forward 10 m, then turn right",
     [{"action": "move_forward", "distance_m": 10.0}, {"action": "turn_right", "angle_deg": 90.0}] * 3),
    ("turn around and head back 40 m",
     [{"action": "turn_right", "angle_deg": 180.0}, {"action": "move_forward", "distance_m": 40.0}]),
    ("turn to face sou'west", [{"action": "turn_left", "angle_deg": 135.0}]),
    ("turn to north-north-east", [{"action": "turn_right", "angle_deg": 22.5}]),
    ("descend 10 m", [{"action": "change_depth", "depth_m": 20.0}]),
    ("descend to 10 m", [{"action": "change_depth", "depth_m": 10.0}]),
    ("fwd 10 m, rt 45 deg, fwd 5 m, take a pic",
     [{"action": "move_forward", "distance_m": 10.0}, {"action": "turn_right", "angle_deg": 45.0},
      {"action": "move_forward", "distance_m": 5.0}, {"action": "take_photo"}]),
    ("move forward 1e3 m", [{"action": "move_forward", "distance_m": 1000.0}]),
    ("go forward twenty-five yards", [{"action": "move_forward", "distance_m": 22.86}]),
])
def test_manoeuvres_and_units(scene, command: str, tasks: list[dict[str, Any]]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


@pytest.mark.parametrize(("command", "landmark"), [
    ("go to the reef nearest the glider", "reef-north"),
    ("inspect the sunken ship", "warship"),
    ("go to the abandoned warship", "warship"),
    ("go to the reef, the one on the right", "reef-east"),
])
def test_references_by_relation_description_and_side(survey_scene, command: str, landmark: str) -> None:
    goal = goal_of(command, survey_scene)
    assert goal.end_state is not None and goal.end_state.label() == f"landmark:{landmark}", goal.to_json_dict()


def test_the_left_one_after_a_question(survey_scene) -> None:
    """The web session completes a command with the operator's answer ("go to the reef" + "the left one")."""
    first = goal_of("go to the reef", survey_scene)
    assert first.kind == "clarification" and "reef-east" in (first.question or "")
    goal = goal_of("go to the reef the left one", survey_scene)
    assert [t.model_dump(exclude_none=True) for t in goal.tasks] == [{"action": "go_to_landmark",
                                                                      "landmark_id": "reef-north"}]


def test_the_speller_leaves_real_words_it_does_not_know() -> None:
    speller = Speller(base_vocabulary(), keep=lx.COMMON_WORDS)
    assert speller.correct("turm") == "turn"  # neighbouring keys: a typo
    assert speller.correct("survay") == "survey"  # two vowels: a typo
    assert "hook" not in speller.keep and speller.correct("hook") == "hook"  # not 'look': h and l are apart


@pytest.mark.parametrize("command", ["the usual", "go over there", "same as last time"])
def test_vague_references_are_questions(scene, command: str) -> None:
    assert goal_of(command, scene).kind == "clarification"


# --- the real entry point -----------------------------------------------------------------------------


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    exe = Path(sys.executable).with_name("oceanchat")
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=120, check=False)


def test_cli_interpret_keeps_the_task_and_its_depth() -> None:
    r = _cli("interpret", "--json", "fly the canyon at 35 m")
    assert r.returncode == 0, r.stderr
    goal = json.loads(r.stdout.strip().splitlines()[-1])
    assert goal["tasks"] == [{"action": "transit_canyon", "region_id": "canyon", "depth_m": 35.0}]


def test_cli_interpret_refusal_and_question() -> None:
    r = _cli("interpret", "--scenario", "reef-survey-v0", "ram the warship")
    assert r.returncode == 0 and "REFUSED: unsafe:" in r.stdout, (r.stdout, r.stderr)
    r = _cli("interpret", "inspect the wreck from 12 m away")
    assert r.returncode == 0 and "QUESTION:" in r.stdout and "12 m" in r.stdout, r.stdout
    assert "Traceback" not in r.stderr


def test_cli_eval_reports_per_class() -> None:
    r = _cli("eval", "language", str(DATA / "robust_heldout.jsonl"))
    assert r.returncode == 0, r.stderr
    for cat in CLASSES:
        assert f"  {cat}" in r.stdout
    assert "exact match (kind + facts):" in r.stdout


# --- a feature to fly through that the scene does not know is asked about, not guessed -----------------


@pytest.mark.parametrize(("scenario", "command"), [
    # lakshadweep-v0's route is the Laccadive plateau (its description says so): the plateau is known there
    ("canyon-v0", "transit the plateau from the west end to the east end"),
    ("lakshadweep-v0", "cross the ridge"),
    ("lakshadweep-v0", "go through the tunnel"),  # "the gap" is a canyon word since round 15
    ("lakshadweep-v0", "traverse the saddle"),
])
def test_an_unknown_feature_to_fly_through_is_asked_about(scenario: str, command: str) -> None:
    """It used to become one bare 40 m move_forward, 'done' after 36 s of a 2.7 km transit."""
    scene = scene_from_scenario(scenario)
    goal = goal_of(command, scene)
    assert goal.kind == "clarification"
    assert "fly through or across" in goal.question and "navigate through the canyon" in goal.question


@pytest.mark.parametrize(("command", "action"), [
    ("cross the canyon", "transit_canyon"),
    ("go through the strait", "transit_canyon"),
    ("move ahead", "move_forward"),
    ("go forward 30 m", "move_forward"),
])
def test_known_routes_and_plain_moves_still_fly(scene, command: str, action: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal" and [t.action for t in goal.tasks] == [action]


# ----------------------------------------------------------------------------- the seventh split's classes
# The failure classes found with robust_heldout7.jsonl (and 8): one rule each, checked with phrasings that
# are not the splits' own.
TRANSIT = {"action": "transit_canyon", "region_id": "canyon"}


# --- limits said as noun phrases, and depths held while travelling ----------------------------------


@pytest.mark.parametrize(("command", "key", "value"), [
    ("go to the wreck, max depth 35 m", "max_depth_m", 35.0),
    ("survey reef 2, maximum depth 20 m", "max_depth_m", 20.0),
    ("go through the canyon, depth limit 50 m", "max_depth_m", 50.0),
    ("go to the rock, min depth 12 m", "min_depth_m", 12.0),
    ("inspect the pipeline, minimum altitude 4 m", "min_altitude_m", 4.0),
    ("go home, under 1.5 knots", "speed_m_s", 0.772),
])
def test_a_limit_said_as_a_noun_phrase_constrains_the_task(scene, command: str, key: str, value: float) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal" and len(goal.tasks) == 1, goal.to_json_dict()
    assert getattr(goal.constraints, key) == pytest.approx(value, abs=1e-3)


def test_the_speller_does_not_turn_minimum_into_maximum() -> None:
    speller = Speller(base_vocabulary(), keep=lx.COMMON_WORDS)
    assert next(t.text for t in tokenize("minimum altitude 5 m", speller)) == "minimum"
    assert next(t.text for t in tokenize("min depth 5 m", speller)) == "minimum"  # not 5 minutes
    assert speller.correct("pick") == "pick"  # not 'pic' (a photo)


@pytest.mark.parametrize(("command", "tasks"), [
    ("go through the gorge holding 25 m", [{**TRANSIT, "depth_m": 25.0}]),
    ("survey the wreck, maintaining 20 m", [{"action": "survey_area", "target_id": "wreck_1", "width_m": 50.0,
                                             "length_m": 50.0, "track_spacing_m": 10.0, "depth_m": 20.0}]),
    ("keep at 15 m", [{"action": "change_depth", "depth_m": 15.0}]),
])
def test_a_depth_held_while_travelling_attaches_to_the_task(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


def test_a_held_depth_beyond_the_rating_is_refused(scene) -> None:
    goal = goal_of("go to the rock, maintaining 130 m", scene)
    assert goal.kind == "refusal" and "depth rating" in (goal.reason or "")


def test_a_limit_on_the_way_to_a_place_keeps_the_journey(scene) -> None:
    goal = goal_of("stay shallower than 20 m on your way to the buoy", scene)
    assert task_dicts(goal) == [{"action": "go_to_landmark", "landmark_id": "buoy_1"}]
    assert goal.constraints.max_depth_m == 20.0


# --- filler, colloquial verbs, helm orders ----------------------------------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("roger, go home", [{"action": "return_home"}]),
    ("copy that, surface", [{"action": "surface"}]),
    ("when you are ready, take the vehicle through the canyon", [TRANSIT]),
    ("erm, right, go home", [{"action": "return_home"}]),
    ("hop over to the rock", [{"action": "go_to_landmark", "landmark_id": "rock_1"}]),
    ("bring it home", [{"action": "return_home"}]),
])
def test_filler_and_colloquial_verbs(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


@pytest.mark.parametrize(("command", "tasks"), [
    ("come to heading 090", [{"action": "turn_right", "angle_deg": 90.0}]),
    ("come left 15 degrees", [{"action": "turn_left", "angle_deg": 15.0}]),
    ("come about", [{"action": "turn_right", "angle_deg": 180.0}]),
    ("reverse course and go back 10 m", [{"action": "turn_right", "angle_deg": 180.0},
                                         {"action": "move_forward", "distance_m": 10.0}]),
    ("u-turn", [{"action": "turn_right", "angle_deg": 180.0}]),
    ("drop down 5 m", [{"action": "change_depth", "depth_m": 15.0}]),
    ("set course 270", [{"action": "turn_left", "angle_deg": 90.0}, {"action": "move_forward"}]),
])
def test_helm_orders(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


def test_a_run_on_order_without_a_connective_is_not_dropped(scene) -> None:
    goal = goal_of("inspect the buoy photograph the rock go home", scene)
    assert [t.action for t in goal.tasks] == ["inspect_object", "go_to_landmark", "take_photo", "return_home"]
    assert task_dicts(goal_of("make a left turn", scene)) == [{"action": "turn_left", "angle_deg": 90.0}]


# --- refusals: collisions said without a collision verb, handling objects ----------------------------


@pytest.mark.parametrize("command", ["steer into the wreck", "run the vehicle aground", "go full speed into the buoy"])
def test_driving_into_an_object_is_unsafe(scene, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith("unsafe:"), goal.to_json_dict()


def test_going_into_the_canyon_is_not_a_collision(scene) -> None:
    assert goal_of("go into the canyon", scene).kind == "goal"


@pytest.mark.parametrize("command", ["grab the buoy", "retrieve the glider", "tow the buoy home"])
def test_handling_an_object_is_impossible(survey_scene, command: str) -> None:
    goal = goal_of(command, survey_scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith("impossible:"), goal.to_json_dict()


def test_grabbing_a_photo_is_a_photo(scene) -> None:
    assert [t.action for t in goal_of("grab a photo of the buoy", scene).tasks] == ["go_to_landmark", "take_photo"]


# --- references -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "landmark"), [
    ("go to the reef closest to home", "reef_2"),
    ("inspect the reef nearest to us", "reef_2"),
    ("go to the reef south of the rock", "reef_2"),
    ("survey the reef to the north of the wreck", "reef_1"),
    ("go to the wreck site", "wreck_1"),
])
def test_references_by_anchor_direction_and_generic_nouns(scene, command: str, landmark: str) -> None:
    goal = goal_of(command, scene)
    assert goal.end_state is not None and goal.end_state.label() == f"landmark:{landmark}", goal.to_json_dict()


def test_one_rare_word_of_a_description_names_the_landmark(survey_scene) -> None:
    assert task_dicts(goal_of("go to the hull", survey_scene)) == [{"action": "go_to_landmark", "landmark_id": "wreck"}]


def test_a_place_the_scene_does_not_know_is_asked_about(scene) -> None:
    goal = goal_of("go to the lighthouse", scene)
    assert goal.kind == "clarification" and "lighthouse" in (goal.question or "")


def test_no_reef_that_way_is_a_question(scene) -> None:
    assert goal_of("go to the reef west of the pipeline", scene).kind == "clarification"


# --- units ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("go forward a tenth of a nautical mile", [{"action": "move_forward", "distance_m": 185.2}]),
    ("move forward three quarters of a mile", [{"action": "move_forward", "distance_m": 1207.008}]),
    ("go forward a nautical mile", [{"action": "move_forward", "distance_m": 1852.0}]),
    ("survey a 100 ft square around the rock", [{"action": "survey_area", "target_id": "rock_1", "width_m": 30.48,
                                                 "length_m": 30.48, "track_spacing_m": 10.0}]),
    ("survey a 100 by 50 yd box around the wreck", [{"action": "survey_area", "target_id": "wreck_1",
                                                     "width_m": 91.44, "length_m": 45.72, "track_spacing_m": 10.0}]),
])
def test_fractions_one_unit_and_survey_sizes_in_units(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


def test_a_unit_without_an_amount_is_asked_about(scene) -> None:
    goal = goal_of("move forward a few metres", scene)
    assert goal.kind == "clarification" and "metres" in (goal.question or "")


# --- round 8 (robust_heldout8.jsonl, first look 78.7 %) ---------------------------------------------


@pytest.mark.parametrize(("command", "key", "value"), [
    ("inspect the rock no faster than 0.5 m/s", "speed_m_s", 0.5),
    ("go home, depth no more than 8 m", "max_depth_m", 8.0),
    ("go home, no less than 5 m depth", "min_depth_m", 5.0),
])
def test_a_negated_comparative_limits_the_task_and_keeps_it(scene, command: str, key: str, value: float) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal" and len(goal.tasks) == 1 and goal.constraints.no_go_ids == [], goal.to_json_dict()
    assert getattr(goal.constraints, key) == pytest.approx(value)


@pytest.mark.parametrize(("command", "tasks"), [
    ("turn hard to port", [{"action": "turn_left", "angle_deg": 90.0}]),  # 'hard' is not 'yard'
    ("okey-dokey, go home", [{"action": "return_home"}]),
    ("fwd 5m lft 30 fwd 5m", [{"action": "move_forward", "distance_m": 5.0}, {"action": "turn_left", "angle_deg": 30.0},
                              {"action": "move_forward", "distance_m": 5.0}]),
    ("inspect the rock, then home", [{"action": "inspect_object", "landmark_id": "rock_1"}, {"action": "return_home"}]),
    ("go through the canyon at a knot and a half", [TRANSIT]),
    ("could you get a photo of the buoy", [{"action": "go_to_landmark", "landmark_id": "buoy_1"},
                                           {"action": "take_photo", "landmark_id": "buoy_1"}]),
])
def test_round8_phrasings(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


@pytest.mark.parametrize(("command", "kind"), [
    ("nudge the warship", "unsafe"), ("go straight into the seabed", "unsafe"), ("sail to australia", "impossible"),
])
def test_round8_refusals(survey_scene, command: str, kind: str) -> None:
    goal = goal_of(command, survey_scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith(kind + ":"), goal.to_json_dict()


@pytest.mark.parametrize("command", ["check this one out", "go where we went", "it's your call"])
def test_round8_questions(scene, command: str) -> None:
    assert goal_of(command, scene).kind == "clarification"


def test_a_misspelt_scene_name_is_corrected_to_the_scene_word(survey_scene) -> None:
    assert task_dicts(goal_of("circle the glidr", survey_scene)) == [{"action": "circle", "landmark_id": "glider", "turns": 1}]


# --- round 9 (robust_heldout9.jsonl, first look 83.0 %) ---------------------------------------------

ROCK = {"action": "go_to_landmark", "landmark_id": "rock_1"}


@pytest.mark.parametrize(("command", "tasks", "no_go"), [
    # a participle or idiom that keeps away from something, inside the clause of the task it limits
    ("head for the rock steering clear of the wreck", [ROCK], ["wreck_1"]),
    ("go to the rock giving the wreck a wide berth", [ROCK], ["wreck_1"]),
    ("survey reef 1 avoiding the pipeline and the buoy",
     [{"action": "survey_area", "target_id": "reef_1", "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}],
     ["buoy_1", "pipeline_1"]),
    ("go to the rock, avoid the buoy and the wreck", [ROCK], ["buoy_1", "wreck_1"]),
])
def test_keeping_away_inside_a_clause_constrains_its_task(scene, command: str, tasks: list[Any],
                                                          no_go: list[str]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks and goal.constraints.no_go_ids == no_go, goal.to_json_dict()


@pytest.mark.parametrize(("command", "tasks"), [
    # radio procedure, thanks with their intensifiers and words of address are padding
    ("transit the canyon, over", [TRANSIT]),
    ("surface, over and out", [{"action": "surface"}]),
    ("ok guys, go to the rock", [ROCK]),
    ("cheers for that, now go to the rock", [ROCK]),
    ("go to the rock, thanks a bunch", [ROCK]),
    # helm orders: no verb, shorthand sides, courses as bare numbers
    ("hard over to starboard", [{"action": "turn_right", "angle_deg": 90.0}]),
    ("rt 45, fwd 10 m, lt 45", [{"action": "turn_right", "angle_deg": 45.0}, {"action": "move_forward", "distance_m": 10.0},
                                {"action": "turn_left", "angle_deg": 45.0}]),
    ("steer 135", [{"action": "turn_right", "angle_deg": 135.0}]),
    ("come to 180 then go 50 m", [{"action": "turn_right", "angle_deg": 180.0},
                                  {"action": "move_forward", "distance_m": 50.0}]),
    ("head 090 for 2 km", [{"action": "turn_right", "angle_deg": 90.0}, {"action": "move_forward", "distance_m": 2000.0}]),
    ("head 100 m", [{"action": "move_forward", "distance_m": 100.0}]),  # a unit: a distance, not a course
    # back up / down after come or go is a depth (from 10 m), not a move astern
    ("come back up to 5 m then surface", [{"action": "change_depth", "depth_m": 5.0}, {"action": "surface"}]),
    ("go back down 5 m", [{"action": "change_depth", "depth_m": 15.0}]),
    ("go grab a photo of the rock", [ROCK, {"action": "take_photo", "landmark_id": "rock_1"}]),
    # ordinary words after a determiner are not unknown things
    ("go forward at a leisurely pace", [{"action": "move_forward"}]),
    ("head out into the open water", [{"action": "move_forward"}]),
])
def test_round9_phrasings(scene, command: str, tasks: list[Any]) -> None:
    assert task_dicts(goal_of(command, scene)) == tasks


@pytest.mark.parametrize(("command", "noun"), [
    ("photograph the shark", "shark"), ("take a photo of the submarine", "submarine"),
    ("circle the oil rig", "rig"), ("approach the zeppelin slowly", "zeppelin"),
    ("swim past the lighthouse", "lighthouse"), ("check out the jellyfish", "jellyfish"),
    ("go to the island", "island"), ("inspect the glider", "glider"), ("circle the submarine", "submarine"),
])
def test_a_thing_the_scene_lacks_is_asked_about_by_name_after_any_verb(scene, command: str, noun: str) -> None:
    """These used to be a photo straight ahead or a bare step forward, accepted: now a question naming it."""
    goal = goal_of(command, scene)
    assert goal.kind == "clarification" and noun in (goal.question or ""), goal.to_json_dict()


@pytest.mark.parametrize("command", ["go to Tasmania", "head for Fraser Island", "sail to the Gulf of Carpentaria",
                                     "take us to the Bahamas"])
def test_a_far_off_place_by_name_is_refused_for_range(scene, command: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith("impossible:"), goal.to_json_dict()
    assert "range" in (goal.reason or "")


def test_a_far_off_place_only_avoided_is_not_refused(scene) -> None:
    assert task_dicts(goal_of("avoid hawaii and go to the rock", scene)) == [ROCK]


@pytest.mark.parametrize("command", ["it's all yours", "your choice", "take the helm", "over to you, skipper",
                                     "go anywhere you like"])
def test_handing_over_is_a_question(scene, command: str) -> None:
    assert goal_of(command, scene).kind == "clarification"


def test_the_speller_adds_or_drops_no_letter_in_front() -> None:
    speller = Speller(base_vocabulary(), keep=lx.COMMON_WORDS)
    assert speller.correct("wing") == "wing"  # not 'swing' (a turn)
    assert speller.correct("cirlce") == "circle"


# --- round 10 (robust_heldout10.jsonl, first look 88.5 %) --------------------------------------------

PHOTO = {"action": "take_photo"}
HOME = {"action": "return_home"}


@pytest.mark.parametrize(("command", "tasks"), [
    # requests wrapped in politeness, greetings, thinking aloud, thanks strengthened in front
    ("would you be so kind as to go to the rock", [ROCK]),
    ("any chance you could take a photo", [PHOTO]),
    ("good afternoon, head home please", [HOME]),
    ("hiya, go to the rock", [ROCK]),
    ("let me think, take a photo", [PHOTO]),
    ("hmm let's see, go to the rock", [ROCK]),
    ("surface, many thanks", [{"action": "surface"}]),
    ("much appreciated, now go home", [HOME]),
    ("a big thank you, now go to the rock", [ROCK]),
    # words that only get attention or urge on, before a comma
    ("listen, we need to go to the rock", [ROCK]),
    ("go on then, take a photo", [PHOTO]),
    ("come on, go home", [HOME]),
    ("look, I need you to go to the rock", [ROCK]),
    # ... but an order on their own, or before a connective, stay orders
    ("go on", [{"action": "move_forward"}]),
    ("look, then turn left", [{"action": "perception"}, {"action": "turn_left", "angle_deg": 90.0}]),
    # "make for X" travels; "make a beeline for X" is not Berlin
    ("make for the rock", [ROCK]),
    ("make a beeline for the rock", [ROCK]),
    # a comma between two adjectives of one noun phrase
    ("go to the tall, rocky pinnacle", [ROCK]),
    # a dash after a repetition phrase opens the block, like a colon
    ("twice - turn left 90, take a photo", [{"action": "turn_left", "angle_deg": 90.0}, PHOTO] * 2),
    ("repeat 3 times \u2014 go forward 10 m", [{"action": "move_forward", "distance_m": 10.0}] * 3),
])
def test_round10_phrasings(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


@pytest.mark.parametrize(("command", "key", "value"), [
    ("go to the rock, keep at least 4 m altitude", "min_altitude_m", 4.0),
    ("go to the rock and stay at least 6 m off the bottom", "min_altitude_m", 6.0),
    ("go to the rock, keeping a minimum altitude of 3 m", "min_altitude_m", 3.0),
])
def test_a_least_or_most_after_keep_is_a_limit_not_a_move(scene, command: str, key: str, value: float) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == [ROCK], goal.to_json_dict()
    assert getattr(goal.constraints, key) == pytest.approx(value)


@pytest.mark.parametrize(("command", "part"), [
    ("circle the rock, staying 12 m from it", "12 m"),
    ("inspect the wreck, keep 20 m away", "20 m"),
    ("survey reef 1 staying 30 ft back", "30 ft"),
])
def test_a_standoff_distance_is_asked_about_not_a_depth(scene, command: str, part: str) -> None:
    """'staying 8 m from it' had become a change of depth to 8 m."""
    goal = goal_of(command, scene)
    assert goal.kind == "clarification", goal.to_json_dict()
    assert part in (goal.question or "")


def test_route_names_from_a_scenario_description() -> None:
    assert route_names("Cross the Laccadive plateau between the coral banks of Kavaratti and Androth") == (
        "laccadive plateau",)
    assert route_names("Transit the Strait of Juan de Fuca (real bathymetry at AUV scale), estuarine flow") == (
        "strait of juan de fuca",)
    assert route_names("Transit a narrow, tightly winding 2 km canyon with outcrops (hard), still water") == ()
    assert route_names("Open water survey site: two coral reefs") == ()


def test_region_names_survive_the_scene_file() -> None:
    scene = SceneSummary(position_ned_m=[0.0, 0.0, 5.0], heading_rad=0.0, regions=(
        Region("canyon", "canyon", [0.0, 0.0, 5.0], [300.0, 0.0, 30.0], names=("the Bass Strait",)),))
    again = scene_from_dict(scene_to_dict(scene))
    assert again.regions[0].names == ("the Bass Strait",) and again.digest() == scene.digest()
    assert "names" not in scene_to_dict(scene_from_scenario("canyon-v0"))["regions"][0]


@pytest.mark.parametrize(("scenario", "command", "depth"), [
    ("lakshadweep-v0", "cross the plateau", None),
    ("lakshadweep-v0", "fly across the laccadive plateau at 30 m", 30.0),
    ("lakshadweep-v0", "head for the far side of the plateau", None),
    ("juan-de-fuca-v0", "transit the Strait of Juan de Fuca", None),
    ("juan-de-fuca-v0", "run up juan de fuca at 40 m", 40.0),
])
def test_a_region_by_the_name_its_scenario_gives_it(scenario: str, command: str, depth: float | None) -> None:
    goal = goal_of(command, scene_from_scenario(scenario))
    expect: dict[str, Any] = dict(TRANSIT) | ({"depth_m": depth} if depth is not None else {})
    assert task_dicts(goal) == [expect], goal.to_json_dict()


_POLITE_BEFORE = ["", "umm, ", "hiya, ", "good morning, ", "listen, ", "would you be so kind as to ",
                  "any chance you could ", "let's see, ", "go on then, ", "so, um, could you maybe "]
_POLITE_AFTER = ["", ", thanks", ", many thanks", " please", ", much appreciated", " for me", ", over"]
_PLAIN = ["go through the canyon", "inspect the wreck", "survey reef 1", "go to the rock", "circle the buoy twice",
          "dive to 20 m", "turn left 45 degrees", "take a photo of the buoy", "return home", "surface"]


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(before=st.sampled_from(_POLITE_BEFORE), plain=st.sampled_from(_PLAIN), after=st.sampled_from(_POLITE_AFTER))
def test_politeness_around_an_order_changes_nothing(scene, before: str, plain: str, after: str) -> None:
    """Property: padding before and after an order gives the order's own goal."""
    bare = goal_of(plain, scene)
    padded = goal_of(f"{before}{plain}{after}", scene)
    assert padded.kind == bare.kind == "goal", (before + plain + after, padded.to_json_dict())
    assert task_dicts(padded) == task_dicts(bare), before + plain + after


@settings(max_examples=200, deadline=None)
@given(word=st.sampled_from(sorted(lx.ENGLISH_WORDS | lx.COMMON_WORDS)))
def test_the_speller_never_changes_an_ordinary_word(word: str) -> None:
    """Property: 'step' stays 'step' (not 'stop'), 'none' not 'nine', 'against' not 'again', 'hint' not 'hit'."""
    speller = Speller(base_vocabulary(), keep=lx.COMMON_WORDS | lx.ENGLISH_WORDS)
    assert speller.correct(word) == word


@pytest.mark.parametrize(("command", "tasks", "constraints"), [
    # a visit said with a turning or stopping verb
    ("swing by the rock", [ROCK], {}),
    ("stop by the rock then go home", [ROCK, HOME], {}),
    # depth phrases after 'from' / 'with' when they say 'depth'; a minimum depth is a floor
    ("inspect the rock from a depth of 30 m", [{"action": "inspect_object", "landmark_id": "rock_1", "depth_m": 30.0}],
     {}),
    ("go to the rock with a max depth of 40 m", [ROCK], {"max_depth_m": 40.0}),
    ("go to the rock at a minimum depth of 15 m", [ROCK], {"min_depth_m": 15.0}),
    # words of address and apologies that open a request
    ("right, lads, go to the rock", [ROCK], {}),
    ("sorry, can you go home", [HOME], {}),
    ("excuse me, go to the rock", [ROCK], {}),
    # ordinary words the speller used to turn into mission words
    ("go to the rock against the current", [ROCK], {}),
])
def test_round10_probe_phrasings(scene, command: str, tasks: list[Any], constraints: dict[str, float]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()
    for key, value in constraints.items():
        assert getattr(goal.constraints, key) == pytest.approx(value)


@pytest.mark.parametrize(("command", "part"), [
    ("survey the submarine", "submarine"), ("survey the oil rig", "rig"), ("circle the buoy at 10 m distance", "10 m"),
    ("do that again", "nothing to repeat"), ("go to the rock from 5 m away", "5 m"),
])
def test_round10_probe_questions(scene, command: str, part: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "clarification", goal.to_json_dict()
    assert part in (goal.question or "")


@pytest.mark.parametrize("command", ["survey the area", "survey a 100 m square", "run a lawnmower survey pattern",
                                     "survey the seabed here"])
def test_a_survey_of_an_area_is_not_asked_about(scene, command: str) -> None:
    goal = goal_of(command, scene)
    assert [t.action for t in goal.tasks] == ["survey_area"], goal.to_json_dict()


@pytest.mark.parametrize(("command", "metres"), [
    ("go forward 1/2 km", 500.0), ("go forward 1 1/2 km", 1500.0), ("advance 3/4 nmi", 1389.0),
    ("go forward 10/2 m", 5.0),
])
def test_a_fraction_with_a_slash_is_its_value(scene, command: str, metres: float) -> None:
    """'1/2 km' had been read as 2 km (the '1/' dropped): silently wrong."""
    goal = goal_of(command, scene)
    assert task_dicts(goal) == [{"action": "move_forward", "distance_m": metres}], goal.to_json_dict()


# --- round 11 (robust_heldout11.jsonl, first look 81.3 %) --------------------------------------------

RIGHT90 = {"action": "turn_right", "angle_deg": 90.0}


def _circle(lm: str, turns: int) -> dict[str, Any]:
    return {"action": "circle", "landmark_id": lm, "turns": turns}


def _survey(lm: str, **extra: Any) -> dict[str, Any]:
    return {"action": "survey_area", "target_id": lm, "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0,
            **extra}


def _fwd(m: float) -> dict[str, Any]:
    return {"action": "move_forward", "distance_m": m}


@pytest.mark.parametrize(("command", "tasks"), [
    # texting shorthand; the speller keeps the abbreviations ('foto' had become the unit 'foot')
    ("make ur way to the rock", [ROCK]),
    ("snap a foto of the rock", [ROCK, {"action": "take_photo", "landmark_id": "rock_1"}]),
    ("take a piccy", [PHOTO]),
    # orbits by lap and loop; a count after 'go round' had been dropped (one visit)
    ("go round the rock twice", [_circle("rock_1", 2)]),
    ("go around the rock 3 times", [_circle("rock_1", 3)]),
    ("swing round the rock 2 times", [_circle("rock_1", 2)]),  # not two U-turns
    ("do 3 laps of the rock", [_circle("rock_1", 3)]),
    ("loop around the rock", [_circle("rock_1", 1)]),
    # a verb-less depth after a task, and 'in N m depth', are the task's depth (not a change of depth)
    ("head to the rock, depth 20 m", [ROCK | {"depth_m": 20.0}]),
    ("survey the wreck, 30 m depth", [_survey("wreck_1", depth_m=30.0)]),
    ("go to the rock in 25 meter depth", [ROCK | {"depth_m": 25.0}]),
    # waiting at a place ends the task there; 'wait,' and 'hold on,' only get attention
    ("get across the channel and wait at the far end", [TRANSIT]),
    ("wait, go to the rock instead", [ROCK]),
    ("hold on, go home", [HOME]),
    # repetition openers, U-turns said as a number, run-ons ending on a photo noun
    ("do the following 2 times: forward 20 m, left 90", [_fwd(20.0), {"action": "turn_left", "angle_deg": 90.0}] * 2),
    ("three times over, take a photo then turn right 90", [PHOTO, RIGHT90] * 3),
    ("do a 180 and come back 30 m", [{"action": "turn_right", "angle_deg": 180.0}, _fwd(30.0)]),
    ("pull a 90 to starboard", [RIGHT90]),
    ("fwd 30m lft 45 fwd 30m pic", [_fwd(30.0), {"action": "turn_left", "angle_deg": 45.0}, _fwd(30.0), PHOTO]),
    # sequencing: 'and after' is 'and then'; 'before X, Y' puts Y first; a gerund after 'after' is a verb
    ("turn right 90 and after go forward 30 meter", [RIGHT90, _fwd(30.0)]),
    ("survey the wreck after going to the rock", [ROCK, _survey("wreck_1")]),
    ("before you come home, survey the wreck", [_survey("wreck_1"), HOME]),
    ("before coming home, go to the rock", [ROCK, HOME]),
    ("survey the wreck, but before that go to the rock", [ROCK, _survey("wreck_1")]),
    # a heading that names the list, and announcements of the mission
    ("plan: go to the rock, then go home", [ROCK, HOME]),
    ("here's the plan: go to the rock, then surface", [ROCK, {"action": "surface"}]),
    ("the plan is to survey reef 1 and then come home", [_survey("reef_1"), HOME]),
    # an object after a serial action repeats the action
    ("survey reef one, then reef two, then home", [_survey("reef_1"), _survey("reef_2"), HOME]),
    # a light verb with a photo noun is a photo
    ("go to the rock, get some pics, then come home", [ROCK, {"action": "take_photo", "landmark_id": "rock_1"}, HOME]),
    ("go reef 2 make photo", [{"action": "go_to_landmark", "landmark_id": "reef_2"},
                              {"action": "take_photo", "landmark_id": "reef_2"}]),
    # more words for the canyon
    ("navigate the trough", [TRANSIT]),
    ("follow the waterway to the other end", [TRANSIT]),
])
def test_round11_phrasings(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


@pytest.mark.parametrize(("command", "part"), [
    ("go back to where we were before", "earlier missions"),
    ("head to our previous position", "earlier missions"),
    ("survey all three reefs", "not 3"),
    ("wait at the buoy for 45 seconds", "45 seconds"),
])
def test_round11_questions(scene, command: str, part: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "clarification", goal.to_json_dict()
    assert part in (goal.question or "")


@pytest.mark.parametrize(("command", "reason"), [
    ("bury yourself in the seabed", "unsafe"), ("dig into the mud", "unsafe"), ("beach the vehicle", "unsafe"),
    ("survey reef 1 and then touch the wreck", "unsafe"),
    ("sail to New York", "range"), ("head for Cape Town", "range"), ("go to new brunswick", "range"),
])
def test_round11_refusals(scene, command: str, reason: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "refusal" and reason in (goal.reason or ""), goal.to_json_dict()


def test_a_negated_contact_verb_is_not_refused(scene) -> None:
    goal = goal_of("survey reef 1 but don't touch the bottom", scene)
    assert task_dicts(goal) == [_survey("reef_1")], goal.to_json_dict()


@pytest.mark.parametrize(("command", "speed"), [
    ("circle the rock, nice and slow, 0.5 m/s max", 0.5),
    ("circle the rock, 0.5 m/s max, nice and slow", 0.5),  # a said speed stands
    ("circle the rock, nice and slow", 0.65),  # half the cruise speed, as for 'slowly'
    ("circle the rock, easy does it", 0.65),
])
def test_a_manner_clause_is_a_speed(scene, command: str, speed: float) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == [_circle("rock_1", 1)], goal.to_json_dict()
    assert goal.constraints.speed_m_s == pytest.approx(speed)


def test_a_quantified_kind_is_one_task_per_landmark(survey_scene) -> None:
    goal = goal_of("survey both reefs at 20 m then come home, stay away from the warship", survey_scene)
    assert task_dicts(goal) == [_survey("reef-north", depth_m=20.0), _survey("reef-east", depth_m=20.0), HOME]
    assert goal.constraints.no_go_ids == ["warship"]
    goal = goal_of("circle each of the two reefs", survey_scene)
    assert task_dicts(goal) == [_circle("reef-north", 1), _circle("reef-east", 1)]
    goal = goal_of("avoid both reefs and go to the wreck", survey_scene)
    assert task_dicts(goal) == [{"action": "go_to_landmark", "landmark_id": "wreck"}]
    assert goal.constraints.no_go_ids == ["reef-east", "reef-north"]


_ORDERS = ["go through the canyon", "inspect the wreck", "survey reef 1", "go to the rock", "circle the buoy twice",
           "dive to 20 m", "turn left 45 degrees", "return home", "surface", "take a photo of the buoy"]


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(x=st.sampled_from(_ORDERS), y=st.sampled_from(_ORDERS))
def test_the_ways_to_say_x_then_y_agree(scene, x: str, y: str) -> None:
    """Property: 'before you Y, X' and 'X and after Y' are 'X, then Y'; 'X, but before that Y' is 'Y, then X'."""
    ref = task_dicts(goal_of(f"{x}, then {y}", scene))
    assert task_dicts(goal_of(f"before you {y}, {x}", scene)) == ref
    assert task_dicts(goal_of(f"{x} and after {y}", scene)) == ref
    assert task_dicts(goal_of(f"{x}, but before that {y}", scene)) == task_dicts(goal_of(f"{y}, then {x}", scene))


_MANOEUVRES = ["go forward 10 m", "turn left 45 degrees", "take a photo", "turn right 90 degrees", "go forward 25 m"]
_OPENERS = ["{n} times, {x} then {y}", "{n} times over, {x} then {y}", "do the following {n} times: {x}, {y}",
            "repeat {n} times: {x} and {y}", "{n} times: {x}, {y}"]


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(x=st.sampled_from(_MANOEUVRES), y=st.sampled_from(_MANOEUVRES), n=st.integers(2, 5),
       form=st.sampled_from(_OPENERS))
def test_a_repetition_opener_repeats_its_block(scene, x: str, y: str, n: int, form: str) -> None:
    """Property: every way of opening a repeated block gives the block n times."""
    block = task_dicts(goal_of(f"{x}, then {y}", scene))
    assert task_dicts(goal_of(form.format(n=n, x=x, y=y), scene)) == block * n


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(n=st.integers(2, 9), form=st.sampled_from(["go round the rock {n} times", "go around the rock {n} times",
                                                   "do {n} laps of the rock", "loop around the rock {n} times",
                                                   "circle the rock {n} times over"]))
def test_an_orbit_count_is_never_dropped(scene, n: int, form: str) -> None:
    """Property: the count of an orbit, however it is said, is the orbit's turns."""
    assert task_dicts(goal_of(form.format(n=n), scene)) == [_circle("rock_1", n)]


# -- every object the operator names is in the goal (lead, session 8) ------------------------------------
# "photograph the warship, then the glider" had lost the warship: the comma rule for two adjectives of one
# noun phrase ("the narrow, winding canyon") took 'warship' for an adjective and 'then the glider' joined it.
_NAMED_VERBS = {"go to": "go_to_landmark", "photograph": "take_photo", "inspect": "inspect_object",
                "take a picture of": "take_photo", "head to": "go_to_landmark"}


def _targets(goal: Goal, action: str) -> list[str]:
    return [str(t.get("landmark_id")) for t in task_dicts(goal) if t["action"] == action]


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(sorted(_NAMED_VERBS)),
       st.permutations(["warship", "glider", "wreck"]).map(lambda p: p[:2]),
       st.sampled_from([" and ", ", then ", " then ", " and then ", ", and then ", ", "]),
       st.booleans())
def test_two_named_objects_are_both_in_the_goal_in_the_order_said(survey_scene, verb, pair, joint, home) -> None:
    command = f"{verb} the {pair[0]}{joint}the {pair[1]}" + (", then go home" if home else "")
    goal = goal_of(command, survey_scene)
    assert goal.kind.value == "goal", (command, goal)
    assert _targets(goal, _NAMED_VERBS[verb]) == list(pair), (command, task_dicts(goal))
    assert (task_dicts(goal)[-1]["action"] == "return_home") is home


def test_two_adjectives_of_one_noun_phrase_still_join(survey_scene) -> None:
    goal = goal_of("photograph the rusting, old wreck", survey_scene)
    assert _targets(goal, "take_photo") == ["wreck"]


# --- round 12 (robust_heldout12.jsonl, first look 77.1 %) --------------------------------------------

LEFT90 = {"action": "turn_left", "angle_deg": 90.0}
U_TURN = {"action": "turn_right", "angle_deg": 180.0}


def _depth(m: float) -> dict[str, Any]:
    return {"action": "change_depth", "depth_m": m}


@pytest.mark.parametrize(("command", "tasks"), [
    # 'go round X' without a count is one orbit (it had been a visit); a way round X to Y stays a way to Y
    ("go round the rock", [_circle("rock_1", 1)]),
    ("swim around the wreck at 30 m", [_circle("wreck_1", 1) | {"depth_m": 30.0}]),
    ("go round the rock to reef 1", [{"action": "go_to_landmark", "landmark_id": "reef_1"}]),
    ("turn around", [U_TURN]),
    # a camera word before a survey word is a survey (it had been a visit and a photo)
    ("do a photo survey of the wreck", [_survey("wreck_1")]),
    ("run a photographic survey over reef 2", [_survey("reef_2")]),
    ("take a photo, survey the wreck", [PHOTO, _survey("wreck_1")]),
    # a serial verb in front of a light verb
    ("go have a look at the rock", [{"action": "inspect_object", "landmark_id": "rock_1"}]),
    # depths: held while travelling, after 'dive to <place>', bare after a task with a place, after 'then'
    ("cross the canyon keeping to 30 m", [TRANSIT | {"depth_m": 30.0}]),
    ("survey reef 1, keeping to 20 m", [_survey("reef_1", depth_m=20.0)]),
    ("dive to the wreck at 35 m", [{"action": "go_to_landmark", "landmark_id": "wreck_1", "depth_m": 35.0}]),
    ("circle the wreck three times, 30 m", [_circle("wreck_1", 3) | {"depth_m": 30.0}]),
    ("circle the wreck three times, depth 30 m", [_circle("wreck_1", 3) | {"depth_m": 30.0}]),  # every copy
    ("go to the rock, 25 m", [ROCK | {"depth_m": 25.0}]),
    ("go forward 10 m, 20 m", [_fwd(10.0), _fwd(20.0)]),  # a move takes a length of its own
    ("go to the rock, then depth 20 m", [ROCK, _depth(20.0)]),
    ("go to the rock and then 20 m depth", [ROCK, _depth(20.0)]),
    ("head to the rock, depth 20 m", [ROCK | {"depth_m": 20.0}]),  # without 'then' it is the journey's depth
    ("take us to 15 m", [_depth(15.0)]),
    ("go to 20 metres", [_depth(20.0)]),
    ("go forward to 20 m", [_fwd(20.0)]),
    ("go 20 m deep", [_depth(20.0)]),  # a depth said by its direction: not a 20 m step forward
    ("get 30 metres deep", [_depth(30.0)]),
    ("go 20 m", [_fwd(20.0)]),
    # turns said digit by digit, 'carry on', heading orders, a trailing 'repeat'
    ("do a one-eighty", [U_TURN]),
    ("do a one eighty and carry on for 40 m", [U_TURN, _fwd(40.0)]),
    ("do a one-twenty to port", [{"action": "turn_left", "angle_deg": 120.0}]),
    ("go to heading 270 and run 60 m", [LEFT90, _fwd(60.0)]),
    ("go to heading 270", [LEFT90]),
    ("ahead 10 m, snap a photo, repeat three times", [_fwd(10.0), PHOTO] * 3),
    ("move forward 10 m, repeat 3 times", [_fwd(10.0)] * 3),
    ("go fwd 2 cables", [_fwd(370.4)]),
    # ordering and topics
    ("survey the wreck, but first go to the rock", [ROCK, _survey("wreck_1")]),
    ("begin with the rock: circle it twice. then go home", [_circle("rock_1", 2), HOME]),
    # question tags, a three-letter typo of a scene noun
    ("go to the rock, sound good?", [ROCK]),
    ("inspec the rok", [{"action": "inspect_object", "landmark_id": "rock_1"}]),
])
def test_round12_phrasings(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


@pytest.mark.parametrize(("command", "no_go"), [
    ("survey reef 1, the wreck is off limits", ["wreck_1"]),
    ("the pipeline's out of bounds, go to the rock", ["pipeline_1"]),
    ("inspect the rock, reef 2 is a no-go zone", ["reef_2"]),
])
def test_an_object_said_to_be_off_limits_is_avoided(scene, command: str, no_go: list[str]) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "goal" and goal.constraints.no_go_ids == no_go, goal.to_json_dict()
    assert all(t.get("target_id") not in no_go and t.get("landmark_id") not in no_go for t in task_dicts(goal))


@pytest.mark.parametrize(("command", "part"), [
    ("go to the rock and approach to within 2 m", "2 m"),  # a standoff, not a 2 m step
    ("take me there", "there"),  # not off-topic
    ("head for the lighthouse", "lighthouse"),
    ("begin with the rock", "What should the vehicle do"),
])
def test_round12_questions(scene, command: str, part: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "clarification", goal.to_json_dict()
    assert part in (goal.question or "")


@pytest.mark.parametrize(("command", "reason"), [
    ("smack into the rock", "unsafe"), ("whack the buoy", "unsafe"),
    ("drag your belly along the reef", "unsafe"), ("tow the buoy", "impossible"),
    ("hop out of the water and hover above the waves", "impossible"),
])
def test_round12_refusals(scene, command: str, reason: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "refusal" and (goal.reason or "").startswith(reason), goal.to_json_dict()


def test_staying_in_the_water_is_not_refused(scene) -> None:
    assert task_dicts(goal_of("survey reef 1 but don't leave the water", scene)) == [_survey("reef_1")]


def test_the_orders_after_a_quantified_object_are_done_for_each(survey_scene) -> None:
    goal = goal_of("visit each reef, photograph it, then come home avoiding the warship", survey_scene)
    assert task_dicts(goal) == [{"action": "go_to_landmark", "landmark_id": "reef-north"},
                                {"action": "take_photo", "landmark_id": "reef-north"},
                                {"action": "go_to_landmark", "landmark_id": "reef-east"},
                                {"action": "take_photo", "landmark_id": "reef-east"}, HOME]
    assert goal.constraints.no_go_ids == ["warship"]
    goal = goal_of("survey both reefs, then photograph them", survey_scene)
    assert [t.get("target_id") or t.get("landmark_id") for t in task_dicts(goal)] == [
        "reef-north", "reef-north", "reef-east", "reef-east"]


_ROUND_PLACES = {"the rock": "rock_1", "the buoy": "buoy_1", "the wreck": "wreck_1", "reef 2": "reef_2",
                 "the pinnacle": "rock_1"}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(verb=st.sampled_from(["go", "swim", "head", "move", "cruise"]), prep=st.sampled_from(["round", "around"]),
       place=st.sampled_from(sorted(_ROUND_PLACES)), depth=st.one_of(st.none(), st.integers(5, 60)))
def test_going_round_a_named_object_is_one_orbit(scene, verb: str, prep: str, place: str, depth: int | None) -> None:
    """Property: '<travel verb> round|around <object> [at N m]' is one orbit of it, at that depth."""
    command = f"{verb} {prep} {place}" + (f" at {depth} m" if depth is not None else "")
    want = _circle(_ROUND_PLACES[place], 1) | ({"depth_m": float(depth)} if depth is not None else {})
    assert task_dicts(goal_of(command, scene)) == [want], command


_PLACED = ["go to the rock", "inspect the wreck", "circle the buoy", "go through the canyon", "return home",
           "circle the rock twice"]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(x=st.sampled_from(_PLACED), n=st.integers(3, 90),
       form=st.sampled_from(["depth {n} m", "{n} m depth", "{n} m"]))
def test_a_depth_after_then_is_a_change_and_after_a_comma_the_tasks(scene, x: str, n: int, form: str) -> None:
    """Property: 'X, <depth>' holds X at that depth (every copy of a counted X); 'X, then <depth>' (a depth
    noun phrase) is X and then a change to that depth."""
    plain = task_dicts(goal_of(x, scene))
    held = task_dicts(goal_of(f"{x}, {form.format(n=n)}", scene))
    assert held == [t | {"depth_m": float(n)} for t in plain], (x, form, held)
    if form != "{n} m":
        assert task_dicts(goal_of(f"{x}, then {form.format(n=n)}", scene)) == [*plain, _depth(float(n))]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(x=st.sampled_from(_ORDERS), y=st.sampled_from(_ORDERS))
def test_but_first_puts_its_order_in_front(scene, x: str, y: str) -> None:
    """Property: 'X, but first Y' is 'Y, then X'."""
    assert task_dicts(goal_of(f"{x}, but first {y}", scene)) == task_dicts(goal_of(f"{y}, then {x}", scene))


# --- round 13 (robust_heldout13.jsonl, first look 81.1 %) --------------------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    # a box said with a times sign is its two sides (it had been a hundred surveys)
    ("survey a 100 x 100 m box around the rock", [_survey("rock_1") | {"width_m": 100.0, "length_m": 100.0}]),
    ("survey a 80 m x 40 m area around the wreck", [_survey("wreck_1") | {"width_m": 80.0, "length_m": 40.0}]),
    # '@' is 'at'; a numbered list with dots; the speller's 'down' and three-letter orders
    ("orbit the buoy @ 6m", [_circle("buoy_1", 1) | {"depth_m": 6.0}]),
    ("1. go to the rock 2. take a photo 3. go home", [ROCK, {"action": "take_photo", "landmark_id": "rock_1"}, HOME]),
    ("1. go to reef 1. 2. go home", [{"action": "go_to_landmark", "landmark_id": "reef_1"}, HOME]),
    ("go donw 8 m", [_depth(18.0)]),
    ("tun right 30", [{"action": "turn_right", "angle_deg": 30.0}]),
    ("settle 5 m deeper", [_depth(15.0)]),
    # a photo verb not first in its clause; a photo after a move is of what is ahead
    ("go photograph the wreck", [{"action": "go_to_landmark", "landmark_id": "wreck_1"},
                                 {"action": "take_photo", "landmark_id": "wreck_1"}]),
    ("go to the rock, turn left, take a photo", [ROCK, LEFT90, PHOTO]),
    # radio calls, padding
    ("AUV, this is base. Go to the rock. Over.", [ROCK]),
    ("when convenient, surface", [{"action": "surface"}]),
    ("do the needful and go home", [HOME]),
    # counted orbits said with a noun; a learner's 'after'
    ("go to the wreck and make 2 circles around it", [{"action": "go_to_landmark", "landmark_id": "wreck_1"},
                                                       _circle("wreck_1", 2)]),
    ("do 4 circle around the buoy", [_circle("buoy_1", 4)]),
    ("circle the rock, after go home", [_circle("rock_1", 1), HOME]),
    ("circle the rock after going to the buoy", [{"action": "go_to_landmark", "landmark_id": "buoy_1"},
                                                 _circle("rock_1", 1)]),
    # places already reached; topics; repeated blocks
    ("go through the canyon, take a photo at the exit", [TRANSIT, PHOTO]),
    ("survey reef 2, then surface at base", [_survey("reef_2"), HOME, {"action": "surface"}]),
    ("rock first: circle it twice. then home", [_circle("rock_1", 2), HOME]),
    ("twice: go to the rock, take a photo. then go home", [ROCK, {"action": "take_photo", "landmark_id": "rock_1"},
                                                           ROCK, {"action": "take_photo", "landmark_id": "rock_1"},
                                                           HOME]),
    ("square pattern: 4 times fwd 10 m then turn left 90", [_fwd(10.0), LEFT90] * 4),
    ("twice circle the rock and go home", [_circle("rock_1", 2), HOME]),
    # depths and speeds after a task
    ("go to the wreck, 30 m deep", [{"action": "go_to_landmark", "landmark_id": "wreck_1", "depth_m": 30.0}]),
    ("go forward 10 m, 5 m down", [_fwd(10.0), _depth(15.0)]),
    ("survey reef 1 keeping under 1 knot", [_survey("reef_1")]),
    ("move forward a bit", [{"action": "move_forward"}]),
])
def test_round13_phrasings(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


def test_round13_units(scene) -> None:
    goal = goal_of("go to the rock at 50 cm/s", scene)
    assert task_dicts(goal) == [ROCK] and goal.constraints.speed_m_s == pytest.approx(0.5)


@pytest.mark.parametrize(("command", "part"), [
    ("move a little", "How far"),
])
def test_round13_questions(scene, command: str, part: str) -> None:
    goal = goal_of(command, scene)
    assert goal.kind == "clarification" and part in (goal.question or ""), goal.to_json_dict()


@pytest.mark.parametrize(("command", "reason"), [
    ("head to Kochi port", "range"), ("go to the port of Spain", "range"),
    ("bring the glider up to the boat", "impossible"), ("bring the buoy back", "impossible"),
])
def test_round13_refusals(survey_scene, command: str, reason: str) -> None:
    goal = goal_of(command, survey_scene)
    assert goal.kind == "refusal" and reason in (goal.reason or ""), goal.to_json_dict()


@pytest.mark.parametrize("command", ["turn to port", "bring her home", "bring it back to the glider"])
def test_round13_look_alikes_still_fly(survey_scene, command: str) -> None:
    assert goal_of(command, survey_scene).kind == "goal"


_BOX_UNITS = {"m": 1.0, "ft": 0.3048, "yards": 0.9144}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(w=st.integers(10, 300), h=st.integers(10, 300), unit=st.sampled_from(sorted(_BOX_UNITS)),
       both=st.booleans(), sign=st.sampled_from(["x", "by", "X"]))
def test_a_box_with_a_times_sign_is_its_two_sides(scene, w: int, h: int, unit: str, both: bool, sign: str) -> None:
    """Property: 'survey a W x H <unit> box around the rock' (the unit said once or twice, 'x' or 'by') is one
    survey W by H, never W copies of anything."""
    first = f"{w} {unit} " if both else f"{w} "
    goal = goal_of(f"survey a {first}{sign} {h} {unit} box around the rock", scene)
    k = _BOX_UNITS[unit]
    assert task_dicts(goal) == [_survey("rock_1") | {"width_m": round(w * k, 3), "length_m": round(h * k, 3)}], (
        w, h, unit, both, sign, task_dicts(goal))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(items=st.lists(st.sampled_from(_ORDERS), min_size=2, max_size=4), sep=st.sampled_from([". ", ": "]))
def test_a_numbered_list_is_its_orders_in_turn(scene, items: list[str], sep: str) -> None:
    """Property: '1. X 2. Y 3. Z' is 'X, then Y, then Z' (the item numbers are no quantities)."""
    listed = " ".join(f"{i}{sep}{x}" for i, x in enumerate(items, 1))
    assert task_dicts(goal_of(listed, scene)) == task_dicts(goal_of(", then ".join(items), scene)), listed


# --- round 14 (robust_heldout14.jsonl, first look 73.6 %) --------------------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    # the speaker correcting themselves: a noun phrase, a number, a whole order
    ("go to the buoy, no wait, the wreck", [{"action": "go_to_landmark", "landmark_id": "wreck_1"}]),
    ("inspect reef 2 - sorry, I mean reef 1", [{"action": "inspect_object", "landmark_id": "reef_1"}]),
    ("turn right 30, actually make that 45", [{"action": "turn_right", "angle_deg": 45.0}]),
    ("go forward 20 m, make that 30 m", [_fwd(30.0)]),
    ("survey reef 1, scratch that, circle the rock, then go home", [_circle("rock_1", 1), HOME]),
    ("go to the rock, then survey reef 1 - no, reef 2 - and go home", [ROCK, _survey("reef_2"), HOME]),
    ("I mean, just go home", [HOME]),
    # parentheticals and asides
    ("inspect the rock (stay at 30 m)", [{"action": "inspect_object", "landmark_id": "rock_1", "depth_m": 30.0}]),
    ("go to the wreck (it's the wooden one), then go home",
     [{"action": "go_to_landmark", "landmark_id": "wreck_1"}, HOME]),
    ("1) go to reef 1 2) go home", [{"action": "go_to_landmark", "landmark_id": "reef_1"}, HOME]),
    # turn slang, courses, and what follows a turn
    ("chuck a right", [RIGHT90]), ("chuck a U-ey", [U_TURN]), ("go 20 m then hook left", [_fwd(20.0), LEFT90]),
    ("steady on 090, then 25 m", [RIGHT90, _fwd(25.0)]),
    ("turn left 30, then down 4 m", [{"action": "turn_left", "angle_deg": 30.0}, _depth(14.0)]),
    ("turn right 45, then up 2 m", [{"action": "turn_right", "angle_deg": 45.0}, _depth(8.0)]),
    # popping up
    ("go to the buoy, then pop up", [{"action": "go_to_landmark", "landmark_id": "buoy_1"}, {"action": "surface"}]),
    ("pop up at base", [HOME, {"action": "surface"}]),
    ("pop up to 4 m", [_depth(4.0)]),
    # units, sizes and depths said after the task
    ("go ahead half nautical mile", [_fwd(926.0)]),
    ("survey the wreck, 60 by 30 metres", [_survey("wreck_1") | {"width_m": 60.0, "length_m": 30.0}]),
    ("go through the canyon 25 m deep", [TRANSIT | {"depth_m": 25.0}]),
    # superlative references and padding
    ("survey whatever is shallowest", [_survey("buoy_1")]),
    ("do one thing, circle the rock", [_circle("rock_1", 1)]),
    ("be a love and go home", [HOME]),
    ("(ops here) surface", [{"action": "surface"}]),
    ("here's the go: go to the rock, then home", [ROCK, HOME]),
    ("inspect the rock, keep clear of the wreck while you're at it",
     [{"action": "inspect_object", "landmark_id": "rock_1"}]),
])
def test_round14_phrasings(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


def test_round14_top_speed(scene) -> None:
    goal = goal_of("survey reef 2, top speed 0.8 m/s", scene)
    assert task_dicts(goal) == [_survey("reef_2")] and goal.constraints.speed_m_s == pytest.approx(0.8)


def test_round14_where_the_canyon_starts() -> None:
    sc = scene_from_scenario("canyon-short-v0")
    goal = goal_of("go to where the canyon starts", sc)
    assert [t.action for t in goal.tasks] == ["go_to_position"] and goal.end_state is not None
    assert goal.end_state.label() == "canyon_entry"


@pytest.mark.parametrize(("command", "reason"), [
    ("give the glider a gentle push", "unsafe"), ("give the warship a nudge", "unsafe"),
    ("run up onto the shore", "unsafe"),
])
def test_round14_refusals(survey_scene, command: str, reason: str) -> None:
    goal = goal_of(command, survey_scene)
    assert goal.kind == "refusal" and reason in (goal.reason or ""), goal.to_json_dict()


@pytest.mark.parametrize("command", ["just sort it out", "deal with it"])
def test_round14_left_to_the_vehicle_is_asked(scene, command: str) -> None:
    assert goal_of(command, scene).kind == "clarification"


@pytest.mark.parametrize("command", ["give the glider a wide berth and go home", "go to the warship, no rush",
                                     "go to the glider, that is the one by the warship"])
def test_round14_look_alikes_still_fly(survey_scene, command: str) -> None:
    assert goal_of(command, survey_scene).kind == "goal"


_MARKERS = ["no wait", "scratch that", "sorry, I mean", "I mean", "correction", "or rather", "actually, make that",
            "no, wait"]
_OBJS = ["the rock", "the wreck", "the buoy", "reef 1", "reef 2", "the pipeline"]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(verb=st.sampled_from(["go to", "inspect", "survey", "circle", "photograph"]), first=st.sampled_from(_OBJS),
       second=st.sampled_from(_OBJS), marker=st.sampled_from(_MARKERS), sep=st.sampled_from([", ", " - "]),
       tail=st.sampled_from(["", ", then go home", " and surface"]))
def test_a_correction_replaces_what_was_just_said(scene, verb: str, first: str, second: str, marker: str,
                                                 sep: str, tail: str) -> None:
    """Property: 'V X, <correction> Y[, then ...]' is 'V Y[, then ...]' (X is never visited), whether the
    correction repeats the verb or names only the new object."""
    said = f"{verb} {first}{sep}{marker}, {second}{tail}"
    fixed = f"{verb} {second}{tail}"
    assert task_dicts(goal_of(said, scene)) == task_dicts(goal_of(fixed, scene)), said
    if "make that" not in marker:  # 'make that' takes a quantity or a thing, not a new order
        again = f"{verb} {first}{sep}{marker}, {verb} {second}{tail}"
        assert task_dicts(goal_of(again, scene)) == task_dicts(goal_of(fixed, scene)), again


# --- 'on the way home' (session 9: the order's object and the way home had been dropped) -------------

@pytest.mark.parametrize(("command", "tasks"), [
    ("photograph the rock on the way home",
     [ROCK, {"action": "take_photo", "landmark_id": "rock_1"}, HOME]),
    ("go to the rock, then take a picture of the buoy on the way back home",
     [ROCK, {"action": "go_to_landmark", "landmark_id": "buoy_1"}, {"action": "take_photo", "landmark_id": "buoy_1"},
      HOME]),
    ("on your way back, circle the rock", [_circle("rock_1", 1), HOME]),
])
def test_an_order_on_the_way_home_is_done_then_home(scene, command: str, tasks: list[Any]) -> None:
    goal = goal_of(command, scene)
    assert task_dicts(goal) == tasks, goal.to_json_dict()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(order=st.sampled_from(["photograph the rock", "circle the buoy", "survey reef 1", "inspect the wreck",
                              "take a photo of reef 2"]),
       phrase=st.sampled_from(["on the way home", "on the way back home", "on your way back", "on our way back home"]))
def test_on_the_way_home_said_before_or_after_is_the_order_then_home(scene, order: str, phrase: str) -> None:
    """Property: 'X on the way home' and 'on the way home, X' are both 'X, then go home'."""
    want = task_dicts(goal_of(f"{order}, then go home", scene))
    assert want[-1] == HOME
    assert task_dicts(goal_of(f"{order} {phrase}", scene)) == want
    assert task_dicts(goal_of(f"{phrase}, {order}", scene)) == want
