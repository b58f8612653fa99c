"""Security and robustness of the web server against a real uvicorn on 127.0.0.1: the Host check that
defeats DNS rebinding (HTTP and WebSocket alike), frames that used to kill their session, and run
folders that used to kill a replay."""

from __future__ import annotations

import json
import logging
import os
import socket
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from .conftest import LiveServer
from .test_server import Client


def http_get(port: int, path: str, host: str | None) -> tuple[int, str]:
    """A raw HTTP/1.1 GET to 127.0.0.1:port with exactly the Host header given (None: no Host)."""
    head = f"GET {path} HTTP/1.1\r\n" + (f"Host: {host}\r\n" if host is not None else "") + "Connection: close\r\n\r\n"
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(head.encode("latin-1"))
        data = b""
        while chunk := s.recv(65536):
            data += chunk
    status_line, _, rest = data.partition(b"\r\n")
    body = rest.partition(b"\r\n\r\n")[2]
    return int(status_line.split()[1]), body.decode("utf-8", "replace")


def ws_via_loopback(port: int, host: str, origin: str | None) -> Any:
    """A WebSocket handshake sent to 127.0.0.1:port but naming ``host`` (as a browser does after a DNS
    rebinding: the name resolves to 127.0.0.1, the Host header keeps the name)."""
    sock = socket.create_connection(("127.0.0.1", port), timeout=10)
    return connect(f"ws://{host}/ws", sock=sock, origin=origin, open_timeout=10)  # type: ignore[arg-type]


@pytest.fixture
def server(tmp_path: Path) -> Iterator[LiveServer]:
    with LiveServer(tmp_path / "runs", allowed_hosts=("127.0.0.1", "localhost", "::1", "oceanchat.test")) as srv:
        yield srv


# ------------------------------------------------------------------------ DNS rebinding: the Host check
@pytest.mark.parametrize("host", ["evil.example:8790", "evil.example", "127.0.0.1.evil.example", "",
                                  "127.0.0.1:80:80", "::1"])
def test_http_naming_another_host_is_refused(server: LiveServer, host: str) -> None:
    status, body = http_get(server.port, "/api/runs", host)
    assert status == 400
    assert "host not allowed" in body and "--allowed-host" in body


def test_http_without_a_host_is_refused(server: LiveServer) -> None:
    assert http_get(server.port, "/api/runs", None)[0] == 400  # (HTTP/1.1 requires one: h11 says so first)


@pytest.mark.parametrize("host", ["127.0.0.1", "localhost", "LOCALHOST.", "[::1]", "oceanchat.test"])
def test_http_naming_an_allowed_host_is_served(server: LiveServer, host: str) -> None:
    status, body = http_get(server.port, "/api/runs", f"{host}:{server.port}")
    assert status == 200 and json.loads(body) == []


def test_the_page_itself_is_behind_the_host_check(server: LiveServer) -> None:
    assert http_get(server.port, "/", "evil.example:8790")[0] == 400
    assert http_get(server.port, "/static/index.html", "evil.example:8790")[0] == 400
    assert http_get(server.port, "/", f"127.0.0.1:{server.port}")[0] == 200


def test_a_rebound_page_cannot_open_the_websocket(server: LiveServer) -> None:
    # the attack of the report: Origin equal to Host, both the attacker's name
    with pytest.raises(InvalidStatus) as info:
        ws_via_loopback(server.port, "evil.example:8790", "http://evil.example:8790")
    assert info.value.response.status_code == 403
    with pytest.raises(InvalidStatus) as info:  # and without an Origin (not a browser)
        ws_via_loopback(server.port, "evil.example:8790", None)
    assert info.value.response.status_code == 403


def test_an_allowed_host_name_opens_the_websocket(server: LiveServer) -> None:
    with ws_via_loopback(server.port, f"oceanchat.test:{server.port}", f"http://oceanchat.test:{server.port}") as ws:
        assert json.loads(ws.recv(timeout=20))["type"] == "hello"
    with ws_via_loopback(server.port, f"localhost:{server.port}", f"http://localhost:{server.port}") as ws:
        assert json.loads(ws.recv(timeout=20))["type"] == "hello"


