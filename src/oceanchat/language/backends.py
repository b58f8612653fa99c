"""Backends that turn a command into a validated :class:`Goal`, and :func:`interpret`, the entry point.

* :class:`OfflineBackend`: the deterministic offline interpreter (default; no network).
* :class:`OpenAIBackend`: any OpenAI-compatible chat-completions server (OpenAI, Ollama, vLLM,
  llama.cpp) through the official ``openai`` client. The answer's shape is the scene's exact schema
  (:mod:`oceanchat.language.schema`). A llama.cpp server (recognised by its ``/props`` or
  ``/extras/tokenize/count`` endpoint) gets it as a GBNF ``grammar``, which also enforces the numeric
  ranges; other servers get ``json_schema``, then ``json_object`` with the schema (llama.cpp's Python
  server answers HTTP 500 to the first), then plain text parsed as JSON. The prompt is fitted to the
  server's context: its size comes from the configuration, the server's ``/props``, or the server's
  own HTTP 400 ``context_length_exceeded`` answer (then the request is retried, trimmed), and the
  schema text and few-shot examples are dropped until the prompt and the answer fit. Each answer is
  validated (schema, then grounding); on failure the model is re-asked with the error up to
  ``max_reasks`` times, then the backend fails clearly or falls back to the offline interpreter, as
  configured, and the result says which layer answered (``backend_used``) and why it fell back.
  Transport errors are retried with exponential backoff. The model's output is data: it is parsed
  with ``json.loads``, never evaluated.
* :class:`ReplayBackend` / :class:`RecordingBackend`: record answers to a JSONL file and replay them.
"""

from __future__ import annotations

import json
import os
import re
import time
import urllib.error
import urllib.request
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, Literal, Protocol

from pydantic import ValidationError

from oceanchat.core.errors import ConfigError, OceanChatError, check_range
from oceanchat.language.goal import Goal
from oceanchat.language.grounding import GroundingError, check_command_text, ground
from oceanchat.language.offline import OfflineInterpreter
from oceanchat.language.prompts import FEW_SHOT_COMMANDS, build_messages, reask_message
from oceanchat.language.scene import SceneSummary
from oceanchat.language.schema import goal_grammar_for_scene, goal_schema_for_scene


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


BackendUsed = Literal["llm", "offline", "replay", "none"]


@dataclass(frozen=True)
class InterpretResult:
    """What a backend returns: a status, the goal (None when FAILED) and a trace.

    ``backend`` is the backend asked; ``backend_used`` the layer whose answer this is: ``llm`` (the
    LLM's own answer), ``offline`` (the offline interpreter, asked directly or as the fallback; a replayed
    answer says the layer that gave it when it was recorded, ``replay`` when the record does not say) or
    ``none`` (FAILED). ``asks`` counts the answers the LLM gave and
    ``valid_answers`` those that were valid Goals for the scene (schema and grounding)."""

    status: InterpretStatus
    goal: Goal | None
    backend: str
    latency_s: float
    attempts: tuple[Attempt, ...] = ()
    errors: tuple[str, ...] = ()
    backend_used: BackendUsed = "offline"
    asks: int = 0
    valid_answers: int = 0

    @property
    def fallback_reason(self) -> str | None:
        """Why the LLM's answer was not used (the last error), or None when it was (or none was asked)."""
        if self.status is InterpretStatus.OK:
            return None
        return self.errors[-1] if self.errors else "no answer"

    def to_json_dict(self) -> dict[str, Any]:
        """The goal's JSON plus ``backend_used``, ``status`` and ``fallback_reason`` (for scripts)."""
        d = self.goal.to_json_dict() if self.goal is not None else {}
        return {**d, "backend_used": self.backend_used, "status": self.status.value,
                "fallback_reason": self.fallback_reason}


class LLMBackendError(OceanChatError):
    """An LLM backend could not produce a valid goal and no fallback was configured."""


class Backend(Protocol):
    name: str

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult: ...


# --- offline -----------------------------------------------------------------------------------------


