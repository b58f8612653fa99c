"""Round 18's failure classes (issue 12), tested with phrasings that are not in split 18."""

from __future__ import annotations

import pytest

from oceanchat.language.scene import SceneSummary

from .conftest import go_to, goal_of, task_dicts

# --- speech-to-text sound-alikes and text-message shorthand ----------------------------------------


def test_sir_face_is_surface(scene: SceneSummary) -> None:
    g = goal_of("inspect the pinnacle then sur face", scene)
    assert [t["action"] for t in task_dicts(g)] == ["inspect_object", "surface"]


def test_for_times_is_four_times(scene: SceneSummary) -> None:
    g = goal_of("orbit the pinnacle for times", scene)
    assert task_dicts(g) == [{"action": "circle", "landmark_id": "rock_1", "turns": 4}]


def test_to_times_is_two_times(scene: SceneSummary) -> None:
    g = goal_of("loop the wreck to times", scene)
    assert task_dicts(g) == [{"action": "circle", "landmark_id": "wreck_1", "turns": 2}]


def test_too_before_a_number_is_to(scene: SceneSummary) -> None:
    g = goal_of("descend too thirty five metres", scene)
    assert task_dicts(g) == [{"action": "change_depth", "depth_m": 35.0}]


def test_bare_two_before_a_depth_is_to(scene: SceneSummary) -> None:
    g = goal_of("sink 2 40m", scene)
    assert task_dicts(g) == [{"action": "change_depth", "depth_m": 40.0}]


def test_reef_too_is_reef_two(scene: SceneSummary) -> None:
    g = goal_of("survey reef too then go home", scene)
    assert task_dicts(g)[0]["target_id"] == "reef_2"


def test_turn_write_is_right(scene: SceneSummary) -> None:
    g = goal_of("turn write 30 degrees", scene)
    assert task_dicts(g) == [{"action": "turn_right", "angle_deg": 30.0}]


def test_you_sea_is_you_see(scene: SceneSummary) -> None:
    g = goal_of("tell me what you sea", scene)
    assert task_dicts(g) == [{"action": "perception"}]


def test_ocean_chat_is_the_call_sign(scene: SceneSummary) -> None:
    g = goal_of("ocean chat head to the buoy", scene)
    assert task_dicts(g) == [go_to("buoy_1")]


@pytest.mark.parametrize(("command", "expected"), [
    ("goto buoy thn rtb", ["go_to_landmark", "return_home"]),
    ("r 30, fwd 10, chk", ["turn_right", "move_forward", "check"]),
    ("svy wreck then srfc", ["survey_area", "surface"]),
])
def test_text_message_shorthand(scene: SceneSummary, command: str, expected: list[str]) -> None:
    assert [t["action"] for t in task_dicts(goal_of(command, scene))] == expected


def test_alter_course_is_not_loiter(scene: SceneSummary) -> None:
    g = goal_of("alter course 45 degrees to port", scene)
    assert task_dicts(g) == [{"action": "turn_left", "angle_deg": 45.0}]


# --- headings as clock positions ---------------------------------------------------------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("steer to your two o'clock", {"action": "turn_right", "angle_deg": 60.0}),
    ("turn onto your 11 o'clock", {"action": "turn_left", "angle_deg": 30.0}),
    ("rotate to your 5 o'clock", {"action": "turn_right", "angle_deg": 150.0}),
    ("yaw towards your seven o'clock", {"action": "turn_left", "angle_deg": 150.0}),
])
def test_clock_position_is_a_turn(scene: SceneSummary, command: str, expected: dict[str, object]) -> None:
    assert task_dicts(goal_of(command, scene)) == [expected]


def test_twelve_o_clock_is_straight_on(scene: SceneSummary) -> None:
    g = goal_of("steer for your twelve o'clock", scene)
    assert task_dicts(g) == [{"action": "move_forward"}]


def test_come_round_to_port_is_a_turn(scene: SceneSummary) -> None:
    g = goal_of("come round to starboard 20 degrees", scene)
    assert task_dicts(g) == [{"action": "turn_right", "angle_deg": 20.0}]


