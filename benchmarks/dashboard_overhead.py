"""Dashboard overhead: the wall-time cost of streaming an unpaced run to one browser-like client.

Requirement (issue 4): streaming to one client costs ≤ 10 % extra wall time on an unpaced run
(`mazebot run --live --speed max`). The same episode (world, seed, strategy, mapper) runs in
three variants, interleaved over the repetitions so machine load hits them alike:

  bare       no sinks at all
  recorder   the TelemetryRecorder every run writes (telemetry.jsonl in a temp directory)
  live       the recorder + a LiveServer + one WebSocket client in a separate process that
             reads and parses every message (as a browser tab would)

The live overhead is median(live) / median(recorder) − 1: what `--live` adds to a normal run.
Because wall times on a shared machine are noisy, the script also measures the streaming's own
CPU time directly: what the live sink spends in the simulation thread plus everything the
server thread does (per-thread CPU clocks), as a share of the run's CPU time, and runs a
paired test: within one run the live sink is switched on and off every `--window` ticks and
each tick's wall time is booked to its state, so load swings hit both states alike. Usage:

    .venv/bin/python benchmarks/dashboard_overhead.py [--reps 7] [--time 480] [--seed 1]
        [--paired 5] [--window 100]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from typing import Any

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import httpx

from mazebot.monitor.live import LiveServer
from mazebot.record.telemetry import TelemetryRecorder
from mazebot.runner import RunSpec, run_episode
from mazebot.telemetry import Frame, FrameSink
from mazebot.world.random_maze import random_world

CLIENT = r"""
import asyncio, json, sys, websockets
async def client():
    counts = {}
    async with websockets.connect(sys.argv[1], max_size=None, max_queue=None) as ws:
        async for text in ws:
            kinds = [json.loads(line)["type"] for line in text.split("\n") if line]
            for kind in kinds:
                counts[kind] = counts.get(kind, 0) + 1
            if "end" in kinds:
                break
    print(json.dumps(counts), flush=True)
asyncio.run(client())
"""


class Metered:
    """A sink wrapper adding up the CPU time its sink spends in the simulation thread."""

    def __init__(self, sink: FrameSink) -> None:
        self.sink = sink
        self.cpu_s = 0.0

    def on_frame(self, frame: Frame) -> None:
        t = time.thread_time()
        self.sink.on_frame(frame)
        self.cpu_s += time.thread_time() - t

    def close(self) -> None:
        t = time.thread_time()
        self.sink.close()
        self.cpu_s += time.thread_time() - t


def thread_cpu_s(thread: threading.Thread) -> float:
    assert thread.ident is not None
    return time.clock_gettime(time.pthread_getcpuclockid(thread.ident))


def run_variant(spec: RunSpec, variant: str) -> dict[str, Any]:
    """One run: wall and process CPU time; for `live` also the streaming's own CPU time."""
    with tempfile.TemporaryDirectory() as tmp:
        sinks: list[Any] = []
        live = client = None
        if variant in ("recorder", "live"):
            sinks.append(TelemetryRecorder(tmp))
        if variant == "live":
            live = LiveServer("127.0.0.1", 0).start()
            client = subprocess.Popen(
                [sys.executable, "-c", CLIENT, f"ws://127.0.0.1:{live.port}/ws"],
                stdout=subprocess.PIPE,
                text=True,
            )
            deadline = time.monotonic() + 30
            while httpx.get(live.url + "healthz").json()["clients"] < 1:
                if time.monotonic() > deadline:
                    raise RuntimeError("the benchmark client did not connect")
                time.sleep(0.05)
            sinks.append(Metered(live))
            server_thread = live._server._thread
            server_cpu0 = thread_cpu_s(server_thread)
        t0, c0 = time.perf_counter(), time.process_time()
        run_episode(spec, sinks=sinks, realtime=False)
        server_cpu = thread_cpu_s(server_thread) - server_cpu0 if live is not None else 0.0
        for sink in sinks:
            sink.close()
        out: dict[str, Any] = {"wall": time.perf_counter() - t0, "cpu": time.process_time() - c0}
        if client is not None:
            out["stream_cpu"] = sinks[-1].cpu_s + server_cpu
            text, _ = client.communicate(timeout=60)
            out["client"] = json.loads(text.strip().splitlines()[-1])
        return out