class OfflineBackend:
    name = "offline"

    def __init__(self, parser: OfflineInterpreter | None = None) -> None:
        self.parser = parser or OfflineInterpreter.shared()

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult:
        t0 = time.perf_counter()
        goal = ground(self.parser.parse(command, scene), scene)
        return InterpretResult(InterpretStatus.OK, goal, self.name, time.perf_counter() - t0, backend_used="offline")


# --- OpenAI-compatible ------------------------------------------------------------------------------

StructuredMode = Literal["grammar", "json_schema", "json_object", "none"]
_MODES: tuple[StructuredMode, ...] = ("grammar", "json_schema", "json_object", "none")
_GENERIC_CHAIN: tuple[StructuredMode, ...] = ("json_schema", "json_object", "none")
_LLAMA_CPP_CHAIN: tuple[StructuredMode, ...] = ("grammar", "json_object", "none")
#: Tokens the chat template adds per message (role markers), and once per request (the reply's header).
_TEMPLATE_TOKENS_PER_MESSAGE = 6
_TEMPLATE_TOKENS_PER_REQUEST = 6
#: The smallest answer budget worth sending: a refusal or a one-task goal in the schema's form.
MIN_ANSWER_TOKENS = 96

_ENV_PREFIX = "OCEANCHAT_LLM_"
_TRUE = {"1", "true", "yes", "on"}
_FALSE = {"0", "false", "no", "off"}


@dataclass(frozen=True)
class OpenAIConfig:
    """Settings of :class:`OpenAIBackend`. ``from_env`` reads ``OCEANCHAT_LLM_BASE_URL``,
    ``OCEANCHAT_LLM_MODEL``, ``OCEANCHAT_LLM_API_KEY`` (falling back to ``OPENAI_BASE_URL``,
    ``OPENAI_MODEL``, ``OPENAI_API_KEY``) and the prompt options ``OCEANCHAT_LLM_CONTEXT_TOKENS``,
    ``OCEANCHAT_LLM_MAX_TOKENS``, ``OCEANCHAT_LLM_EXAMPLES``, ``OCEANCHAT_LLM_SCHEMA_IN_PROMPT``,
    ``OCEANCHAT_LLM_STRUCTURED_OUTPUT``, ``OCEANCHAT_LLM_FALLBACK``, ``OCEANCHAT_LLM_TIMEOUT_S``.

    ``context_tokens``: the server's context size; None: ask the server (``/props``), or learn it from
    its first ``context_length_exceeded`` answer. ``max_examples``: few-shot examples at most (trimmed
    further to fit the context); ``max_tokens``: the answer's budget."""

    base_url: str | None = None
    model: str = "gpt-4o-mini"
    api_key: str | None = None
    timeout_s: float = 60.0
    max_retries: int = 2  # transport retries (connection errors, timeouts, HTTP 429)
    backoff_s: float = 0.5  # first backoff; doubles each retry
    max_reasks: int = 2  # re-asks with the validation error
    fallback: Literal["offline", "error"] = "offline"
    structured_output: Literal["auto", "grammar", "json_schema", "json_object", "none"] = "auto"
    temperature: float = 0.0
    max_tokens: int = 600
    few_shot: bool = True
    schema_in_prompt: bool = True
    context_tokens: int | None = None
    max_examples: int = len(FEW_SHOT_COMMANDS)
    probe_server: bool = True  # ask a local server (base_url set) what it is and how large its context is

    def __post_init__(self) -> None:
        check_range("llm.timeout_s", self.timeout_s, 0.1, 3600.0, "s")
        check_range("llm.max_retries", self.max_retries, 0, 10)
        check_range("llm.max_reasks", self.max_reasks, 0, 10)
        check_range("llm.temperature", self.temperature, 0.0, 2.0)
        check_range("llm.max_tokens", self.max_tokens, 16, 32768)
        check_range("llm.max_examples", self.max_examples, 0, len(FEW_SHOT_COMMANDS))
        if self.context_tokens is not None:
            check_range("llm.context_tokens", self.context_tokens, 128, 10_000_000)
        if self.fallback not in ("offline", "error"):
            raise ConfigError("llm.fallback", f"got {self.fallback!r}; allowed 'offline' or 'error'")
        if self.structured_output not in ("auto", *_MODES):
            raise ConfigError("llm.structured_output", f"got {self.structured_output!r}; allowed auto, "
                                                       "grammar, json_schema, json_object, none")

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None, **overrides: Any) -> OpenAIConfig:
        """Settings from the environment; ``overrides`` that are not None win (the CLI's options)."""
        e = os.environ if env is None else env
        base_url = e.get("OCEANCHAT_LLM_BASE_URL") or e.get("OPENAI_BASE_URL") or None
        kw: dict[str, Any] = {
            "base_url": base_url,
            "model": e.get("OCEANCHAT_LLM_MODEL") or e.get("OPENAI_MODEL") or cls.model,
            "api_key": e.get("OCEANCHAT_LLM_API_KEY") or e.get("OPENAI_API_KEY") or None,
        }
        for name, conv in (("context_tokens", int), ("max_tokens", int), ("max_examples", int),
                           ("timeout_s", float), ("schema_in_prompt", _env_bool),
                           ("structured_output", str), ("fallback", str)):
            var = _ENV_PREFIX + ("EXAMPLES" if name == "max_examples" else name.upper())
            raw = e.get(var)
            if raw is None or raw.strip() == "":
                continue
            try:
                kw[name] = conv(raw.strip())
            except ValueError:
                raise ConfigError(var, f"got {raw!r}; expected {'a whole number' if conv is int else 'a number' if conv is float else 'true or false'}") from None
        kw.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**kw)


