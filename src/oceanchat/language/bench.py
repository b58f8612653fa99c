"""Scoring a labelled command set: exact match per category, per-field accuracy, latency.

Each JSONL line: ``{"command", "category", "expected_kind", "expected_end_state"?, "expected_tasks"?,
"expected_constraints"?, "expected_text"?, "scene"? | "scenario"?}``. ``scene`` is a scene JSON path
relative to the labelled file, ``scenario`` a registered scenario id (default: the package's
``data/scene.json``). ``expected_text`` lists phrases that a refusal's reason or a clarification's
question must contain (case-insensitive), e.g. ``["unsafe"]`` or ``["12 m"]``. ``expected_end_state`` is the label form of
:meth:`EndState.label` (``canyon_exit``, ``landmark:reef_1``, ``after_tasks`` ...). A line is an
exact match when the kind, and for goals the end state, the task list (numbers to 0.01) and the
listed constraints all agree, and for refusals and clarifications the expected phrases appear.
"""

from __future__ import annotations

import json
import statistics
import time
from importlib import resources
from pathlib import Path
from typing import Any

from oceanchat.core.errors import ConfigError, OceanChatError
from oceanchat.language.backends import Backend, OfflineBackend, interpret
from oceanchat.language.goal import Goal, task_to_dict
from oceanchat.language.scene import SceneSummary, load_scene_json, scene_from_scenario


def default_commands_path() -> Path:
    return Path(str(resources.files("oceanchat.language").joinpath("data/commands.jsonl")))


def default_scene_path() -> Path:
    return Path(str(resources.files("oceanchat.language").joinpath("data/scene.json")))


def load_labelled(path: str | Path) -> list[dict[str, Any]]:
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise ConfigError(str(p), f"cannot read the labelled set ({exc.strerror})") from exc
    rows = []
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            raise ConfigError(f"{p}:{n}", f"not valid JSON ({exc.msg})") from exc
        if not isinstance(row, dict) or "command" not in row or "expected_kind" not in row:
            raise ConfigError(f"{p}:{n}", "each line needs at least 'command' and 'expected_kind'")
        rows.append(row)
    if not rows:
        raise ConfigError(str(p), "the labelled set is empty")
    return rows


def _round(x: Any) -> Any:
    if isinstance(x, float):
        return round(x, 2)
    if isinstance(x, list):
        return [_round(v) for v in x]
    if isinstance(x, dict):
        return {k: _round(v) for k, v in x.items()}
    return x


def _norm_tasks(tasks: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [_round({k: (float(v) if isinstance(v, int) and not isinstance(v, bool) else v) for k, v in t.items()})
            for t in tasks]


def score_one(goal: Goal | None, row: dict[str, Any]) -> dict[str, bool]:
    """Per-field agreement of one answer with its label."""
    kind = goal.kind.value if goal is not None else "error"
    res = {"kind": kind == row["expected_kind"]}
    if row["expected_kind"] == "goal":
        got_end = goal.end_state.label() if goal is not None and goal.end_state is not None else None
        got_tasks = [task_to_dict(t) for t in goal.tasks] if goal is not None else []
        res["end_state"] = res["kind"] and got_end == row.get("expected_end_state")
        exp_tasks = row.get("expected_tasks")
        if exp_tasks is not None:
            res["actions"] = res["kind"] and [t["action"] for t in got_tasks] == [t["action"] for t in exp_tasks]
            res["tasks"] = res["kind"] and _norm_tasks(got_tasks) == _norm_tasks(exp_tasks)
        exp_c = row.get("expected_constraints")
        if exp_c is not None:
            got_c = goal.constraints.model_dump() if goal is not None else {}
            res["constraints"] = res["kind"] and all(_round(got_c.get(k)) == _round(v) for k, v in exp_c.items())
    phrases = row.get("expected_text")
    if phrases and row["expected_kind"] in ("refusal", "clarification"):
        said = (goal.reason or goal.question or "") if goal is not None else ""
        res["text"] = res["kind"] and all(str(ph).lower() in said.lower() for ph in phrases)
    res["exact"] = all(res.values())
    return res


def run_language_eval(path: str | Path | None = None, backend: Backend | None = None) -> dict[str, Any]:
    """Score ``backend`` (default: offline) on the labelled set at ``path`` (default: the shipped set).

    Returns ``{"n", "exact_match", "per_category": {cat: {"n", "kind", "exact_match"}}, "per_field": {field:
    accuracy}, "latency_ms": {"median", "p95", "max"}, "failures": [...]}``."""
    p = Path(path) if path is not None else default_commands_path()
    rows = load_labelled(p)
    backend = backend or OfflineBackend()
    scenes: dict[str, SceneSummary] = {}
    per_cat: dict[str, list[bool]] = {}
    per_cat_kind: dict[str, list[bool]] = {}
    per_field: dict[str, list[bool]] = {}
    latencies: list[float] = []
    failures: list[dict[str, Any]] = []
    for row in rows:
        scene_ref = row.get("scene")
        scenario = row.get("scenario")
        scene_path = (p.parent / scene_ref) if scene_ref else default_scene_path()
        key = f"scenario:{scenario}" if scenario else str(scene_path)
        if key not in scenes:
            scenes[key] = scene_from_scenario(str(scenario)) if scenario else load_scene_json(scene_path)
        t0 = time.perf_counter()
        goal: Goal | None
        try:
            goal = interpret(row["command"], scenes[key], backend).goal
        except OceanChatError as exc:
            goal = None
            row = {**row, "_error": str(exc)}
        except Exception as exc:  # a crash on one command is that command's failure, not the whole eval's
            goal = None
            row = {**row, "_error": f"crashed: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"}
        latencies.append((time.perf_counter() - t0) * 1000.0)
        s = score_one(goal, row)
        cat = str(row.get("category", "uncategorised"))
        per_cat.setdefault(cat, []).append(s["exact"])
        per_cat_kind.setdefault(cat, []).append(s["kind"])
        for f, ok in s.items():
            per_field.setdefault(f, []).append(ok)
        if not s["exact"]:
            failures.append({"command": row["command"], "category": row.get("category"),
                             "expected_kind": row["expected_kind"], "wrong": [f for f, ok in s.items()
                                                                              if not ok and f != "exact"],
                             "got": goal.to_json_dict() if goal else row.get("_error")})
    lat_sorted = sorted(latencies)
    p95 = lat_sorted[min(len(lat_sorted) - 1, round(0.95 * (len(lat_sorted) - 1)))]
    return {
        "path": str(p),
        "backend": backend.name,
        "n": len(rows),
        "exact_match": sum(per_field["exact"]) / len(rows),
        "per_category": {c: {"n": len(v), "kind": sum(per_cat_kind[c]) / len(v), "exact_match": sum(v) / len(v)}
                         for c, v in sorted(per_cat.items())},
        "per_field": {f: sum(v) / len(v) for f, v in per_field.items()},
        "latency_ms": {"median": statistics.median(latencies), "p95": p95, "max": lat_sorted[-1]},
        "failures": failures,
    }
