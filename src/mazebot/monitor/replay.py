"""Replaying a recording: the same page, fed from a telemetry.jsonl instead of a live run.

Every WebSocket client gets its own playback (play, pause, seek, speed), driven by control
messages from the page: {"cmd": "play"}, {"cmd": "pause"}, {"cmd": "seek", "t_s": 12.5},
{"cmd": "speed", "speed": 4}. Frame and map lines go out exactly as recorded; at most
`RATE_HZ` frames a second are sent (at high speeds the frames between are skipped, never the
map or the path). A malformed control message gets an {"type": "error"} reply and changes
nothing. After every change the client receives {"type": "playback", ...} with the state.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import math
import time
from typing import Any

import numpy as np
from starlette.applications import Starlette
from starlette.websockets import WebSocket, WebSocketDisconnect

from mazebot.monitor.app import build_app
from mazebot.monitor.live import PATH_STEP_M
from mazebot.record.telemetry import dumps
from mazebot.record.telemetry_reader import Recording

RATE_HZ = 30.0
SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0)


def thin_path(xy: np.ndarray, step_m: float = PATH_STEP_M) -> np.ndarray:
    """Indices of the frames kept as path points (a point every `step_m` of travel)."""
    keep: list[int] = []
    last: tuple[float, float] | None = None
    for k, (x, y) in enumerate(xy.tolist()):
        if last is None or math.hypot(x - last[0], y - last[1]) >= step_m:
            keep.append(k)
            last = (x, y)
    return np.asarray(keep, dtype=np.int64)


class _Playback:
    def __init__(self) -> None:
        self.playing = True
        self.speed = 1.0
        self.k = 0  # the frame index shown
        self.anchor_t_s = 0.0
        self.anchor_wall = time.monotonic()
        self.map_i: int | None = None  # the map shown
        self.path_n = 0  # path points the client holds
        self.outbox: list[str] = []  # replies to control messages, sent by the player
        self.wake = asyncio.Event()


class ReplayServer:
    """The replay app for one recording (`app`), served by `mazebot monitor RUN_DIR`."""

    def __init__(self, recording: Recording) -> None:
        self.rec = recording
        self._path_idx = thin_path(recording.frame_xy)
        self._path_pts = np.round(recording.frame_xy[self._path_idx], 3).tolist()
        self._clients = 0
        self.app: Starlette = build_app(self._handle_ws, self._health)

    def _health(self) -> dict[str, Any]:
        return {
            "mode": "replay",
            "clients": self._clients,
            "frames": self.rec.n_frames,
            "duration_s": self.rec.duration_s,
        }

    def _state(self, pb: _Playback) -> str:
        return dumps(
            {
                "type": "playback",
                "playing": pb.playing,
                "speed": pb.speed,
                "t_s": float(self.rec.frame_t_s[pb.k]),
                "index": pb.k,
                "duration_s": self.rec.duration_s,
                "ended": pb.k >= self.rec.n_frames - 1,
            }
        )

    async def _show(self, ws: WebSocket, pb: _Playback, k: int, reset: bool) -> None:
        """Bring the client to frame k: map, path and the frame itself."""
        rec = self.rec
        i = rec.map_index_for(k)
        if i is not None and (reset or i != pb.map_i):
            await ws.send_text(rec.map_lines[i])
        pb.map_i = i
        n = int(np.searchsorted(self._path_idx, k, side="right"))
        if reset or n < pb.path_n:
            await ws.send_text(dumps({"type": "path", "from": 0, "points": self._path_pts[:n]}))
        elif n > pb.path_n:
            pts = self._path_pts[pb.path_n : n]
            await ws.send_text(dumps({"type": "path", "from": pb.path_n, "points": pts}))
        pb.path_n = n
        await ws.send_text(rec.frame_lines[k])
        pb.k = k

    def _control(self, pb: _Playback, text: str) -> str | None:
        """Apply one control message; an error text if it is malformed."""
        try:
            msg = json.loads(text)
            cmd = msg["cmd"]
        except (json.JSONDecodeError, TypeError, KeyError):
            return 'control messages are JSON objects with a "cmd" (play, pause, seek, speed)'
        now_t = float(self.rec.frame_t_s[pb.k])
        if cmd == "play":
            if pb.k >= self.rec.n_frames - 1:
                pb.k = 0
                pb.path_n = -1  # force a path reset
                now_t = float(self.rec.frame_t_s[0])
            pb.playing = True
        elif cmd == "pause":
            pb.playing = False
        elif cmd == "seek":
            t = msg.get("t_s")
            if not isinstance(t, int | float) or not math.isfinite(t):
                return "seek: t_s must be a number of seconds"
            pb.k = self.rec.index_at(float(t))
            pb.path_n = -1
            now_t = float(self.rec.frame_t_s[pb.k])
        elif cmd == "speed":
            s = msg.get("speed")
            if not isinstance(s, int | float) or float(s) not in SPEEDS:
                return f"speed: must be one of {', '.join(f'{v:g}' for v in SPEEDS)}"
            pb.speed = float(s)
        else:
            return f"unknown cmd {cmd!r}; use play, pause, seek or speed"
        pb.anchor_t_s, pb.anchor_wall = now_t, time.monotonic()
        return None

    async def _player(self, ws: WebSocket, pb: _Playback) -> None:
        """The only task that sends on this client's socket."""
        rec = self.rec
        await ws.send_text(self._state(pb))
        await self._show(ws, pb, pb.k, reset=True)
        while True:
            while pb.outbox:
                await ws.send_text(pb.outbox.pop(0))
            if pb.path_n < 0:  # a seek or restart: redraw from scratch
                await self._show(ws, pb, pb.k, reset=True)
            if not pb.playing:
                pb.wake.clear()
                await pb.wake.wait()
                continue
            target = pb.anchor_t_s + (time.monotonic() - pb.anchor_wall) * pb.speed
            j = rec.index_at(target)
            if j > pb.k:
                await self._show(ws, pb, j, reset=False)
            if pb.k >= rec.n_frames - 1:
                pb.playing = False
                await self._show(ws, pb, pb.k, reset=False)  # the final map, if any
                await ws.send_text(self._state(pb))
                continue
            pb.wake.clear()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(pb.wake.wait(), 1.0 / RATE_HZ)

    async def _handle_ws(self, ws: WebSocket) -> None:
        await ws.accept()
        self._clients += 1
        pb = _Playback()
        pb.anchor_t_s = float(self.rec.frame_t_s[0])
        hello = {
            "type": "hello",
            "mode": "replay",
            "duration_s": self.rec.duration_s,
            "frames": self.rec.n_frames,
            "complete": self.rec.complete,
            "speeds": list(SPEEDS),
        }
        player: asyncio.Task[None] | None = None
        try:
            await ws.send_text(dumps(hello))
            await ws.send_text(dumps(self.rec.header))
            player = asyncio.create_task(self._player(ws, pb))
            while True:
                receive = asyncio.ensure_future(ws.receive())
                done, _ = await asyncio.wait({receive, player}, return_when="FIRST_COMPLETED")
                if player in done:
                    receive.cancel()
                    break
                msg = receive.result()
                if msg["type"] == "websocket.disconnect":
                    break
                text = msg.get("text")
                error = self._control(pb, text) if text is not None else "send text messages"
                del pb.outbox[:-15]  # a client that floods controls keeps only the newest
                if error is not None:
                    pb.outbox.append(dumps({"type": "error", "message": error}))
                else:
                    pb.outbox.append(self._state(pb))
                pb.wake.set()
        except (WebSocketDisconnect, RuntimeError, OSError):
            pass
        finally:
            self._clients -= 1
            if player is not None:
                player.cancel()
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await player
