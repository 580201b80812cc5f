"""The live server's WebSocket against a real uvicorn: content, joins and leaves, stalled
clients, many clients at once, cross-site refusal."""

from __future__ import annotations

import asyncio
import itertools
import json
import threading
import time

import numpy as np
import pytest
import websockets
from dashboard_helpers import collect, stalled_ws_client

from mazebot.monitor.live import LiveServer
from mazebot.monitor.synthetic import synthetic_frames
from mazebot.record.telemetry import decode_map, decode_ranges

pytestmark = pytest.mark.timeout(90)


def ws_url(srv: LiveServer) -> str:
    return f"ws://127.0.0.1:{srv.port}/ws"


def feed(srv: LiveServer, n: int, pause_s: float = 0.0, **kw: object) -> None:
    for f in synthetic_frames(n, **kw):  # type: ignore[arg-type]
        srv.on_frame(f)
        if pause_s:
            time.sleep(pause_s)


def test_stream_carries_map_path_frames_and_end(live: LiveServer) -> None:
    async def main() -> list[dict]:
        async with websockets.connect(ws_url(live)) as ws:
            hello = json.loads(await ws.recv())
            assert hello == {"type": "hello", "mode": "live", "ended": False}
            t = threading.Thread(target=lambda: (feed(live, 60, 0.002), live.close()))
            t.start()
            recs = await collect(ws, lambda r: r["type"] == "end")
            t.join()
            return recs

    recs = asyncio.run(main())
    kinds = [r["type"] for r in recs]
    assert kinds[0] == "header" and recs[0]["format"] == "mazebot-telemetry"
    frames = [r for r in recs if r["type"] == "frame"]
    maps = [r for r in recs if r["type"] == "map"]
    assert frames[-1]["t_s"] == pytest.approx(5.9)  # the last frame always goes out
    assert [f["t_s"] for f in frames] == sorted(f["t_s"] for f in frames)
    # maps only when map_version changes (synthetic: a new version every 5 ticks)
    versions = [m["map_version"] for m in maps]
    assert versions == sorted(set(versions)) and 1 < len(maps) <= 12
    grid = decode_map(maps[-1])
    assert grid.data.shape == (maps[-1]["height"], maps[-1]["width"])
    assert (grid.data == 0).sum() > 100
    ranges = decode_ranges(frames[-1]["scan"]["ranges_mm"])
    assert len(ranges) == 640 and np.isnan(ranges[:20]).all()
    assert frames[-1]["bumps"] == 1  # ticks 30-32 pressed: one press
    path = [p for r in recs if r["type"] == "path" for p in r["points"]]
    assert len(path) > 20
    # every record is strict JSON (the NaN in strategy_state became null)
    assert any(f["strategy_state"]["front_m"] is None for f in frames)


def test_client_joining_mid_run_gets_map_and_whole_path(live: LiveServer) -> None:
    feed(live, 100)

    async def main() -> list[dict]:
        async with websockets.connect(ws_url(live)) as ws:
            return await collect(ws, lambda r: r["type"] == "frame")

    recs = asyncio.run(main())
    kinds = [r["type"] for r in recs]
    assert kinds[:2] == ["hello", "header"]
    assert "map" in kinds and "path" in kinds
    path = next(r for r in recs if r["type"] == "path")
    assert (
        path["from"] == 0 and len(path["points"]) >= 45
    )  # 2 m of travel, a point per 4 cm or less
    frame = recs[-1]
    assert frame["t_s"] == pytest.approx(9.9)


def test_clients_leave_mid_run_and_the_run_goes_on(live: LiveServer) -> None:
    async def main() -> None:
        # a deep client queue: the client library stops reading when its queue is full and
        # would then miss the server's close reply (its own flow control, not the server's)
        a = await websockets.connect(ws_url(live), max_queue=4096)
        b = await websockets.connect(ws_url(live), max_queue=4096)
        await collect(a, lambda r: r["type"] == "hello")
        await collect(b, lambda r: r["type"] == "hello")
        await asyncio.to_thread(feed, live, 20)
        await a.close()  # one leaves mid-run
        await asyncio.to_thread(feed, live, 20)
        recs = await collect(b, lambda r: r["type"] == "frame" and r["t_s"] >= 1.9)
        assert recs[-1]["t_s"] == pytest.approx(1.9)
        await b.close()

    asyncio.run(main())
    deadline = time.monotonic() + 5
    while live._health()["clients"] and time.monotonic() < deadline:
        time.sleep(0.02)
    assert live._health()["clients"] == 0