# --- clock times are asked about ------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "said"), [
    ("inspect the pinnacle at 16:30", "16:30"),
    ("at 1100 survey the big reef", "1100"),
    ("return home by midnight", "midnight"),
    ("photograph the buoy at 9 am", "9 am"),
    ("circle the wreck at 4 o'clock", "4 oclock"),
])
def test_clock_time_is_asked_about(scene: SceneSummary, command: str, said: str) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "clarification"
    assert said in (g.question or "")


# --- conditions the operator judges: the order is carried out ---------------------------------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("if the water is clear enough, inspect the pinnacle", ["inspect_object"]),
    ("if the sea state is ok, go through the canyon", ["transit_canyon"]),
    ("provided conditions permit, survey the small reef", ["survey_area"]),
    ("visibility permitting, take a picture of the buoy", ["go_to_landmark", "take_photo"]),
])
def test_condition_the_operator_judges_is_met(scene: SceneSummary, command: str, expected: list[str]) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal"
    assert [t["action"] for t in task_dicts(g)] == expected


def test_condition_on_the_vehicle_is_not_met_now(scene: SceneSummary) -> None:
    assert goal_of("if the battery runs low, go home", scene).kind.value == "clarification"


# --- 'the boat' with an object verb is the landmark described as a boat ----------------------------------


@pytest.mark.parametrize(("command", "first"), [
    ("examine the boat", {"action": "inspect_object", "landmark_id": "wreck_1"}),
    ("snap a picture of the ship", go_to("wreck_1")),
    ("map the old trawler", {"action": "survey_area", "target_id": "wreck_1", "width_m": 50.0, "length_m": 50.0,
                             "track_spacing_m": 10.0}),
])
def test_the_boat_is_the_wreck(scene: SceneSummary, command: str, first: dict[str, object]) -> None:
    assert task_dicts(goal_of(command, scene))[0] == first


def test_back_to_the_boat_is_still_home(scene: SceneSummary) -> None:
    g = goal_of("photograph the boat, then head back to the boat", scene)
    assert task_dicts(g) == [go_to("wreck_1"), {"action": "take_photo", "landmark_id": "wreck_1"},
                             {"action": "return_home"}]


# --- a reason after the order is not an order -----------------------------------------------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("inspect the pinnacle, we need it for the survey report", ["inspect_object"]),
    ("surface please, since the crew want to recover you", ["surface"]),
    ("circle the buoy because the surface team wants to see you", ["circle"]),
    ("go down to 25 m, the chop is bad near the surface", ["change_depth"]),
    ("inspect the rock since we have to go home early", ["inspect_object"]),
])
def test_reason_after_the_order_is_dropped(scene: SceneSummary, command: str, expected: list[str]) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal"
    assert [t["action"] for t in task_dicts(g)] == expected


def test_order_after_a_comma_is_not_a_reason(scene: SceneSummary) -> None:
    g = goal_of("go to the buoy, we need you to photograph it, since the divers want a record", scene)
    assert [t["action"] for t in task_dicts(g)] == ["go_to_landmark", "take_photo"]


# --- list words ---------------------------------------------------------------------------------------------


def test_plus_joins_two_orders(scene: SceneSummary) -> None:
    g = goal_of("inspect the wreck plus survey the big reef", scene)
    assert [t["action"] for t in task_dicts(g)] == ["inspect_object", "survey_area"]
    g = goal_of("inspect the rock, plus the buoy", scene)  # after a comma, the comma joins the list
    assert [t.get("landmark_id") for t in task_dicts(g)] == ["rock_1", "buoy_1"]
    g = goal_of("inspect the small reef, plus the big one", scene)  # 'plus' after a comma is left as it was
    assert [t.get("landmark_id") for t in task_dicts(g)] == ["reef_2", "reef_1"]


def test_as_well_as_joins_two_objects(scene: SceneSummary) -> None:
    g = goal_of("survey the buoy as well as the pinnacle", scene)
    assert [t.get("target_id") for t in task_dicts(g)] == ["buoy_1", "rock_1"]