def _env_bool(raw: str) -> bool:
    if raw.lower() in _TRUE:
        return True
    if raw.lower() in _FALSE:
        return False
    raise ValueError(raw)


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


_CTX_RE = re.compile(r"(?:maximum context length is|context window of|context size \(?)\s*(\d+)", re.I)


def _status_message(exc: Any) -> str:
    """The server's own error message of an openai.APIStatusError (its JSON body's message)."""
    body = getattr(exc, "body", None)
    if isinstance(body, dict):
        err = body.get("error", body)
        if isinstance(err, dict) and err.get("message"):
            return str(err["message"])
        if isinstance(body.get("message"), str):
            return str(body["message"])
    return str(getattr(exc, "message", "") or exc)


def _is_context_error(exc: Any, message: str) -> bool:
    body = getattr(exc, "body", None)
    code = None
    if isinstance(body, dict):
        err = body.get("error", body)
        code = err.get("code") if isinstance(err, dict) else None
    return code in ("context_length_exceeded", "exceed_context_size_error") or bool(
        re.search(r"context (length|window|size)", message, re.I))


@dataclass
class ServerInfo:
    """What a local server told about itself: ``kind`` (``llama-cpp-python``, ``llama.cpp`` or
    ``unknown``), its context size (None: not told) and how to count tokens (None: estimate)."""

    kind: str = "unknown"
    context_tokens: int | None = None
    count_url: str | None = None  # llama-cpp-python: POST {"input": text} -> {"count": n}
    tokenize_url: str | None = None  # llama.cpp: POST {"content": text} -> {"tokens": [...]}


def _http_json(url: str, payload: dict[str, Any] | None, timeout_s: float, api_key: str | None) -> Any:
    data = None if payload is None else json.dumps(payload).encode()
    req = urllib.request.Request(url, data=data, method="GET" if payload is None else "POST",
                                 headers={"Content-Type": "application/json",
                                          **({"Authorization": f"Bearer {api_key}"} if api_key else {})})
    with urllib.request.urlopen(req, timeout=timeout_s) as r:
        return json.loads(r.read().decode("utf-8"))


