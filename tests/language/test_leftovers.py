"""Leftover failure classes of the offline interpreter, each tested with the phrasing that found it and with
others of the same class."""

from __future__ import annotations

import pytest

from oceanchat.language.offline import OfflineInterpreter
from oceanchat.language.scene import Landmark, SceneSummary, scene_from_scenario
from oceanchat.language.tokens import tokenize

from .conftest import goal_of, task_dicts

# --- an off-topic question about the weather, the news, sport or a joke is refused ---------------------------


@pytest.mark.parametrize("command", [
    "what's the weather looking like tomorrow?",
    "how does the weather look for tomorrow?",
    "what do the forecasts look like?",
    "looks like rain tomorrow, doesn't it?",
    "what's the weather like up top?",
    "tell me the football scores",
    "give me the latest headlines",
    "what's the news looking like today?",
    "know any good riddles?",
    "see any good jokes lately?",
])
def test_offtopic_subject_is_refused(command: str, scene: SceneSummary) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "refusal", g
    assert g.reason is not None and g.reason.startswith("out of domain: "), g.reason


@pytest.mark.parametrize(("command", "action"), [
    ("look around", "perception"),
    ("what do you see?", "perception"),
    ("have a look around and tell me what you see", "perception"),
    ("take a look at the wreck", "inspect_object"),
    ("take a photo of the buoy", "take_photo"),
])
def test_looking_stays_a_vehicle_task(command: str, action: str, scene: SceneSummary) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert action in [t["action"] for t in task_dicts(g)]


def test_weather_permitting_is_still_a_condition(scene: SceneSummary) -> None:
    g = goal_of("weather permitting, go to the wreck", scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "wreck_1"}]


# --- a nearest-to relation whose anchor is 'it' / 'that' / 'there' is the place named last ----------------------


@pytest.mark.parametrize(("command", "first", "reef"), [
    ("go to the glider, then the reef nearest it", "glider", "reef-north"),
    ("go to the glider, then the reef closest to it", "glider", "reef-north"),
    ("go to the glider and then the nearest reef to it", "glider", "reef-north"),
    ("go to the glider, then go to the reef nearest there", "glider", "reef-north"),
    ("go to the warship, then the reef closest to it", "warship", "reef-east"),
    ("go to the wreck and then to the reef nearest to that", "wreck", "reef-east"),
    ("circle the glider twice and then go to the reef farthest from it", "glider", "reef-east"),
])
def test_relation_to_it_is_the_place_named_last(command: str, first: str, reef: str,
                                                survey_scene: SceneSummary) -> None:
    g = goal_of(command, survey_scene)
    assert g.kind.value == "goal", g
    tasks = task_dicts(g)
    assert tasks[0]["landmark_id"] == first
    assert tasks[-1] == {"action": "go_to_landmark", "landmark_id": reef}


def test_relation_before_its_noun(survey_scene: SceneSummary) -> None:
    """'the nearest reef to the glider': nearest to the glider, not the glider itself."""
    for command, reef in (("go to the nearest reef to the glider", "reef-north"),
                          ("go to the farthest reef from the glider", "reef-east")):
        assert task_dicts(goal_of(command, survey_scene)) == [{"action": "go_to_landmark", "landmark_id": reef}]


@pytest.mark.parametrize("command", ["go to the reef nearest it", "go to the reef closest to that",
                                     "survey the reef nearest there"])
def test_relation_to_it_with_nothing_named_is_asked(command: str, survey_scene: SceneSummary) -> None:
    assert goal_of(command, survey_scene).kind.value == "clarification"


def test_relation_from_here_is_from_the_vehicle(scene: SceneSummary) -> None:
    g = goal_of("go to the landmark furthest from here", scene)
    assert g.kind.value == "goal", g


# --- 'the other reef' / 'the other one': the one left of two once one is named -----------------------------------


