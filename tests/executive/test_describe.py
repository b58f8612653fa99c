"""Goals, plans and tasks in plain words."""

from __future__ import annotations

import numpy as np

from oceanchat.executive.describe import describe_goal, plan_preview, task_label
from oceanchat.language import Goal


def _goal(tasks: list[dict], **constraints: float) -> Goal:
    end = ({"kind": "canyon_exit", "region_id": "canyon"} if tasks[0]["action"] == "transit_canyon"
           else {"kind": "after_tasks"})
    return Goal.model_validate({"kind": "goal", "tasks": tasks, "end_state": end, "constraints": constraints})


def test_goals_in_words() -> None:
    g = _goal([{"action": "transit_canyon", "region_id": "canyon"}], max_depth_m=60.0, speed_m_s=1.2)
    text = describe_goal(g)
    assert "transit the canyon" in text and "60 m" in text and "1.2 m/s" in text
    assert describe_goal(Goal.clarification("Which reef?")).endswith("Which reef?")
    g2 = _goal([{"action": "turn_left", "angle_deg": 30.0}, {"action": "move_forward", "distance_m": 20.0}])
    assert describe_goal(g2) == "I will turn left 30 degrees, then move forward 20 m."


def test_task_labels() -> None:
    assert task_label("turn_left(p3)").startswith("leg 4: turn left")
    assert task_label("check(p0)").startswith("leg 1: check")
    assert task_label("move_forward (long-horizon plan)") == "move_forward (long-horizon plan)"


def test_plan_previews_differ_by_pipeline() -> None:
    g = _goal([{"action": "transit_canyon", "region_id": "canyon"}])
    start, target = np.array([0.0, 0.0]), np.array([2000.0, 0.0])
    ltm = plan_preview("ltm", g, start, 0.0, target)
    assert "50 legs" in ltm[0] and any("turn left" in t for t in ltm) and any("check" in t for t in ltm)
    llm = plan_preview("llm", g, start, 0.0, target)
    assert "without replanning" in llm[0] and any("move_forward(100.0 m)" in t for t in llm)
    assert len(llm) <= 13
    lm = plan_preview("lm", g, start, 0.0, target)
    assert "A*" in lm[0] and "2000 m" in lm[0]
    explicit = _goal([{"action": "take_photo"}, {"action": "turn_right", "angle_deg": 90.0}])
    preview = plan_preview("ltm", explicit, start, 0.0, None)
    assert preview[1:3] == ["1. take a photo ahead", "2. turn right 90 degrees"]
    assert "HTN" in preview[0] and "open-loop" in plan_preview("llm", explicit, start, 0.0, None)[0]


def test_the_task_list_counts_legs_on_across_a_task_level_replan() -> None:
    from oceanchat.harness import Mission, MissionConfig

    m = Mission(MissionConfig(scenario="canyon-short-v0"))
    m.interpret()
    assert m.begin() is None
    assert m.ctx is not None
    view = m.task_view()
    assert [i["status"] for i in view["items"]][:1] == ["active"] and view["pending_count"] > 0
    # legs 1-3 flown, then a task-level replan: the new plan starts again at p0 where the vehicle is
    m.task_history = ["perception(p0)", "move_forward(p0, p1)", "check(p1)", "move_forward(p1, p2)",
                      "check(p2)", "move_forward(p2, p3)", "perception (recovery)"]
    m.ctx.task = "turn_left(p0)"
    labels = [i["label"] for i in m.task_view(before=3, after=2)["items"]]
    assert labels[0].startswith("leg 3: check") and labels[1].startswith("leg 3: move forward")
    assert labels[2] == "perception (recovery)" and labels[3].startswith("leg 4: turn left")
    assert m.finish().summary["outcome"] == "aborted"  # finished before it flew: stopped, evaluated


def _scene(scenario: str):
    from oceanchat.language.scene import scene_from_world
    from oceanchat.sim import Simulator

    sim = Simulator(scenario, 0)
    return scene_from_world(sim.world, sim.params)


def test_the_default_time_limit_fits_the_goal() -> None:
    """A long round trip gets more than the hour a short one gets; the estimate reads the scene summary only
    (the canyon's exit and the start), and no limit exceeds the vehicle's endurance."""
    from oceanchat.executive.describe import MIN_TIME_LIMIT_S, estimate_mission_s, mission_time_limit_s
    from oceanchat.language import interpret

    scene = _scene("lakshadweep-v0")
    there = interpret("navigate through the canyon", scene).goal
    back = interpret("navigate through the canyon, then come back home", scene).goal
    dive = interpret("dive to 20 m", scene).goal
    exit_ne = np.asarray(scene.canyons()[0].exit_ned_m, float)[:2]
    straight_m = float(np.hypot(*(exit_ne - np.asarray(scene.position_ned_m, float)[:2])))
    speed = scene.envelope.cruise_speed_m_s
    assert estimate_mission_s(there, scene) >= straight_m / speed
    assert estimate_mission_s(back, scene) >= 2.0 * straight_m / speed
    assert mission_time_limit_s(back, scene) > mission_time_limit_s(there, scene) >= MIN_TIME_LIMIT_S
    assert mission_time_limit_s(back, scene) >= 2.0 * (2.0 * straight_m / speed)
    assert mission_time_limit_s(dive, scene) == MIN_TIME_LIMIT_S
    assert mission_time_limit_s(back, scene) <= 3600.0 * scene.envelope.endurance_h


def test_aided_navigation_adds_its_fixes_to_the_estimate() -> None:
    """Aided, a mission surfaces for GPS fixes (one before each photo pass, four for an inspection, and one
    each time the bound grows by the limit): the estimate counts them, so the fitted limit does not cut
    off a mission that spends its time on fixes; a go-to with no chart task adds only the drift's."""
    from oceanchat.executive.describe import estimate_mission_s, mission_time_limit_s
    from oceanchat.language import interpret

    scene = _scene("reef-nav-v0")
    inspect = interpret("inspect the warship", scene).goal
    photo = interpret("photograph the warship", scene).goal
    plain = estimate_mission_s(inspect, scene)
    aided = estimate_mission_s(inspect, scene, fix_drift_fraction=0.0265)
    assert estimate_mission_s(inspect, scene, fix_drift_fraction=None) == plain
    # four fixes at least, each a climb from the operating depth and back plus the wait at the surface
    assert aided - plain >= 4 * 120.0
    assert (aided - plain) > (estimate_mission_s(photo, scene, fix_drift_fraction=0.0265)
                              - estimate_mission_s(photo, scene))
    assert mission_time_limit_s(inspect, scene, fix_drift_fraction=0.0265) >= 2.0 * aided
    # an ideal suite's drift never reaches the limit on a short trip: nearly nothing is added
    goto = interpret("go to the warship", scene).goal
    assert estimate_mission_s(goto, scene, fix_drift_fraction=0.0) == estimate_mission_s(goto, scene)
