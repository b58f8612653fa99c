"""The FastAPI application behind ``oceanchat serve``: the page, its bundle, and one WebSocket per
browser session (:class:`~oceanchat.web.session.WebSession`, each with its own simulation).

Security: binds to 127.0.0.1 unless told otherwise; the WebSocket accepts only pages served from
this server (Origin must match the Host, or be listed in ``allowed_origins``; clients that send no
Origin, i.e. not browsers, are let in); every message is size- and rate-limited and validated against
:mod:`oceanchat.web.protocol`; nothing in a message is executed; at most ``max_sessions`` at once.
"""

from __future__ import annotations

import asyncio
import contextlib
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


@dataclass(frozen=True)
class ServerConfig:
    """``runs_dir``: where missions write their run folders (and replays are read from);
    ``telemetry_hz``: the steady telemetry rate; ``max_sessions``: concurrent WebSocket sessions."""

    runs_dir: Path = Path("runs")
    telemetry_hz: float = 10.0
    max_sessions: int = 8
    allowed_origins: tuple[str, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        check_range("telemetry_hz", self.telemetry_hz, 0.5, 60.0, "Hz")
        check_range("max_sessions", self.max_sessions, 1, 256)


def check_bundle() -> None:
    """Raise a clear error when the page's JavaScript bundle has not been built."""
    if not BUNDLE.is_file():
        raise ConfigError(
            "web bundle", f"{BUNDLE} is missing: build it with `bin/build-web` (needs Node.js and npm), "
            "or run through `bin/oceanchat serve`, which builds it"
        )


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
    """The ASGI app (FastAPI). (FastAPI reads the endpoints' annotations, hence its module-level import.)"""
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

    @app.get("/api/runs")
    async def runs_api() -> Any:
        return JSONResponse(list_runs(cfg.runs_dir))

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

    return app


def serve(host: str = "127.0.0.1", port: int = 8000, config: ServerConfig | None = None) -> None:
    """Run the server until interrupted (uvicorn)."""
    import uvicorn

    check_bundle()
    check_range("port", port, 0, 65_535)
    uvicorn.run(create_app(config), host=host, port=port, log_level="info", ws_max_size=64 * 1024)