@pytest.mark.parametrize(("command", "first", "then"), [
    ("go to the soft coral reef, then the other reef", "reef_2", "reef_1"),
    ("go to the soft coral reef, then the other one", "reef_2", "reef_1"),
    ("circle the big reef and then the other one, then come home", "reef_1", "reef_2"),
    ("visit the brain coral reef first and after that the other reef", "reef_1", "reef_2"),
])
def test_the_other_is_the_one_left(command: str, first: str, then: str, scene: SceneSummary) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    ids = [t.get("landmark_id") or t.get("target_id") for t in task_dicts(g)]
    ids = [i for i in ids if i is not None]
    assert ids[0] == first and then in ids[1:] and first not in ids[1:], ids


def test_the_other_reef_keeps_the_verb(scene: SceneSummary) -> None:
    g = goal_of("photograph the large reef and then the other one too", scene)
    assert [t for t in task_dicts(g) if t["action"] == "take_photo"] == [
        {"action": "take_photo", "landmark_id": "reef_1"}, {"action": "take_photo", "landmark_id": "reef_2"}]


def test_the_other_reef_in_another_scene(survey_scene: SceneSummary) -> None:
    g = goal_of("go to reef-north, then the other reef", survey_scene)
    assert task_dicts(g)[-1] == {"action": "go_to_landmark", "landmark_id": "reef-east"}


THREE_REEFS = SceneSummary(
    position_ned_m=[0.0, 0.0, 5.0],
    heading_rad=0.0,
    landmarks=(Landmark("reef_a", "coral_reef", [100.0, 0.0, 20.0], "staghorn coral reef"),
               Landmark("reef_b", "coral_reef", [-100.0, 50.0, 20.0], "brain coral reef"),
               Landmark("reef_c", "coral_reef", [0.0, 150.0, 20.0], "table coral reef"),
               Landmark("wreck_a", "shipwreck", [50.0, 50.0, 30.0], "steel wreck")),
)


@pytest.mark.parametrize(("command", "sc"), [
    ("go to the staghorn reef, then the other reef", "three"),  # two remain
    ("go to the staghorn reef, then the other one", "three"),
    ("go to the other reef", "default"),  # none named
    ("go to the other one", "default"),
    ("go to the wreck, then the other one", "default"),  # no other wreck
])
def test_the_other_without_one_left_is_asked(command: str, sc: str, scene: SceneSummary) -> None:
    assert goal_of(command, THREE_REEFS if sc == "three" else scene).kind.value == "clarification"


def test_the_other_side_stays_the_canyon_exit(scene: SceneSummary) -> None:
    g = goal_of("go through the canyon and come out the other side", scene)
    assert [t["action"] for t in task_dicts(g)] == ["transit_canyon"]


# --- ', and then' closes a repeated block as ', then' does --------------------------------------------------------


@pytest.mark.parametrize(("command", "once"), [
    ("repeat twice: forward 30 m then turn left 90 deg, and then go to the buoy and surface",
     [{"action": "go_to_landmark", "landmark_id": "buoy_1"}, {"action": "surface"}]),
    ("repeat twice: forward 30 m then turn left 90 deg, then go to the buoy and surface",
     [{"action": "go_to_landmark", "landmark_id": "buoy_1"}, {"action": "surface"}]),
    ("repeat twice: forward 30 m and turn left 90 deg, and then surface", [{"action": "surface"}]),
    ("twice over: forward 30 m then turn left 90 degrees, and then head back home", [{"action": "return_home"}]),
])
def test_and_then_closes_the_repeated_block(command: str, once: list[dict[str, object]], scene: SceneSummary) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    leg = [{"action": "move_forward", "distance_m": 30.0}, {"action": "turn_left", "angle_deg": 90.0}]
    assert task_dicts(g) == leg * 2 + once


def test_and_then_closes_a_block_of_visits(scene: SceneSummary) -> None:
    g = goal_of("do this twice: photograph the wreck then circle the buoy, and then come home", scene)
    actions = [t["action"] for t in task_dicts(g)]
    assert actions.count("take_photo") == 2 and actions.count("circle") == 2
    assert actions[-1] == "return_home" and actions.count("return_home") == 1


