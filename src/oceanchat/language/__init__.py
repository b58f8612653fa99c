"""The high-level planner: natural-language commands to goals (Goal | clarification | refusal).

Quick use::

    from oceanchat.language import interpret, load_scene_json
    result = interpret("navigate through the canyon", load_scene_json("scene.json"))
    result.goal.to_json_dict()
"""

from oceanchat.language.backends import (
    Backend,
    InterpretResult,
    InterpretStatus,
    OfflineBackend,
    OpenAIBackend,
    OpenAIConfig,
    RecordingBackend,
    ReplayBackend,
    interpret,
    make_backend,
    parse_goal_text,
)
from oceanchat.language.goal import (
    COMPOUND_TASKS,
    NAVIGATION_ACTIONS,
    PRIMITIVE_ACTIONS,
    Constraints,
    EndState,
    Goal,
    GoalKind,
    StartState,
    goal_json_schema,
)
from oceanchat.language.grounding import CommandError, GroundingError, check_command_text, ground
from oceanchat.language.offline import OfflineInterpreter
from oceanchat.language.scene import (
    Landmark,
    Region,
    SceneSummary,
    VehicleEnvelope,
    load_scene_json,
    scene_from_dict,
    scene_from_world,
)

__all__ = [
    "COMPOUND_TASKS",
    "NAVIGATION_ACTIONS",
    "PRIMITIVE_ACTIONS",
    "Backend",
    "CommandError",
    "Constraints",
    "EndState",
    "Goal",
    "GoalKind",
    "GroundingError",
    "InterpretResult",
    "InterpretStatus",
    "Landmark",
    "OfflineBackend",
    "OfflineInterpreter",
    "OpenAIBackend",
    "OpenAIConfig",
    "RecordingBackend",
    "Region",
    "ReplayBackend",
    "SceneSummary",
    "StartState",
    "VehicleEnvelope",
    "check_command_text",
    "goal_json_schema",
    "ground",
    "interpret",
    "load_scene_json",
    "make_backend",
    "parse_goal_text",
    "scene_from_dict",
    "scene_from_world",
]
