"""Grounding and safety: nothing reaches the planners unvalidated.

:func:`check_command_text` rejects empty, enormous (> 2000 characters) or binary input with a
:class:`CommandError`. :func:`ground` checks a Goal against the scene: ids that do not exist raise
:class:`GroundingError` (an LLM backend re-asks with that message); numbers outside the vehicle's
envelope turn the goal into a refusal with the reason.
"""

from __future__ import annotations

import unicodedata
from typing import Any

from oceanchat.core.errors import ConfigError
from oceanchat.language.goal import (
    ChangeDepth,
    Circle,
    Goal,
    GoalKind,
    GoToLandmark,
    GoToPosition,
    InspectObject,
    MoveForward,
    SurveyArea,
    TakePhoto,
    TransitCanyon,
)
from oceanchat.language.scene import SceneSummary

MAX_COMMAND_CHARS = 2000
MAX_GOAL_TASKS = 200


class CommandError(ConfigError):
    """The command text itself is unusable (empty, too long, binary)."""


class GroundingError(ConfigError):
    """A goal refers to something the scene does not have (an unknown landmark or region id)."""


def check_command_text(command: Any) -> str:
    """Return the stripped command or raise CommandError naming what is wrong."""
    if isinstance(command, bytes | bytearray):
        try:
            command = bytes(command).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise CommandError("command", "is binary data, not UTF-8 text") from exc
    if not isinstance(command, str):
        raise CommandError("command", f"must be text, got {type(command).__name__}")
    if len(command) > MAX_COMMAND_CHARS:
        raise CommandError("command", f"has {len(command)} characters; at most {MAX_COMMAND_CHARS} are allowed")
    bad = [c for c in command if unicodedata.category(c) in {"Cc", "Cs", "Co", "Cn"} and c not in "\t\n\r"]
    if bad or "\ufffd" in command:
        example = ascii(bad[0]) if bad else "U+FFFD"
        raise CommandError("command", f"contains {len(bad) or 1} binary or control characters "
                                      f"(e.g. {example}); send plain text")
    text = " ".join(command.split())
    if not text:
        raise CommandError("command", "is empty; type what the vehicle should do, e.g. 'navigate through the canyon'")
    if not any(c.isalnum() for c in text):
        raise CommandError("command", f"has no words ({text[:20]!r}); type what the vehicle should do")
    return text


def check_references(goal: Goal, scene: SceneSummary) -> None:
    """Raise GroundingError if the goal names a landmark or region the scene does not have."""
    landmark_ids = {lm.id for lm in scene.landmarks}
    region_ids = {r.id for r in scene.regions}
    known = sorted(landmark_ids | region_ids)
    for i, t in enumerate(goal.tasks):
        if isinstance(t, GoToLandmark | InspectObject | Circle | TakePhoto) and t.landmark_id is not None \
                and t.landmark_id not in landmark_ids:
            raise GroundingError(f"tasks[{i}].landmark_id", f"{t.landmark_id!r} is not in the scene; known "
                                                            f"landmarks: {sorted(landmark_ids) or 'none'}")
        if isinstance(t, TransitCanyon):
            region = scene.region(t.region_id)
            if region is None or region.kind != "canyon":
                raise GroundingError(f"tasks[{i}].region_id", f"{t.region_id!r} is not a canyon of the scene; "
                                                              f"known canyons: {[r.id for r in scene.canyons()]}")
            if region.exit_ned_m is None:
                raise GroundingError(f"tasks[{i}].region_id", f"canyon {t.region_id!r} has no known exit")
        if isinstance(t, SurveyArea) and t.target_id is not None and t.target_id not in known:
            raise GroundingError(f"tasks[{i}].target_id", f"{t.target_id!r} is not in the scene; known ids: {known}")
    for j, nid in enumerate(goal.constraints.no_go_ids):
        if nid not in known:
            raise GroundingError(f"constraints.no_go_ids[{j}]", f"{nid!r} is not in the scene; known ids: {known}")
    end = goal.end_state
    if end is not None:
        if end.kind == "landmark" and end.landmark_id not in landmark_ids:
            raise GroundingError("end_state.landmark_id", f"{end.landmark_id!r} is not in the scene; known "
                                                          f"landmarks: {sorted(landmark_ids) or 'none'}")
        if end.kind in {"canyon_exit", "canyon_entry"} and not scene.canyons():
            raise GroundingError("end_state.kind", f"{end.kind!r} but the scene has no canyon")
        if end.region_id is not None and end.region_id not in region_ids:
            raise GroundingError("end_state.region_id", f"{end.region_id!r} is not in the scene; known regions: "
                                                        f"{sorted(region_ids) or 'none'}")


