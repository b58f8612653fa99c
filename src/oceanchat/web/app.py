"""The FastAPI application behind ``oceanchat serve``: the page, its bundle, and one WebSocket per
browser session (:class:`~oceanchat.web.session.WebSession`, each with its own simulation).

Security: binds to 127.0.0.1 unless told otherwise; every HTTP request and WebSocket handshake must
name one of ``allowed_hosts`` in its Host header (the loopback names by default, plus the bound address
and any ``--allowed-host``), which defeats DNS rebinding (a page from evil.example whose name now points
at 127.0.0.1 still sends ``Host: evil.example``); the WebSocket accepts only pages served from this
server (Origin must match the Host, or be listed in ``allowed_origins``; clients that send no Origin,
i.e. not browsers, are let in); every message is size- and rate-limited and validated against
:mod:`oceanchat.web.protocol`; nothing in a message is executed; at most ``max_sessions`` at once.
"""

from __future__ import annotations

import asyncio
import contextlib
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from fastapi import FastAPI, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles

from oceanchat.core.errors import ConfigError, check_range

STATIC_DIR = Path(__file__).parent / "static"
BUNDLE = STATIC_DIR / "dist" / "app.js"
LOOPBACK_HOSTS: tuple[str, ...] = ("127.0.0.1", "localhost", "::1")
WILDCARD_BINDS = ("0.0.0.0", "::", "")


@dataclass(frozen=True)
class ServerConfig:
    """``runs_dir``: where missions write their run folders (and replays are read from);
    ``telemetry_hz``: the steady telemetry rate; ``max_sessions``: concurrent WebSocket sessions;
    ``allowed_hosts``: the host names a request's Host header may name (case-insensitive, port ignored);
    ``allowed_origins``: page origins let open the WebSocket besides the server's own."""

    runs_dir: Path = Path("runs")
    telemetry_hz: float = 10.0
    max_sessions: int = 8
    allowed_origins: tuple[str, ...] = field(default_factory=tuple)
    allowed_hosts: tuple[str, ...] = LOOPBACK_HOSTS

    def __post_init__(self) -> None:
        check_range("telemetry_hz", self.telemetry_hz, 0.5, 60.0, "Hz")
        check_range("max_sessions", self.max_sessions, 1, 256)
        for h in self.allowed_hosts:
            if normalise_host(h) is None:
                raise ConfigError("--allowed-host", f"{h!r} is not a host name or address: give e.g. "
                                                    "myhost.example or 192.168.1.20")


def check_bundle() -> None:
    """Raise a clear error when the page's JavaScript bundle has not been built."""
    if not BUNDLE.is_file():
        raise ConfigError(
            "web bundle", f"{BUNDLE} is missing: build it with `bin/build-web` (needs Node.js and npm), "
            "or run through `bin/oceanchat serve`, which builds it"
        )


_HOST_RE = re.compile(r"[a-z0-9_]([a-z0-9_.-]*[a-z0-9_])?|[0-9a-f:.]+")


def normalise_host(name: str) -> str | None:
    """A host name as compared: lower case, without a trailing dot or IPv6 brackets; None if it is not a
    plausible host name or address."""
    h = name.strip().lower().rstrip(".")
    if h.startswith("[") and h.endswith("]"):
        h = h[1:-1]
    return h if h and len(h) <= 253 and _HOST_RE.fullmatch(h) else None


def host_of(header: str | None) -> str | None:
    """The host name of a Host header (``example.org:8000`` -> ``example.org``, ``[::1]:8000`` ->
    ``::1``); None when missing or malformed."""
    if not header:
        return None
    h = header.strip()
    if h.startswith("["):
        end = h.find("]")
        name, rest = (h[: end + 1], h[end + 1:]) if end > 0 else ("", "")
    elif h.count(":") == 1:
        name, rest = h.split(":")[0], h[h.index(":"):]
    elif ":" in h:
        return None  # an IPv6 address must be bracketed in a Host header
    else:
        name, rest = h, ""
    if rest and not re.fullmatch(r":[0-9]{1,5}", rest):
        return None
    return normalise_host(name)


def allowed_hosts_for(bind_host: str, extra: tuple[str, ...] | list[str] = ()) -> tuple[str, ...]:
    """The Host names a server bound to ``bind_host`` answers: the loopback names, the bound address
    itself (unless it is a wildcard such as 0.0.0.0) and ``extra``."""
    names = list(LOOPBACK_HOSTS)
    if bind_host not in WILDCARD_BINDS:
        names.append(bind_host)
    names.extend(extra)
    return tuple(dict.fromkeys(n for n in (normalise_host(x) or x for x in names)))