class Paired:
    """Paired measurement in one run: the live sink is switched on and off every `window`
    ticks, and each tick's wall and CPU time (from one frame to the next: simulation, mapper,
    strategy, governor and every sink, this one included) is added to its window. Each "on"
    window is compared with the "off" window just before it, so load swings hit both alike."""

    def __init__(self, live: FrameSink, window: int) -> None:
        self.live, self.window = live, window
        self.tick = 0
        self.last: tuple[float, float] | None = None
        self.windows: list[list[float]] = []  # [on, wall_s, cpu_s, ticks]

    def on_frame(self, frame: Frame) -> None:
        now = (time.perf_counter(), time.thread_time())
        if self.last is not None:  # book the tick that just ended to its window
            w = self.windows[-1]
            w[1] += now[0] - self.last[0]
            w[2] += now[1] - self.last[1]
            w[3] += 1
        self.last = now
        if self.tick % self.window == 0:
            self.windows.append([float((self.tick // self.window) % 2 == 1), 0.0, 0.0, 0.0])
        if self.windows[-1][0]:
            self.live.on_frame(frame)
        self.tick += 1

    def ratios(self) -> tuple[list[float], list[float]]:
        """(wall, cpu) ratios of mean tick time, each "on" window over the "off" before it."""
        wall, cpu = [], []
        for off, on in zip(self.windows, self.windows[1:], strict=False):
            if off[0] or not on[0] or min(off[3], on[3]) < self.window // 2:
                continue
            wall.append((on[1] / on[3]) / (off[1] / off[3]))
            cpu.append((on[2] / on[3]) / (off[2] / off[3]))
        return wall, cpu

    def close(self) -> None:
        self.live.close()


def run_paired(spec: RunSpec, window: int) -> Paired:
    with tempfile.TemporaryDirectory() as tmp:
        live = LiveServer("127.0.0.1", 0).start()
        client = subprocess.Popen(
            [sys.executable, "-c", CLIENT, f"ws://127.0.0.1:{live.port}/ws"],
            stdout=subprocess.PIPE,
            text=True,
        )
        while httpx.get(live.url + "healthz").json()["clients"] < 1:
            time.sleep(0.05)
        paired = Paired(live, window)
        recorder = TelemetryRecorder(tmp)
        run_episode(spec, sinks=[paired, recorder], realtime=False)
        recorder.close()
        paired.close()
        client.communicate(timeout=60)
        return paired


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--time", type=float, default=480.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--strategy", default="grid")
    ap.add_argument("--mapper", default="odom")
    ap.add_argument("--paired", type=int, default=5, help="paired runs (0: none)")
    ap.add_argument("--window", type=int, default=100, help="ticks per on/off window")
    args = ap.parse_args()
    world = random_world(args.seed)
    run_episode(RunSpec(world, strategy=args.strategy, mapper=args.mapper, time_s=5.0))  # warm-up
    spec = RunSpec(
        world, strategy=args.strategy, mapper=args.mapper, seed=args.seed, time_s=args.time
    )
    runs: dict[str, list[dict[str, Any]]] = {"bare": [], "recorder": [], "live": []}
    for rep in range(args.reps):
        for variant, done in runs.items():
            r = run_variant(spec, variant)
            done.append(r)
            extra = ""
            if "client" in r:
                extra = f", streaming {r['stream_cpu']:.3f} s cpu, client got {r['client']}"
            line = f"rep {rep + 1} {variant:8s}: {r['wall']:6.2f} s wall, {r['cpu']:6.2f} s cpu"
            print(line + extra, flush=True)
    med = {k: statistics.median(r["wall"] for r in v) for k, v in runs.items()}
    best = {k: min(r["wall"] for r in v) for k, v in runs.items()}
    cmed = {k: statistics.median(r["cpu"] for r in v) for k, v in runs.items()}
    stream = statistics.median(r["stream_cpu"] for r in runs["live"])
    print(
        f"\n{platform.node()} {os.cpu_count()} cores, python {platform.python_version()}, "
        f"load average {os.getloadavg()[0]:.1f}"
    )
    print(
        f"{args.strategy}/{args.mapper}, seed {args.seed}, {args.time:.0f} s runs, "
        f"{args.reps} reps (cpu: this process, server thread included; not the client)"
    )
    print("  variant   wall median  wall min  cpu median")
    for k in runs:
        print(f"  {k:8s}  {med[k]:9.2f} s {best[k]:7.2f} s {cmed[k]:9.2f} s")
    for a, b in (("recorder", "bare"), ("live", "recorder")):
        print(
            f"{a} vs {b}: wall median {100 * (med[a] / med[b] - 1):+.1f} %, "
            f"wall min {100 * (best[a] / best[b] - 1):+.1f} %, "
            f"cpu median {100 * (cmed[a] / cmed[b] - 1):+.1f} %"
        )
    print(
        f"streaming's own cpu (live sink in the sim thread + server thread): median "
        f"{stream:.3f} s = {100 * stream / cmed['recorder']:.1f} % of a recorder run's cpu"
    )
    print("budget: live vs recorder ≤ +10 % wall")
    if args.paired:
        wall_r: list[float] = []
        cpu_r: list[float] = []
        for _ in range(args.paired):
            w, c = run_paired(spec, args.window).ratios()
            wall_r += w
            cpu_r += c
        qw = statistics.quantiles(wall_r, n=4)
        qc = statistics.quantiles(cpu_r, n=4)
        print(
            f"paired ({args.paired} runs, live on/off every {args.window} ticks, "
            f"{len(wall_r)} window pairs): tick time with live / without, median "
            f"{100 * (statistics.median(wall_r) - 1):+.1f} % wall "
            f"(quartiles {100 * (qw[0] - 1):+.1f} / {100 * (qw[2] - 1):+.1f} %), "
            f"{100 * (statistics.median(cpu_r) - 1):+.1f} % cpu "
            f"(quartiles {100 * (qc[0] - 1):+.1f} / {100 * (qc[2] - 1):+.1f} %)"
        )


if __name__ == "__main__":
    main()