def test_allowed_hosts_for_a_bound_address() -> None:
    from oceanchat.core.errors import ConfigError
    from oceanchat.web.app import ServerConfig, allowed_hosts_for, host_of

    assert allowed_hosts_for("127.0.0.1") == ("127.0.0.1", "localhost", "::1")
    assert allowed_hosts_for("0.0.0.0") == ("127.0.0.1", "localhost", "::1")  # a wildcard names nobody
    assert allowed_hosts_for("192.168.1.20", ["Lab.Example"]) == ("127.0.0.1", "localhost", "::1",
                                                                  "192.168.1.20", "lab.example")
    assert host_of("[::1]:8000") == "::1" and host_of("Example.ORG:80") == "example.org"
    assert host_of("a:b") is None and host_of("::1") is None and host_of("") is None
    with pytest.raises(ConfigError, match="--allowed-host"):
        ServerConfig(allowed_hosts=("bad host!",))


# ------------------------------------------------------------------------ frames that killed a session
class _Records(logging.Handler):
    def __init__(self) -> None:
        super().__init__(logging.DEBUG)
        self.records: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record)


def test_deep_or_huge_frames_get_an_error_and_the_session_lives_on(server: LiveServer) -> None:
    logs = _Records()
    watched = [logging.getLogger(n) for n in ("uvicorn.error", "oceanchat.web", "")]
    for lg in watched:
        lg.addHandler(logs)
    try:
        c = Client(server.ws_url)
        c.wait_for("hello")
        for frame in ("[" * 1000,                                          # 2 KB of nesting
                      "9" * 5000,                                          # a 5,000-digit number
                      '{"type": "start", "command": "go", "seed": ' + "9" * 5000 + "}",
                      '{"type": "start", "command": ' + "[" * 500 + "]" * 500 + "}"):
            c.send(frame)
            assert "not JSON" in c.wait_for("error", timeout_s=20)["message"]
        c.send({"type": "ping"})
        c.wait_for("pong", timeout_s=20)
        c.close()
    finally:
        for lg in watched:
            lg.removeHandler(logs)
    assert not [r for r in logs.records if r.exc_info], [r.getMessage() for r in logs.records]


# ------------------------------------------------------------------------ run folders a replay trips on
def _run(runs: Path, name: str, summary: Any, traj: list[Any] | str, events: list[Any] | None = None) -> Path:
    d = runs / name
    d.mkdir(parents=True)
    (d / "summary.json").write_text(json.dumps(summary))
    text = traj if isinstance(traj, str) else "".join(json.dumps(r) + "\n" for r in traj)
    (d / "trajectory.jsonl").write_text(text)
    (d / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events or []))
    return d


GOOD_SUMMARY = {"scenario": "canyon-short-v0", "seed": 0, "outcome": "success"}
GOOD_RECORD = {"time_s": 0.0, "position_ned_m": [0, 0, 10], "nav_position_ned_m": [0, 0, 10], "task": "t"}


@pytest.mark.parametrize(
    ("summary", "traj", "events", "says"),
    [
        ([], [GOOD_RECORD], [], "summary.json must hold a JSON object"),
        ({"seed": 0}, [GOOD_RECORD], [], "summary.json: scenario"),
        ({"scenario": "../../etc/x.toml", "seed": 0}, [GOOD_RECORD], [], "summary.json: scenario"),
        ({"scenario": "atlantis-v9", "seed": 0}, [GOOD_RECORD], [], "not registered"),
        ({"scenario": "canyon-short-v0", "seed": "zero"}, [GOOD_RECORD], [], "summary.json: seed"),
        (GOOD_SUMMARY, [GOOD_RECORD | {"time_s": [1, 2]}], [], "trajectory.jsonl line 1: time_s"),
        (GOOD_SUMMARY, [GOOD_RECORD, GOOD_RECORD | {"nav_position_ned_m": None}], [],
         "trajectory.jsonl line 2: nav_position_ned_m"),
        (GOOD_SUMMARY, [GOOD_RECORD | {"position_ned_m": [1, 2]}], [], "position_ned_m must be three numbers"),
        (GOOD_SUMMARY, [GOOD_RECORD | {"nav_yaw_rad": "north"}], [], "nav_yaw_rad must be a number"),
        (GOOD_SUMMARY, [[1, 2, 3]], [], "must be a JSON object"),
        (GOOD_SUMMARY, '{"time_s": 0.0, "posi', [], "no records"),  # only a torn line
        (GOOD_SUMMARY, "", [], "no finished run"),  # an empty trajectory is no run
        (GOOD_SUMMARY, [GOOD_RECORD], [{"time_s": "soon", "kind": "x"}], "events.jsonl line 1: time_s"),
    ],
)
def test_a_malformed_run_folder_is_an_error_naming_file_and_field(server: LiveServer, summary: Any,
                                                                   traj: list[Any] | str, events: list[Any],
                                                                   says: str) -> None:
    run = _run(server.runs_dir, "20260101T000000Z-bad", summary, traj, events)
    c = Client(server.ws_url)
    c.wait_for("hello")
    c.send({"type": "replay", "run": run.name})
    err = c.wait_for("error", timeout_s=30)
    assert says in err["message"] and run.name in err["message"], err
    if says != "no finished run":  # (refused before any replay started)
        assert c.wait_for("mission", timeout_s=30, where=lambda m: m["state"] == "finished")["replay"]
    assert not c.of("world")  # nothing was replayed
    c.send({"type": "ping"})
    c.wait_for("pong", timeout_s=20)
    c.close()


