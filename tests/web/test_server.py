"""The web server over a real WebSocket (uvicorn on a loopback port, the `websockets` client)."""

from __future__ import annotations

import base64
import json
import time
from pathlib import Path
from typing import Any

import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import ClientConnection, connect

from .conftest import LiveServer


class Client:
    """A WebSocket client that keeps every message it received, by type."""

    def __init__(self, url: str, **kw: Any) -> None:
        self._cm = connect(url, max_size=16 * 2**20, **kw)
        self.ws: ClientConnection = self._cm.__enter__()
        self.received: list[dict[str, Any]] = []

    def send(self, obj: Any) -> None:
        self.ws.send(obj if isinstance(obj, str | bytes) else json.dumps(obj))

    def wait_for(self, kind: str, timeout_s: float = 60.0, where: Any = None) -> dict[str, Any]:
        deadline = time.monotonic() + timeout_s
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                seen = sorted({m["type"] for m in self.received})
                raise AssertionError(f"no {kind!r} message within {timeout_s} s (saw {seen})")
            msg = json.loads(self.ws.recv(timeout=left))
            self.received.append(msg)
            if msg["type"] == kind and (where is None or where(msg)):
                return msg

    def of(self, kind: str) -> list[dict[str, Any]]:
        return [m for m in self.received if m["type"] == kind]

    def close(self) -> None:
        self._cm.__exit__(None, None, None)


def test_hello_lists_scenarios_pipelines_and_limits(live_server: LiveServer) -> None:
    c = Client(live_server.ws_url)
    hello = c.wait_for("hello")
    ids = {s["id"] for s in hello["scenarios"]}
    assert {"canyon-v0", "canyon-short-v0", "reef-survey-v0"} <= ids
    assert hello["pipelines"] == ["ltm", "lm", "llm"]
    assert "offline" in hello["backends"] and "replay" not in hello["backends"]
    assert hello["limits"]["max_message_bytes"] > 0
    c.close()


@pytest.mark.parametrize(
    ("frame", "says"),
    [
        ("not json at all", "not JSON"),
        ("[1, 2]", "JSON object"),
        (json.dumps({"type": "launch_missiles"}), "bad 'launch_missiles'"),
        (json.dumps({"type": "start"}), "command"),
        (json.dumps({"type": "start", "command": "go", "seed": -3}), "seed"),
        (json.dumps({"type": "start", "command": "go", "scenario": "../../etc/passwd"}), "scenario"),
        (json.dumps({"type": "start", "command": "go", "scenario": "atlantis-v9"}), "unknown scenario"),
        (json.dumps({"type": "start", "command": "go", "pipeline": "__import__('os')"}), "pipeline"),
        (json.dumps({"type": "confirm", "extra": 1}), "extra"),
        (json.dumps({"type": "answer", "text": "the north one"}), "no question"),
        (json.dumps({"type": "confirm"}), "nothing to confirm"),
        (json.dumps({"type": "stop"}), "nothing is running"),
        (json.dumps({"type": "replay", "run": "no-such-run"}), "no finished run"),
        ("x" * 20_000, "too long"),
    ],
)
def test_a_malformed_message_gets_an_error_and_the_session_lives_on(live_server: LiveServer, frame: str,
                                                                     says: str) -> None:
    c = Client(live_server.ws_url)
    c.wait_for("hello")
    c.send(frame)
    err = c.wait_for("error", timeout_s=20)
    assert says.lower() in err["message"].lower()
    c.send({"type": "ping"})
    c.wait_for("pong", timeout_s=20)
    c.close()


def test_binary_frames_are_refused_politely(live_server: LiveServer) -> None:
    c = Client(live_server.ws_url)
    c.wait_for("hello")
    c.send(b"\x00\x01binary")
    assert "binary" in c.wait_for("error")["message"]
    c.send({"type": "ping"})
    c.wait_for("pong")
    c.close()


