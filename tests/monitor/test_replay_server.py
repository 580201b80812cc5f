"""The replay server against a real uvicorn: play, pause, seek, speed, bad control messages."""

from __future__ import annotations

import asyncio
import json
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import websockets
from dashboard_helpers import collect

from mazebot.monitor.replay import ReplayServer, thin_path
from mazebot.monitor.server import BackgroundServer
from mazebot.monitor.synthetic import synthetic_frames
from mazebot.record.telemetry import TelemetryRecorder
from mazebot.record.telemetry_reader import read_telemetry

pytestmark = pytest.mark.timeout(60)
N = 120  # 11.9 s of robot time


@pytest.fixture
def replay(tmp_path: Path) -> Iterator[tuple[ReplayServer, int]]:
    rec = TelemetryRecorder(tmp_path, map_period_s=0.5)
    for f in synthetic_frames(N):
        rec.on_frame(f)
    rec.close()
    server = ReplayServer(read_telemetry(tmp_path))
    bg = BackgroundServer(server.app, "127.0.0.1", 0).start()
    yield server, bg.port
    bg.stop()


def is_state(r: dict) -> bool:
    return r["type"] == "playback"


def test_connect_shows_the_first_frame_and_plays(replay: tuple[ReplayServer, int]) -> None:
    server, port = replay

    async def main() -> list[dict]:
        async with websockets.connect(f"ws://127.0.0.1:{port}/ws", max_queue=4096) as ws:
            first = await collect(ws, lambda r: r["type"] == "frame")
            await ws.send(json.dumps({"cmd": "speed", "speed": 64}))
            rest = await collect(ws, lambda r: is_state(r) and r["ended"], timeout_s=20)
            return first + rest

    recs = asyncio.run(main())
    hello = recs[0]
    assert hello["type"] == "hello" and hello["mode"] == "replay"
    assert hello["duration_s"] == pytest.approx(11.9) and hello["frames"] == N
    assert recs[1]["type"] == "header"
    kinds = [r["type"] for r in recs]
    assert kinds.index("map") < kinds.index("frame")
    frames = [r for r in recs if r["type"] == "frame"]
    assert frames[0]["t_s"] == 0.0 and frames[-1]["t_s"] == pytest.approx(11.9)
    assert [f["t_s"] for f in frames] == sorted(f["t_s"] for f in frames)
    assert len(frames) < N  # at 64x most frames are skipped ...
    path = [p for r in recs if r["type"] == "path" for p in r["points"]]
    assert len(path) == len(thin_path(server.rec.frame_xy))  # ... but never the path
    assert server._health()["mode"] == "replay"


def test_pause_seek_and_bad_controls(replay: tuple[ReplayServer, int]) -> None:
    _, port = replay

    async def main() -> None:
        async with websockets.connect(f"ws://127.0.0.1:{port}/ws", max_queue=4096) as ws:
            await collect(ws, lambda r: r["type"] == "frame")
            await ws.send(json.dumps({"cmd": "pause"}))
            state = (await collect(ws, lambda r: is_state(r) and not r["playing"]))[-1]
            paused_at = state["t_s"]
            # while paused nothing moves
            with pytest.raises(TimeoutError):
                await collect(ws, lambda r: r["type"] == "frame", timeout_s=0.4)
            await ws.send(json.dumps({"cmd": "seek", "t_s": 8.0}))
            recs = await collect(ws, lambda r: r["type"] == "frame")
            assert recs[-1]["t_s"] == pytest.approx(8.0)
            path = [r for r in recs if r["type"] == "path"]
            assert path and path[-1]["from"] == 0 and len(path[-1]["points"]) > 20
            assert any(r["type"] == "map" for r in recs)
            # seek back: the path is reset, not appended
            await ws.send(json.dumps({"cmd": "seek", "t_s": 1.0}))
            recs = await collect(ws, lambda r: r["type"] == "frame")
            assert recs[-1]["t_s"] == pytest.approx(1.0)
            short = [r for r in recs if r["type"] == "path"][-1]
            assert short["from"] == 0 and len(short["points"]) < len(path[-1]["points"])
            for bad, word in [
                ("not json", "JSON"),
                (json.dumps({"cmd": "fly"}), "unknown cmd"),
                (json.dumps({"cmd": "seek", "t_s": "soon"}), "seek"),
                (json.dumps({"cmd": "speed", "speed": 3}), "speed"),
                (json.dumps([1, 2]), "JSON"),
            ]:
                await ws.send(bad)
                err = (await collect(ws, lambda r: r["type"] == "error"))[-1]
                assert word in err["message"]
            await ws.send(json.dumps({"cmd": "play"}))
            state = (await collect(ws, lambda r: is_state(r) and r["playing"]))[-1]
            assert state["t_s"] == pytest.approx(1.0) and paused_at < 11.9

    asyncio.run(main())


def test_replay_serves_the_same_page(replay: tuple[ReplayServer, int]) -> None:
    _, port = replay
    page = httpx.get(f"http://127.0.0.1:{port}/")
    assert page.status_code == 200 and 'id="replay"' in page.text
    assert httpx.get(f"http://127.0.0.1:{port}/static/../pyproject.toml").status_code == 404
