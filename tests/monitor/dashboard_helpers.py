"""Helpers for the dashboard tests: raw HTTP requests and reading records from a WebSocket."""

from __future__ import annotations

import asyncio
import json
import socket
import time
from collections.abc import Callable
from typing import Any


def raw_get(port: int, target: str, host: str = "127.0.0.1") -> tuple[int, bytes]:
    """Send `GET target` byte for byte (no client-side normalisation of `..` or `%2e`)."""
    with socket.create_connection((host, port), timeout=5) as s:
        s.sendall(
            f"GET {target} HTTP/1.1\r\nHost: {host}:{port}\r\nConnection: close\r\n\r\n".encode()
        )
        data = b""
        while chunk := s.recv(65536):
            data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    status = int(head.split(b" ", 2)[1]) if head.startswith(b"HTTP/") else 0
    return status, body


async def collect(
    ws: Any, until: Callable[[dict[str, Any]], bool], timeout_s: float = 10.0
) -> list[dict[str, Any]]:
    """Read records from a websocket until `until(record)` holds (inclusive). A message may
    hold several records as JSON lines (the live server batches them)."""
    out: list[dict[str, Any]] = []
    deadline = time.monotonic() + timeout_s
    pending: list[dict[str, Any]] = getattr(ws, "_mazebot_pending", [])
    ws._mazebot_pending = pending  # records of a batch beyond the one that satisfied `until`
    while True:
        if not pending:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"timed out; got types {[r['type'] for r in out][-20:]}")
            text = await asyncio.wait_for(ws.recv(), left)
            pending.extend(json.loads(line) for line in text.split("\n") if line)
            continue
        rec = pending.pop(0)
        out.append(rec)
        if until(rec):
            return out


def stalled_ws_client(port: int, host: str = "127.0.0.1") -> socket.socket:
    """A WebSocket client that completes the handshake and then never reads again (a tiny
    receive buffer, so the server's writes back up at once)."""
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)
    s.connect((host, port))
    s.sendall(
        (
            f"GET /ws HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\n"
            "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
            "Sec-WebSocket-Version: 13\r\n\r\n"
        ).encode()
    )
    head = b""
    while b"\r\n\r\n" not in head:
        chunk = s.recv(1)
        if not chunk:
            raise AssertionError("the server closed the stalled client's handshake")
        head += chunk
    assert head.startswith(b"HTTP/1.1 101"), head[:80]
    return s
