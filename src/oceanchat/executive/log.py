"""The executive's event log: every event, decision and plan with its simulated and wall-clock time.

Records go to ``events.jsonl`` as they happen (a line-buffered :class:`~oceanchat.sim.recording.JsonlWriter`,
so an interrupted run keeps its log) and are kept in memory for the result.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

from oceanchat.sim.recording import JsonlWriter


class EventLog:
    """Append-only log (changing state). ``category`` is ``event`` (something happened), ``decision``
    (what the executive chose to do about it), ``plan`` (a planner's output) or ``outcome``."""

    def __init__(self, path: Path | None = None, keep: int = 20_000) -> None:
        self._writer = JsonlWriter(path) if path is not None else None
        self._t0 = time.perf_counter()
        self.records: list[dict[str, Any]] = []
        self.counts: Counter[str] = Counter()
        self._keep = int(keep)
        #: called with every record as it is written (live displays); must not raise
        self.listeners: list[Callable[[dict[str, Any]], None]] = []

    def attach(self, path: Path) -> None:
        """Start writing to ``path`` (JSON lines), first the records kept so far."""
        if self._writer is not None:
            self._writer.close()
        self._writer = JsonlWriter(path)
        for rec in self.records:
            self._writer.write(rec)

    def write(self, time_s: float, category: str, kind: str, **data: Any) -> dict[str, Any]:
        rec = {
            "time_s": round(float(time_s), 3),
            "wall_s": round(time.perf_counter() - self._t0, 4),
            "category": category,
            "kind": kind,
            **data,
        }
        self.counts[f"{category}:{kind}"] += 1
        if len(self.records) < self._keep:
            self.records.append(rec)
        if self._writer is not None:
            self._writer.write(rec)
        for listener in self.listeners:
            listener(rec)
        return rec

    def event(self, time_s: float, kind: str, **data: Any) -> dict[str, Any]:
        return self.write(time_s, "event", kind, **data)

    def decision(self, time_s: float, kind: str, **data: Any) -> dict[str, Any]:
        return self.write(time_s, "decision", kind, **data)

    def plan(self, time_s: float, kind: str, **data: Any) -> dict[str, Any]:
        return self.write(time_s, "plan", kind, **data)

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