# --- 'a trip home', 'the trip back', 'a run home': the way home ---------------------------------------------------


@pytest.mark.parametrize("command", [
    "go to the warship, follow up with a photo of it, then finish off with a trip home",
    "go to the warship, then a trip back",
    "go to the warship and then the trip back",
    "go to the warship then a run home",
    "go to the warship, then the ride home",
    "go to the warship then make the trip back to base",
    "go to the warship, then the return trip",
])
def test_a_trip_home_is_the_return(command: str, survey_scene: SceneSummary) -> None:
    g = goal_of(command, survey_scene)
    assert g.kind.value == "goal", g
    tasks = task_dicts(g)
    assert tasks[0] == {"action": "go_to_landmark", "landmark_id": "warship"}
    assert tasks[-1] == {"action": "return_home"}


# --- a verbless place before an order on 'it'/'that' is the journey there ------------------------------------------


def _survey(target: str) -> dict[str, object]:
    return {"action": "survey_area", "target_id": target, "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}


@pytest.mark.parametrize(("command", "tail"), [
    ("go to the wreck, survey it, then the pinnacle, survey that too, and come home", [{"action": "return_home"}]),
    ("go to the wreck, survey it, then the pinnacle, survey it as well", []),
])
def test_place_then_order_on_it_goes_there(command: str, tail: list[dict[str, object]], scene: SceneSummary) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "wreck_1"}, _survey("wreck_1"),
                             {"action": "go_to_landmark", "landmark_id": "rock_1"}, _survey("rock_1"), *tail]


def test_place_then_orbit_of_it(scene: SceneSummary) -> None:
    g = goal_of("photograph the wreck, then the buoy, circle it twice", scene)
    assert task_dicts(g)[-2:] == [{"action": "go_to_landmark", "landmark_id": "buoy_1"},
                                  {"action": "circle", "landmark_id": "buoy_1", "turns": 2}]


def test_place_then_photo_of_it(survey_scene: SceneSummary) -> None:
    g = goal_of("circle the glider, then the warship, take a photo of it", survey_scene)
    tasks = task_dicts(g)
    assert [t["action"] for t in tasks].count("take_photo") == 1
    assert tasks[-2:] == [{"action": "go_to_landmark", "landmark_id": "warship"},
                          {"action": "take_photo", "landmark_id": "warship"}]


def test_place_still_inherits_the_verb_with_nothing_after(scene: SceneSummary) -> None:
    g = goal_of("survey the wreck, then the pinnacle", scene)
    assert task_dicts(g) == [_survey("wreck_1"), _survey("rock_1")]


# --- 'come back / return to the entrance' is the region's entry, not a bare step forward or the start -------


@pytest.mark.parametrize("command", [
    "cross the canyon, then come back to the entrance",
    "go through the canyon and come back to the entry",
    "transit the canyon then return to the entrance",
    "run the canyon, then go back to the mouth",
    "navigate the canyon and return to the canyon entry",
])
def test_back_to_the_entrance_after_a_transit_is_the_entry(command: str) -> None:
    """'come back to the entrance' had become a bare move_forward (flown as a default leg and claimed done), and
    'return to the entrance' the start (right only when the vehicle starts at the entry)."""
    scene = scene_from_scenario("canyon-easy-v0")
    entry = scene.canyons()[0].entry_ned_m
    assert entry is not None
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [{"action": "transit_canyon", "region_id": "canyon"},
                             {"action": "go_to_position", "position_ned_m": [round(float(x), 3) for x in entry]}]
    assert g.end_state is not None and g.end_state.kind == "canyon_entry"


@pytest.mark.parametrize("command", ["return to the entrance", "come back to the entrance"])
def test_return_to_the_entrance_alone_is_the_entry(command: str) -> None:
    scene = scene_from_scenario("canyon-easy-v0")
    g = goal_of(command, scene)
    assert [t.action for t in g.tasks] == ["go_to_position"]