def probe_server(base_url: str, timeout_s: float = 3.0, api_key: str | None = None) -> ServerInfo:
    """Ask an OpenAI-compatible server at ``base_url`` (``.../v1``) what it is: llama.cpp's
    ``llama-server`` answers ``GET /props`` (with ``default_generation_settings.n_ctx``);
    llama-cpp-python's server answers ``POST /extras/tokenize/count`` (it does not report its context
    size: that comes from its first ``context_length_exceeded`` answer). Unreachable or neither: unknown."""
    root = re.sub(r"/v1/?$", "", base_url.rstrip("/"))
    info = ServerInfo()
    try:
        props = _http_json(root + "/props", None, timeout_s, api_key)
        if isinstance(props, dict):
            settings = props.get("default_generation_settings") or {}
            n_ctx = settings.get("n_ctx") if isinstance(settings, dict) else None
            info = ServerInfo("llama.cpp", int(n_ctx) if isinstance(n_ctx, int) and n_ctx > 0 else None,
                              tokenize_url=root + "/tokenize")
            return info
    except (OSError, ValueError, urllib.error.URLError):
        pass
    try:
        r = _http_json(root + "/extras/tokenize/count", {"input": "ok"}, timeout_s, api_key)
        if isinstance(r, dict) and isinstance(r.get("count"), int):
            return ServerInfo("llama-cpp-python", None, count_url=root + "/extras/tokenize/count")
    except (OSError, ValueError, urllib.error.URLError):
        pass
    return info


@dataclass(frozen=True)
class PromptPlan:
    """The messages sent and how they were fitted: examples kept, schema text in or out, prompt tokens
    (counted by the server's tokenizer, or estimated at ~3 characters a token) and the answer's budget."""

    messages: list[dict[str, str]]
    examples: int
    schema_in_prompt: bool
    prompt_tokens: int
    max_tokens: int
    counted: bool


