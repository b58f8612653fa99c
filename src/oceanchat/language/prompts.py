"""Prompts for LLM backends: a system prompt built from the scene summary (capabilities, limits,
pose, objects, regions: the paper's "symbolic understanding of the underwater scene"), optionally the
scene's exact answer schema (:mod:`oceanchat.language.schema`), and few-shot examples produced by the
offline interpreter against the same scene, written in the schema's canonical form (so every example is
valid for it and shows the shape decoding will enforce). ``examples`` picks how many (the backend trims
them to fit the server's context)."""

from __future__ import annotations

import json
from typing import Any

from oceanchat.language.scene import SceneSummary
from oceanchat.language.schema import canonical_goal_json, goal_schema_for_scene

ACTION_DOCS: tuple[tuple[str, str], ...] = (
    ("perception", "sense the surroundings (depth map and laser ranges)"),
    ("turn_left(angle_deg)", "turn to port by angle_deg (0 < angle_deg <= 360), default 90"),
    ("turn_right(angle_deg)", "turn to starboard by angle_deg, default 90"),
    ("move_forward(distance_m)", "move ahead distance_m metres (omit distance_m for one default step)"),
    ("check", "check with the lasers that the way ahead is free"),
    ("take_photo(landmark_id?)", "capture one camera image of a listed object (or straight ahead)"),
    ("change_depth(depth_m)", "go to the absolute depth depth_m metres"),
    ("surface", "rise to the surface"),
    ("transit_canyon(region_id)", "compound: navigate through the canyon from its entry to its exit"),
    ("go_to_landmark(landmark_id)", "compound: go to a listed object"),
    ("go_to_position(position_ned_m)", "compound: go to [north_m, east_m, depth_m]"),
    ("survey_area(target_id?, width_m, length_m, track_spacing_m)", "compound: lawnmower survey"),
    ("inspect_object(landmark_id)", "compound: approach, look at and photograph a listed object"),
    ("circle(landmark_id, turns)", "compound: orbit a listed object turns full times at a standoff distance"),
    ("return_home", "compound: go back to the start position"),
)

#: Few-shot commands, most useful first (the backend drops them from the end to fit the context).
FEW_SHOT_COMMANDS: tuple[str, ...] = (
    "navigate through the canyon",
    "turn left 30 degrees then move forward 20 m twice",
    "make me a sandwich",
    "go there",
    "dive to 500 m",
)


def system_prompt(scene: SceneSummary, schema_in_prompt: bool = True) -> str:
    env = scene.envelope
    lines = [
        "You are the high-level planner of OceanChat. You translate an operator's command for an autonomous "
        "underwater vehicle into a goal: a starting state, an ending state and an ordered list of tasks.",
        "Answer with ONE JSON object and nothing else. Fields: kind ('goal', 'clarification' or 'refusal'); "
        "for a goal: end_state {kind: landmark|canyon_exit|canyon_entry|start|surface|position|after_tasks, "
        "with landmark_id, region_id or position_ned_m as the kind needs, depth_m}, tasks [{action, "
        "...parameters}], available_actions (primitive actions the task planner may use), constraints "
        "{max_depth_m, min_depth_m, min_altitude_m, speed_m_s, no_go_ids, no_go_areas}; question for a "
        "clarification; reason for a refusal. Write every field of an object; null where a value is not given.",
        "Refuse (kind 'refusal') commands outside the vehicle's limits, impossible ones and off-topic ones. "
        "Ask (kind 'clarification') when a reference is ambiguous or unknown. Use only the ids listed below. "
        "Every number carries its unit in its name: angle_deg, distance_m, depth_m.",
        "",
        f"Vehicle: {env.name}. Depth rating {env.depth_rating_m:g} m; maximum speed {env.max_speed_m_s:g} m/s; "
        f"cruise {env.cruise_speed_m_s:g} m/s; minimum turning radius {env.min_turning_radius_m:g} m (it cannot "
        f"turn on the spot); range about {env.max_range_m / 1000:.0f} km; it cannot move backwards.",
        f"Pose: position [north, east, depth] = {_v(scene.position_ned_m)} m, heading {scene.heading_deg:.0f} deg "
        "(clockwise from north).",
        "Actions:",
        *[f"- {name}: {doc}" for name, doc in ACTION_DOCS],
        "Objects:" if scene.landmarks else "Objects: none",
        *[f"- {lm.id} ({lm.kind}) at {_v(lm.position_ned_m)} m: {lm.description}" for lm in scene.landmarks],
        "Regions:" if scene.regions else "Regions: none",
        *[
            f"- {r.id} ({r.kind})" + (f" entry {_v(r.entry_ned_m)} m" if r.entry_ned_m is not None else "")
            + (f" exit {_v(r.exit_ned_m)} m" if r.exit_ned_m is not None else "")
            + (f": {r.description}" if r.description else "")
            + (f" (also called: {', '.join(r.names)})" if r.names else "")
            for r in scene.regions
        ],
    ]
    if schema_in_prompt:
        lines += ["", "JSON Schema of the answer:", json.dumps(goal_schema_for_scene(scene), separators=(",", ":"))]
    return "\n".join(lines)


def _v(a: Any) -> str:
    return "[" + ", ".join(f"{float(x):g}" for x in a) + "]"


def few_shot_messages(scene: SceneSummary, commands: tuple[str, ...] = FEW_SHOT_COMMANDS) -> list[dict[str, str]]:
    """User / assistant pairs; the answers come from the offline interpreter on this scene (grounded),
    in the schema's canonical form."""
    from oceanchat.language.grounding import ground
    from oceanchat.language.offline import OfflineInterpreter

    parser = OfflineInterpreter.shared()
    msgs: list[dict[str, str]] = []
    for c in commands:
        if "canyon" in c and not scene.canyons():
            continue
        goal = ground(parser.parse(c, scene), scene)
        msgs.append({"role": "user", "content": c})
        msgs.append({"role": "assistant", "content": canonical_goal_json(goal, scene)})
    return msgs


def build_messages(scene: SceneSummary, command: str, few_shot: bool = True,
                   schema_in_prompt: bool = True, examples: int | None = None) -> list[dict[str, str]]:
    """System prompt, ``examples`` few-shot pairs (default: all when ``few_shot``), then the command."""
    n = (len(FEW_SHOT_COMMANDS) if few_shot else 0) if examples is None else max(0, examples)
    msgs = [{"role": "system", "content": system_prompt(scene, schema_in_prompt)}]
    if n:
        msgs += few_shot_messages(scene, FEW_SHOT_COMMANDS[:n])
    msgs.append({"role": "user", "content": command})
    return msgs


def reask_message(error: str) -> dict[str, str]:
    return {"role": "user", "content": f"Your answer was not valid: {error}. Reply again with only one JSON "
                                       "object that follows the schema and uses only the listed ids."}