class HostCheck:
    """ASGI middleware: a request (HTTP or WebSocket) whose Host header names none of ``allowed`` gets
    400 (HTTP) or a refused handshake (WebSocket: closed before accept, HTTP 403) and never reaches the
    app."""

    def __init__(self, app: Any, allowed: tuple[str, ...]) -> None:
        self.app = app
        self.allowed = frozenset(n for n in (normalise_host(x) for x in allowed) if n)
        shown = ", ".join(f"[{n}]" if ":" in n else n for n in sorted(self.allowed))
        self.message = (f"host not allowed: this server answers to {shown} (start it with --allowed-host NAME "
                        "to add the name clients use)")

    async def __call__(self, scope: dict[str, Any], receive: Any, send: Any) -> None:
        if scope["type"] in ("http", "websocket"):
            raw = [v for k, v in scope.get("headers", []) if k == b"host"]
            name = host_of(raw[0].decode("latin-1")) if len(raw) == 1 else None
            if name is None or name not in self.allowed:
                if scope["type"] == "http":
                    body = self.message.encode()
                    await send({"type": "http.response.start", "status": 400,
                                "headers": [(b"content-type", b"text/plain; charset=utf-8"),
                                            (b"content-length", str(len(body)).encode())]})
                    await send({"type": "http.response.body", "body": body})
                else:
                    await send({"type": "websocket.close", "code": 1008, "reason": "host not allowed"})
                return
        await self.app(scope, receive, send)


def _origin_ok(origin: str | None, host: str | None, allowed: tuple[str, ...]) -> bool:
    if origin is None:
        return True  # not a browser (browsers always send Origin on a WebSocket handshake)
    if origin in allowed:
        return True
    parts = urlsplit(origin)
    return bool(host) and parts.scheme in ("http", "https") and parts.netloc == host


def _scenario_list() -> list[dict[str, Any]]:
    from oceanchat.world.scenario import list_scenarios

    out = []
    for spec in list_scenarios():
        out.append({"id": spec.id, "title": spec.description or spec.id, "kind": spec.world.kind})
    return out


def create_app(config: ServerConfig | None = None) -> FastAPI:
    """The ASGI app (FastAPI, every request through :class:`HostCheck`). (FastAPI reads the endpoints'
    annotations, hence its module-level import.)"""
    from oceanchat.web.session import WebSession, list_runs

    cfg = config or ServerConfig()
    cfg.runs_dir.mkdir(parents=True, exist_ok=True)
    scenarios = _scenario_list()
    app = FastAPI(title="OceanChat", docs_url=None, redoc_url=None, openapi_url=None)
    app.state.sessions = {}

    @app.get("/")
    async def index() -> Any:
        return FileResponse(STATIC_DIR / "index.html", media_type="text/html")

    @app.get("/api/health")
    async def health() -> Any:
        return JSONResponse({"status": "ok", "sessions": len(app.state.sessions), "bundle": BUNDLE.is_file()})

    @app.get("/api/scenarios")
    async def scenarios_api() -> Any:
        return JSONResponse(scenarios)

    scenario_ids = frozenset(sc["id"] for sc in scenarios)

    @app.get("/api/runs")
    async def runs_api() -> Any:
        return JSONResponse(await asyncio.to_thread(list_runs, cfg.runs_dir, 50, scenario_ids))

    app.mount("/static", StaticFiles(directory=STATIC_DIR), name="static")

    @app.websocket("/ws")
    async def ws_endpoint(ws: WebSocket) -> None:
        if not _origin_ok(ws.headers.get("origin"), ws.headers.get("host"), cfg.allowed_origins):
            await ws.close(code=1008, reason="origin not allowed")
            return
        if len(app.state.sessions) >= cfg.max_sessions:
            await ws.accept()
            await ws.send_json({"type": "error", "message": f"the server is full ({cfg.max_sessions} sessions): "
                                                            "try again later"})
            await ws.close(code=1013)
            return
        await ws.accept()

        async def send(msg: dict[str, Any]) -> None:
            await ws.send_json(msg)

        session = WebSession(send, cfg.runs_dir, cfg.telemetry_hz, scenarios)
        app.state.sessions[session.id] = session
        session.loop = asyncio.get_running_loop()
        sender = asyncio.create_task(session.run())
        session.post(session.hello())
        try:
            while True:
                frame = await ws.receive()
                if frame.get("type") == "websocket.disconnect":
                    break
                text = frame.get("text")
                if text is None:
                    session.post({"type": "error", "message": "binary frames are not accepted: send JSON text"})
                    continue
                await session.handle(text)
        except WebSocketDisconnect:
            pass
        finally:
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await sender
            await asyncio.to_thread(session.close)
            app.state.sessions.pop(session.id, None)

    app.add_middleware(HostCheck, allowed=cfg.allowed_hosts)
    return app


def serve(host: str = "127.0.0.1", port: int = 8000, config: ServerConfig | None = None) -> None:
    """Run the server until interrupted (uvicorn). It answers the Host names of ``config.allowed_hosts``
    plus the loopback names and ``host`` itself (see :func:`allowed_hosts_for`)."""
    import dataclasses

    import uvicorn

    check_bundle()
    check_range("port", port, 0, 65_535)
    cfg = config or ServerConfig()
    cfg = dataclasses.replace(cfg, allowed_hosts=allowed_hosts_for(host, cfg.allowed_hosts))
    uvicorn.run(create_app(cfg), host=host, port=port, log_level="info", ws_max_size=64 * 1024)
