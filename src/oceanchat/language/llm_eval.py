"""The LLM behind the OpenAI-compatible backend, measured: ``oceanchat eval llm``.

:func:`run_llm_eval` asks the LLM every command of a labelled set (default: the held-out split) with the
offline fallback off, and reports what the LLM itself did: the schema-valid rate (answers that are valid
Goals for the scene, schema and grounding, out of all answers), how often its first answer was valid,
its accuracy (exact match with the label, scored as ``oceanchat eval language`` scores, on the LLM's own
answers: a command it gave no valid answer for counts as wrong), and the latency per command. It also
holds the CLI options shared by ``interpret`` and ``eval llm`` (:func:`llm_config`).
"""

from __future__ import annotations

import dataclasses
import json
import statistics
import time
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

import typer

from oceanchat.core.errors import ConfigError, OceanChatError
from oceanchat.language.backends import InterpretStatus, OpenAIBackend, OpenAIConfig, interpret


def default_heldout_path() -> Path:
    return Path(str(resources.files("oceanchat.language").joinpath("data/heldout.jsonl")))


def llm_config(url: str | None = None, model: str | None = None, context_tokens: int | None = None,
               max_tokens: int | None = None, examples: int | None = None, schema_in_prompt: bool | None = None,
               structured_output: str | None = None, fallback: str | None = None,
               timeout_s: float | None = None) -> OpenAIConfig:
    """The OpenAI backend's settings: the environment (``OCEANCHAT_LLM_*``), then these options."""
    return OpenAIConfig.from_env(base_url=url, model=model, context_tokens=context_tokens, max_tokens=max_tokens,
                                 max_examples=examples, schema_in_prompt=schema_in_prompt,
                                 structured_output=structured_output, fallback=fallback, timeout_s=timeout_s)


def run_llm_eval(path: str | Path | None = None, config: OpenAIConfig | None = None,
                 limit: int | None = None) -> dict[str, Any]:
    """Score the LLM on the labelled set at ``path`` (default: the held-out split); see the module doc."""
    from oceanchat.language.bench import default_scene_path, load_labelled, score_one
    from oceanchat.language.scene import SceneSummary, load_scene_json

    p = Path(path) if path is not None else default_heldout_path()
    rows = load_labelled(p)[:limit] if limit else load_labelled(p)
    cfg = config or OpenAIConfig.from_env()
    backend = OpenAIBackend(dataclasses.replace(cfg, fallback="error"))
    scenes: dict[str, SceneSummary] = {}
    answers = valid = first_valid = exact = 0
    transport_failures = 0
    latencies: list[float] = []
    failures: list[dict[str, Any]] = []
    for row in rows:
        scene_ref = row.get("scene")
        scene_path = (p.parent / scene_ref) if scene_ref else default_scene_path()
        if str(scene_path) not in scenes:
            scenes[str(scene_path)] = load_scene_json(scene_path)
        t0 = time.perf_counter()
        res = interpret(row["command"], scenes[str(scene_path)], backend)
        latencies.append(time.perf_counter() - t0)
        answers += res.asks
        valid += res.valid_answers
        first_valid += int(res.status is InterpretStatus.OK and res.asks == 1)
        transport_failures += int(res.asks == 0)
        goal = res.goal if res.status is InterpretStatus.OK else None
        s = score_one(goal, row)
        exact += int(s["exact"])
        if not s["exact"]:
            failures.append({"command": row["command"], "expected_kind": row["expected_kind"],
                             "got": goal.to_json_dict() if goal is not None else None,
                             "errors": list(res.errors)[-2:]})
    n = len(rows)
    lat = sorted(latencies)
    plan = backend.last_plan
    return {
        "path": str(p),
        "n": n,
        "model": cfg.model,
        "base_url": cfg.base_url,
        "server": backend.server.kind,
        "structured_output": backend.structured_mode,
        "context_tokens": backend.context_tokens,
        "prompt": ({"examples": plan.examples, "schema_in_prompt": plan.schema_in_prompt,
                    "prompt_tokens": plan.prompt_tokens, "max_tokens": plan.max_tokens} if plan else None),
        "answers": answers,
        "schema_valid_rate": valid / answers if answers else 0.0,
        "first_answer_valid_rate": first_valid / n,
        "no_answer": transport_failures,
        "exact_match": exact / n,
        "latency_s": {"median": statistics.median(lat), "p95": lat[min(n - 1, round(0.95 * (n - 1)))],
                      "max": lat[-1], "total": sum(lat)},
        "failures": failures,
    }


