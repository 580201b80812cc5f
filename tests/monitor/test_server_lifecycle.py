"""Server start/stop: the bound address, keep_open, stopping twice, errors before start."""

from __future__ import annotations

import httpx
import pytest

from mazebot.errors import RunError
from mazebot.monitor.live import LiveServer, start_live
from mazebot.monitor.server import bind_socket, display_url
from mazebot.monitor.synthetic import synthetic_frames

pytestmark = pytest.mark.timeout(60)


def test_close_stops_the_server_unless_keep_open() -> None:
    srv = start_live("127.0.0.1", 0)
    url = srv.url
    for f in synthetic_frames(5):
        srv.on_frame(f)
    srv.close()
    with pytest.raises(httpx.HTTPError):
        httpx.get(url + "healthz", timeout=2)
    kept = start_live("127.0.0.1", 0, keep_open=True)
    try:
        for f in synthetic_frames(5):
            kept.on_frame(f)
        kept.close()  # the run ended: the page stays up
        health = httpx.get(kept.url + "healthz", timeout=5).json()
        assert health["ended"] is True and health["frames_seen"] == 5
        kept.on_frame(next(synthetic_frames(1)))  # after close: ignored, no error
        assert httpx.get(kept.url + "healthz", timeout=5).json()["frames_seen"] == 5
    finally:
        kept.stop()
        kept.stop()  # twice is harmless


def test_on_frame_before_any_client_and_without_start_is_harmless() -> None:
    srv = LiveServer("127.0.0.1", 0)  # bound, not started: no loop yet
    try:
        for f in synthetic_frames(3):
            srv.on_frame(f)
        assert srv.frames_seen == 3
    finally:
        srv.stop()


@pytest.mark.parametrize("port", [-1, 70000])
def test_bad_port_is_a_one_line_error(port: int) -> None:
    with pytest.raises(RunError, match=r"^--port: .* is not a TCP port"):
        bind_socket("127.0.0.1", port)


def test_display_url() -> None:
    assert display_url("127.0.0.1", 8765) == "http://127.0.0.1:8765/"
    assert display_url("0.0.0.0", 80) == "http://127.0.0.1:80/"
    assert display_url("::1", 8765) == "http://[::1]:8765/"
