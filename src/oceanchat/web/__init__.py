"""The OceanChat web app: chat with the vehicle and watch it fly (``oceanchat serve``).

``app.create_app`` builds the FastAPI application; ``session.WebSession`` is one browser session with
its own simulation; ``protocol`` is the WebSocket message contract; ``views`` builds what the page is
sent. The page itself (three.js, bundled from npm by ``bin/build-web``) lives in ``static/`` and the
repository's ``web/`` folder.
"""

from oceanchat.web.app import ServerConfig, create_app, serve

__all__ = ["ServerConfig", "create_app", "serve"]
