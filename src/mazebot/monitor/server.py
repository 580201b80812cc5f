"""Running the dashboard app under uvicorn: in a background thread (live) or in the foreground.

The listening socket is bound in the caller's thread before uvicorn starts, so a port in use
or a bad host is a `RunError` raised right there (one line naming the option and the fix),
never a dead thread. The background server owns its own asyncio loop (`loop`), which producers
in other threads reach only through `loop.call_soon_threadsafe`.
"""

from __future__ import annotations

import asyncio
import contextlib
import errno
import socket
import threading
import time

import uvicorn
from starlette.applications import Starlette

from mazebot.errors import RunError


def bind_socket(host: str, port: int) -> socket.socket:
    """A listening TCP socket on host:port (port 0 picks a free one)."""
    if not 0 <= port <= 65535:
        raise RunError(f"--port: {port} is not a TCP port; give 1-65535 (0 picks a free one)")
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
    except socket.gaierror as err:
        raise RunError(
            f"--host: cannot resolve {host!r} ({err.strerror}); give an address such as "
            f"127.0.0.1 (this machine only) or 0.0.0.0 (every interface)"
        ) from err
    family, kind, proto, _, addr = infos[0]
    sock = socket.socket(family, kind, proto)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(addr)
        sock.listen(64)
    except OSError as err:
        sock.close()
        if err.errno == errno.EADDRINUSE:
            raise RunError(
                f"--port: {host}:{port} is already in use; choose another port with --port "
                f"(0 picks a free one)"
            ) from err
        raise RunError(
            f"--host: cannot listen on {host}:{port} ({err.strerror}); give a local address "
            f"such as 127.0.0.1"
        ) from err
    sock.setblocking(False)
    return sock


def _config(app: Starlette) -> uvicorn.Config:
    return uvicorn.Config(
        app,
        log_level="warning",
        access_log=False,
        lifespan="off",
        ws_per_message_deflate=False,  # maps are compressed already; save the CPU
        ws_max_size=1 << 20,
        timeout_graceful_shutdown=1,
    )


def display_url(host: str, port: int) -> str:
    shown = "127.0.0.1" if host in ("0.0.0.0", "") else host
    if ":" in shown:
        shown = f"[{shown}]"
    return f"http://{shown}:{port}/"


class BackgroundServer:
    """uvicorn serving `app` from a daemon thread; `start()` returns once it accepts."""

    def __init__(self, app: Starlette, host: str = "127.0.0.1", port: int = 8765) -> None:
        self.host = host
        self._sock = bind_socket(host, port)
        self.port = int(self._sock.getsockname()[1])
        self._server = uvicorn.Server(_config(app))
        self.loop: asyncio.AbstractEventLoop | None = None
        self._ready = threading.Event()
        self._thread = threading.Thread(target=self._run, name="mazebot-dashboard", daemon=True)
        self._error: BaseException | None = None

    @property
    def url(self) -> str:
        return display_url(self.host, self.port)

    def _run(self) -> None:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        self.loop = loop
        try:
            loop.run_until_complete(self._server.serve(sockets=[self._sock]))
        except BaseException as err:  # surfaced by start(); the thread must not die silently
            self._error = err
        finally:
            self._ready.set()
            with contextlib.suppress(Exception):
                loop.run_until_complete(loop.shutdown_asyncgens())
            loop.close()

    def start(self, timeout_s: float = 10.0) -> BackgroundServer:
        self._thread.start()
        deadline = time.monotonic() + timeout_s
        while not self._server.started:
            if self._error is not None or not self._thread.is_alive():
                raise RunError(f"dashboard: the server failed to start ({self._error})")
            if time.monotonic() > deadline:
                raise RunError("dashboard: the server did not start within 10 s")
            time.sleep(0.005)
        return self

    def call_soon(self, fn, *args) -> bool:  # type: ignore[no-untyped-def]
        """Schedule fn(*args) on the server loop from any thread; False if it is gone."""
        loop = self.loop
        if loop is None or loop.is_closed():
            return False
        try:
            loop.call_soon_threadsafe(fn, *args)
        except RuntimeError:
            return False
        return True

    def stop(self, timeout_s: float = 3.0) -> None:
        self._server.should_exit = True
        if self._thread.is_alive():
            self._thread.join(timeout_s)
        if self._thread.is_alive():
            self._server.force_exit = True
            self._thread.join(1.0)
        with contextlib.suppress(OSError):
            self._sock.close()


def serve_foreground(app: Starlette, sock: socket.socket) -> None:
    """Serve on a socket from `bind_socket` until Ctrl-C (uvicorn shuts down gracefully)."""
    server = uvicorn.Server(_config(app))
    try:
        server.run(sockets=[sock])
    finally:
        with contextlib.suppress(OSError):
            sock.close()
