"""The live stream's update rate during a real paced run: at least 10 frames a second.

A simulated run at 4× real time (40 ticks a second of wall time) streams to one client; the
frames it receives per second of wall time must be at least 10 (the issue's floor) and at most
the server's cap (20 a second by default): the stream is neither starved nor flooding.
"""

from __future__ import annotations

import asyncio
import json
import threading
import time

import pytest
import websockets

from mazebot.monitor.live import LiveServer
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_maze import random_world

pytestmark = pytest.mark.timeout(120)


def test_at_least_ten_updates_a_second() -> None:
    spec = RunSpec(random_world(5), strategy="wander", mapper="odom", seed=5, time_s=16.0)
    live = LiveServer("127.0.0.1", 0).start()
    arrivals: list[float] = []
    connected = threading.Event()

    async def reader() -> None:
        async with websockets.connect(f"ws://127.0.0.1:{live.port}/ws", max_queue=None) as ws:
            connected.set()
            while True:
                text = await asyncio.wait_for(ws.recv(), 30)
                kinds = [json.loads(line)["type"] for line in text.split("\n") if line]
                arrivals.extend(time.monotonic() for k in kinds if k == "frame")
                if "end" in kinds:
                    return

    t = threading.Thread(target=lambda: asyncio.run(reader()), daemon=True)
    try:
        t.start()
        assert connected.wait(10)
        run_episode(spec, sinks=[live], realtime=True, speed=4.0)
        live.close()
        t.join(20)
    finally:
        live.stop()
    # the steady part of the run: drop the first and last half second
    steady = [a for a in arrivals if arrivals[0] + 0.5 <= a <= arrivals[-1] - 0.5]
    span = steady[-1] - steady[0]
    rate = (len(steady) - 1) / span
    assert span > 2.0
    assert 10.0 <= rate <= 22.0, f"{rate:.1f} frames/s"
