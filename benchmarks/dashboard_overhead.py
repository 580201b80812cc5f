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
server thread does (per-thread CPU clocks), as a share of the run's CPU time. Usage:

    .venv/bin/python benchmarks/dashboard_overhead.py [--reps 7] [--time 480] [--seed 1]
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--time", type=float, default=480.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--strategy", default="grid")
    ap.add_argument("--mapper", default="odom")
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


if __name__ == "__main__":
    main()
