"""A real paced run with a stalled dashboard client: the run keeps its pace.

The simulated run (real run loop, 4× real time) streams to one client that completed the
WebSocket handshake and never reads, and to one that reads. Nothing may wait on the stalled
client: every hand-over of a frame to the server returns at once (timed around the sink, so a
CPU-starved machine, which slows the whole run, does not fail it) and, when the machine has
CPU to spare (load below its cores), the run ends on time; the reading client must see the last tick. (That a stalled
client's frames are dropped, not queued, is shown in tests/monitor/test_live_server.py, where
enough data flows to fill the socket buffers.)
"""

from __future__ import annotations

import asyncio
import json
import os
import socket
import threading
import time

import pytest
import websockets

from mazebot.monitor.live import LiveServer
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_maze import random_world

pytestmark = pytest.mark.timeout(120)


def stalled_client(port: int) -> socket.socket:
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)
    s.connect(("127.0.0.1", port))
    s.sendall(
        (
            f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
            "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
            "Sec-WebSocket-Version: 13\r\n\r\n"
        ).encode()
    )
    head = b""
    while b"\r\n\r\n" not in head:
        head += s.recv(1)
    assert head.startswith(b"HTTP/1.1 101")
    return s


class TimedSink:
    """Passes frames on to a sink and keeps the longest and the total time a hand-over took."""

    max_s = 0.0
    total_s = 0.0

    def __init__(self, sink: LiveServer) -> None:
        self.sink = sink

    def on_frame(self, frame: object) -> None:
        t0 = time.perf_counter()
        self.sink.on_frame(frame)  # type: ignore[arg-type]
        dt = time.perf_counter() - t0
        TimedSink.max_s = max(TimedSink.max_s, dt)
        TimedSink.total_s += dt

    def close(self) -> None:
        pass  # the test closes the server itself


def test_paced_run_keeps_its_pace_with_a_stalled_client() -> None:
    robot_s, speed = 12.0, 4.0
    spec = RunSpec(random_world(2), strategy="wander", mapper="odom", seed=2, time_s=robot_s)
    live = LiveServer("127.0.0.1", 0).start()
    stalled = stalled_client(live.port)
    last_t: list[float] = []

    async def reader() -> None:
        async with websockets.connect(f"ws://127.0.0.1:{live.port}/ws", max_queue=None) as ws:
            while True:
                text = await asyncio.wait_for(ws.recv(), 30)
                for line in text.split("\n"):
                    rec = json.loads(line)
                    if rec["type"] == "frame":
                        last_t.append(rec["t_s"])
                    if rec["type"] == "end":
                        return

    t_reader = threading.Thread(target=lambda: asyncio.run(reader()), daemon=True)
    try:
        t_reader.start()
        deadline = time.monotonic() + 10
        while live._health()["clients"] < 2 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert live._health()["clients"] == 2
        t0 = time.perf_counter()
        result = run_episode(spec, sinks=[TimedSink(live)], realtime=True, speed=speed)
        wall = time.perf_counter() - t0
        stats = live._health()["client_stats"]
        live.close()
        t_reader.join(20)
    finally:
        stalled.close()
        live.stop()
    paced_s = robot_s / speed
    assert result.robot_time_s == pytest.approx(robot_s - 0.1, abs=0.11)
    # nothing waited on the stalled client: each frame handed over at once (a blocked send
    # would hold a call for seconds), and in all a small part of the run
    assert TimedSink.max_s < 0.5 and TimedSink.total_s < 0.25 * wall + 0.5
    if os.getloadavg()[0] < (os.cpu_count() or 1):  # a machine with CPU to spare: on time too
        assert wall < paced_s * 1.5 + 1.0
    assert last_t and last_t[-1] == pytest.approx(robot_s - 0.1, abs=0.11)
    assert len(stats) == 2  # the stalled client was there all along