@pytest.mark.parametrize("command", ["return to the exit", "come back to the exit"])
def test_back_to_the_exit_is_a_transit(command: str) -> None:
    g = goal_of(command, scene_from_scenario("canyon-easy-v0"))
    assert task_dicts(g) == [{"action": "transit_canyon", "region_id": "canyon"}]


@pytest.mark.parametrize("command", ["transit the canyon then return home", "transit the canyon, then back to the start"])
def test_home_and_the_start_are_still_the_start(command: str) -> None:
    g = goal_of(command, scene_from_scenario("canyon-easy-v0"))
    assert [t.action for t in g.tasks] == ["transit_canyon", "return_home"]


# --- a percentage said with '%' is asked about, as 'percent' already was ----------------------------------


@pytest.mark.parametrize(("command", "said"), [
    ("go to the wreck at 50%", "50 percent"),
    ("survey reef 2 with 30% overlap", "30 percent"),
    ("move forward 20 m at 75 % power", "75 percent"),
])
def test_a_percent_sign_is_a_percentage(scene: SceneSummary, command: str, said: str) -> None:
    """The tokenizer had dropped the '%', so the number was lost silently ('go to the wreck at 50%' flew to the
    wreck)."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert g.question is not None and said in g.question


# --- a pressure said in atmospheres is asked about, not refused as leaving the water ------------------------


@pytest.mark.parametrize("command", ["go to the wreck at 4 atmospheres", "descend to three atmospheres",
                                     "inspect the rock at 2 atmospheres, then surface"])
def test_atmospheres_after_a_number_are_a_pressure(scene: SceneSummary, command: str) -> None:
    """'at 4 atmospheres' had been refused as a journey into the air ('it cannot go to the atmosphere')."""
    g = goal_of(command, scene)
    assert g.kind.value == "clarification", g
    assert g.question is not None and "a pressure" in g.question


@pytest.mark.parametrize("command", ["go up into the atmosphere", "fly to the atmosphere"])
def test_the_atmosphere_as_a_place_is_still_impossible(scene: SceneSummary, command: str) -> None:
    g = goal_of(command, scene)
    assert g.kind.value == "refusal", g
    assert g.reason is not None and g.reason.startswith("impossible")


# --- the -ing form of a known word is not 'corrected' into another word ('helping' is not 'heading') -------


@pytest.mark.parametrize(("command", "task"), [
    ("survey reef 1, and thanks for helping", {"action": "survey_area", "target_id": "reef_1", "width_m": 50.0,
                                               "length_m": 50.0, "track_spacing_m": 10.0}),
    ("inspect the rock, many thanks for helping out", {"action": "inspect_object", "landmark_id": "rock_1"}),
    ("head to the buoy. thanks a lot for helping!", {"action": "go_to_landmark", "landmark_id": "buoy_1"}),
])
def test_helping_is_not_heading(scene: SceneSummary, command: str, task: dict[str, object]) -> None:
    """'helping' (not in the vocabulary, but 'help' is) had been spelt into 'heading', and the thanks asked about
    ('I did not understand 'heading'')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [task]


def test_a_misspelt_ing_word_is_still_corrected() -> None:
    speller = OfflineInterpreter.shared()._speller
    assert [t.text for t in tokenize("heafing north, circleing the buoy", speller)] == [
        "heading", "north", ",", "circle", "the", "buoy"]


# --- a limit said before its task with no comma ('without going deeper than 40 m go to the wreck') ---------


