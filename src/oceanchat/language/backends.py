"""Backends that turn a command into a validated :class:`Goal`, and :func:`interpret`, the entry point.

* :class:`OfflineBackend`: the deterministic offline interpreter (default; no network).
* :class:`OpenAIBackend`: any OpenAI-compatible chat-completions server (OpenAI, Ollama, vLLM,
  llama.cpp) through the official ``openai`` client. Structured output is tried as ``json_schema``,
  then ``json_object`` with the schema (llama.cpp's server answers HTTP 500 to the first and accepts
  the second), then plain text parsed as JSON. Each answer is validated (schema, then grounding);
  on failure the model is re-asked with the error up to ``max_reasks`` times, then the backend fails
  clearly or falls back to the offline interpreter, as configured. Transport errors are retried with
  exponential backoff. The model's output is data: it is parsed with ``json.loads``, never evaluated.
* :class:`ReplayBackend` / :class:`RecordingBackend`: record answers to a JSONL file and replay them.
"""

from __future__ import annotations

import json
import os
import re
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, Literal, Protocol

from pydantic import ValidationError

from oceanchat.core.errors import ConfigError, OceanChatError, check_range
from oceanchat.language.goal import Goal, goal_json_schema
from oceanchat.language.grounding import GroundingError, check_command_text, ground
from oceanchat.language.offline import OfflineInterpreter
from oceanchat.language.prompts import build_messages, reask_message
from oceanchat.language.scene import SceneSummary


class InterpretStatus(StrEnum):
    OK = "ok"  # the backend's own answer, validated
    FALLBACK = "fallback"  # the backend failed; the offline interpreter answered
    FAILED = "failed"  # no valid goal


@dataclass(frozen=True)
class Attempt:
    """One request to an LLM: the structured-output mode used, and what went wrong (if anything)."""

    mode: str
    ok: bool
    error: str | None = None
    latency_s: float = 0.0


@dataclass(frozen=True)
class InterpretResult:
    """What a backend returns: a status, the goal (None when FAILED) and a trace."""

    status: InterpretStatus
    goal: Goal | None
    backend: str
    latency_s: float
    attempts: tuple[Attempt, ...] = ()
    errors: tuple[str, ...] = ()


class LLMBackendError(OceanChatError):
    """An LLM backend could not produce a valid goal and no fallback was configured."""


class Backend(Protocol):
    name: str

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult: ...


# --- offline -----------------------------------------------------------------------------------------


class OfflineBackend:
    name = "offline"

    def __init__(self, parser: OfflineInterpreter | None = None) -> None:
        self.parser = parser or OfflineInterpreter()

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult:
        t0 = time.perf_counter()
        goal = ground(self.parser.parse(command, scene), scene)
        return InterpretResult(InterpretStatus.OK, goal, self.name, time.perf_counter() - t0)


# --- OpenAI-compatible ------------------------------------------------------------------------------

StructuredMode = Literal["json_schema", "json_object", "none"]
_MODES: tuple[StructuredMode, ...] = ("json_schema", "json_object", "none")


@dataclass(frozen=True)
class OpenAIConfig:
    """Settings of :class:`OpenAIBackend`. ``from_env`` reads ``OCEANCHAT_LLM_BASE_URL``,
    ``OCEANCHAT_LLM_MODEL``, ``OCEANCHAT_LLM_API_KEY`` (falling back to ``OPENAI_BASE_URL``,
    ``OPENAI_MODEL``, ``OPENAI_API_KEY``)."""

    base_url: str | None = None
    model: str = "gpt-4o-mini"
    api_key: str | None = None
    timeout_s: float = 60.0
    max_retries: int = 2  # transport retries (connection errors, timeouts, HTTP 429)
    backoff_s: float = 0.5  # first backoff; doubles each retry
    max_reasks: int = 2  # re-asks with the validation error
    fallback: Literal["offline", "error"] = "offline"
    structured_output: Literal["auto", "json_schema", "json_object", "none"] = "auto"
    temperature: float = 0.0
    max_tokens: int = 600
    few_shot: bool = True
    schema_in_prompt: bool = True

    def __post_init__(self) -> None:
        check_range("llm.timeout_s", self.timeout_s, 0.1, 3600.0, "s")
        check_range("llm.max_retries", self.max_retries, 0, 10)
        check_range("llm.max_reasks", self.max_reasks, 0, 10)
        check_range("llm.temperature", self.temperature, 0.0, 2.0)
        check_range("llm.max_tokens", self.max_tokens, 16, 32768)
        if self.fallback not in ("offline", "error"):
            raise ConfigError("llm.fallback", f"got {self.fallback!r}; allowed 'offline' or 'error'")
        if self.structured_output not in ("auto", *_MODES):
            raise ConfigError("llm.structured_output", f"got {self.structured_output!r}; allowed auto, "
                                                       "json_schema, json_object, none")

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None, **overrides: Any) -> OpenAIConfig:
        e = os.environ if env is None else env
        base_url = e.get("OCEANCHAT_LLM_BASE_URL") or e.get("OPENAI_BASE_URL") or None
        kw: dict[str, Any] = {
            "base_url": base_url,
            "model": e.get("OCEANCHAT_LLM_MODEL") or e.get("OPENAI_MODEL") or cls.model,
            "api_key": e.get("OCEANCHAT_LLM_API_KEY") or e.get("OPENAI_API_KEY") or None,
        }
        kw.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**kw)


