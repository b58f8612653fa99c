from __future__ import annotations

from typing import Any

import pytest

from oceanchat.language.backends import interpret
from oceanchat.language.bench import default_scene_path
from oceanchat.language.goal import Goal
from oceanchat.language.offline import OfflineInterpreter
from oceanchat.language.scene import Landmark, Region, SceneSummary, load_scene_json, scene_from_scenario


@pytest.fixture(scope="session")
def scene() -> SceneSummary:
    return load_scene_json(default_scene_path())


@pytest.fixture(scope="session")
def survey_scene() -> SceneSummary:
    """reef-survey-v0's scene summary: two reefs, a wreck, a glider and a warship."""
    return scene_from_scenario("reef-survey-v0")


@pytest.fixture(scope="session")
def single_reef_scene() -> SceneSummary:
    return SceneSummary(
        position_ned_m=[0.0, 0.0, 5.0],
        heading_rad=0.0,
        landmarks=(Landmark("reef_a", "coral_reef", [100.0, 0.0, 20.0], "staghorn coral reef"),),
        regions=(Region("canyon", "canyon", [0.0, 0.0, 5.0], [300.0, 0.0, 30.0]),),
    )


@pytest.fixture(scope="session")
def parser() -> OfflineInterpreter:
    return OfflineInterpreter()


#: The classes of issue 12 that splits 19-23 were written in (each split's categories are exactly these).
ISSUE12_CLASSES = frozenset({"depth_speed_constraint", "unit_consumed", "envelope_refusal", "filler_politeness",
                             "refusal_reason", "known_word_spelling", "region_synonym", "constraint_clause", "manoeuvre",
                             "reference", "bare_reference", "units", "long_mission"})


def goal_of(command: str, sc: SceneSummary) -> Goal:
    """The goal ``command`` gives in ``sc`` (a clarification and a refusal are goals too; None fails)."""
    goal = interpret(command, sc).goal
    assert goal is not None
    return goal


def task_dicts(goal: Goal) -> list[dict[str, Any]]:
    return [t.model_dump(exclude_none=True) for t in goal.tasks]


def go_to(lm: str, depth: float | None = None) -> dict[str, Any]:
    """A go_to_landmark task as ``task_dicts`` writes it."""
    t: dict[str, Any] = {"action": "go_to_landmark", "landmark_id": lm}
    if depth is not None:
        t["depth_m"] = depth
    return t
