"""A survey's size said right after the object's name ('survey the wreck 80 by 60 m') and its lanes'
spacing said as 'with 20 m lanes'. The number after an object noun had been taken for a name ('reef 2'), so
'80 by 60 m' became a 60 x 60 m survey (silently) and '80 m by 80 m' was asked about; '20 m lanes' was
asked about, and 'with 4 lanes' became a 4 x 4 m survey (now: 4 lanes across the width)."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.language.backends import interpret
from oceanchat.language.scene import SceneSummary


def _survey(command: str, sc: SceneSummary) -> dict[str, object]:
    goal = interpret(command, sc).goal
    assert goal is not None and goal.kind.value == "goal", (command, goal)
    (task,) = [t.model_dump(exclude_none=True) for t in goal.tasks]
    assert task["action"] == "survey_area", task
    return task


@pytest.mark.parametrize(("command", "width", "length", "spacing"), [
    ("survey the wreck 120 by 90 m", 120.0, 90.0, None),
    ("map the warship 70 m by 40 m", 70.0, 40.0, None),
    ("survey the glider 60 m by 60 m with 15 m lanes", 60.0, 60.0, 15.0),
    ("lawnmower the wreck with 25 m tracks", None, None, 25.0),
])
def test_a_size_right_after_the_name_is_the_surveys(survey_scene, command, width, length, spacing):
    task = _survey(command, survey_scene)
    if width is not None:
        assert (task["width_m"], task["length_m"]) == (width, length), task
    if spacing is not None:
        assert task["track_spacing_m"] == spacing, task


def test_a_number_that_names_a_landmark_is_still_its_name(scene):
    sc = scene  # the default scene (conftest): reef_1, reef_2
    task = _survey("survey reef 2", sc)
    assert task["target_id"] == "reef_2"
    task = _survey("survey reef 1 40 m by 30 m", sc)
    assert (task["target_id"], task["width_m"], task["length_m"]) == ("reef_1", 40.0, 30.0)


def test_a_count_of_lanes_is_never_a_size_but_their_spacing(survey_scene):
    task = _survey("survey the wreck with 3 lanes", survey_scene)
    assert (task["width_m"], task["length_m"], task["track_spacing_m"]) == (50.0, 50.0, 25.0), task
    # N lanes across the width, the first and the last on its edges, as the executive lays them out
    task = _survey("survey the wreck 90 by 60 m in 4 lanes", survey_scene)
    assert (task["width_m"], task["length_m"], task["track_spacing_m"]) == (90.0, 60.0, 30.0), task


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(w=st.integers(20, 300), length=st.integers(20, 300), unit_both=st.booleans())
def test_width_by_length_after_the_name(survey_scene, w, length, unit_both):
    first = f"{w} m" if unit_both else str(w)
    task = _survey(f"survey the wreck {first} by {length} m", survey_scene)
    assert (task["width_m"], task["length_m"]) == (float(w), float(length)), task


@pytest.mark.parametrize("lanes", [2, 3, 4, 6, 7])
def test_the_executive_flies_the_lanes_said(survey_scene, lanes):
    """'in N lanes' over widths that do not divide evenly: the executive lays out N lanes (a swath wider
    than the spacing, so that the sensors do not ask for more)."""
    from oceanchat.executive.pilots.goal_pilot import GoalPilot
    from oceanchat.language.goal import SurveyArea
    from oceanchat.sensors.swath import SurveySwath

    for width in (50, 100, 70, 130):
        task = _survey(f"survey the wreck {width} by 40 m in {lanes} lanes", survey_scene)
        wide = SurveySwath(half_angle_deg=80.0, max_swath_m=400.0)
        n, _, _ = GoalPilot.survey_layout(SurveyArea(**task), 20.0, wide)
        assert n == lanes, (width, task, n)


@pytest.mark.parametrize("command", ["survey a 0 by 0 m box", "survey a 0 m square around the wreck",
                                     "survey the wreck 0 m wide", "map the wreck 0 by 40 m"])
def test_a_zero_size_is_asked_about_not_a_crash(survey_scene, command):
    """A size the task cannot have is a question naming the value and the rule (it had been pydantic's
    ValidationError: a traceback from `interpret` and from `pilot`)."""
    goal = interpret(command, survey_scene).goal
    assert goal is not None and goal.kind.value == "clarification", goal
    assert "greater than 0" in goal.question and ("width_m" in goal.question or "length_m" in goal.question)


def test_the_cli_asks_about_a_zero_size_with_its_exit_code():
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "oceanchat", "interpret", "--scenario", "reef-survey-v0", "--json",
                        "survey a 0 by 0 m box"], capture_output=True, text=True, timeout=120)
    assert "Traceback" not in r.stderr, r.stderr[-2000:]
    assert '"clarification"' in r.stdout


def test_a_command_that_crashes_the_backend_fails_its_row_not_the_eval(tmp_path):
    from oceanchat.language.bench import run_language_eval

    class Broken:
        name = "broken"

        def interpret(self, command, scene):
            raise RuntimeError("boom")

    f = tmp_path / "set.jsonl"
    f.write_text('{"command": "go to the wreck", "expected_kind": "goal"}\n')
    report = run_language_eval(f, backend=Broken())  # type: ignore[arg-type]
    assert report["n"] == 1 and report["exact_match"] == 0.0
    assert "crashed: RuntimeError: boom" in str(report["failures"][0]["got"])
