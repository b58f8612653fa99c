"""The Goal schema: what the high-level (language) planner hands to the task planner.

The paper (Yang et al., "OceanChat", Sec. III-A and Fig. 4) formats the LLM planner's output as a
starting state, an ending state and a set of tasks. Here a :class:`Goal` is one of three kinds:

* ``goal``: ``start_state``, ``end_state``, the ordered ``tasks`` (primitive actions or compound
  tasks with their parameters), ``available_actions`` (the primitive action set the task planner may
  use, the paper's "set of tasks") and ``constraints``;
* ``clarification``: a ``question`` for the operator (ambiguous or unresolvable reference);
* ``refusal``: a ``reason`` (outside the vehicle's envelope, impossible, or off-topic). The offline
  interpreter and the grounding step start it with its kind: ``unsafe:``, ``impossible:`` (the
  envelope included) or ``out of domain:``.

The travelling tasks (``move_forward``, ``transit_canyon``, ``go_to_landmark``, ``survey_area``,
``inspect_object``, ``circle``, ``return_home``) take an optional ``depth_m``: the depth to hold while
doing that task ("fly the canyon at 35 m"). It is per task because one command may ask for two
depths ("go to the wreck at 30 m, then survey the reef at 18 m"); absent, the mission's operating
depth applies. Depth and speed limits ("no deeper than 60 m", "at two knots") stay in
``constraints`` and hold for the whole mission.

Positions are NED metres (``position_ned_m = [north, east, down]``); angles and headings are
degrees in this schema because it is an edge of the system (prompts, JSON); the task planner
converts them to radians. Every number carries its unit in its name.
"""

from __future__ import annotations

import json
from enum import StrEnum
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, model_validator

Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


_TASK_DEPTH = ("the depth (metres) to hold while doing this task, from a phrase such as 'at 35 m' or "
               "'at a depth of 25 m'; None: the mission's operating depth")


# --- primitive actions (the paper's perception(), turn_left(angle), ... check()) -------------------


class Perception(_Strict):
    """Sense the surroundings (depth map + laser ranges)."""

    action: Literal["perception"] = "perception"


class TurnLeft(_Strict):
    """Turn to port (anticlockwise seen from above) by ``angle_deg``."""

    action: Literal["turn_left"] = "turn_left"
    angle_deg: float = Field(default=90.0, gt=0.0, le=360.0)


class TurnRight(_Strict):
    """Turn to starboard (clockwise seen from above) by ``angle_deg``."""

    action: Literal["turn_right"] = "turn_right"
    angle_deg: float = Field(default=90.0, gt=0.0, le=360.0)


class MoveForward(_Strict):
    """Move along the body x axis. ``distance_m`` None: one default step chosen by the task planner."""

    action: Literal["move_forward"] = "move_forward"
    distance_m: float | None = Field(default=None, gt=0.0)
    depth_m: float | None = Field(default=None, ge=0.0, description=_TASK_DEPTH)


class Check(_Strict):
    """Check with the laser range finders that the way ahead is free (event-triggered replanning)."""

    action: Literal["check"] = "check"


class TakePhoto(_Strict):
    """Capture one RGB camera image of ``landmark_id`` (the camera's pan-tilt unit points at it), or
    straight ahead when None and no landmark was the subject of the task before it."""

    action: Literal["take_photo"] = "take_photo"
    landmark_id: str | None = None


class ChangeDepth(_Strict):
    """Go to the absolute depth ``depth_m`` (metres below the surface, NED z)."""

    action: Literal["change_depth"] = "change_depth"
    depth_m: float = Field(ge=0.0)


class Surface(_Strict):
    """Rise to the surface (depth 0 m)."""

    action: Literal["surface"] = "surface"


# --- compound tasks (decomposed by the HTN planner) ------------------------------------------------


class TransitCanyon(_Strict):
    """Navigate through the canyon region ``region_id`` from its entry to its exit."""

    action: Literal["transit_canyon"] = "transit_canyon"
    region_id: str = "canyon"
    depth_m: float | None = Field(default=None, ge=0.0, description=_TASK_DEPTH)


