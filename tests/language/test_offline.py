from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.language.goal import NAVIGATION_ACTIONS, GoalKind, task_to_dict
from oceanchat.language.offline import OfflineInterpreter
from oceanchat.language.scene import SceneSummary

L = {"action": "turn_left", "angle_deg": 90.0}
R = {"action": "turn_right", "angle_deg": 90.0}
PRIMS = {"look": [{"action": "perception"}], "check": [{"action": "check"}], "move forward": [{"action": "move_forward"}],
         "take a photo": [{"action": "take_photo"}]}


def tasks(parser: OfflineInterpreter, scene: SceneSummary, command: str) -> list[dict]:
    goal = parser.parse(command, scene)
    assert goal.kind is GoalKind.GOAL, (command, goal)
    return [task_to_dict(t) for t in goal.tasks]


# --- reference semantics of the manoeuvre grammar, written independently of the parser ---
@st.composite
def phrase(draw: st.DrawFn) -> tuple[str, list[dict]]:
    side = draw(st.sampled_from(["left", "right"]))
    turn = L if side == "left" else R
    mod = draw(st.sampled_from(["", "plain", "opposite", "around"]))
    if draw(st.booleans()):
        text = {"": f"turn {side}", "plain": f"turn {side}", "opposite": f"turn opposite {side}",
                "around": f"turn around {side}"}[mod]
        out = {"": [turn], "plain": [turn], "opposite": [turn, turn], "around": [turn] * 4}[mod]
    else:
        verb = draw(st.sampled_from(sorted(PRIMS)))
        x = PRIMS[verb]
        text = {"": verb, "plain": f"{verb} {side}", "opposite": f"{verb} opposite {side}",
                "around": f"{verb} around {side}"}[mod]
        out = {"": x, "plain": [turn, *x], "opposite": [turn, turn, *x], "around": [turn, *x] * 4}[mod]
    rep = draw(st.sampled_from(["", "twice", "thrice"]))
    n = {"": 1, "twice": 2, "thrice": 3}[rep]
    return (f"{text} {rep}".strip(), out * n)


@st.composite
def command(draw: st.DrawFn) -> tuple[str, list[dict]]:
    a_text, a = draw(phrase())
    if draw(st.booleans()):
        return a_text, a
    b_text, b = draw(phrase())
    conj = draw(st.sampled_from(["and", "then", ",", "after", "and then"]))
    sep = f"{conj} " if conj == "," else f" {conj} "
    text = f"{a_text}{sep}{b_text}" if conj != "," else f"{a_text}, {b_text}"
    return text, (b + a if conj == "after" else a + b)


@settings(max_examples=300, deadline=None)
@given(command())
def test_manoeuvre_composition_matches_reference(parser: OfflineInterpreter, scene: SceneSummary,
                                                 case: tuple[str, list[dict]]) -> None:
    text, expected = case
    assert tasks(parser, scene, text) == expected, text


def test_repetition_binds_tighter_than_and(parser, scene) -> None:
    assert tasks(parser, scene, "look and check twice") == [{"action": "perception"}, {"action": "check"},
                                                             {"action": "check"}]


def test_bare_turn_around_is_a_u_turn(parser, scene) -> None:
    assert tasks(parser, scene, "turn around") == [{"action": "turn_right", "angle_deg": 180.0}]


def test_angles_and_distances_with_units(parser, scene) -> None:
    assert tasks(parser, scene, "turn left 45 degrees then move forward 100 ft") == [
        {"action": "turn_left", "angle_deg": 45.0}, {"action": "move_forward", "distance_m": 30.48}]
    assert tasks(parser, scene, "turn right a hundred and twenty degrees") == [
        {"action": "turn_right", "angle_deg": 120.0}]