def parse_goal_text(text: str) -> Goal:
    """Parse an LLM answer: strip code fences, take the outermost JSON object, validate it.
    Raises ValueError (not JSON) or pydantic ValidationError (wrong shape). Nothing is evaluated."""
    s = text.strip()
    fence = re.search(r"```(?:json)?\s*(.*?)```", s, flags=re.S)
    if fence:
        s = fence.group(1).strip()
    start, end = s.find("{"), s.rfind("}")
    if start < 0 or end <= start:
        raise ValueError("the answer contains no JSON object")
    try:
        data = json.loads(s[start:end + 1])
    except json.JSONDecodeError as exc:
        raise ValueError(f"the answer is not valid JSON ({exc.msg} at character {exc.pos})") from exc
    if not isinstance(data, dict):
        raise ValueError("the answer is not a JSON object")
    return Goal.model_validate(data)


def _short_validation(exc: ValidationError) -> str:
    parts = []
    for err in exc.errors()[:4]:
        loc = ".".join(str(x) for x in err.get("loc", ()))
        parts.append(f"{loc or 'goal'}: {err.get('msg')}")
    return "; ".join(parts)


class OpenAIBackend:
    """Chat completions through the ``openai`` client (see the module docstring)."""

    name = "openai"

    def __init__(self, config: OpenAIConfig | None = None, client: Any = None,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        self.config = config or OpenAIConfig.from_env()
        self._sleep = sleep
        if client is None:
            try:
                import openai
            except ImportError as exc:  # pragma: no cover - openai is a declared dependency
                raise ConfigError("backend", "the openai package is not installed (pip install openai)") from exc
            if not self.config.base_url and not self.config.api_key:
                raise ConfigError("llm.api_key", "no API key: set OCEANCHAT_LLM_API_KEY or OPENAI_API_KEY, or "
                                                 "OCEANCHAT_LLM_BASE_URL for a local server")
            client = openai.OpenAI(base_url=self.config.base_url, api_key=self.config.api_key or "not-needed",
                                   timeout=self.config.timeout_s, max_retries=0)
        self.client = client
        self._mode: StructuredMode | None = (None if self.config.structured_output == "auto"
                                             else self.config.structured_output)
        self._offline = OfflineBackend()

    @property
    def structured_mode(self) -> str | None:
        """The structured-output mode that last worked (remembered for the next requests)."""
        return self._mode

    def _response_format(self, mode: StructuredMode) -> dict[str, Any] | None:
        schema = goal_json_schema()
        if mode == "json_schema":
            return {"type": "json_schema", "json_schema": {"name": "goal", "schema": schema, "strict": False}}
        if mode == "json_object":
            return {"type": "json_object", "schema": schema}
        return None

    def _create(self, messages: list[dict[str, str]], mode: StructuredMode) -> str:
        kwargs: dict[str, Any] = {
            "model": self.config.model,
            "messages": messages,
            "temperature": self.config.temperature,
            "max_tokens": self.config.max_tokens,
        }
        rf = self._response_format(mode)
        if rf is not None:
            kwargs["response_format"] = rf
        resp = self.client.chat.completions.create(**kwargs)
        content = resp.choices[0].message.content if resp.choices else None
        return content or ""

    def _complete(self, messages: list[dict[str, str]], attempts: list[Attempt]) -> str:
        """One answer, walking down the structured-output chain; transport errors retried with backoff."""
        import openai

        chain = [self._mode] if self._mode is not None else list(_MODES)
        last_error = "no request made"
        for mode in chain:
            for retry in range(self.config.max_retries + 1):
                t0 = time.perf_counter()
                try:
                    content = self._create(messages, mode)
                except (openai.APIConnectionError, openai.RateLimitError) as exc:  # includes timeouts
                    last_error = f"{type(exc).__name__}: {exc}"
                    attempts.append(Attempt(mode, False, last_error, time.perf_counter() - t0))
                    if retry < self.config.max_retries:
                        self._sleep(self.config.backoff_s * (2**retry))
                        continue
                    raise _TransportError(last_error) from exc
                except openai.APIStatusError as exc:
                    last_error = f"HTTP {exc.status_code} for response_format {mode}"
                    attempts.append(Attempt(mode, False, last_error, time.perf_counter() - t0))
                    if exc.status_code in (401, 403, 404):
                        raise _TransportError(f"{last_error}: {exc.message}") from exc
                    break  # this mode is not supported: try the next one
                attempts.append(Attempt(mode, True, None, time.perf_counter() - t0))
                self._mode = mode
                return content
        raise _TransportError(f"every structured-output mode failed; last error: {last_error}")

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult:
        t0 = time.perf_counter()
        cfg = self.config
        messages = build_messages(scene, command, few_shot=cfg.few_shot, schema_in_prompt=cfg.schema_in_prompt)
        attempts: list[Attempt] = []
        errors: list[str] = []
        for _ask in range(cfg.max_reasks + 1):
            try:
                content = self._complete(messages, attempts)
            except _TransportError as exc:
                errors.append(str(exc))
                break
            try:
                goal = ground(parse_goal_text(content), scene)
            except ValidationError as exc:
                err = _short_validation(exc)
            except (ValueError, GroundingError) as exc:
                err = str(exc)
            else:
                return InterpretResult(InterpretStatus.OK, goal, self.name, time.perf_counter() - t0,
                                       tuple(attempts), tuple(errors))
            errors.append(err)
            messages = [*messages, {"role": "assistant", "content": content[:4000]}, reask_message(err)]
        if cfg.fallback == "offline":
            fb = self._offline.interpret(command, scene)
            return InterpretResult(InterpretStatus.FALLBACK, fb.goal, self.name, time.perf_counter() - t0,
                                   tuple(attempts), tuple(errors))
        return InterpretResult(InterpretStatus.FAILED, None, self.name, time.perf_counter() - t0,
                               tuple(attempts), tuple(errors))


class _TransportError(Exception):
    pass


# --- record / replay --------------------------------------------------------------------------------


def _replay_key(command: str) -> str:
    return " ".join(command.lower().split())


class ReplayBackend:
    """Answers from a JSONL file of records ``{"command", "scene_digest"?, "goal"}`` (as written by
    :class:`RecordingBackend`). A record with a ``scene_digest`` only matches that scene. Every
    replayed goal is validated and grounded again."""

    name = "replay"

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._records: dict[tuple[str, str | None], dict[str, Any]] = {}
        try:
            lines = self.path.read_text(encoding="utf-8").splitlines()
        except OSError as exc:
            raise ConfigError("--replay", f"cannot read {self.path} ({exc.strerror})") from exc
        except UnicodeDecodeError:
            raise ConfigError("--replay", f"{self.path} is not UTF-8 text: give the JSONL file that "
                                          "--record wrote") from None
        for n, line in enumerate(lines, 1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError as exc:
                raise ConfigError(f"{self.path}:{n}", f"not valid JSON ({exc.msg})") from exc
            if not isinstance(rec, dict) or "command" not in rec or ("goal" not in rec and "text" not in rec):
                raise ConfigError(f"{self.path}:{n}", "a record needs 'command' and 'goal' (or 'text')")
            self._records[(_replay_key(str(rec["command"])), rec.get("scene_digest"))] = rec

    def __len__(self) -> int:
        return len(self._records)

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult:
        t0 = time.perf_counter()
        key = _replay_key(command)
        rec = self._records.get((key, scene.digest())) or self._records.get((key, None))
        if rec is None:
            raise ConfigError("command", f"no recorded answer for {command!r} (scene {scene.digest()}) in "
                                         f"{self.path}; record it first")
        try:
            goal = Goal.model_validate(rec["goal"]) if "goal" in rec else parse_goal_text(str(rec["text"]))
            goal = ground(goal, scene)
        except (ValidationError, ValueError, GroundingError) as exc:
            msg = _short_validation(exc) if isinstance(exc, ValidationError) else str(exc)
            return InterpretResult(InterpretStatus.FAILED, None, self.name, time.perf_counter() - t0,
                                   errors=(f"recorded answer is invalid: {msg}",))
        return InterpretResult(InterpretStatus.OK, goal, self.name, time.perf_counter() - t0)


@dataclass
class RecordingBackend:
    """Wraps a backend and appends each answered command to a JSONL file for :class:`ReplayBackend`."""

    inner: Backend
    path: Path
    name: str = field(default="recording")

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult:
        result = self.inner.interpret(command, scene)
        if result.goal is not None:
            rec = {"command": command, "scene_digest": scene.digest(), "backend": self.inner.name,
                   "status": result.status.value, "goal": result.goal.to_json_dict()}
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with self.path.open("a", encoding="utf-8") as fh:
                fh.write(json.dumps(rec) + "\n")
        return result


# --- entry point ------------------------------------------------------------------------------------


def interpret(command: Any, scene: SceneSummary, backend: Backend | None = None) -> InterpretResult:
    """Check the command text (empty, > 2000 characters or binary: CommandError), then interpret it
    with ``backend`` (default: the offline interpreter). The goal in the result is grounded."""
    text = check_command_text(command)
    return (backend or OfflineBackend()).interpret(text, scene)


def make_backend(name: str, replay_path: str | Path | None = None, config: OpenAIConfig | None = None) -> Backend:
    """A backend by name: 'offline', 'openai' or 'replay' (needs ``replay_path``)."""
    if name == "offline":
        return OfflineBackend()
    if name == "openai":
        return OpenAIBackend(config)
    if name == "replay":
        if replay_path is None:
            raise ConfigError("--replay", "the replay backend needs a recorded JSONL file (--replay FILE)")
        return ReplayBackend(replay_path)
    raise ConfigError("--backend", f"got {name!r}; allowed offline, openai, replay")