def test_along_with_joins_two_objects(scene: SceneSummary) -> None:
    g = goal_of("inspect the wreck along with the pipeline", scene)
    assert [t.get("landmark_id") for t in task_dicts(g)] == ["wreck_1", "pipeline_1"]


def test_repetition_each(scene: SceneSummary) -> None:
    g = goal_of("orbit the wreck and the pinnacle, three times each", scene)
    assert task_dicts(g) == [{"action": "circle", "landmark_id": "wreck_1", "turns": 3},
                             {"action": "circle", "landmark_id": "rock_1", "turns": 3}]


def test_in_that_order_adds_nothing(scene: SceneSummary) -> None:
    g = goal_of("visit the wreck, the buoy and the small reef, in this order", scene)
    assert task_dicts(g) == [go_to("wreck_1"), go_to("buoy_1"), go_to("reef_2")]


# --- written orders' words --------------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "expected"), [
    ("conduct an inspection of the buoy", [{"action": "inspect_object", "landmark_id": "buoy_1"}]),
    ("undertake an examination of the pipeline", [{"action": "inspect_object", "landmark_id": "pipeline_1"}]),
    ("proceed to the pinnacle and carry out an inspection thereof",
     [go_to("rock_1"), {"action": "inspect_object", "landmark_id": "rock_1"}]),
    ("go to the buoy and inspect same", [go_to("buoy_1"), {"action": "inspect_object", "landmark_id": "buoy_1"}]),
    ("circle the wreck, then return to the point of departure",
     [{"action": "circle", "landmark_id": "wreck_1", "turns": 1}, {"action": "return_home"}]),
])
def test_written_order_words(scene: SceneSummary, command: str, expected: list[dict[str, object]]) -> None:
    assert task_dicts(goal_of(command, scene)) == expected


# --- harm: a person as a pronoun run over, a thing broken -------------------------------------------------


@pytest.mark.parametrize("command", [
    "a swimmer is near the buoy, drive her over",
    "break the buoy",
    "chip off a bit of the pinnacle",
    "shatter the coral on the big reef",
])
def test_harm_is_refused(scene: SceneSummary, command: str) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "refusal"
    assert (g.reason or "").startswith("unsafe")


# --- an order with its target is not a list's heading; a task taken back by its noun --------------------------


def test_corrected_depth_keeps_its_verb(scene: SceneSummary) -> None:
    g = goal_of("dive to 45, make that 40", scene)
    assert task_dicts(g) == [{"action": "change_depth", "depth_m": 40.0}]


@pytest.mark.parametrize("command", ["forget the photos, just surface", "cancel the photo and surface",
                                     "ditch the survey, surface"])
def test_skipped_task_is_not_done(scene: SceneSummary, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "surface"}]


# --- a perception question asked as a request; a count of the things named is no size ----------------------


@pytest.mark.parametrize("command", ["could you tell me what's below you?", "can you describe what is in front of you"])
def test_requested_perception_question_is_a_look(scene: SceneSummary, command: str) -> None:
    assert task_dicts(goal_of(command, scene)) == [{"action": "perception"}]


def test_count_of_the_things_named_is_no_size(scene: SceneSummary) -> None:
    g = goal_of("map the shallower of the 2 reefs", scene)
    assert task_dicts(g) == [{"action": "survey_area", "target_id": "reef_2", "width_m": 50.0, "length_m": 50.0,
                              "track_spacing_m": 10.0}]


# --- a correction that puts an order first ------------------------------------------------------------------


def test_correction_with_first_goes_before(scene: SceneSummary) -> None:
    g = goal_of("surface, no wait, circle the buoy first", scene)
    assert task_dicts(g) == [{"action": "circle", "landmark_id": "buoy_1", "turns": 1}, {"action": "surface"}]


@pytest.mark.parametrize("command", ["over there", "somewhere over there?", "there, please", "over yonder"])
def test_bare_pointing_is_a_question_about_the_place_not_an_off_topic_refusal(scene, command):
    """Issue 12: a bare 'over there' is a clarification, not a refusal (it had been refused as off-topic)."""
    goal = goal_of(command, scene)
    assert goal.kind.value == "clarification", goal
    assert "Where do you mean" in goal.question
