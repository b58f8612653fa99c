"""The OpenAI backend against a real local HTTP server speaking the chat-completions protocol, with
scripted answers (the real-LLM test is test_llm_server.py), and the record / replay backends."""

from __future__ import annotations

import json
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from oceanchat.language.backends import (
    InterpretStatus,
    OpenAIBackend,
    OpenAIConfig,
    RecordingBackend,
    ReplayBackend,
    interpret,
    parse_goal_text,
)
from oceanchat.language.goal import GoalKind

CANYON = json.dumps({"kind": "goal", "end_state": {"kind": "canyon_exit", "region_id": "canyon"},
                     "tasks": [{"action": "transit_canyon", "region_id": "canyon"}],
                     "available_actions": ["perception", "turn_left", "turn_right", "move_forward", "check"]})
BAD_ID = json.dumps({"kind": "goal", "end_state": {"kind": "landmark", "landmark_id": "atlantis"},
                     "tasks": [{"action": "go_to_landmark", "landmark_id": "atlantis"}]})


class ScriptedServer:
    """Answers POST /v1/chat/completions from a script: each entry is (status, content) or a callable."""

    def __init__(self) -> None:
        self.script: list[tuple[int, str]] = []
        self.requests: list[dict] = []
        self.reject_json_schema = False
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: object) -> None:
                pass

            def do_POST(self) -> None:
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                if not self.path.endswith("/chat/completions"):  # not a llama.cpp server: no /extras/...
                    self.send_error(404)
                    return
                outer.requests.append(body)
                rf = body.get("response_format") or {}
                if outer.reject_json_schema and rf.get("type") == "json_schema":
                    status, content = 500, ""
                else:
                    status, content = outer.script.pop(0) if outer.script else (200, "{}")
                payload = ({"id": "x", "object": "chat.completion", "created": 0, "model": body["model"],
                            "choices": [{"index": 0, "finish_reason": "stop",
                                         "message": {"role": "assistant", "content": content}}]}
                           if status == 200 else json.loads(content) if content else
                           {"error": {"message": "scripted failure"}})
                data = json.dumps(payload).encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)


@pytest.fixture()
def server() -> Iterator[ScriptedServer]:
    s = ScriptedServer()
    s.thread.start()
    yield s
    s.httpd.shutdown()
    s.httpd.server_close()


def backend(server: ScriptedServer, **kw) -> OpenAIBackend:
    cfg = OpenAIConfig(base_url=server.url, model="scripted", api_key="k", timeout_s=5, **kw)
    return OpenAIBackend(cfg, sleep=lambda s: None)


def test_request_shape_and_json_schema_mode(server, scene) -> None:
    server.script = [(200, CANYON)]
    res = backend(server).interpret("navigate through the canyon", scene)
    assert res.status is InterpretStatus.OK and res.goal is not None and res.goal.end_state.kind == "canyon_exit"
    req = server.requests[0]
    assert req["model"] == "scripted" and req["temperature"] == 0.0
    assert req["messages"][0]["role"] == "system" and "canyon" in req["messages"][0]["content"]
    assert req["messages"][-1] == {"role": "user", "content": "navigate through the canyon"}
    assert req["response_format"]["type"] == "json_schema"
    assert req["response_format"]["json_schema"]["schema"]["title"] == "Goal"


def test_http_500_on_json_schema_falls_back_to_json_object(server, scene) -> None:
    server.reject_json_schema = True
    server.script = [(200, CANYON), (200, CANYON)]
    be = backend(server)
    res = be.interpret("navigate through the canyon", scene)
    assert res.status is InterpretStatus.OK
    kinds = [r.get("response_format", {}).get("type") for r in server.requests]
    assert kinds == ["json_schema", "json_object"]
    assert "schema" in server.requests[1]["response_format"]
    assert be.structured_mode == "json_object"
    be.interpret("navigate through the canyon", scene)  # remembered: no json_schema try again
    assert server.requests[-1]["response_format"]["type"] == "json_object"


def test_reask_with_the_validation_error(server, scene) -> None:
    server.script = [(200, "not json at all"), (200, BAD_ID), (200, "```json\n" + CANYON + "\n```")]
    res = backend(server).interpret("navigate through the canyon", scene)
    assert res.status is InterpretStatus.OK
    assert len(res.errors) == 2 and "atlantis" in res.errors[1]
    last = server.requests[-1]["messages"]
    assert last[-1]["role"] == "user" and "atlantis" in last[-1]["content"]
    assert last[-2]["role"] == "assistant"


