"""The goal executive's skills: a skill is one goal task's behaviour, stepped at the control rate.

:class:`Skill` is their base (a status, a reason, the evidence for the task record); :class:`SkillSequence`
runs skills one after another and :class:`Instant` ends at once (a look, a check). The skills themselves
live beside this module: ``navigate`` (transit to a point, replanning), ``photos`` (a photo, photo passes),
``tracks`` (orbits, survey lanes) and ``manoeuvres`` (depth changes, surfacing, turns, runs forward).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from oceanchat.core.frames import FloatArray
from oceanchat.executive.context import MissionContext
from oceanchat.vehicle import AutopilotSetpoint

if TYPE_CHECKING:
    pass

def bearing_rad(a: FloatArray, b: FloatArray) -> float:
    d = np.asarray(b, float)[:2] - np.asarray(a, float)[:2]
    return math.atan2(float(d[1]), float(d[0]))


class Skill:
    """One goal task's behaviour. :meth:`step` returns a setpoint while it runs and None once it has
    ended, with ``status`` (``done`` / ``failed``), ``reason`` and ``evidence`` set."""

    status = "active"
    reason: str | None = None

    def __init__(self) -> None:
        self.evidence: dict[str, Any] = {}

    def end(self, status: str, reason: str | None = None, **evidence: Any) -> None:
        self.status, self.reason = status, reason
        self.evidence.update(evidence)

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        raise NotImplementedError

    @staticmethod
    def hold(ctx: MissionContext, heading_rad: float | None = None, depth_m: float | None = None,
             speed: float | None = None) -> AutopilotSetpoint:
        return AutopilotSetpoint(heading_rad=ctx.nav.yaw_rad if heading_rad is None else heading_rad,
                                 depth_m=ctx.operating_depth_m if depth_m is None else depth_m,
                                 speed_m_s=ctx.speed_m_s if speed is None else speed)


class Instant(Skill):
    """perception / check: sensing is continuous; check reports what the lasers see ahead."""

    def __init__(self, action: str) -> None:
        super().__init__()
        self.action = action

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        hits = ctx.range_hits_ne()
        near = int(np.sum(np.linalg.norm(hits - ctx.position_ne_m[None, :], axis=1) < 20.0)) if len(hits) else 0
        self.end("done", None, hits_within_20m=near)
        return None


class SkillSequence(Skill):
    """Skills one after another (an approach, then a photo; a dive, then the task)."""

    def __init__(self, parts: list[Skill]) -> None:
        super().__init__()
        self.parts = parts
        self.i = 0

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        while self.i < len(self.parts):
            part = self.parts[self.i]
            sp = part.step(ctx)
            if sp is not None and part.status == "active":
                return sp
            self.evidence.update(part.evidence)
            if part.status != "done":
                self.end("failed", part.reason or ctx.reason)
                return None
            self.i += 1
        self.end("done", None)
        return None
