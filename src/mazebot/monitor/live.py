"""The live dashboard: a FrameSink that streams a run to browsers over a WebSocket.

`on_frame` runs in the simulation thread and never blocks: it updates the running counts and,
at most `max_rate_hz` times a second of wall time, serialises the frame once (and the map, only
when `map_version` changed since the last one sent, at most `map_rate_hz` times a second) and
hands the text to the server's asyncio loop with `call_soon_threadsafe`. Each client has
newest-wins slots, not a queue: its sender sends the latest map if it has not seen that
version, the path points it lacks, and the latest frame, together as one WebSocket message of
JSON lines (records separated by "\n"); frames a slow or stalled client could not take are
dropped for that client only, so the run never waits and memory stays bounded. Clients may connect and leave at any time; a
new client first gets the current map, the whole path so far and the latest frame.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import time
from typing import Any

from starlette.websockets import WebSocket, WebSocketDisconnect

from mazebot.monitor.app import build_app
from mazebot.monitor.server import BackgroundServer
from mazebot.record.telemetry import FrameEncoder, dumps, encode_map, header_record
from mazebot.telemetry import Frame

PATH_STEP_M = 0.02  # a path point every 2 cm of travel


class _Client:
    __slots__ = (
        "dropped", "end_sent", "frame_seq", "header_sent", "map_version", "path_n", "peer", "sent",
        "wake",
    )  # fmt: skip

    def __init__(self, peer: str = "") -> None:
        self.peer = peer  # "host:port" of the client, for the health report
        self.wake = asyncio.Event()
        self.header_sent = False
        self.map_version: int | None = None
        self.path_n = 0
        self.frame_seq = 0
        self.sent = 0
        self.dropped = 0
        self.end_sent = False


class LiveServer:
    """Serves the dashboard at `url` while a run goes; pass it to the run loop as a sink.

    `close()` (the FrameSink end) sends the last frame and an "end" record, then stops the
    server unless `keep_open=True`, in which case the page stays up until `stop()`.
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 8765,
        *,
        max_rate_hz: float = 20.0,
        map_rate_hz: float = 5.0,
        keep_open: bool = False,
    ) -> None:
        self._min_interval_s = 1.0 / max_rate_hz if max_rate_hz > 0 else 0.0
        self._map_interval_s = 1.0 / map_rate_hz if map_rate_hz > 0 else 0.0
        self._last_map_emit = -math.inf
        self._keep_open = keep_open
        # simulation-thread state
        self._encoder = FrameEncoder()
        self._next_emit = -math.inf
        self._sent_map_version: int | None = None
        self._latch = [False, False, False]
        self._pending_path: list[list[float]] = []
        self._last_xy: tuple[float, float] | None = None
        self._last_frame: Frame | None = None
        self._header_sent = False
        self._closed = False
        # loop-thread state
        self._clients: set[_Client] = set()
        self._header: str | None = None
        self._map_msg: str | None = None
        self._map_version: int | None = None
        self._frame_msg: str | None = None
        self._frame_seq = 0
        self._path: list[list[float]] = []
        self._ended = False
        self.frames_seen = 0
        self.frames_published = 0
        app = build_app(self._handle_ws, self._health)
        self._server = BackgroundServer(app, host, port)

    # ------------------------------------------------------------------ lifecycle
    @property
    def url(self) -> str:
        return self._server.url

    @property
    def port(self) -> int:
        return self._server.port

    def start(self) -> LiveServer:
        self._server.start()
        return self

    def _health(self) -> dict[str, Any]:
        clients = list(self._clients)  # a snapshot: the loop thread adds and removes clients
        return {
            "mode": "live",
            "clients": len(clients),
            "frames_seen": self.frames_seen,
            "frames_published": self.frames_published,
            "ended": self._ended,
            "client_stats": [
                {"peer": c.peer, "sent": c.sent, "dropped": c.dropped} for c in clients
            ],
        }

    # ------------------------------------------------------------------ simulation thread
    def on_frame(self, frame: Frame) -> None:
        if self._closed:
            return
        self.frames_seen += 1
        self._encoder.observe(frame)
        b = frame.bumpers
        self._latch = [self._latch[0] or b[0], self._latch[1] or b[1], self._latch[2] or b[2]]
        x, y = frame.pose.x_m, frame.pose.y_m
        last = self._last_xy
        if last is None or math.hypot(x - last[0], y - last[1]) >= PATH_STEP_M:
            self._pending_path.append([round(x, 3), round(y, 3)])
            self._last_xy = (x, y)
        self._last_frame = frame
        now = time.monotonic()
        if now >= self._next_emit:
            # a schedule, not "interval since the last": ticks arriving with jitter still get
            # the full rate, and after a stall it restarts from now (no burst)
            interval = self._min_interval_s
            self._next_emit = max(self._next_emit + interval, now + interval / 2)
            self._emit(frame, map_due=now - self._last_map_emit >= self._map_interval_s * 0.9)

    def _emit(self, frame: Frame, map_due: bool = True) -> None:
        header = None
        if not self._header_sent:
            header = dumps(header_record(frame))
            self._header_sent = True
        map_msg = None
        if map_due and frame.map_version != self._sent_map_version:
            map_msg = dumps(encode_map(frame.grid, frame.map_version, frame.t_s))
            self._sent_map_version = frame.map_version
            self._last_map_emit = time.monotonic()
        latched = (self._latch[0], self._latch[1], self._latch[2])
        self._latch = [False, False, False]
        # the latest scan rides with every frame sent, so a client joining late draws it at once
        frame_msg = self._encoder.encode_text(frame, include_scan=True, bumpers=latched)
        path, self._pending_path = self._pending_path, []
        self._server.call_soon(
            self._publish, header, map_msg, frame.map_version, frame_msg, path, False
        )

    def close(self) -> None:
        """End of the run: flush the last frame, tell the clients, stop unless keep_open."""
        if self._closed:
            return
        if self._last_frame is not None:
            self._emit(self._last_frame)
        self._closed = True
        self._server.call_soon(self._publish, None, None, None, None, [], True)
        self._drain(timeout_s=1.0)
        if not self._keep_open:
            self.stop()

    def stop(self) -> None:
        self._closed = True
        self._server.stop()

    def _drain(self, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if all(c.end_sent for c in list(self._clients)):
                return
            time.sleep(0.01)

    # ------------------------------------------------------------------ loop thread
    def _publish(
        self,
        header: str | None,
        map_msg: str | None,
        map_version: int | None,
        frame_msg: str | None,
        path: list[list[float]],
        ended: bool,
    ) -> None:
        if header is not None:
            self._header = header
        if map_msg is not None:
            self._map_msg, self._map_version = map_msg, map_version
        if frame_msg is not None:
            self._frame_msg = frame_msg
            self._frame_seq += 1
            self.frames_published += 1
        self._path.extend(path)
        self._ended = self._ended or ended
        for client in self._clients:
            client.wake.set()

    async def _sender(self, ws: WebSocket, client: _Client) -> None:
        """Send what the client lacks, as one WebSocket message of JSON lines per wake-up."""
        while True:
            await client.wake.wait()
            client.wake.clear()
            batch: list[str] = []
            if self._header is not None and not client.header_sent:
                batch.append(self._header)
                client.header_sent = True
            if self._map_msg is not None and client.map_version != self._map_version:
                batch.append(self._map_msg)
                client.map_version = self._map_version
            if len(self._path) > client.path_n:
                start, pts = client.path_n, self._path[client.path_n :]
                batch.append(dumps({"type": "path", "from": start, "points": pts}))
                client.path_n = start + len(pts)
            if self._frame_msg is not None and client.frame_seq != self._frame_seq:
                seq = self._frame_seq
                client.dropped += max(0, seq - client.frame_seq - 1)
                batch.append(self._frame_msg)
                client.frame_seq = seq
                client.sent += 1
            if self._ended and not client.end_sent and client.frame_seq == self._frame_seq:
                batch.append(dumps({"type": "end"}))
                client.end_sent = True
            if batch:
                await ws.send_text("\n".join(batch))

    async def _handle_ws(self, ws: WebSocket) -> None:
        await ws.accept()
        peer = f"{ws.client.host}:{ws.client.port}" if ws.client else ""
        client = _Client(peer)
        client.frame_seq = max(0, self._frame_seq - 1)  # so the latest frame goes out first
        client.wake.set()
        self._clients.add(client)  # counted from the handshake on
        sender: asyncio.Task[None] | None = None
        try:
            await ws.send_text(dumps({"type": "hello", "mode": "live", "ended": self._ended}))
            sender = asyncio.create_task(self._sender(ws, client))
            while True:
                receive = asyncio.ensure_future(ws.receive())
                done, _ = await asyncio.wait({receive, sender}, return_when="FIRST_COMPLETED")
                if sender in done:
                    receive.cancel()
                    break
                if receive.result()["type"] == "websocket.disconnect":
                    break
                # the live page sends nothing that matters; control is for replay only
        except (WebSocketDisconnect, RuntimeError, OSError):
            pass
        finally:
            self._clients.discard(client)
            if sender is not None:
                sender.cancel()
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await sender


def start_live(host: str = "127.0.0.1", port: int = 8765, *, keep_open: bool = False) -> LiveServer:
    """Start the live dashboard and return it (a FrameSink); RunError if the port is taken."""
    return LiveServer(host, port, keep_open=keep_open).start()
