"""Typed simulator events (collisions, leaving the map, ...)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any


class SimEventKind(StrEnum):
    COLLISION = "collision"
    LEFT_MAP = "left_map"
    DEPTH_RATING_EXCEEDED = "depth_rating_exceeded"
    PHYSICS_DIVERGED = "physics_diverged"
    BROACHED = "broached"  # the hull left the water (depth < 0)
    TIME_LIMIT = "time_limit"


TERMINAL_EVENTS = frozenset(
    {
        SimEventKind.COLLISION,
        SimEventKind.LEFT_MAP,
        SimEventKind.DEPTH_RATING_EXCEEDED,
        SimEventKind.PHYSICS_DIVERGED,
    }
)


@dataclass(frozen=True)
class SimEvent:
    """Something that happened during a step, at simulated time ``time_s``."""

    time_s: float
    kind: SimEventKind
    message: str
    data: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"time_s": self.time_s, "kind": str(self.kind), "message": self.message, **self.data}
