"""Goals, plans and tasks in plain words, for an operator who does not read JSON.

:func:`describe_goal` says what the vehicle understood; :func:`plan_preview` says how the selected
pipeline will go about it (before anything moves); :func:`task_label` turns one HTN action
(``turn_left(p3)``) into words.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from oceanchat.core.frames import FloatArray

_ACTION_WORDS = {
    "perception": "look around with the range finders and cameras",
    "turn_left": "turn left (the motion planner picks the angle)",
    "turn_right": "turn right (the motion planner picks the angle)",
    "move_forward": "move forward (the motion planner picks the distance)",
    "check": "check the way is clear and the vehicle on track",
}


def _task_words(t: Any) -> str:
    a = t.action
    if a == "transit_canyon":
        rid = getattr(t, "region_id", None)
        return f"transit the canyon{f' {rid}' if rid and rid != 'canyon' else ''} to its exit"
    if a == "go_to_landmark":
        return f"go to {t.landmark_id}"
    if a == "go_to_position":
        p = t.position_ned_m
        return f"go to {p[0]:.0f} m north, {p[1]:.0f} m east"
    if a in ("turn_left", "turn_right"):
        return f"turn {'left' if a == 'turn_left' else 'right'} {t.angle_deg:g} degrees"
    if a == "move_forward":
        return f"move forward {t.distance_m:g} m" if t.distance_m is not None else "move forward"
    if a == "change_depth":
        return f"change depth to {t.depth_m:g} m"
    if a == "inspect_object":
        return f"inspect {getattr(t, 'landmark_id', 'the object')} (photos from four sides)"
    if a == "take_photo":
        return f"photograph {t.landmark_id}" if getattr(t, "landmark_id", None) else "take a photo ahead"
    if a == "circle":
        return f"circle {t.landmark_id} {'once' if t.turns == 1 else f'{t.turns} times'}"
    if a == "survey_area":
        where = f" around {t.target_id}" if t.target_id else ""
        return f"survey {t.width_m:g} x {t.length_m:g} m{where} in lanes"
    if a == "return_home":
        return "return to the start"
    if a == "surface":
        return "surface and get a GPS fix"
    return a.replace("_", " ")


def describe_goal(goal: Any) -> str:
    """One or two sentences: what the interpreted goal asks for, and its constraints."""
    kind = goal.kind.value
    if kind == "clarification":
        return f"I need to know more: {goal.question}"
    if kind == "refusal":
        return f"I will not do that: {goal.reason}"
    parts = [_task_words(t) for t in goal.tasks]
    text = "I will " + (", then ".join(parts) if parts else "hold position")
    c = goal.constraints
    limits = []
    if c.max_depth_m is not None:
        limits.append(f"no deeper than {c.max_depth_m:g} m")
    if c.speed_m_s is not None:
        limits.append(f"at {c.speed_m_s:g} m/s")
    if c.min_altitude_m is not None:
        limits.append(f"at least {c.min_altitude_m:g} m above the seabed")
    if c.no_go_ids:
        limits.append("keeping away from " + ", ".join(c.no_go_ids))
    if limits:
        text += " (" + ", ".join(limits) + ")"
    return text + "."


def _places(action: Any) -> list[int]:
    text = action if isinstance(action, str) else str(action)
    _, _, rest = text.partition("(")
    args = [a.strip().rstrip(")") for a in rest.split(",")] if rest else []
    return [int(a[1:]) for a in args if a[:1] == "p" and a[1:].isdigit()]


def leg_index(action: Any) -> int | None:
    """The place ``pK`` an HTN action starts at (0-based), or None."""
    p = _places(action)
    return p[0] if p else None


def place_reached(action: Any) -> int | None:
    """The place ``pK`` the vehicle is at after the action (``move_forward(p2, p3)``: 3), or None."""
    p = _places(action)
    return p[-1] if p else None


def task_label(action: Any, leg_offset: int = 0) -> str:
    """An HTN action (``name`` + ``args``, or its string form) in words, e.g. ``turn_left(p3)`` ->
    "leg 4: turn left ..." (legs counted from ``leg_offset``); anything else comes back as it is."""
    if isinstance(action, str):
        name, _, rest = action.partition("(")
        args: tuple[Any, ...] = tuple(a.strip() for a in rest.rstrip(")").split(",") if a.strip())
    else:
        name, args = getattr(action, "name", str(action)), tuple(getattr(action, "args", ()))
    leg = ""
    if args and isinstance(args[0], str) and args[0][:1] == "p" and args[0][1:].isdigit():
        leg = f"leg {int(args[0][1:]) + 1 + leg_offset}: "
    if name not in _ACTION_WORDS:
        return str(action)
    return leg + _ACTION_WORDS[name]


def plan_preview(pipeline: str, goal: Any, start_ne_m: FloatArray, heading_rad: float,
                 target_ne_m: FloatArray | None, leg_m: float = 40.0, max_items: int = 12) -> list[str]:
    """How ``pipeline`` will fly ``goal``, in words, before anything moves."""
    import numpy as np

    from oceanchat.executive.pipelines import compose_straight_line

    if goal.kind.value != "goal" or not goal.tasks:
        return ["nothing to fly"]
    single_leg = len(goal.tasks) == 1 and goal.tasks[0].action in (
        "transit_canyon", "go_to_landmark", "go_to_position", "return_home")
    if not single_leg or target_ne_m is None:
        from oceanchat.executive.pilots import REGISTRY

        info = REGISTRY.get(pipeline)
        lines = [f"{k}. {_task_words(t)}" for k, t in enumerate(goal.tasks, 1)]
        if len(lines) > max_items:
            lines = [*lines[: max_items - 1], f"... {len(lines) - max_items + 1} more"]
        how = info.description if info is not None else pipeline
        return [f"the tasks, in order ({how}):", *lines,
                "each task is checked by the vehicle and verified independently when the mission ends"]
    dist = float(np.hypot(*(np.asarray(target_ne_m) - np.asarray(start_ne_m)[:2])))
    if pipeline == "llm":
        acts = compose_straight_line(start_ne_m, heading_rad, target_ne_m)
        out = [a.label for a in acts]
        if len(out) > max_items:
            out = [*out[: max_items - 1], f"... {len(out) - max_items + 1} more"]
        return ["fly the whole sequence as composed, without replanning:", *out]
    if pipeline == "lm":
        return [
            f"plan one long path to the goal ({dist:.0f} m away) with A*, unknown water counted free",
            f"fly it, checking the range finders every {leg_m:g} m",
            "replan from scratch when a check fails or a new obstacle lies on the path",
        ]
    from oceanchat.tasks import canyon_transit_problem, plan

    legs = max(1, math.ceil(1.5 * dist / leg_m))
    res = plan(canyon_transit_problem(min(legs, 2)))
    out = [task_label(a) for a in res.plan]
    return [
        f"about {math.ceil(dist / leg_m)} legs of {leg_m:g} m over {dist:.0f} m, each planned on what the "
        f"sensors have seen:",
        *out,
        "... and so on until the goal; a failed check or a new obstacle replans the leg",
    ]


#: The time limit of a mission left to the default: this multiple of :func:`estimate_mission_s`, never
#: less than ``MIN_TIME_LIMIT_S`` nor more than the vehicle's endurance.
TIME_LIMIT_FACTOR = 2.0
MIN_TIME_LIMIT_S = 3600.0
#: Ways are rarely straight: a transit's estimate is this multiple of the straight line.
DETOUR_FACTOR = 1.5
#: Metres flown per metre of depth changed (the depth autopilot climbs or dives about 0.15 m per m).
_PATH_PER_DEPTH_M = 7.0
#: A photo pass goes out to its run-in point and back over the object (m); an inspection is four.
_PHOTO_PASS_M = 150.0


#: Waiting at the surface for a GPS fix, and circling round to the heading flown after it (s).
_FIX_WAIT_S = 120.0


def estimate_mission_s(goal: Any, scene: Any, *, fix_drift_fraction: float | None = None,
                       fix_sigma_m: float = 10.0) -> float:
    """A rough duration (s) of ``goal``'s tasks from the scene summary alone (no map, no truth): the legs
    between the tasks' places at ``DETOUR_FACTOR`` times their straight length, plus each task's own
    flying (photo passes, orbits, survey lanes, depth changes), at the speed the operator said (else the
    vehicle's cruise speed).

    ``fix_drift_fraction`` (aided navigation: the datasheet's drift rate): add the GPS fixes, one each time
    the bound grows by ``fix_sigma_m`` and one before each photo pass, orbit or survey, each a climb from
    the cruise depth and back plus the wait at the surface."""
    # the executive's own geometry (imported here: the plain-words functions above stay light to import)
    from oceanchat.executive.pilots.goal_pilot import CHART_TASKS, survey_centre
    from oceanchat.executive.pilots.tracks import orbit_radius_m

    env = scene.envelope
    said = getattr(getattr(goal, "constraints", None), "speed_m_s", None)  # the operator's speed, as it is flown
    speed = min(float(said), float(env.max_speed_m_s)) if said else float(env.cruise_speed_m_s)
    here = np.asarray(scene.position_ned_m, float)[:2]
    home = here.copy()
    depth = float(scene.position_ned_m[2])
    path = 0.0
    extra_s = 0.0
    fixes = 0.0

    def go(to: Any) -> None:
        nonlocal here, path
        if to is None:
            return
        p = np.asarray(to, float)[:2]
        path += DETOUR_FACTOR * float(np.hypot(*(p - here)))
        here = p

    def dive(to_m: float) -> None:
        nonlocal depth, path
        path += _PATH_PER_DEPTH_M * abs(float(to_m) - depth)
        depth = float(to_m)

    for t in getattr(goal, "tasks", ()) or ():
        a = t.action
        lm = scene.landmark(t.landmark_id) if getattr(t, "landmark_id", None) else None
        d = getattr(t, "depth_m", None)
        if d is not None and a != "change_depth":
            dive(d)
        if a == "transit_canyon":
            region = scene.region(t.region_id) if getattr(t, "region_id", None) else None
            region = region or (scene.canyons()[0] if scene.canyons() else None)
            go(None if region is None else region.exit_ned_m)
        elif a == "go_to_position":
            go(t.position_ned_m)
        elif a == "return_home":
            go(home)
        elif a == "go_to_landmark" and lm is not None:
            go(lm.position_ned_m)
        elif a == "take_photo" and lm is not None:
            go(lm.position_ned_m)
            path += _PHOTO_PASS_M
        elif a == "inspect_object" and lm is not None:
            go(lm.position_ned_m)
            path += 4 * _PHOTO_PASS_M
        elif a == "circle" and lm is not None:
            go(lm.position_ned_m)
            path += 2.0 * math.pi * orbit_radius_m(float(env.min_turning_radius_m), lm) * int(getattr(t, "turns", 1))
        elif a == "survey_area":
            go(survey_centre(t, scene))
            lanes = max(1.0, float(t.width_m) / float(t.track_spacing_m))
            path += lanes * (float(t.length_m) + math.pi * float(env.min_turning_radius_m))
        elif a == "change_depth":
            dive(t.depth_m)
        elif a == "surface":
            dive(0.0)
            extra_s += 120.0  # waiting for the fix
        elif a == "move_forward":
            path += float(t.distance_m or 0.0)
        elif a in ("turn_left", "turn_right"):
            path += math.radians(float(getattr(t, "angle_deg", 90.0) or 90.0)) * float(env.min_turning_radius_m)
        if fix_drift_fraction is not None and a in CHART_TASKS:  # each starts from a fix (GoalPilot._fix_before)
            fixes += 4 if a == "inspect_object" else 1
    if fix_drift_fraction is not None and fix_drift_fraction > 0.0:
        fixes += path * fix_drift_fraction / fix_sigma_m
        cruise_m = float(getattr(scene, "operating_depth_m", None) or scene.position_ned_m[2])
        extra_s += fixes * (2.0 * _PATH_PER_DEPTH_M * cruise_m / speed + _FIX_WAIT_S)
    return path / speed + extra_s


def mission_time_limit_s(goal: Any, scene: Any, *, fix_drift_fraction: float | None = None) -> float:
    """The simulated time limit of a mission when none is given: ``TIME_LIMIT_FACTOR`` times its estimate
    (with aided navigation's fixes when ``fix_drift_fraction`` is given), at least ``MIN_TIME_LIMIT_S``, at
    most the vehicle's endurance (and 24 h)."""
    cap = min(86_400.0, max(MIN_TIME_LIMIT_S, 3600.0 * float(scene.envelope.endurance_h)))
    est = estimate_mission_s(goal, scene, fix_drift_fraction=fix_drift_fraction)
    return float(min(cap, max(MIN_TIME_LIMIT_S, TIME_LIMIT_FACTOR * est)))
