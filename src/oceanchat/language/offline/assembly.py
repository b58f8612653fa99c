"""Assembling the goal: relative depths and headings turned into absolute ones along the task list, the
tasks normalised, the end state derived, and :func:`build_goal` (start state, action set, grounding).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from oceanchat.language.goal import (
    NAVIGATION_ACTIONS,
    PRIMITIVE_ACTIONS,
    ChangeDepth,
    Circle,
    Constraints,
    EndState,
    Goal,
    GoalKind,
    GoToLandmark,
    GoToPosition,
    InspectObject,
    MoveForward,
    ReturnHome,
    StartState,
    Surface,
    SurveyArea,
    TakePhoto,
    TransitCanyon,
    TurnLeft,
    TurnRight,
    said_depth_m,
)
from oceanchat.language.offline.core import _Clarify, _Heading, _Refuse, _RelDepth
from oceanchat.language.offline.references import _bearing_deg
from oceanchat.language.scene import SceneSummary


def _resolve_relative(steps: list[Any], scene: SceneSummary) -> list[Any]:
    """Replace heading and relative-depth placeholders using the running heading / depth."""
    heading = scene.heading_deg
    depth = float(scene.position_ned_m[2])
    pos = np.array(scene.position_ned_m, dtype=float)
    known_heading = True
    out: list[Any] = []
    for s in steps:
        if isinstance(s, _Heading):
            if not known_heading:
                raise _Clarify(f"After the previous task the heading is not known; turn left or right instead of "
                               f"'{s.label}'.")
            delta = (s.heading_deg - heading + 180.0) % 360.0 - 180.0
            if s.side is not None:
                delta = (s.heading_deg - heading) % 360.0 if s.side == "right" else -((heading - s.heading_deg) % 360.0)
            if abs(delta) >= 0.5:
                if delta == -180.0:
                    delta = 180.0
                out.append(TurnRight(angle_deg=round(delta, 3)) if delta > 0 else TurnLeft(angle_deg=round(-delta, 3)))
            heading = s.heading_deg % 360.0
            continue
        if isinstance(s, _RelDepth):
            new = depth + s.delta_m
            rating = scene.envelope.depth_rating_m
            if new > rating:
                raise _Refuse(f"going {s.delta_m:g} m deeper from {depth:g} m reaches {new:g} m, beyond the depth "
                              f"rating of {rating:g} m")
            s = Surface() if new <= 0.0 else ChangeDepth(depth_m=round(new, 3))
        out.append(s)
        if isinstance(s, TurnLeft):
            heading = (heading - s.angle_deg) % 360.0
        elif isinstance(s, TurnRight):
            heading = (heading + s.angle_deg) % 360.0
        elif isinstance(s, ChangeDepth):
            depth = s.depth_m
        elif isinstance(s, Surface):
            depth = 0.0
        elif isinstance(s, MoveForward) and s.distance_m is not None and known_heading:
            rad = math.radians(heading)
            pos = pos + s.distance_m * np.array([math.cos(rad), math.sin(rad), 0.0])
        elif isinstance(s, GoToLandmark | InspectObject | Circle | TransitCanyon | ReturnHome | GoToPosition):
            dest = _destination(s, scene)
            if dest is not None and np.linalg.norm(dest[:2] - pos[:2]) > 1e-6:
                heading = _bearing_deg(pos, dest)
                pos = dest
            else:
                known_heading = dest is not None
        held = said_depth_m(s)
        if held is not None:
            depth = held  # "go to the rock at 15 m, then rise 5 m": 5 m up from the 15 m held there
    return out


def _destination(task: Any, scene: SceneSummary) -> np.ndarray | None:
    if isinstance(task, GoToLandmark | InspectObject | Circle):
        lm = scene.landmark(task.landmark_id)
        return None if lm is None else np.array(lm.position_ned_m)
    if isinstance(task, TransitCanyon):
        r = scene.region(task.region_id)
        return None if r is None or r.exit_ned_m is None else np.array(r.exit_ned_m)
    if isinstance(task, ReturnHome):
        return np.array(scene.position_ned_m)
    if isinstance(task, GoToPosition):
        return np.array(task.position_ned_m, dtype=float)
    return None


def normalise_tasks(tasks: Sequence[Any], scene: SceneSummary) -> list[Any]:
    """Make implicit references explicit: a photo without a subject is of the landmark the task before
    it went to (inspected, circled, surveyed), and consecutive orbits of one landmark are one orbit of
    their summed turns ("circle the glider twice")."""
    out: list[Any] = []
    subject: str | None = None
    for t in tasks:
        if isinstance(t, TakePhoto) and t.landmark_id is None and subject is not None:
            t = TakePhoto(landmark_id=subject)
        if isinstance(t, Circle) and out and isinstance(out[-1], Circle) and out[-1].landmark_id == t.landmark_id \
                and out[-1].depth_m == t.depth_m:
            out[-1] = out[-1].model_copy(update={"turns": min(out[-1].turns + t.turns, 20)})
            continue
        if isinstance(t, TransitCanyon | GoToLandmark) and out and out[-1] == t:
            continue  # "go through the canyon and come out the other end": one transit, said twice
        if isinstance(t, GoToLandmark | InspectObject | Circle):
            subject = t.landmark_id
        elif isinstance(t, SurveyArea):
            subject = t.target_id if t.target_id and scene.landmark(t.target_id) is not None else None
        elif isinstance(t, TransitCanyon | ReturnHome | GoToPosition | MoveForward | TurnLeft | TurnRight):
            subject = None  # "go to the rock, then go forward 30 m, take a photo": of what is ahead, not the rock
        out.append(t)
    return out


def derive_end_state(tasks: Sequence[Any], scene: SceneSummary) -> EndState:
    """Where the tasks leave the vehicle: the last task that fixes a place decides (see EndState)."""
    end: EndState = EndState(kind="after_tasks")
    depth: float | None = None
    for t in tasks:
        if isinstance(t, GoToLandmark | InspectObject | Circle):
            end, depth = EndState(kind="landmark", landmark_id=t.landmark_id), None
        elif isinstance(t, SurveyArea) and t.target_id and scene.landmark(t.target_id) is not None:
            end, depth = EndState(kind="landmark", landmark_id=t.target_id), None
        elif isinstance(t, SurveyArea):
            end, depth = EndState(kind="after_tasks"), None
        elif isinstance(t, TransitCanyon):
            end, depth = EndState(kind="canyon_exit", region_id=t.region_id), None
        elif isinstance(t, ReturnHome):
            end, depth = EndState(kind="start"), None
        elif isinstance(t, GoToPosition):
            label = None
            for r in scene.canyons():
                if r.entry_ned_m is not None and np.allclose(r.entry_ned_m, t.position_ned_m, atol=1e-3):
                    label = r.id
            end = (EndState(kind="canyon_entry", region_id=label, position_ned_m=list(t.position_ned_m))
                   if label else EndState(kind="position", position_ned_m=list(t.position_ned_m)))
            depth = None
        elif isinstance(t, Surface):
            end, depth = EndState(kind="surface", depth_m=0.0), None
        elif isinstance(t, ChangeDepth):
            depth = t.depth_m
            if end.kind == "surface":
                end = EndState(kind="after_tasks")
        elif isinstance(t, MoveForward | TurnLeft | TurnRight):
            if end.kind != "after_tasks":
                end = EndState(kind="after_tasks")
    if depth is not None and end.kind != "surface":
        end = end.model_copy(update={"depth_m": depth})
    return end


def build_goal(tasks: Sequence[Any], scene: SceneSummary, constraints: Constraints | None = None,
               reasoning: str | None = None) -> Goal:
    """Assemble a Goal (start state from the scene, derived end state, the action set)."""
    tasks = normalise_tasks(tasks, scene)
    used = {t.action for t in tasks}
    actions: set[str] = {a for a in used if a in PRIMITIVE_ACTIONS}
    if used - set(PRIMITIVE_ACTIONS):
        actions |= set(NAVIGATION_ACTIONS)
    if used & {"inspect_object"}:
        actions |= {"take_photo"}
    if used & {"circle"}:
        actions |= {"perception", "move_forward", "turn_left", "turn_right", "check"}
    if used & {"survey_area"}:
        actions |= {"perception", "move_forward", "turn_left", "turn_right", "check"}
    start = StartState(
        position_ned_m=[round(float(x), 3) for x in scene.position_ned_m],
        heading_deg=round(scene.heading_deg, 3) % 360.0,
        at=scene.at_label(),
    )
    return Goal(
        kind=GoalKind.GOAL,
        start_state=start,
        end_state=derive_end_state(tasks, scene),
        tasks=list(tasks),
        available_actions=[a for a in PRIMITIVE_ACTIONS if a in actions],
        constraints=constraints or Constraints(),
        reasoning=reasoning,
    )