def register_eval_llm(eval_app: typer.Typer) -> None:
    """Add ``eval llm`` to the ``eval`` sub-app."""

    @eval_app.command("llm")
    def eval_llm(
        file: Annotated[Path | None, typer.Argument(help="labelled JSONL (default: the held-out split)")] = None,
        url: Annotated[str | None, typer.Option("--llm-url", help="server base URL, e.g. "
                                                "http://127.0.0.1:8080/v1 (env OCEANCHAT_LLM_BASE_URL)")] = None,
        model: Annotated[str | None, typer.Option("--llm-model", help="model name (env OCEANCHAT_LLM_MODEL)")] = None,
        context_tokens: Annotated[int | None, typer.Option("--context-tokens", help="the server's context size "
                                                           "(default: ask the server)")] = None,
        max_tokens: Annotated[int | None, typer.Option("--max-tokens", help="answer budget in tokens")] = None,
        examples: Annotated[int | None, typer.Option("--examples", help="few-shot examples at most")] = None,
        schema_in_prompt: Annotated[bool | None, typer.Option("--schema-in-prompt/--no-schema-in-prompt",
                                                              help="put the JSON Schema text in the prompt")] = None,
        structured_output: Annotated[str | None, typer.Option("--structured-output", help="auto | grammar | "
                                                              "json_schema | json_object | none")] = None,
        limit: Annotated[int | None, typer.Option("--limit", help="only the first N commands", min=1)] = None,
        as_json: Annotated[bool, typer.Option("--json", help="print the report as JSON")] = False,
        show_failures: Annotated[int, typer.Option("--failures", help="list up to N failures")] = 10,
    ) -> None:
        """Measure the LLM itself (no offline fallback): schema-valid rate, accuracy, latency."""
        cfg = llm_config(url, model, context_tokens, max_tokens, examples, schema_in_prompt, structured_output)
        if not cfg.base_url and not cfg.api_key:
            raise ConfigError("--llm-url", "no LLM server: give --llm-url URL (or OCEANCHAT_LLM_BASE_URL)")
        try:
            report = run_llm_eval(file, cfg, limit)
        except ConfigError:
            raise
        except OceanChatError as exc:
            raise OceanChatError(f"eval llm: {exc}") from exc
        if as_json:
            typer.echo(json.dumps(report))
            return
        lat = report["latency_s"]
        typer.echo(f"{report['n']} commands from {report['path']} ({report['model']} at {report['base_url']}, "
                   f"server {report['server']}, structured output {report['structured_output']}, context "
                   f"{report['context_tokens']} tokens, prompt {report['prompt']})")
        typer.echo(f"schema-valid answers: {report['schema_valid_rate']:.1%} of {report['answers']}; first answer "
                   f"valid: {report['first_answer_valid_rate']:.1%}; no answer: {report['no_answer']}")
        typer.echo(f"exact match (the LLM's own answers): {report['exact_match']:.1%}")
        typer.echo(f"latency per command: median {lat['median']:.2f} s, p95 {lat['p95']:.2f} s, max {lat['max']:.2f} s")
        for f in report["failures"][:show_failures]:
            typer.echo(f"  FAIL {f['command']!r}: got {json.dumps(f['got'])[:160] if f['got'] else f['errors']}")
