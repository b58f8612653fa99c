from __future__ import annotations

import pytest

from oceanchat.language.bench import default_scene_path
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