def test_a_flood_of_messages_is_rate_limited(live_server: LiveServer) -> None:
    c = Client(live_server.ws_url)
    c.wait_for("hello")
    for _ in range(120):
        c.send({"type": "ping"})
    err = c.wait_for("error", timeout_s=20, where=lambda m: "too many" in m["message"])
    assert "dropped" in err["message"]
    c.close()


def test_a_page_from_another_origin_cannot_open_the_websocket(live_server: LiveServer) -> None:
    with pytest.raises(InvalidStatus) as info:
        connect(live_server.ws_url, origin="http://evil.example")  # type: ignore[arg-type]
    assert info.value.response.status_code == 403
    ok = Client(live_server.ws_url, origin=live_server.url)  # the page's own origin is fine
    ok.wait_for("hello")
    ok.close()


def test_the_page_and_its_api_are_served(live_server: LiveServer) -> None:
    import urllib.request

    with urllib.request.urlopen(live_server.url + "/") as r:
        html = r.read().decode()
    assert "/static/dist/app.js" in html
    with urllib.request.urlopen(live_server.url + "/api/scenarios") as r:
        assert any(s["id"] == "canyon-v0" for s in json.load(r))


def test_an_ambiguous_command_asks_and_the_answer_resolves_it(live_server: LiveServer) -> None:
    c = Client(live_server.ws_url)
    c.wait_for("hello")
    c.send({"type": "start", "command": "go to the reef", "scenario": "reef-survey-v0"})
    world = c.wait_for("world")
    assert world["scenario"] == "reef-survey-v0" and len(world["landmarks"]) == 5
    q = c.wait_for("question")
    assert "reef-north" in q["question"] and "reef-east" in q["question"]
    c.send({"type": "answer", "text": "the northern one"})
    it = c.wait_for("interpretation")
    assert it["goal"]["tasks"] == [{"action": "go_to_landmark", "landmark_id": "reef-north"}]
    assert "reef-north" in it["summary"] and it["tasks"]
    assert it["backend"] == "offline" and it["backend_used"] == "offline" and it["fallback_reason"] is None
    c.send({"type": "cancel"})
    c.wait_for("mission", where=lambda m: m["state"] == "cancelled")
    c.send({"type": "confirm"})  # nothing left to confirm: the cancel dropped it
    assert "nothing to confirm" in c.wait_for("error")["message"]
    assert not list(live_server.runs_dir.glob("*"))  # nothing flew, nothing was written
    c.close()


def test_a_refusal_is_explained(live_server: LiveServer) -> None:
    c = Client(live_server.ws_url)
    c.wait_for("hello")
    c.send({"type": "start", "command": "dive to 5000 m", "scenario": "reef-survey-v0"})
    assert "depth rating" in c.wait_for("refusal")["reason"]
    c.close()


