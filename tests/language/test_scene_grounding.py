from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError, ScenarioFileError
from oceanchat.language import backends
from oceanchat.language.goal import Goal, GoalKind
from oceanchat.language.grounding import CommandError, GroundingError, check_command_text, ground
from oceanchat.language.scene import load_scene_json, scene_from_dict, scene_from_world, scene_to_dict

MIN_SCENE = {"vehicle": {"position_m": [1, 2, 3], "heading_deg": 90},
             "objects": [{"id": "reef", "kind": "coral_reef", "position_m": [10, 0, 20], "description": "a reef"}],
             "regions": [{"id": "canyon", "kind": "canyon", "entry_m": [0, 0, 5], "exit_m": [100, 0, 20]}]}


def test_scene_from_minimum_json(tmp_path) -> None:
    p = tmp_path / "s.json"
    p.write_text(json.dumps(MIN_SCENE))
    s = load_scene_json(p)
    assert math.isclose(s.heading_rad, math.pi / 2)
    assert s.landmark("reef") is not None and s.canyons()[0].exit_ned_m is not None
    assert scene_from_dict(scene_to_dict(s)).digest() == s.digest()


@pytest.mark.parametrize("bad, field", [
    ({}, "vehicle"),
    ({"vehicle": {"heading_deg": 0}}, "vehicle.position_m"),
    ({"vehicle": {"position_m": [0, 0], "heading_deg": 0}}, "vehicle.position_m"),
    ({"vehicle": {"position_m": [0, 0, 0], "heading_deg": "north"}}, "vehicle.heading_deg"),
    ({**MIN_SCENE, "objects": [{"id": "a", "position_m": [0, 0, 0]}, {"id": "a", "position_m": [1, 0, 0]}]}, "objects"),
    ({**MIN_SCENE, "objects": "nope"}, "objects"),
])
def test_bad_scene_json_names_the_field(bad, field) -> None:
    with pytest.raises(ScenarioFileError) as info:
        scene_from_dict(bad)
    assert info.value.field == field


def test_unreadable_scene_file(tmp_path) -> None:
    with pytest.raises(ScenarioFileError):
        load_scene_json(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(ScenarioFileError, match="not valid JSON"):
        load_scene_json(tmp_path / "bad.json")


def test_scene_from_world_object_contract() -> None:
    lm = SimpleNamespace(id="rock_1", kind="rock", position_ned_m=np.array([5.0, 5.0, 30.0]), description="a rock")
    world = SimpleNamespace(landmarks=[lm], entry_ned_m=np.zeros(3), exit_ned_m=np.array([50.0, 0, 20]),
                            start_position_ned_m=np.array([0.0, 0, 5]), start_yaw_rad=0.1, scenario_id="x-v0")
    preset = SimpleNamespace(depth_rating_m=200.0, max_speed_m_s=2.5, cruise_speed_m_s=1.5)
    s = scene_from_world(world, preset)
    assert s.envelope.depth_rating_m == 200.0 and s.envelope.min_turning_radius_m == 20.0
    assert s.canyons()[0].id == "canyon" and s.landmark("rock_1") is not None
    open_water = SimpleNamespace(**{**world.__dict__, "exit_ned_m": None})
    assert scene_from_world(open_water).regions == ()


def test_scene_from_registered_scenario() -> None:
    world_mod = pytest.importorskip("oceanchat.world")
    if not hasattr(world_mod, "build_world"):
        pytest.skip("oceanchat.world has no build_world yet")
    from oceanchat.language.scene import scene_from_scenario

    s = scene_from_scenario("canyon-v0")
    assert s.scenario_id == "canyon-v0"
    goal = backends.interpret("navigate through the canyon", s).goal
    assert goal is not None and goal.kind in set(GoalKind)


@pytest.mark.parametrize("text, msg", [("", "empty"), ("   \n ", "empty"), ("x" * 2001, "2001 characters"),
                                       ("go\x00 left", "binary"), (b"\xff\xfe", "binary"), ("!!!", "no words"),
                                       (42, "must be text")])
def test_bad_command_text(text, msg) -> None:
    with pytest.raises(CommandError, match=msg):
        check_command_text(text)


def test_grounding_rejects_unknown_ids_and_refuses_out_of_envelope(scene) -> None:
    g = Goal.model_validate({"kind": "goal", "end_state": {"kind": "landmark", "landmark_id": "atlantis"},
                             "tasks": [{"action": "go_to_landmark", "landmark_id": "atlantis"}]})
    with pytest.raises(GroundingError, match="atlantis"):
        ground(g, scene)
    deep = Goal.model_validate({"kind": "goal", "end_state": {"kind": "after_tasks"},
                                "tasks": [{"action": "change_depth", "depth_m": 400}]})
    out = ground(deep, scene)
    assert out.kind is GoalKind.REFUSAL and "depth rating" in (out.reason or "")


def test_schema_rejects_inconsistent_goals() -> None:
    with pytest.raises(ValueError):
        Goal.model_validate({"kind": "goal", "tasks": []})
    with pytest.raises(ValueError):
        Goal.model_validate({"kind": "clarification"})
    with pytest.raises(ValueError):
        Goal.model_validate({"kind": "goal", "end_state": {"kind": "after_tasks"},
                             "tasks": [{"action": "turn_left", "angle_deg": 900}]})
    with pytest.raises(ConfigError):
        backends.OpenAIConfig(max_reasks=99)
