"""Pilots: what turns a goal into setpoints, one per pipeline of the paper, behind one protocol.

A :class:`Pilot` is started once with the mission context and then stepped at the control rate; it
returns an autopilot setpoint, or None once it has finished (``ctx.done``) or has nothing to command.
:data:`REGISTRY` names each pipeline with what it is and how it is built, so the harness, the CLI, the
web app and the benchmarks share one list instead of string switches.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from oceanchat.executive.context import MissionContext
from oceanchat.vehicle import AutopilotSetpoint


class Pilot(Protocol):
    name: str

    def start(self, ctx: MissionContext) -> None: ...

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None: ...


@dataclass(frozen=True)
class PipelineInfo:
    """One pipeline: ``name``, a one-line ``description``, whether it uses the HTN task planner
    (``task_planner``), whether it replans (``closed_loop``), and the task kinds it flies."""

    name: str
    description: str
    task_planner: bool
    closed_loop: bool
    supports: tuple[str, ...]


TASK_KINDS: tuple[str, ...] = (
    "transit_canyon", "go_to_landmark", "go_to_position", "return_home", "take_photo", "inspect_object",
    "circle", "survey_area", "change_depth", "surface", "turn_left", "turn_right", "move_forward",
    "perception", "check",
)

REGISTRY: dict[str, PipelineInfo] = {
    "ltm": PipelineInfo("ltm", "LLM-task-motion (ours): goal -> HTN task plan -> short-horizon A* per leg, "
                        "checks and replanning", True, True, TASK_KINDS),
    "lm": PipelineInfo("lm", "LLM-motion: each goal task straight to a long-horizon A* over the whole map, "
                       "replanned from scratch when a check fails", False, True, TASK_KINDS),
    "llm": PipelineInfo("llm", "LLM planning: the language planner's open-loop action sequence from the scene "
                        "summary alone, flown as given", False, False, TASK_KINDS),
}


def build_pilot(name: str, *, model: Any, cfg: Any, goal: Any, scene: Any, steps: Sequence[Any],
                open_loop: Callable[[], Sequence[Any]]) -> Pilot:
    """The pilot of pipeline ``name`` for ``goal``: ``steps`` are the goal's tasks with their HTN actions
    (``ltm``) or without (``lm``); ``open_loop()`` composes the ``llm`` sequence."""
    from oceanchat.core.errors import ConfigError
    from oceanchat.executive.pilots.goal_pilot import GoalPilot
    from oceanchat.executive.pipelines import SequencePilot

    if name not in REGISTRY:
        raise ConfigError("pipeline", f"got {name!r}; allowed {', '.join(REGISTRY)}")
    if not REGISTRY[name].closed_loop:
        return SequencePilot(list(open_loop()), guarded=False, name=name)
    return GoalPilot(name, model, cfg, goal, scene, steps)
