"""The OceanChat web app: chat with the vehicle and watch it fly (``oceanchat serve``).

``app.create_app`` builds the FastAPI application; ``session.WebSession`` is one browser session with
its own simulation; ``protocol`` is the WebSocket message contract; ``views`` builds what the page is
sent. The page itself (three.js, bundled from npm by ``bin/build-web``) lives in ``static/`` and the
repository's ``web/`` folder.
The names load their modules on first use (FastAPI is heavy).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from oceanchat.core.lazy import lazy_exports

if TYPE_CHECKING:
    from oceanchat.web.app import ServerConfig, create_app, serve

_HOMES = {
    "ServerConfig": "oceanchat.web.app",
    "create_app": "oceanchat.web.app",
    "serve": "oceanchat.web.app",
}
__all__ = [
    "ServerConfig",
    "create_app",
    "serve",
]
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)
