"""The LLM's answer schema for a scene (oceanchat.language.schema): documents valid under the JSON Schema
are valid Goals for the scene that grounding leaves unchanged; known-good goals are valid under it; the
GBNF number ranges match exactly the numbers in range."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import jsonschema
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError
from oceanchat.language.bench import default_commands_path, load_labelled
from oceanchat.language.goal import EndState, Goal, GoalKind
from oceanchat.language.grounding import ground
from oceanchat.language.llm_eval import default_heldout_path
from oceanchat.language.scene import Landmark, Region, SceneSummary, VehicleEnvelope, load_scene_json
from oceanchat.language.schema import (
    DECIMALS,
    canonical_goal_dict,
    goal_grammar_for_scene,
    goal_schema_for_scene,
    int_range,
    number_range,
    schema_to_gbnf,
    task_actions,
    task_models,
    to_regex,
)


def from_schema(s: dict[str, Any]) -> st.SearchStrategy[Any]:
    """Documents valid under a schema of the dialect schema.py writes (checked with jsonschema below)."""
    if "const" in s:
        return st.just(s["const"])
    if "enum" in s:
        return st.sampled_from(s["enum"])
    for key in ("oneOf", "anyOf"):
        if key in s:
            return st.one_of([from_schema(v) for v in s[key]])
    t = s["type"]
    if t == "null":
        return st.none()
    if t == "object":
        return st.fixed_dictionaries({k: from_schema(v) for k, v in s["properties"].items()})
    if t == "array":
        if "prefixItems" in s:
            return st.tuples(*[from_schema(v) for v in s["prefixItems"]]).map(list)
        if s.get("maxItems", 1) == 0 or "items" not in s:
            return st.just([])
        return st.lists(from_schema(s["items"]), min_size=s.get("minItems", 0), max_size=min(s["maxItems"], 4))
    if t == "string":
        return st.text(min_size=s.get("minLength", 0), max_size=s["maxLength"])
    if t == "integer":
        return st.integers(s["minimum"], s["maximum"])
    if t == "number":
        excl = "exclusiveMinimum" in s
        return st.floats(min_value=s["exclusiveMinimum"] if excl else s["minimum"], max_value=s["maximum"],
                         exclude_min=excl, allow_nan=False, allow_infinity=False)
    raise AssertionError(f"schema construct not covered: {s}")


def _scenes() -> dict[str, SceneSummary]:
    full = load_scene_json(Path(default_commands_path()).parent / "scene.json")
    bare = SceneSummary(position_ned_m=[0.0, 0.0, 2.0], heading_rad=0.0,
                        envelope=VehicleEnvelope(name="blind", depth_rating_m=50.0, max_speed_m_s=1.5,
                                                 cruise_speed_m_s=1.0, endurance_h=1.0, has_camera=False),
                        operating_area_ne_m=(-200.0, 800.0, 50.0, 400.5))
    reef = SceneSummary(position_ned_m=[0.0, 0.0, 5.0], heading_rad=0.0,
                        landmarks=(Landmark("reef_a", "coral_reef", [100.0, 0.0, 20.0], "staghorn coral reef"),),
                        regions=(Region("bay", "area"), Region("gorge", "canyon", [0.0, 0.0, 5.0], [300.0, 0.0, 30.0])))
    return {"full": full, "bare": bare, "reef": reef}


SCENES = _scenes()


@pytest.mark.parametrize("name", sorted(SCENES))
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_any_schema_valid_document_is_a_valid_goal_for_the_scene(name: str, data: st.DataObject) -> None:
    scene = SCENES[name]
    schema = goal_schema_for_scene(scene)
    doc = data.draw(from_schema(schema))
    jsonschema.Draft202012Validator(schema).validate(doc)  # the sample is valid under the schema
    goal = Goal.model_validate(json.loads(json.dumps(doc)))
    c = goal.constraints
    # the one rule a JSON Schema cannot state; grounding refuses such a goal with the reason
    assume(c.min_depth_m is None or c.max_depth_m is None or c.min_depth_m <= c.max_depth_m)
    assert ground(goal, scene) == goal  # grounding accepts it unchanged: ids exist, numbers are in the envelope
    assert canonical_goal_dict(goal, scene) == doc  # and the canonical form is the document itself


def test_schema_uses_the_scene_and_the_vehicle() -> None:
    bare, full = SCENES["bare"], SCENES["full"]
    s = json.dumps(goal_schema_for_scene(bare))
    assert "take_photo" not in s and "transit_canyon" not in s and "go_to_landmark" not in s  # no camera, ids
    props = goal_schema_for_scene(full)["oneOf"][0]["properties"]
    tasks = {v["properties"]["action"]["const"]: v for v in props["tasks"]["items"]["oneOf"]}
    assert tasks["go_to_landmark"]["properties"]["landmark_id"]["enum"] == [lm.id for lm in full.landmarks]
    assert tasks["transit_canyon"]["properties"]["region_id"]["enum"] == ["canyon"]
    assert tasks["change_depth"]["properties"]["depth_m"] == {"type": "number", "minimum": 0, "maximum": 100}
    speed = props["constraints"]["properties"]["speed_m_s"]["anyOf"][0]
    assert speed == {"type": "number", "exclusiveMinimum": 0, "maximum": 2}


def test_every_task_of_the_goal_model_is_in_the_schema() -> None:
    assert set(task_actions(SCENES["full"])) == set(task_models())


def _label_goal(row: dict[str, Any]) -> Goal | None:
    if row["expected_kind"] != "goal" or row.get("expected_tasks") is None:
        return None
    label = row["expected_end_state"]
    end = EndState(kind="landmark", landmark_id=label.split(":", 1)[1]) if label.startswith("landmark:") \
        else EndState(kind=label, region_id="canyon" if label.startswith("canyon_") else None)
    if end.kind == "position":
        return None  # the label holds no position
    cons = {k: v for k, v in (row.get("expected_constraints") or {}).items() if v is not None}
    return Goal(kind=GoalKind.GOAL, end_state=end, tasks=row["expected_tasks"], constraints=cons)


def test_known_good_goals_are_valid_under_the_schema() -> None:
    """The labelled goals of the shipped sets (those the envelope accepts) are valid under the schema in
    their canonical form, and read back to the same goal."""
    checked = 0
    for path in (default_commands_path(), default_heldout_path()):
        for row in load_labelled(path):
            scene = load_scene_json(Path(path).parent / row.get("scene", "scene.json"))
            goal = _label_goal(row)
            if goal is None or ground(goal, scene) != goal:
                continue
            doc = canonical_goal_dict(goal, scene)
            jsonschema.Draft202012Validator(goal_schema_for_scene(scene)).validate(doc)
            assert Goal.model_validate(doc) == goal
            checked += 1
    assert checked >= 100


def test_refusal_and_clarification_need_their_text() -> None:
    schema = goal_schema_for_scene(SCENES["full"])
    v = jsonschema.Draft202012Validator(schema)
    assert v.is_valid({"kind": "refusal", "reason": "beyond the depth rating"})
    assert not v.is_valid({"kind": "refusal", "reason": ""})
    assert not v.is_valid({"kind": "refusal"})
    assert not v.is_valid({"kind": "goal", "end_state": {"kind": "after_tasks", "depth_m": None}, "tasks": [],
                           "available_actions": [], "constraints": {}})


@pytest.mark.parametrize(("lo", "hi"), [(0, 0), (0, 9), (1, 20), (0, 100), (7, 1234), (0, 37440), (95, 105)])
def test_int_range_matches_exactly_the_integers_in_range(lo: int, hi: int) -> None:
    rx = re.compile(to_regex(int_range(lo, hi)))
    assert [i for i in range(0, 40_000) if rx.fullmatch(str(i))] == list(range(lo, hi + 1))
    assert not rx.fullmatch("0" + str(max(lo, 1)))  # no leading zeros


@pytest.mark.parametrize(("lo", "hi", "excl"), [(0, 100, False), (0, 2, True), (0, 360, True), (-250, 120, False),
                                                 (-40, -3, False), (1, 37440, False)])
def test_number_range_matches_exactly_the_decimals_in_range(lo: int, hi: int, excl: bool) -> None:
    rx = re.compile(to_regex(number_range(lo, hi, excl)))
    step = 10**-DECIMALS
    values = [round(lo - 2 + k * 0.25, 3) for k in range(int((hi - lo + 4) / 0.25) + 1)]
    values += [lo, hi, lo + step, hi - step, hi + step, lo - step]
    for x in values:
        for text in {f"{x:g}", f"{x:.1f}", f"{x:.{DECIMALS}f}".rstrip("0").rstrip(".")}:
            inside = (lo < float(text) if excl else lo <= float(text)) and float(text) <= hi
            if text in ("-0", "-0.0"):
                continue
            assert bool(rx.fullmatch(text)) == inside, (text, lo, hi, excl)
    assert not rx.fullmatch(f"{lo}.{'1' * (DECIMALS + 1)}")  # at most DECIMALS decimals
    assert not rx.fullmatch("1e2")


def test_grammar_is_written_for_every_scene() -> None:
    for scene in SCENES.values():
        g = goal_grammar_for_scene(scene)
        assert g.startswith("root ::= ")
        names = set(re.findall(r"^([a-z0-9-]+) ::=", g, flags=re.M))
        used = set(re.findall(r"(?<![\"\w\\-])([a-z][a-z0-9-]*)(?![\"\w-])", re.sub(r'"(?:\\.|[^"\\])*"|\[[^\]]*\]', "", g)))
        assert used <= names, used - names  # every rule referenced is defined


def test_unbounded_schemas_are_refused() -> None:
    with pytest.raises(ConfigError, match="maxLength"):
        schema_to_gbnf({"type": "string"})
    with pytest.raises(ConfigError, match="maxItems"):
        schema_to_gbnf({"type": "array", "items": {"type": "null"}})