def envelope_violation(goal: Goal, scene: SceneSummary) -> str | None:
    """The first reason the goal is outside the vehicle's envelope, or None."""
    env = scene.envelope
    if len(goal.tasks) > MAX_GOAL_TASKS:
        return f"the goal has {len(goal.tasks)} tasks; at most {MAX_GOAL_TASKS} are allowed in one mission"
    for i, t in enumerate(goal.tasks):
        if isinstance(t, ChangeDepth) and t.depth_m > env.depth_rating_m:
            return (f"tasks[{i}]: a depth of {t.depth_m:g} m is beyond the vehicle's depth rating of "
                    f"{env.depth_rating_m:g} m")
        task_depth = getattr(t, "depth_m", None)
        if not isinstance(t, ChangeDepth) and task_depth is not None and task_depth > env.depth_rating_m:
            return (f"tasks[{i}]: {t.action} at a depth of {task_depth:g} m is beyond the vehicle's depth rating "
                    f"of {env.depth_rating_m:g} m")
        if isinstance(t, GoToPosition) and not (0.0 <= t.position_ned_m[2] <= env.depth_rating_m):
            return (f"tasks[{i}]: a depth of {t.position_ned_m[2]:g} m is outside [0, {env.depth_rating_m:g}] m")
        if isinstance(t, MoveForward) and t.distance_m is not None and t.distance_m > env.max_range_m:
            return (f"tasks[{i}]: {t.distance_m:g} m is beyond the vehicle's range of about "
                    f"{env.max_range_m / 1000:.0f} km")
        if isinstance(t, SurveyArea):
            if t.track_spacing_m < 2.0 * env.min_turning_radius_m and t.track_spacing_m < 1.0:
                return f"tasks[{i}]: track spacing {t.track_spacing_m:g} m is too small"
            if max(t.width_m, t.length_m) > env.max_range_m:
                return f"tasks[{i}]: the survey area is larger than the vehicle's range"
    c = goal.constraints
    if c.speed_m_s is not None and c.speed_m_s > env.max_speed_m_s:
        return f"a speed of {c.speed_m_s:g} m/s is beyond the vehicle's maximum of {env.max_speed_m_s:g} m/s"
    if c.min_depth_m is not None and c.min_depth_m > env.depth_rating_m:
        return f"a minimum depth of {c.min_depth_m:g} m is beyond the depth rating of {env.depth_rating_m:g} m"
    if c.min_depth_m is not None and c.max_depth_m is not None and c.min_depth_m > c.max_depth_m:
        return f"the depth limits contradict each other (min {c.min_depth_m:g} m > max {c.max_depth_m:g} m)"
    end = goal.end_state
    if end is not None and end.depth_m is not None and end.depth_m > env.depth_rating_m:
        return f"an end depth of {end.depth_m:g} m is beyond the depth rating of {env.depth_rating_m:g} m"
    return None


def ground(goal: Goal, scene: SceneSummary) -> Goal:
    """Validate ``goal`` against ``scene``: unknown ids raise GroundingError; an out-of-envelope goal
    becomes a refusal. Clarifications and refusals pass unchanged."""
    if goal.kind is not GoalKind.GOAL:
        return goal
    check_references(goal, scene)
    violation = envelope_violation(goal, scene)
    if violation is not None:
        # the kind first, as the offline interpreter's refusals say it (unsafe / impossible / out of domain)
        return Goal.refusal(f"impossible: outside the vehicle's envelope: {violation}", reasoning=goal.reasoning)
    return goal