@pytest.mark.slow
def test_a_confirmed_mission_streams_steady_telemetry_and_ends_with_its_outcome(live_server: LiveServer) -> None:
    c = Client(live_server.ws_url)
    c.wait_for("hello")
    c.send({"type": "start", "command": "navigate through the canyon", "scenario": "canyon-short-v0", "seed": 0,
            "pipeline": "ltm", "speed": 0})
    world = c.wait_for("world")
    nx, ny = world["shape"]
    assert len(world["depth_m"]) == nx * ny and world["exit_ne_m"] is not None
    it = c.wait_for("interpretation")
    assert it["goal"]["tasks"][0]["action"] == "transit_canyon"
    assert any("turn left" in t for t in it["tasks"])
    c.send({"type": "confirm"})
    started = c.wait_for("mission", where=lambda m: m["state"] == "running")
    t0 = time.monotonic()
    outcome = c.wait_for("outcome", timeout_s=600)
    elapsed = time.monotonic() - t0
    s = outcome["summary"]
    assert s["outcome"] == "success" and s["collisions"] == 0, s
    tel = c.of("telemetry")
    assert tel, "no telemetry"
    # steady rate whatever the simulation speed: never more than telemetry_hz (10) a second
    assert len(tel) <= 10 * elapsed + 3
    assert tel[-1]["time_s"] > tel[0]["time_s"]
    assert any(t["beams"] for t in tel) and any("planned_path_ne_m" in t for t in tel)
    trail = [p for t in tel for p in t["trail_ne_m"]]
    assert len(trail) > 10
    tasks = c.of("tasks")
    statuses = {i["status"] for m in tasks for i in m["items"]}
    assert {"done", "active", "pending"} <= statuses
    assert any(e["name"] == "task" or e["kind"] == "plan" for e in c.of("event"))
    cam = c.of("camera")
    assert cam and base64.b64decode(cam[0]["rgb_png_b64"])[:8] == b"\x89PNG\r\n\x1a\n"
    belief = c.of("belief")[-1]
    states = base64.b64decode(belief["states_b64"])
    assert len(states) == belief["shape"][0] * belief["shape"][1] and belief["known_fraction"] > 0
    run = live_server.runs_dir / started["run"]
    assert json.loads((run / "summary.json").read_text())["outcome"] == "success"
    assert (run / "events.jsonl").stat().st_size > 0 and (run / "trajectory.jsonl").stat().st_size > 0
    c.wait_for("mission", where=lambda m: m["state"] == "finished")

    # the finished run can be replayed from its folder
    c.send({"type": "replay", "run": run.name})
    c.send({"type": "speed", "speed": 2000})
    c.wait_for("mission", where=lambda m: m["replay"] and m["state"] == "running")
    replayed = c.wait_for("outcome", timeout_s=120)["summary"]
    assert replayed["replayed"] and replayed["outcome"] == "success"
    c.close()


@pytest.mark.slow
def test_stop_aborts_a_running_mission_and_sessions_are_independent(live_server: LiveServer) -> None:
    a = Client(live_server.ws_url)
    b = Client(live_server.ws_url)
    a.wait_for("hello")
    b.wait_for("hello")
    a.send({"type": "start", "command": "navigate through the canyon", "scenario": "canyon-v0", "speed": 5})
    b.send({"type": "start", "command": "go to the wreck", "scenario": "reef-survey-v0", "speed": 5})
    assert a.wait_for("world")["scenario"] == "canyon-v0"
    assert b.wait_for("world")["scenario"] == "reef-survey-v0"
    a.wait_for("interpretation")
    b.wait_for("interpretation")
    a.send({"type": "confirm"})
    b.send({"type": "confirm"})
    a.wait_for("telemetry", where=lambda m: m["time_s"] > 1.0, timeout_s=120)
    b.wait_for("telemetry", where=lambda m: m["time_s"] > 1.0, timeout_s=120)
    a.send({"type": "stop"})
    s = a.wait_for("outcome", timeout_s=60)["summary"]
    assert s["outcome"] == "aborted" and "operator" in s["reason"]
    # b flies on
    t_before = b.wait_for("telemetry")["time_s"]
    b.wait_for("telemetry", where=lambda m: m["time_s"] > t_before + 1.0, timeout_s=120)
    b.send({"type": "stop"})
    assert b.wait_for("outcome", timeout_s=60)["summary"]["outcome"] == "aborted"
    a.close()
    b.close()


def test_closing_the_page_mid_mission_keeps_the_run_folder(tmp_path: Path) -> None:
    with LiveServer(tmp_path / "runs") as srv:
        c = Client(srv.ws_url)
        c.wait_for("hello")
        c.send({"type": "start", "command": "navigate through the canyon", "scenario": "canyon-short-v0",
                "speed": 2})
        c.wait_for("interpretation")
        c.send({"type": "confirm"})
        run = c.wait_for("mission", where=lambda m: m["state"] == "running")["run"]
        c.wait_for("telemetry", where=lambda m: m["time_s"] > 0.5, timeout_s=120)
        c.close()
        summary = srv.runs_dir / run / "summary.json"
        deadline = time.monotonic() + 60
        while not summary.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert json.loads(summary.read_text())["outcome"] == "aborted"
