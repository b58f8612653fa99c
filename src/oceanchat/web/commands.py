"""`oceanchat serve`: the web app."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def register(app: typer.Typer) -> None:
    app.command("serve")(serve_cmd)


def serve_cmd(
    host: Annotated[str, typer.Option(help="Address to bind; 127.0.0.1 keeps the app on this machine.")] = "127.0.0.1",
    port: Annotated[int, typer.Option(help="TCP port.")] = 8000,
    runs: Annotated[Path, typer.Option(help="Folder for run folders (missions flown from the page; replays).")] = Path("runs"),
    telemetry_hz: Annotated[float, typer.Option("--telemetry-hz", help="Telemetry messages per second.")] = 10.0,
    max_sessions: Annotated[int, typer.Option("--max-sessions", help="Browser sessions at once.")] = 8,
    allowed_host: Annotated[list[str], typer.Option(
        "--allowed-host", help="A host name clients may use to reach the server, besides 127.0.0.1, localhost, "
                               "[::1] and --host (repeatable). Requests naming any other Host are refused.")] = [],  # noqa: B006
) -> None:
    """Serve the web app: chat with the vehicle, confirm, and watch it fly in 3-D.

    Open http://HOST:PORT/ in a browser. Each browser tab gets its own simulation.
    """
    from oceanchat.web.app import LOOPBACK_HOSTS, WILDCARD_BINDS, ServerConfig, serve

    if host not in LOOPBACK_HOSTS:
        typer.secho(f"warning: binding to {host} makes the app reachable from other machines "
                    "(there is no login)", err=True, fg=typer.colors.YELLOW)
        if host in WILDCARD_BINDS and not allowed_host:
            typer.secho("note: only requests for 127.0.0.1, localhost and [::1] are answered; name the host "
                        "clients use with --allowed-host NAME", err=True)
    serve(host, port, ServerConfig(runs_dir=runs, telemetry_hz=telemetry_hz, max_sessions=max_sessions,
                                   allowed_hosts=tuple(allowed_host)))