def test_fallback_to_offline_or_clear_failure(server, scene) -> None:
    server.script = [(200, BAD_ID)] * 3
    res = backend(server).interpret("navigate through the canyon", scene)
    assert res.status is InterpretStatus.FALLBACK and res.goal is not None and res.goal.end_state.kind == "canyon_exit"
    assert len(server.requests) == 3  # one ask + two re-asks
    server.script = [(200, BAD_ID)] * 3
    res = backend(server, fallback="error").interpret("navigate through the canyon", scene)
    assert res.status is InterpretStatus.FAILED and res.goal is None


def test_transport_errors_retry_then_fallback(scene) -> None:
    cfg = OpenAIConfig(base_url="http://127.0.0.1:9/v1", api_key="k", timeout_s=1, max_retries=2, backoff_s=0.01)
    sleeps: list[float] = []
    res = OpenAIBackend(cfg, sleep=sleeps.append).interpret("turn left", scene)
    assert res.status is InterpretStatus.FALLBACK
    assert sleeps == [0.01, 0.02]  # exponential backoff


def test_out_of_envelope_llm_answer_becomes_refusal(server, scene) -> None:
    server.script = [(200, json.dumps({"kind": "goal", "end_state": {"kind": "after_tasks"},
                                       "tasks": [{"action": "change_depth", "depth_m": 500}]}))]
    res = backend(server).interpret("dive to 500 m", scene)
    assert res.status is InterpretStatus.OK and res.goal.kind is GoalKind.REFUSAL


def test_llm_output_is_data_never_code() -> None:
    with pytest.raises(ValueError):
        parse_goal_text("__import__('os').system('echo hacked')")


def test_record_then_replay(tmp_path, scene) -> None:
    path = tmp_path / "rec.jsonl"
    rec = RecordingBackend(inner=__import__("oceanchat.language.backends", fromlist=["x"]).OfflineBackend(), path=path)
    first = interpret("turn left twice and look", scene, rec)
    replay = ReplayBackend(path)
    assert len(replay) == 1
    again = interpret("Turn left twice and  look", scene, replay)
    assert again.goal == first.goal
    assert again.backend_used == first.backend_used == "offline"  # the layer that gave the recorded answer
    with pytest.raises(Exception, match="no recorded answer"):
        interpret("something else", scene, replay)


CONTEXT_400 = json.dumps({"error": {"message": "This model's maximum context length is 2048 tokens. However, you "
                                               "requested 4798 tokens (4198 in the messages, 600 in the completion).",
                                    "type": "invalid_request_error", "param": "messages",
                                    "code": "context_length_exceeded"}})


def test_context_length_400_is_learned_and_the_prompt_refitted(server, scene) -> None:
    """An HTTP 400 context_length_exceeded is not an unsupported structured-output mode: the backend takes
    the size from it, drops schema text and examples to fit, asks again in the same mode, and keeps the
    reason. (The real llama-cpp-python server is exercised in test_llm_server.py where it is installed.)"""
    server.script = [(400, CONTEXT_400), (200, CANYON)]
    be = backend(server)
    res = be.interpret("navigate through the canyon", scene)
    assert res.status is InterpretStatus.OK and res.backend_used == "llm"
    assert "context" in res.errors[0] and "2048" in res.errors[0] and "HTTP 400" in res.errors[0]
    assert be.context_tokens == 2048 and be.structured_mode == "json_schema"
    first, second = server.requests
    assert first["response_format"]["type"] == second["response_format"]["type"] == "json_schema"
    assert len(json.dumps(second["messages"])) < len(json.dumps(first["messages"]))
    plan = be.last_plan
    assert plan is not None and plan.prompt_tokens + plan.max_tokens <= 2048 and not plan.counted


def test_context_too_small_for_any_prompt_falls_back_with_the_reason(server, scene) -> None:
    server.script = [(400, CONTEXT_400.replace("2048", "300"))]
    res = backend(server).interpret("turn left", scene)
    assert res.status is InterpretStatus.FALLBACK and res.backend_used == "offline"
    assert "300 tokens" in (res.fallback_reason or "") and "no room for an answer" in (res.fallback_reason or "")


def test_other_http_errors_keep_the_servers_message(server, scene) -> None:
    server.script = [(400, json.dumps({"error": {"message": "grammar: unknown rule 'x'"}})), (200, CANYON)]
    res = backend(server).interpret("navigate through the canyon", scene)
    assert res.status is InterpretStatus.OK
    assert res.attempts[0].mode == "json_schema" and "unknown rule" in (res.attempts[0].error or "")
    assert res.attempts[1].mode == "json_object" and res.attempts[1].ok