class _ContextError(Exception):
    def __init__(self, message: str, context_tokens: int | None) -> None:
        super().__init__(message)
        self.context_tokens = context_tokens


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
        self._server: ServerInfo | None = None
        self._context_tokens: int | None = self.config.context_tokens
        self._token_cache: dict[str, int] = {}
        self.last_plan: PromptPlan | None = None

    @property
    def structured_mode(self) -> str | None:
        """The structured-output mode that last worked (remembered for the next requests)."""
        return self._mode

    @property
    def context_tokens(self) -> int | None:
        """The server's context size as far as known (configured, reported, or learned from an error)."""
        return self._context_tokens

    @property
    def server(self) -> ServerInfo:
        """What the server is (probed once, when ``base_url`` is set and ``probe_server`` is on)."""
        if self._server is None:
            cfg = self.config
            self._server = (probe_server(cfg.base_url, min(cfg.timeout_s, 3.0), cfg.api_key)
                            if cfg.base_url and cfg.probe_server else ServerInfo())
            if self._context_tokens is None and self._server.context_tokens is not None:
                self._context_tokens = self._server.context_tokens
        return self._server

    def _chain(self) -> list[StructuredMode]:
        if self._mode is not None:
            return [self._mode]
        return list(_LLAMA_CPP_CHAIN if self.server.kind != "unknown" else _GENERIC_CHAIN)

    # -- fitting the prompt to the context --
    def _count(self, text: str) -> tuple[int, bool]:
        if text in self._token_cache:
            return self._token_cache[text], True
        srv = self.server
        try:
            if srv.count_url:
                n = int(_http_json(srv.count_url, {"input": text}, self.config.timeout_s, self.config.api_key)["count"])
            elif srv.tokenize_url:
                n = len(_http_json(srv.tokenize_url, {"content": text}, self.config.timeout_s,
                                   self.config.api_key)["tokens"])
            else:
                return len(text) // 3 + 1, False
        except (OSError, ValueError, KeyError, TypeError, urllib.error.URLError):
            return len(text) // 3 + 1, False
        self._token_cache[text] = n
        return n, True

    def _prompt_tokens(self, messages: list[dict[str, str]]) -> tuple[int, bool]:
        total, counted = _TEMPLATE_TOKENS_PER_REQUEST, True
        for m in messages:
            n, ok = self._count(m["content"])
            total += n + _TEMPLATE_TOKENS_PER_MESSAGE
            counted = counted and ok
        return total, counted

    def plan_prompt(self, scene: SceneSummary, command: str) -> PromptPlan:
        """The fullest prompt that leaves room for the answer in the server's context: first the schema
        text goes (decoding enforces the schema anyway when the mode is grammar / json_schema /
        json_object), then the few-shot examples one by one, then the answer's budget shrinks (to no less
        than :data:`MIN_ANSWER_TOKENS`). Raises _ContextError when even that does not fit."""
        cfg = self.config
        _ = self.server  # probe first: a server that reports its context size sets it
        examples = cfg.max_examples if cfg.few_shot else 0
        schema_options = [True, False] if cfg.schema_in_prompt else [False]
        candidates = [(s, k) for s in schema_options for k in ([examples] if s else range(examples, -1, -1))]
        n_ctx = self._context_tokens
        plan: PromptPlan | None = None
        for schema_text, k in candidates:
            msgs = build_messages(scene, command, examples=k, schema_in_prompt=schema_text)
            if n_ctx is None:  # unknown: send the fullest prompt; the server will say if it is too long
                return PromptPlan(msgs, k, schema_text, -1, cfg.max_tokens, False)
            tokens, counted = self._prompt_tokens(msgs)
            plan = PromptPlan(msgs, k, schema_text, tokens, min(cfg.max_tokens, n_ctx - tokens), counted)
            if tokens + cfg.max_tokens <= n_ctx:
                return plan
        assert plan is not None and n_ctx is not None
        if plan.max_tokens >= MIN_ANSWER_TOKENS:
            return plan
        raise _ContextError(f"the prompt needs {plan.prompt_tokens} tokens even without examples and schema "
                            f"text, and the server's context is {n_ctx} tokens: no room for an answer of "
                            f"{MIN_ANSWER_TOKENS} tokens", n_ctx)

    # -- requests --
    def _response_format(self, mode: StructuredMode, scene: SceneSummary) -> dict[str, Any] | None:
        if mode == "json_schema":
            return {"type": "json_schema", "json_schema": {"name": "goal", "schema": goal_schema_for_scene(scene),
                                                           "strict": False}}
        if mode == "json_object":
            return {"type": "json_object", "schema": goal_schema_for_scene(scene)}
        return None

    def _create(self, messages: list[dict[str, str]], mode: StructuredMode, scene: SceneSummary,
                max_tokens: int) -> str:
        kwargs: dict[str, Any] = {
            "model": self.config.model,
            "messages": messages,
            "temperature": self.config.temperature,
            "max_tokens": max_tokens,
        }
        rf = self._response_format(mode, scene)
        if rf is not None:
            kwargs["response_format"] = rf
        if mode == "grammar":
            kwargs["extra_body"] = {"grammar": goal_grammar_for_scene(scene)}
        resp = self.client.chat.completions.create(**kwargs)
        content = resp.choices[0].message.content if resp.choices else None
        return content or ""

    def _complete(self, messages: list[dict[str, str]], attempts: list[Attempt], scene: SceneSummary,
                  max_tokens: int) -> str:
        """One answer, walking down the structured-output chain; transport errors retried with backoff.
        A context-length error is not a mode error: it raises _ContextError (the prompt is refitted)."""
        import openai

        last_error = "no request made"
        for mode in self._chain():
            for retry in range(self.config.max_retries + 1):
                t0 = time.perf_counter()
                try:
                    content = self._create(messages, mode, scene, max_tokens)
                except (openai.APIConnectionError, openai.RateLimitError) as exc:  # includes timeouts
                    last_error = f"{type(exc).__name__}: {exc}"
                    attempts.append(Attempt(mode, False, last_error, time.perf_counter() - t0))
                    if retry < self.config.max_retries:
                        self._sleep(self.config.backoff_s * (2**retry))
                        continue
                    raise _TransportError(last_error) from exc
                except openai.APIStatusError as exc:
                    msg = _status_message(exc)
                    last_error = f"HTTP {exc.status_code} for response_format {mode}: {msg[:300]}"
                    attempts.append(Attempt(mode, False, last_error, time.perf_counter() - t0))
                    if exc.status_code in (400, 413) and _is_context_error(exc, msg):
                        m = _CTX_RE.search(msg)
                        raise _ContextError(f"the prompt does not fit in the server's context (HTTP "
                                            f"{exc.status_code}: {msg[:300]})", int(m.group(1)) if m else None) from exc
                    if exc.status_code in (401, 403, 404):
                        raise _TransportError(last_error) from exc
                    break  # this mode is not supported: try the next one
                attempts.append(Attempt(mode, True, None, time.perf_counter() - t0))
                self._mode = mode
                return content
        raise _TransportError(f"every structured-output mode failed; last error: {last_error}")

    def _ask(self, scene: SceneSummary, command: str, reask: tuple[list[dict[str, str]], int] | None,
             attempts: list[Attempt], errors: list[str]) -> tuple[str, list[dict[str, str]], int]:
        """One answer to a fresh prompt (``reask`` None) or to a re-ask conversation (messages, budget).
        A fresh prompt that the server rejects as too long for a context size it has just told us is
        refitted and sent once more. Returns (answer, messages sent, answer budget)."""
        if reask is not None:
            return self._complete(reask[0], attempts, scene, reask[1]), reask[0], reask[1]
        for refit in (False, True):
            plan = self.plan_prompt(scene, command)
            self.last_plan = plan
            try:
                return self._complete(plan.messages, attempts, scene, plan.max_tokens), plan.messages, plan.max_tokens
            except _ContextError as exc:
                # refit when the server has just told us a size the plan did not use
                learned = exc.context_tokens is not None and (plan.prompt_tokens < 0
                                                              or exc.context_tokens != self._context_tokens)
                if refit or not learned:
                    raise
                errors.append(str(exc))
                self._context_tokens = exc.context_tokens
        raise AssertionError("unreachable")

    def interpret(self, command: str, scene: SceneSummary) -> InterpretResult:
        t0 = time.perf_counter()
        cfg = self.config
        attempts: list[Attempt] = []
        errors: list[str] = []
        asks = valid = 0
        reask: tuple[list[dict[str, str]], int] | None = None
        for _ask in range(cfg.max_reasks + 1):
            try:
                content, messages, max_tokens = self._ask(scene, command, reask, attempts, errors)
            except (_TransportError, _ContextError) as exc:
                errors.append(str(exc))
                break
            asks += 1
            try:
                goal = ground(parse_goal_text(content), scene)
            except ValidationError as exc:
                err = _short_validation(exc)
            except (ValueError, GroundingError) as exc:
                err = str(exc)
            else:
                valid += 1
                return InterpretResult(InterpretStatus.OK, goal, self.name, time.perf_counter() - t0,
                                       tuple(attempts), tuple(errors), "llm", asks, valid)
            errors.append(err)
            reask = ([*messages, {"role": "assistant", "content": content[:4000]}, reask_message(err)], max_tokens)
        if cfg.fallback == "offline":
            fb = self._offline.interpret(command, scene)
            return InterpretResult(InterpretStatus.FALLBACK, fb.goal, self.name, time.perf_counter() - t0,
                                   tuple(attempts), tuple(errors), "offline", asks, valid)
        return InterpretResult(InterpretStatus.FAILED, None, self.name, time.perf_counter() - t0,
                               tuple(attempts), tuple(errors), "none", asks, valid)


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
                                   errors=(f"recorded answer is invalid: {msg}",), backend_used="none")
        return InterpretResult(InterpretStatus.OK, goal, self.name, time.perf_counter() - t0,
                               backend_used=_recorded_layer(rec))


def _recorded_layer(rec: dict[str, Any]) -> BackendUsed:
    """The layer that gave a recorded answer (``backend_used``, else from the backend's name); ``replay``
    when the record does not say."""
    used = rec.get("backend_used")
    if used in ("llm", "offline"):
        return "llm" if used == "llm" else "offline"
    return {"openai": "llm", "offline": "offline"}.get(str(rec.get("backend")), "replay")  # type: ignore[return-value]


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
                   "backend_used": result.backend_used, "status": result.status.value,
                   "goal": result.goal.to_json_dict()}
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