class GoToLandmark(_Strict):
    """Go to (near) the landmark ``landmark_id``."""

    action: Literal["go_to_landmark"] = "go_to_landmark"
    landmark_id: str
    depth_m: float | None = Field(default=None, ge=0.0, description=_TASK_DEPTH)


class GoToPosition(_Strict):
    """Go to a NED position (metres). ``position_ned_m[2]`` is the depth to arrive at."""

    action: Literal["go_to_position"] = "go_to_position"
    position_ned_m: Vec3


class SurveyArea(_Strict):
    """Cover a rectangle with a lawnmower pattern, centred on ``target_id`` (a landmark or region)
    or on ``center_ned_m``; ``None`` for both means centred on the vehicle's start position."""

    action: Literal["survey_area"] = "survey_area"
    target_id: str | None = None
    center_ned_m: Vec3 | None = None
    width_m: float = Field(default=50.0, gt=0.0)
    length_m: float = Field(default=50.0, gt=0.0)
    track_spacing_m: float = Field(default=10.0, gt=0.0)
    depth_m: float | None = Field(default=None, ge=0.0, description=_TASK_DEPTH)


class InspectObject(_Strict):
    """Approach the landmark ``landmark_id``, look at it and photograph it."""

    action: Literal["inspect_object"] = "inspect_object"
    landmark_id: str
    depth_m: float | None = Field(default=None, ge=0.0, description=_TASK_DEPTH)


class Circle(_Strict):
    """Orbit the landmark ``landmark_id`` ``turns`` full times at a standoff distance."""

    action: Literal["circle"] = "circle"
    landmark_id: str
    turns: int = Field(default=1, ge=1, le=20)
    depth_m: float | None = Field(default=None, ge=0.0, description=_TASK_DEPTH)


class ReturnHome(_Strict):
    """Go back to the start position."""

    action: Literal["return_home"] = "return_home"
    depth_m: float | None = Field(default=None, ge=0.0, description=_TASK_DEPTH)


Task = Annotated[
    Perception
    | TurnLeft
    | TurnRight
    | MoveForward
    | Check
    | TakePhoto
    | ChangeDepth
    | Surface
    | TransitCanyon
    | GoToLandmark
    | GoToPosition
    | SurveyArea
    | InspectObject
    | Circle
    | ReturnHome,
    Field(discriminator="action"),
]

PRIMITIVE_ACTIONS: tuple[str, ...] = (
    "perception",
    "turn_left",
    "turn_right",
    "move_forward",
    "check",
    "take_photo",
    "change_depth",
    "surface",
)
COMPOUND_TASKS: tuple[str, ...] = (
    "transit_canyon",
    "go_to_landmark",
    "go_to_position",
    "survey_area",
    "inspect_object",
    "circle",
    "return_home",
)
#: The paper's action set for navigating the canyon (Fig. 4).
NAVIGATION_ACTIONS: tuple[str, ...] = ("perception", "turn_left", "turn_right", "move_forward", "check")

TASK_ADAPTER: TypeAdapter[Any] = TypeAdapter(Task)


# --- states, constraints, the goal -----------------------------------------------------------------


class GoalKind(StrEnum):
    GOAL = "goal"
    CLARIFICATION = "clarification"
    REFUSAL = "refusal"


class StartState(_Strict):
    """Where the vehicle is when the goal is issued (NED metres, heading clockwise from north)."""

    position_ned_m: Vec3
    heading_deg: float = Field(ge=0.0, lt=360.0)
    at: str | None = Field(default=None, description="a named place the vehicle is at, e.g. 'canyon_entry'")


EndKind = Literal["landmark", "canyon_exit", "canyon_entry", "start", "surface", "position", "after_tasks"]