def test_a_client_that_never_reads_does_not_hold_the_run(live: LiveServer) -> None:
    """A stalled client (handshake, then never reads) only loses frames itself: the feed goes
    on, a reading client sees every chunk's last frame, and the server keeps no backlog.

    The socket buffers take the first few MB (a frame is ~4 kB; on a loaded machine nearly
    every frame goes out one by one), so the feed goes on in chunks until the stalled client's
    count stops moving — or until the server's keepalive (no pong within 20 s) closes it, which
    a slow, loaded machine reaches first. How long that takes depends on the load; the outcome
    for the run and the reading client does not.
    """
    chunk, max_chunks = 200, 40  # 8000 frames ≈ 30 MB offered: far beyond any socket buffer
    stalled = stalled_ws_client(live.port)
    peer = "{}:{}".format(*stalled.getsockname())

    def stalled_stats() -> dict | None:
        return next((c for c in live._health()["client_stats"] if c["peer"] == peer), None)

    try:
        source = synthetic_frames(chunk * (max_chunks + 1), map_every=1)

        async def feed_chunk(good: object) -> list[dict]:
            frames = list(itertools.islice(source, chunk))
            await asyncio.to_thread(lambda: [live.on_frame(f) for f in frames])
            last_t = frames[-1].t_s - 1e-6
            return await collect(good, lambda r: r["type"] == "frame" and r["t_s"] >= last_t, 30)

        async def main() -> tuple[dict | None, dict | None, list[dict], float]:
            async with websockets.connect(ws_url(live)) as good:
                await collect(good, lambda r: r["type"] == "hello")
                assert stalled_stats() is not None
                history: list[int] = []
                for _ in range(max_chunks):
                    await feed_chunk(good)
                    s = stalled_stats()
                    if s is None:
                        break  # closed by the server's keepalive
                    history.append(s["sent"])
                    if len(history) >= 3 and history[-1] == history[-3]:
                        break  # unchanged over two chunks: held at a full socket
                before = stalled_stats()
                t0 = time.perf_counter()
                recs = await feed_chunk(good)
                elapsed = time.perf_counter() - t0
                return before, stalled_stats(), recs, elapsed

        before, after, recs, elapsed = asyncio.run(main())
    finally:
        stalled.close()
    seen = live.frames_seen
    if before is not None and after is not None:
        # the stalled client took what the socket buffers hold, then next to nothing (the
        # kernel may still grow a buffer by a few frames: 9 of 200 seen) ...
        assert after["sent"] - before["sent"] < chunk // 4
        assert after["dropped"] > 0 and after["sent"] + after["dropped"] <= seen
    else:
        assert after is None  # ... or the server let go of it
    # ... while the reading client saw the run to its last frame, without waiting on it
    assert recs[-1]["t_s"] == pytest.approx((seen - 1) * 0.1)
    assert elapsed < 30  # generous: a chunk takes well under a second unloaded


def test_twenty_clients_at_once(live: LiveServer) -> None:
    async def main() -> list[list[dict]]:
        clients = [await websockets.connect(ws_url(live)) for _ in range(20)]
        for c in clients:
            await collect(c, lambda r: r["type"] == "hello")
        assert live._health()["clients"] == 20
        t = threading.Thread(target=lambda: (feed(live, 80, 0.005), live.close()))
        t.start()
        results = await asyncio.gather(
            *(collect(c, lambda r: r["type"] == "end", 30) for c in clients)
        )
        t.join()
        for c in clients:
            await c.close()
        return list(results)

    for recs in asyncio.run(main()):
        frames = [r for r in recs if r["type"] == "frame"]
        assert frames[-1]["t_s"] == pytest.approx(7.9)
        assert any(r["type"] == "map" for r in recs)


def test_cross_site_pages_are_refused(live: LiveServer) -> None:
    async def main() -> None:
        with pytest.raises(websockets.exceptions.InvalidStatus):
            async with websockets.connect(ws_url(live), origin="http://evil.example"):
                pass
        origin = f"http://127.0.0.1:{live.port}"
        async with websockets.connect(ws_url(live), origin=origin) as ws:
            assert json.loads(await ws.recv())["type"] == "hello"

    asyncio.run(main())


def test_rate_cap_latches_bumpers_between_frames_sent() -> None:
    """With a rate cap most frames are skipped, but a press between two sent frames shows."""
    srv = LiveServer("127.0.0.1", 0, max_rate_hz=1e-3).start()  # one frame, then none
    try:
        frames = list(synthetic_frames(40, bump_ticks=(10,)))
        srv.on_frame(frames[0])  # sent
        for f in frames[1:]:
            srv.on_frame(f)  # all skipped by the cap
        srv.close()  # flushes the last frame with the latched press
        assert srv.frames_published == 2
        assert srv._frame_msg is not None
        last = json.loads(srv._frame_msg)
        assert last["t_s"] == pytest.approx(3.9)
        assert last["bumpers"] == [False, True, False] and last["bumps"] == 1
    finally:
        srv.stop()