@pytest.mark.parametrize("broken", ["summary.json", "trajectory.jsonl", "events.jsonl"])
def test_a_run_file_that_is_not_utf8_is_named(server: LiveServer, broken: str) -> None:
    run = _run(server.runs_dir, "20260101T000000Z-latin1", GOOD_SUMMARY, [GOOD_RECORD])
    (run / broken).write_bytes(b"\xff\xfe{}\n")
    c = Client(server.ws_url)
    c.wait_for("hello")
    c.send({"type": "replay", "run": run.name})
    assert f"{broken} is not UTF-8 text" in c.wait_for("error", timeout_s=30)["message"]
    c.send({"type": "ping"})
    c.wait_for("pong", timeout_s=20)
    c.close()


def test_the_runs_list_holds_only_what_can_be_replayed(server: LiveServer, tmp_path: Path) -> None:
    runs = server.runs_dir
    _run(runs, "20260101T000003Z-good", GOOD_SUMMARY, [GOOD_RECORD])
    _run(runs, "20260101T000002Z-empty-summary", [], [GOOD_RECORD])
    _run(runs, "20260101T000001Z-unknown-scenario", {"scenario": "atlantis-v9", "seed": 0}, [GOOD_RECORD])
    outside = _run(tmp_path / "elsewhere", "20260101T000009Z-outside", GOOD_SUMMARY, [GOOD_RECORD])
    os.symlink(outside, runs / outside.name)  # a symlinked run: replay refuses it, so the list must not show it
    inner = _run(runs, "20260101T000008Z-linked-file", GOOD_SUMMARY, [GOOD_RECORD])
    (inner / "summary.json").unlink()
    os.symlink(outside / "summary.json", inner / "summary.json")
    status, body = http_get(server.port, "/api/runs", f"127.0.0.1:{server.port}")
    assert status == 200 and json.loads(body) == ["20260101T000003Z-good"]
    c = Client(server.ws_url)
    assert c.wait_for("hello")["runs"] == ["20260101T000003Z-good"]
    for name in (outside.name, inner.name):
        c.send({"type": "replay", "run": name})
        assert "no finished run" in c.wait_for("error", timeout_s=20)["message"]
    c.close()


def test_a_good_run_folder_still_replays(server: LiveServer) -> None:
    traj = [GOOD_RECORD | {"time_s": float(t), "position_ned_m": [float(t), 0.0, 10.0]} for t in range(5)]
    run = _run(server.runs_dir, "20260101T000000Z-good", GOOD_SUMMARY, traj,
               [{"time_s": 1.0, "category": "plan", "kind": "goal"}])
    c = Client(server.ws_url)
    c.wait_for("hello")
    c.send({"type": "speed", "speed": 1000})
    c.send({"type": "replay", "run": run.name})
    summary = c.wait_for("outcome", timeout_s=60)["summary"]
    assert summary["replayed"] and summary["outcome"] == "success"
    assert not c.of("error")
    t0 = time.monotonic()
    c.wait_for("mission", timeout_s=30, where=lambda m: m["state"] == "finished")
    assert time.monotonic() - t0 < 30
    c.close()
