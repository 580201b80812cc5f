"""The dashboard's web application (starlette): the page, its packaged assets and the WebSocket.

Guarantees: only the files shipped in `mazebot/monitor/static/` are served, looked up by exact
name in a table built at start-up (no request path is ever joined onto a directory, so `..`,
encoded dots and absolute paths cannot reach other files); every asset is local (no CDN); the
WebSocket at /ws refuses cross-site pages (an Origin whose host differs from the Host header).
The live server and the replay server differ only in the WebSocket handler they plug in.
"""

from __future__ import annotations

import re
from collections.abc import Awaitable, Callable
from importlib import resources
from typing import Any
from urllib.parse import urlsplit

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import JSONResponse, PlainTextResponse, Response
from starlette.routing import Route, WebSocketRoute
from starlette.websockets import WebSocket

WsHandler = Callable[[WebSocket], Awaitable[None]]

_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".png": "image/png",
    ".svg": "image/svg+xml",
    ".ico": "image/x-icon",
}
_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")
_HEADERS = {
    "Content-Security-Policy": (
        "default-src 'self'; connect-src 'self'; img-src 'self' data: blob:; "
        "style-src 'self'; script-src 'self'; frame-ancestors 'none'"
    ),
    "X-Content-Type-Options": "nosniff",
    "Cache-Control": "no-cache",
    "Referrer-Policy": "no-referrer",
}


def load_static() -> dict[str, tuple[bytes, str]]:
    """Every packaged asset by file name: (content, media type)."""
    table: dict[str, tuple[bytes, str]] = {}
    root = resources.files("mazebot.monitor") / "static"
    for entry in root.iterdir():
        name = entry.name
        suffix = name[name.rfind(".") :] if "." in name else ""
        if entry.is_file() and _NAME.match(name) and suffix in _TYPES:
            table[name] = (entry.read_bytes(), _TYPES[suffix])
    return table


def same_origin(websocket: WebSocket) -> bool:
    """True when the handshake has no Origin (a script, a test) or one matching the Host."""
    origin = websocket.headers.get("origin")
    if not origin:
        return True
    host = websocket.headers.get("host", "")
    return urlsplit(origin).netloc.lower() == host.lower()


def build_app(ws_handler: WsHandler, health: Callable[[], dict[str, Any]]) -> Starlette:
    """The dashboard app: GET /, GET /static/NAME, GET /healthz, WebSocket /ws."""
    assets = load_static()
    if "index.html" not in assets:
        raise RuntimeError("mazebot/monitor/static/index.html is missing from the package")

    def asset(name: str) -> Response:
        found = assets.get(name)
        if found is None:
            return PlainTextResponse("not found", status_code=404, headers=_HEADERS)
        body, media_type = found
        return Response(body, media_type=media_type, headers=_HEADERS)

    async def index(request: Request) -> Response:
        return asset("index.html")

    async def static(request: Request) -> Response:
        return asset(str(request.path_params.get("name", "")))

    async def healthz(request: Request) -> Response:
        return JSONResponse(health(), headers=_HEADERS)

    async def ws(websocket: WebSocket) -> None:
        if not same_origin(websocket):
            await websocket.close(code=1008)
            return
        await ws_handler(websocket)

    routes = [
        Route("/", index),
        Route("/index.html", index),
        Route("/static/{name}", static),
        Route("/healthz", healthz),
        WebSocketRoute("/ws", ws),
    ]
    return Starlette(routes=routes)
