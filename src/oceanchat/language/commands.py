"""CLI of the language layer: ``oceanchat interpret`` and ``oceanchat eval language``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from oceanchat.core.errors import ConfigError, OceanChatError


def _scene(scene_file: Path | None, scenario: str | None) -> Any:
    from oceanchat.language.bench import default_scene_path
    from oceanchat.language.scene import load_scene_json, scene_from_scenario

    if scene_file is not None and scenario is not None:
        raise ConfigError("--scene/--scenario", "give one of --scene FILE or --scenario ID, not both")
    if scenario is not None:
        return scene_from_scenario(scenario)
    return load_scene_json(scene_file or default_scene_path())


def _summary(goal: Any) -> str:
    if goal.kind.value == "refusal":
        return f"REFUSED: {goal.reason}"
    if goal.kind.value == "clarification":
        return f"QUESTION: {goal.question}"
    lines = [f"GOAL: end at {goal.end_state.label()}" + (f" (depth {goal.end_state.depth_m:g} m)"
                                                          if goal.end_state.depth_m is not None else "")]
    for i, t in enumerate(goal.tasks, 1):
        params = ", ".join(f"{k}={v}" for k, v in t.model_dump(exclude_none=True).items() if k != "action")
        lines.append(f"  {i:2d}. {t.action}({params})")
    lines.append("  actions: " + ", ".join(goal.available_actions))
    c = goal.constraints.model_dump(exclude_none=True, exclude_defaults=True)
    if c:
        lines.append("  constraints: " + json.dumps(c))
    return "\n".join(lines)


def register(app: typer.Typer) -> None:
    """Add ``interpret`` and the ``eval`` sub-app with ``eval language`` to the main app."""

    @app.command("interpret")
    def interpret_cmd(
        command: Annotated[str, typer.Argument(help="the operator's command, e.g. 'navigate through the canyon'")],
        scene: Annotated[Path | None, typer.Option("--scene", help="scene summary JSON file")] = None,
        scenario: Annotated[str | None, typer.Option("--scenario", help="registered scenario id, e.g. canyon-v0")] = None,
        backend: Annotated[str, typer.Option("--backend", help="offline | openai | replay")] = "offline",
        replay: Annotated[Path | None, typer.Option("--replay", help="recorded JSONL for --backend replay")] = None,
        record: Annotated[Path | None, typer.Option("--record", help="append the answer to this JSONL file")] = None,
        as_json: Annotated[bool, typer.Option("--json", help="print the Goal as one JSON object, with "
                                              "backend_used, status and fallback_reason")] = False,
        llm_url: Annotated[str | None, typer.Option("--llm-url", help="openai: server base URL, e.g. "
                                                    "http://127.0.0.1:8080/v1 (env OCEANCHAT_LLM_BASE_URL)")] = None,
        llm_model: Annotated[str | None, typer.Option("--llm-model", help="openai: model name "
                                                      "(env OCEANCHAT_LLM_MODEL)")] = None,
        context_tokens: Annotated[int | None, typer.Option("--context-tokens", help="openai: the server's context "
                                                           "size (env OCEANCHAT_LLM_CONTEXT_TOKENS; default: "
                                                           "ask the server)")] = None,
        max_tokens: Annotated[int | None, typer.Option("--max-tokens", help="openai: answer budget in tokens "
                                                       "(env OCEANCHAT_LLM_MAX_TOKENS)")] = None,
        examples: Annotated[int | None, typer.Option("--examples", help="openai: few-shot examples at most "
                                                     "(env OCEANCHAT_LLM_EXAMPLES)")] = None,
        schema_in_prompt: Annotated[bool | None, typer.Option("--schema-in-prompt/--no-schema-in-prompt",
                                                              help="openai: put the JSON Schema text in the prompt "
                                                              "(env OCEANCHAT_LLM_SCHEMA_IN_PROMPT)")] = None,
        structured_output: Annotated[str | None, typer.Option("--structured-output", help="openai: auto | grammar | "
                                                              "json_schema | json_object | none (env "
                                                              "OCEANCHAT_LLM_STRUCTURED_OUTPUT)")] = None,
        fallback: Annotated[str | None, typer.Option("--fallback", help="openai: offline | error, when the LLM "
                                                     "gives no valid goal (env OCEANCHAT_LLM_FALLBACK)")] = None,
    ) -> None:
        """Translate a natural-language command into a goal (or a clarification / refusal)."""
        from oceanchat.language.backends import InterpretStatus, RecordingBackend, interpret, make_backend
        from oceanchat.language.llm_eval import llm_config

        sc = _scene(scene, scenario)
        llm_opts: dict[str, Any] = {"url": llm_url, "model": llm_model, "context_tokens": context_tokens, "max_tokens": max_tokens,
                    "examples": examples, "schema_in_prompt": schema_in_prompt,
                    "structured_output": structured_output, "fallback": fallback}
        given = [k for k, v in llm_opts.items() if v is not None]
        if given and backend != "openai":
            raise ConfigError("--backend", f"the LLM options ({', '.join(given)}) need --backend openai")
        be: Any = make_backend(backend, replay_path=replay,
                               config=llm_config(**llm_opts) if backend == "openai" else None)
        if record is not None:
            be = RecordingBackend(be, record)
        result = interpret(command, sc, be)
        if result.goal is None or result.status is InterpretStatus.FAILED:
            raise OceanChatError(f"the {backend} backend gave no valid goal: " + "; ".join(result.errors))
        if result.status is InterpretStatus.FALLBACK:
            typer.secho(f"note: the LLM gave no valid goal ({(result.fallback_reason or '')[:300]}); "
                        "the offline interpreter answered", err=True)
        elif backend == "openai":
            typer.secho(f"note: the LLM answered ({len(result.attempts)} request(s), {result.latency_s:.1f} s)",
                        err=True)
        if as_json:
            typer.echo(json.dumps(result.to_json_dict()))
        else:
            typer.echo(_summary(result.goal))

    eval_app = typer.Typer(help="Evaluate a layer on a labelled set.", no_args_is_help=True)

    @eval_app.command("language")
    def eval_language(
        file: Annotated[Path | None, typer.Argument(help="labelled JSONL (default: the shipped set)")] = None,
        backend: Annotated[str, typer.Option("--backend", help="offline | openai | replay")] = "offline",
        replay: Annotated[Path | None, typer.Option("--replay", help="recorded JSONL for --backend replay")] = None,
        as_json: Annotated[bool, typer.Option("--json", help="print the report as JSON")] = False,
        show_failures: Annotated[int, typer.Option("--failures", help="list up to N failures")] = 10,
    ) -> None:
        """Score a labelled command set: exact match per category, per-field accuracy, latency."""
        from oceanchat.language.backends import make_backend
        from oceanchat.language.bench import run_language_eval

        report = run_language_eval(file, make_backend(backend, replay_path=replay))
        if as_json:
            typer.echo(json.dumps(report))
            return
        typer.echo(f"{report['n']} commands from {report['path']} ({report['backend']} backend)")
        typer.echo(f"exact match (kind + facts): {report['exact_match']:.1%}, kind: {report['per_field']['kind']:.1%}")
        typer.echo(f"  {'class':20s} {'kind':>7s} {'exact':>7s}")
        for cat, v in report["per_category"].items():
            typer.echo(f"  {cat:20s} {v['kind']:7.1%} {v['exact_match']:7.1%}  (n={v['n']})")
        typer.echo("per field: " + ", ".join(f"{f} {a:.1%}" for f, a in report["per_field"].items()))
        lat = report["latency_ms"]
        typer.echo(f"latency: median {lat['median']:.2f} ms, p95 {lat['p95']:.2f} ms, max {lat['max']:.2f} ms")
        for f in report["failures"][:show_failures]:
            typer.echo(f"  FAIL [{f['category']}] {f['command']!r}: wrong {', '.join(f['wrong'])}")

    from oceanchat.language.llm_eval import register_eval_llm

    register_eval_llm(eval_app)
    app.add_typer(eval_app, name="eval")