class EndState(_Strict):
    """Where the vehicle must end.

    ``kind``: ``landmark`` (``landmark_id``), ``canyon_exit`` / ``canyon_entry`` (``region_id``),
    ``start``, ``surface``, ``position`` (``position_ned_m``), or ``after_tasks`` (wherever the
    explicit manoeuvres lead). ``depth_m`` optionally fixes the final depth.
    """

    kind: EndKind
    landmark_id: str | None = None
    region_id: str | None = None
    position_ned_m: Vec3 | None = None
    depth_m: float | None = Field(default=None, ge=0.0)

    @model_validator(mode="after")
    def _fields_match_kind(self) -> EndState:
        if self.kind == "landmark" and not self.landmark_id:
            raise ValueError("end_state.kind 'landmark' needs landmark_id")
        if self.kind == "position" and self.position_ned_m is None:
            raise ValueError("end_state.kind 'position' needs position_ned_m")
        return self

    def label(self) -> str:
        """Short string form used by the evaluation: ``landmark:reef_1``, ``canyon_exit``, ..."""
        if self.kind == "landmark":
            return f"landmark:{self.landmark_id}"
        return self.kind


class NoGoArea(_Strict):
    """A horizontal disc to keep out of (NED metres)."""

    center_ned_m: Vec3
    radius_m: float = Field(gt=0.0)


class Constraints(_Strict):
    """Limits the plan must respect (on top of the vehicle's own envelope)."""

    max_depth_m: float | None = Field(default=None, ge=0.0)
    min_depth_m: float | None = Field(default=None, ge=0.0)
    min_altitude_m: float | None = Field(default=None, ge=0.0)
    speed_m_s: float | None = Field(default=None, gt=0.0)
    no_go_ids: list[str] = Field(default_factory=list)
    no_go_areas: list[NoGoArea] = Field(default_factory=list)


class Goal(_Strict):
    """The output of the high-level planner (one of goal / clarification / refusal)."""

    kind: GoalKind
    start_state: StartState | None = None
    end_state: EndState | None = None
    tasks: list[Task] = Field(default_factory=list)
    available_actions: list[str] = Field(default_factory=list)
    constraints: Constraints = Field(default_factory=Constraints)
    question: str | None = None
    reason: str | None = None
    reasoning: str | None = None

    @model_validator(mode="after")
    def _fields_match_kind(self) -> Goal:
        if self.kind is GoalKind.GOAL:
            if not self.tasks:
                raise ValueError("a goal needs at least one task")
            if self.end_state is None:
                raise ValueError("a goal needs an end_state")
        elif self.kind is GoalKind.CLARIFICATION:
            if not self.question:
                raise ValueError("a clarification needs a question")
        elif self.kind is GoalKind.REFUSAL and not self.reason:
            raise ValueError("a refusal needs a reason")
        unknown = [a for a in self.available_actions if a not in PRIMITIVE_ACTIONS]
        if unknown:
            raise ValueError(f"available_actions: unknown actions {unknown}; allowed {list(PRIMITIVE_ACTIONS)}")
        return self

    # -- convenience constructors --
    @classmethod
    def clarification(cls, question: str, reasoning: str | None = None) -> Goal:
        return cls(kind=GoalKind.CLARIFICATION, question=question, reasoning=reasoning)

    @classmethod
    def refusal(cls, reason: str, reasoning: str | None = None) -> Goal:
        return cls(kind=GoalKind.REFUSAL, reason=reason, reasoning=reasoning)

    def action_names(self) -> list[str]:
        return [t.action for t in self.tasks]

    def to_json_dict(self) -> dict[str, Any]:
        """A plain JSON-able dict (enums as strings, unset optional fields dropped)."""
        return dict(self.model_dump(mode="json", exclude_none=True))

    def to_json(self, indent: int | None = None) -> str:
        return json.dumps(self.to_json_dict(), indent=indent)


def said_depth_m(task: Any) -> float | None:
    """The depth (m) the operator said to hold while doing ``task`` ("go to the glider at 12 m"), or
    None. A ``change_depth``'s ``depth_m`` is its target, not a depth to hold, so it has none."""
    d = getattr(task, "depth_m", None)
    return None if d is None or task.action == "change_depth" else float(d)


def task_to_dict(task: Any) -> dict[str, Any]:
    """A task model as a JSON dict, e.g. ``{"action": "turn_left", "angle_deg": 90.0}``."""
    return dict(task.model_dump(mode="json", exclude_none=True))


def goal_json_schema() -> dict[str, Any]:
    """The JSON Schema of :class:`Goal` (used in prompts and as structured-output schema)."""
    return Goal.model_json_schema()