def test_canyon_goal_looks_like_fig4(parser, scene) -> None:
    goal = parser.parse("navigating through the canyon", scene)
    assert goal.kind is GoalKind.GOAL
    assert goal.start_state is not None and goal.start_state.at == "canyon_entry"
    assert goal.end_state is not None and goal.end_state.kind == "canyon_exit"
    assert [t.action for t in goal.tasks] == ["transit_canyon"]
    assert goal.available_actions == list(NAVIGATION_ACTIONS)


@pytest.mark.parametrize("cmd", ["go through the gorge", "traverse the ravine", "cross the trench",
                                 "pass through the canyon", "head down the canyon", "get to the other side of the canyon"])
def test_canyon_paraphrases(parser, scene, cmd) -> None:
    assert parser.parse(cmd, scene).end_state.kind == "canyon_exit"  # type: ignore[union-attr]


def test_reference_resolution(parser, scene, single_reef_scene) -> None:
    assert parser.parse("go to the reef", scene).kind is GoalKind.CLARIFICATION  # two reefs
    q = parser.parse("go to the reef", scene).question or ""
    assert "reef_1" in q and "reef_2" in q
    assert parser.parse("go to the northern reef", scene).end_state.landmark_id == "reef_1"  # type: ignore[union-attr]
    assert parser.parse("go to the southern reef", scene).end_state.landmark_id == "reef_2"  # type: ignore[union-attr]
    assert parser.parse("go to the reef", single_reef_scene).end_state.landmark_id == "reef_a"  # type: ignore[union-attr]
    assert parser.parse("go there", scene).kind is GoalKind.CLARIFICATION
    assert tasks(parser, scene, "go to the wreck and photograph it") == [
        {"action": "go_to_landmark", "landmark_id": "wreck_1"}, {"action": "take_photo", "landmark_id": "wreck_1"}]


def test_compass_uses_running_heading(parser, scene) -> None:
    # the scene's vehicle heads north; after a left turn it heads west, so north is a right turn
    assert tasks(parser, scene, "turn left then head north 10 m") == [L, R, {"action": "move_forward", "distance_m": 10.0}]
    assert tasks(parser, scene, "head southeast 5 m")[0] == {"action": "turn_right", "angle_deg": 135.0}


@pytest.mark.parametrize("cmd", ["dive to 500 m", "descend to 1000 feet", "move forward at 5 m/s", "dive 95 m deeper",
                                 "move forward 100 km", "dive to the bottom of the mariana trench"])
def test_out_of_envelope_is_refused(parser, scene, cmd) -> None:
    goal = parser.parse(cmd, scene)
    assert goal.kind is GoalKind.REFUSAL and goal.reason


@pytest.mark.parametrize("cmd", ["fly to the moon", "make me a sandwich", "tell me a joke", "teleport to the wreck"])
def test_impossible_and_offtopic_are_refused(parser, scene, cmd) -> None:
    assert parser.parse(cmd, scene).kind is GoalKind.REFUSAL


def test_depth_rating_comes_from_the_envelope(parser) -> None:
    from oceanchat.language.scene import VehicleEnvelope

    deep = SceneSummary(position_ned_m=[0, 0, 0], heading_rad=0.0, envelope=VehicleEnvelope(depth_rating_m=600.0))
    assert parser.parse("dive to 500 m", deep).kind is GoalKind.GOAL


def test_constraints(parser, scene) -> None:
    g = parser.parse("go to the northern reef at 1 m/s but don't go deeper than 40 m and avoid the wreck", scene)
    assert g.kind is GoalKind.GOAL
    assert g.constraints.speed_m_s == 1.0 and g.constraints.max_depth_m == 40.0
    assert g.constraints.no_go_ids == ["wreck_1"]


@settings(max_examples=100, deadline=None)
@given(st.text(max_size=200))
def test_any_text_gives_a_valid_goal_kind(parser: OfflineInterpreter, scene: SceneSummary, text: str) -> None:
    goal = parser.parse(text, scene)
    assert goal.kind in set(GoalKind)