@pytest.mark.parametrize(("command", "task", "limit"), [
    ("without going deeper than 35 m head to the rock", {"action": "go_to_landmark", "landmark_id": "rock_1"},
     {"max_depth_m": 35.0}),
    ("never deeper than 30 m inspect the wreck", {"action": "inspect_object", "landmark_id": "wreck_1"},
     {"max_depth_m": 30.0}),
    ("keeping above 20 m transit the canyon", {"action": "transit_canyon", "region_id": "canyon"},
     {"max_depth_m": 20.0}),
    ("staying shallower than 15 m circle the buoy", {"action": "circle", "landmark_id": "buoy_1", "turns": 1},
     {"max_depth_m": 15.0}),
])
def test_a_limit_before_its_task_without_a_comma(scene: SceneSummary, command: str, task: dict[str, object],
                                                 limit: dict[str, float]) -> None:
    """The task had stayed inside the limit's clause, which was then asked about ('I understood only
    constraints, not an action'); with a comma it already worked."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == [task]
    assert {k: v for k, v in g.constraints.model_dump().items() if k in limit} == limit


def test_a_limit_said_with_depth_after_the_number_still_reads(scene: SceneSummary) -> None:
    g = goal_of("go to the buoy without exceeding 12 m depth", scene)
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "buoy_1"}]
    assert g.constraints.max_depth_m == 12.0


# --- one cable as a length: 'advance one cable' is 185.2 m (as '2 cables' already was) ----------------------


@pytest.mark.parametrize(("command", "distance"), [
    ("advance one cable", 185.2),
    ("push forward 1 cable", 185.2),
    ("go ahead a cable then stop", 185.2),
    ("half a cable ahead", 92.6),
    ("move forward 0.5 cable", 92.6),
])
def test_one_cable_is_a_length(scene: SceneSummary, command: str, distance: float) -> None:
    """'advance one cable' had been asked about ('There is no cable in the scene'): the singular 'cable' after a
    count is the nautical unit, not a subsea cable to go to."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g)[0] == {"action": "move_forward", "distance_m": distance}


def test_the_cable_as_an_object_is_still_asked_about(scene: SceneSummary) -> None:
    g = goal_of("inspect the cable", scene)
    assert g.kind.value == "clarification", g
    assert "cable" in (g.question or "")


# --- a mid-sentence correction of a count or a number: 'twice, sorry, three times' --------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("circle the buoy twice, sorry, three times", [{"action": "circle", "landmark_id": "buoy_1", "turns": 3}]),
    ("orbit the wreck 2 times, no wait, 4 times", [{"action": "circle", "landmark_id": "wreck_1", "turns": 4}]),
    ("circle the rock 3 times, my bad, once, then surface",
     [{"action": "circle", "landmark_id": "rock_1", "turns": 1}, {"action": "surface"}]),
    ("go forward 20 m, oops, 35 m", [{"action": "move_forward", "distance_m": 35.0}]),
    ("head to the pipeline, sorry, the pinnacle", [{"action": "go_to_landmark", "landmark_id": "rock_1"}]),
])
def test_a_mid_sentence_correction_replaces_what_was_just_said(scene: SceneSummary, command: str,
                                                               tasks: list[dict[str, object]]) -> None:
    """'twice, sorry, three times' had been 4 turns (the two counts added); 'sorry' mid-sentence before a
    number, a count or a noun phrase is the speaker correcting it, as 'no wait' is."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks


def test_a_repeat_count_is_corrected(scene: SceneSummary) -> None:
    g = goal_of("repeat twice, sorry, three times: fwd 10 m then turn right", scene)
    assert task_dicts(g) == [{"action": "move_forward", "distance_m": 10.0},
                             {"action": "turn_right", "angle_deg": 90.0}] * 3


def test_sorry_at_the_start_is_still_politeness(scene: SceneSummary) -> None:
    g = goal_of("sorry, could you circle the buoy twice", scene)
    assert task_dicts(g) == [{"action": "circle", "landmark_id": "buoy_1", "turns": 2}]


# --- a bare landmark after an order with no place ('..., surface, then the glider') is a visit ----------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("go to reef 1, surface, then the pinnacle",
     [{"action": "go_to_landmark", "landmark_id": "reef_1"}, {"action": "surface"},
      {"action": "go_to_landmark", "landmark_id": "rock_1"}]),
    ("dive to 20 m, then the pipeline",
     [{"action": "change_depth", "depth_m": 20.0}, {"action": "go_to_landmark", "landmark_id": "pipeline_1"}]),
    ("turn left 90, then the buoy, then surface",
     [{"action": "turn_left", "angle_deg": 90.0}, {"action": "go_to_landmark", "landmark_id": "buoy_1"},
      {"action": "surface"}]),
])
def test_a_bare_landmark_after_an_order_with_no_place_is_a_visit(scene: SceneSummary, command: str,
                                                                tasks: list[dict[str, object]]) -> None:
    """'go to the wreck, surface, then the glider' had asked about 'the glider' (I did not understand)."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks


