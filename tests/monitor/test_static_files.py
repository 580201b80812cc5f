"""HTTP side of the dashboard against a real uvicorn: the page, its assets, nothing else."""

from __future__ import annotations

import socket

import httpx
import pytest
from dashboard_helpers import raw_get

from mazebot.errors import RunError
from mazebot.monitor.app import load_static
from mazebot.monitor.live import LiveServer

pytestmark = pytest.mark.timeout(60)


def test_page_and_assets_are_served(live: LiveServer) -> None:
    base = f"http://127.0.0.1:{live.port}"
    page = httpx.get(base + "/")
    assert page.status_code == 200
    assert page.headers["content-type"].startswith("text/html")
    assert "/static/app.js" in page.text and "/static/style.css" in page.text
    assert "default-src 'self'" in page.headers["content-security-policy"]
    js = httpx.get(base + "/static/app.js")
    assert js.status_code == 200 and js.headers["content-type"].startswith("text/javascript")
    assert "WebSocket" in js.text
    css = httpx.get(base + "/static/style.css")
    assert css.status_code == 200 and css.headers["content-type"].startswith("text/css")
    health = httpx.get(base + "/healthz").json()
    assert health["mode"] == "live" and health["clients"] == 0


def test_no_external_assets_in_the_page() -> None:
    for name, (body, _) in load_static().items():
        text = body.decode("utf-8", errors="replace")
        assert "http://" not in text.replace("http://www.w3.org/2000/svg", ""), name
        assert "https://" not in text, name
        assert "//cdn" not in text, name


TRAVERSALS = [
    "/static/../pyproject.toml",
    "/static/../../../../etc/passwd",
    "/static/..%2f..%2f..%2f..%2fetc%2fpasswd",
    "/static/%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
    "/static/%2E%2E%2F%2E%2E%2Flive.py",
    "/static/%2e%2e/live.py",
    "/static/..%5c..%5clive.py",
    "/static//etc/passwd",
    "/static/%2Fetc%2Fpasswd",
    "/static/%2fetc/passwd",
    "/static/....//....//etc/passwd",
    "/static/app.js/../../live.py",
    "/static/.%2e/live.py",
    "/../../../../etc/passwd",
    "/%2e%2e/%2e%2e/etc/passwd",
    "//etc/passwd",
    "/etc/passwd",
    "/static/__init__.py",
    "/static/live.py",
    "/static/",
    "/static/.",
    "/static/..",
    "/static/app.js%00.png",
    "/static/index.html?../../etc/passwd",
]


@pytest.mark.parametrize("target", TRAVERSALS)
def test_path_traversal_is_refused(live: LiveServer, target: str) -> None:
    status, body = raw_get(live.port, target)
    if target.startswith("/static/index.html?"):
        assert status == 200 and b"<canvas" in body  # the query string is ignored
        return
    assert status in (400, 404), (target, status)
    assert b"root:" not in body
    assert b"import " not in body and b"[project]" not in body


def test_binds_loopback_by_default(live: LiveServer) -> None:
    assert live._server._sock.getsockname()[0] == "127.0.0.1"
    assert live.url == f"http://127.0.0.1:{live.port}/"


def test_port_in_use_is_a_one_line_error() -> None:
    blocker = socket.socket()
    blocker.bind(("127.0.0.1", 0))
    blocker.listen(1)
    port = blocker.getsockname()[1]
    try:
        with pytest.raises(RunError, match=r"--port: .* already in use") as err:
            LiveServer("127.0.0.1", port)
        assert "\n" not in str(err.value)
    finally:
        blocker.close()


def test_bad_host_is_a_one_line_error() -> None:
    with pytest.raises(RunError, match=r"^--host: "):
        LiveServer("no-such-host.invalid", 0)
