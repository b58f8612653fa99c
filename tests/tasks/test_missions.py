"""Goal -> HTN: every goal the interpreter can produce from the task kinds has a task plan, one step
per goal task, and the canyon transit keeps the plan of the original canyon problem."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanchat.language import interpret, make_backend, scene_from_world
from oceanchat.tasks import canyon_transit_problem, plan
from oceanchat.tasks.missions import plan_goal
from oceanchat.world import build_world, get_scenario

CLAUSES = ["go to the wreck", "photograph the glider", "inspect the warship", "circle the glider twice",
           "survey the east reef", "dive to 20 m", "surface", "come back home", "turn left 90 degrees",
           "move forward 30 metres", "take a photo", "go to the northern reef", "turn right 45 degrees"]


@pytest.fixture(scope="module")
def reef_scene():
    return scene_from_world(build_world(get_scenario("reef-survey-v0"), seed=0))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(CLAUSES), min_size=1, max_size=4))
def test_every_sequence_of_task_kinds_has_a_plan(reef_scene, clauses):
    goal = interpret(", then ".join(clauses), reef_scene, make_backend("offline")).goal
    assert goal is not None and goal.kind.value == "goal", clauses
    mp = plan_goal(goal, reef_scene)
    assert mp.found, (clauses, mp.result.trace[-3:])
    assert [s.task for s in mp.steps] == list(goal.tasks)
    assert sum(len(s.actions) for s in mp.steps) == len(mp.result.plan)
    for s in mp.steps:  # each goal task gets the primitives its kind needs
        names = {a.name for a in s.actions}
        need = {"inspect_object": "take_photo", "circle": "orbit_arc", "take_photo": "take_photo",
                "surface": "get_fix", "change_depth": "change_depth", "move_forward": "move_forward"}
        if s.task.action in need:
            assert need[s.task.action] in names, (s.task.action, names)


def test_orbit_arcs_and_photos_of_an_inspection(reef_scene):
    goal = interpret("inspect the glider, then circle it three times", reef_scene, make_backend("offline")).goal
    mp = plan_goal(goal, reef_scene)
    inspect, circle = mp.steps
    assert [a.name for a in inspect.actions].count("take_photo") == 4
    assert [a.name for a in circle.actions].count("orbit_arc") == 12


def test_the_canyon_transit_plan_is_the_canyon_problem():
    scene = scene_from_world(build_world(get_scenario("canyon-v0"), seed=0))
    goal = interpret("navigate through the canyon", scene, make_backend("offline")).goal
    mp = plan_goal(goal, scene)
    d = float(np.hypot(*(np.asarray(scene.regions[0].exit_ned_m)[:2] - scene.position_ned_m[:2])))
    ref = plan(canyon_transit_problem(max(1, math.ceil(1.5 * d / 40.0))))
    assert [str(a) for a in mp.result.plan] == [str(a) for a in ref.plan]