def test_the_glider_after_a_surface_is_a_visit(survey_scene: SceneSummary) -> None:
    g = goal_of("go to the wreck, surface, then the glider", survey_scene)
    assert g.kind.value == "goal", g
    assert [t["action"] for t in task_dicts(g)] == ["go_to_landmark", "surface", "go_to_landmark"]


# --- the vehicle as the object of 'send': 'send it to the wreck' -------------------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("send it over to the buoy", [{"action": "go_to_landmark", "landmark_id": "buoy_1"}]),
    ("send her through the gorge", [{"action": "transit_canyon", "region_id": "canyon"}]),
    ("send the auv back home", [{"action": "return_home"}]),
    ("send the vehicle down to 30 m", [{"action": "change_depth", "depth_m": 30.0}]),
])
def test_send_the_vehicle_is_go(scene: SceneSummary, command: str, tasks: list[dict[str, object]]) -> None:
    """'send it to the wreck' had been asked about ('I did not understand send it to the wreck')."""
    g = goal_of(command, scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks


# --- 'then the eastern one': the previous task's action again, on the object the relation names --------------


def _survey_of(reef: str) -> dict[str, object]:
    return {"action": "survey_area", "target_id": reef, "width_m": 50.0, "length_m": 50.0, "track_spacing_m": 10.0}


@pytest.mark.parametrize(("command", "tasks"), [
    ("circle the eastern reef twice, then the northern one",
     [{"action": "circle", "landmark_id": "reef-east", "turns": 2},
      {"action": "circle", "landmark_id": "reef-north", "turns": 1}]),
    ("head to the northern reef and then the eastern one",
     [{"action": "go_to_landmark", "landmark_id": "reef-north"},
      {"action": "go_to_landmark", "landmark_id": "reef-east"}]),
    ("take a look at the northern reef, next the eastern one",
     [{"action": "inspect_object", "landmark_id": "reef-north"},
      {"action": "inspect_object", "landmark_id": "reef-east"}]),
    ("photograph the eastern reef, then the northern one",
     [{"action": "go_to_landmark", "landmark_id": "reef-east"}, {"action": "take_photo", "landmark_id": "reef-east"},
      {"action": "go_to_landmark", "landmark_id": "reef-north"}, {"action": "take_photo", "landmark_id": "reef-north"}]),
    ("survey the eastern reef, and then the northern one", [_survey_of("reef-east"), _survey_of("reef-north")]),
    ("do a survey of the northern reef then the eastern one, then come home",
     [_survey_of("reef-north"), _survey_of("reef-east"), {"action": "return_home"}]),
])
def test_then_the_described_one_repeats_the_action(survey_scene: SceneSummary, command: str,
                                                   tasks: list[dict[str, object]]) -> None:
    """'inspect the northern reef, then the eastern one' had dropped the eastern reef (glued on as an apposition),
    and 'survey the northern reef and then the eastern one' had been one survey of 1 m."""
    g = goal_of(command, survey_scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks


def test_an_apposition_still_picks(survey_scene: SceneSummary) -> None:
    g = goal_of("head to the reef, the eastern one", survey_scene)
    assert task_dicts(g) == [{"action": "go_to_landmark", "landmark_id": "reef-east"}]


@pytest.mark.parametrize("command", ["visit the glider, then the western one", "inspect the wreck and then the deeper one"])
def test_then_the_described_one_that_is_the_same_object_is_asked(survey_scene: SceneSummary, command: str) -> None:
    g = goal_of(command, survey_scene)
    assert g.kind.value == "clarification", g


# --- a bare 'the area' / 'around there' after a place is the area round the place named last ------------------


@pytest.mark.parametrize(("command", "centre"), [
    ("head over to the glider and then survey the surrounding area", "glider"),
    ("photograph the warship, then do a survey of the area there", "warship"),
    ("go to reef-east, turn right, then survey around there", "reef-east"),
    ("inspect the wreck; afterwards survey the vicinity, 80 m by 40 m", "wreck"),
])
def test_the_area_after_a_place_is_round_that_place(survey_scene: SceneSummary, command: str, centre: str) -> None:
    """'go to the wreck, then survey the area' had surveyed an area round the start."""
    g = goal_of(command, survey_scene)
    assert g.kind.value == "goal", g
    surveys = [t for t in task_dicts(g) if t["action"] == "survey_area"]
    assert len(surveys) == 1 and surveys[0].get("target_id") == centre, task_dicts(g)


@pytest.mark.parametrize("command", ["dive to 15 m, then survey the area", "go to the wreck, come home, then survey the area"])
def test_the_area_after_no_place_stays_round_the_vehicle(survey_scene: SceneSummary, command: str) -> None:
    g = goal_of(command, survey_scene)
    assert g.kind.value == "goal", g
    assert "target_id" not in task_dicts(g)[-1], task_dicts(g)


def test_the_area_there_with_no_place_is_asked(survey_scene: SceneSummary) -> None:
    g = goal_of("please survey the area over there", survey_scene)
    assert g.kind.value == "clarification", g


# --- 'one time' / 'two times' after a manoeuvre is a repeat count, not an angle ------------------------------


@pytest.mark.parametrize(("command", "tasks"), [
    ("bear right one time and then ahead 20 m",
     [{"action": "turn_right", "angle_deg": 90.0}, {"action": "move_forward", "distance_m": 20.0}]),
    ("come left 1 time", [{"action": "turn_left", "angle_deg": 90.0}]),
    ("come left two times", [{"action": "turn_left", "angle_deg": 90.0}] * 2),
    ("veer to port one time", [{"action": "turn_left", "angle_deg": 90.0}]),
    ("turn to starboard once", [{"action": "turn_right", "angle_deg": 90.0}]),
])
def test_one_time_after_a_turn_is_a_count(survey_scene: SceneSummary, command: str,
                                          tasks: list[dict[str, object]]) -> None:
    """'turn left one time' had turned 1 degree."""
    g = goal_of(command, survey_scene)
    assert g.kind.value == "goal", g
    assert task_dicts(g) == tasks


def test_one_time_with_degrees_keeps_the_angle(survey_scene: SceneSummary) -> None:
    g = goal_of("turn right 30 degrees one time", survey_scene)
    assert task_dicts(g) == [{"action": "turn_right", "angle_deg": 30.0}]


# --- a survey of the canyon's exit / far end / entrance is centred on that point of the region ---------------


@pytest.mark.parametrize(("command", "part"), [
    ("run a survey over the far end of the canyon", "exit"),
    ("survey the canyon's outlet and then come up", "exit"),
    ("do a survey at the mouth of the canyon, 40 m by 40 m", "entry"),
])
def test_a_survey_of_a_canyon_end_is_centred_there(command: str, part: str) -> None:
    """'survey the canyon exit then surface' had surveyed round the canyon's middle (target canyon)."""
    sc = scene_from_scenario("canyon-easy-v0")
    canyon = sc.canyons()[0]
    point = canyon.exit_ned_m if part == "exit" else canyon.entry_ned_m
    g = goal_of(command, sc)
    assert g.kind.value == "goal", g
    survey = task_dicts(g)[0]
    assert survey["action"] == "survey_area" and "target_id" not in survey, survey
    assert survey["center_ned_m"] == pytest.approx([float(x) for x in point])


def test_a_survey_of_the_whole_canyon_stays_on_the_region() -> None:
    g = goal_of("survey the canyon", scene_from_scenario("canyon-easy-v0"))
    assert task_dicts(g)[0].get("target_id") == "canyon"
