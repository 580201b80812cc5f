"""Dashboard overhead: the wall-time cost of streaming an unpaced run to one browser-like client.

Requirement (issue 4): streaming to one client costs ≤ 10 % extra wall time on an unpaced run
(`mazebot run --live --speed max`). The same episode (world, seed, strategy, mapper) runs in
three variants, interleaved over the repetitions so machine load hits them alike:

  bare       no sinks at all
  recorder   the TelemetryRecorder every run writes (telemetry.jsonl in a temp directory)
  live       the recorder + a LiveServer + one WebSocket client in a separate process that
             reads and parses every message (as a browser tab would)

The live overhead is median(live) / median(recorder) − 1: what `--live` adds to a normal run.
Usage:

    .venv/bin/python benchmarks/dashboard_overhead.py [--reps 5] [--time 480] [--seed 1]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import httpx  # noqa: E402

from mazebot.monitor.live import LiveServer  # noqa: E402
from mazebot.record.telemetry import TelemetryRecorder  # noqa: E402
from mazebot.runner import RunSpec, run_episode  # noqa: E402
from mazebot.world.random_maze import random_world  # noqa: E402

CLIENT = r"""
import asyncio, json, sys, websockets
async def main():
    counts = {}
    async with websockets.connect(sys.argv[1], max_size=None, max_queue=None) as ws:
        async for text in ws:
            kinds = [json.loads(line)["type"] for line in text.split("\n") if line]
            for kind in kinds:
                counts[kind] = counts.get(kind, 0) + 1
            if "end" in kinds:
                break
    print(json.dumps(counts), flush=True)
asyncio.run(main())
"""


def run_variant(spec: RunSpec, variant: str) -> tuple[float, float, dict[str, int]]:
    with tempfile.TemporaryDirectory() as tmp:
        sinks: list = []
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
            sinks.append(live)
        t0, c0 = time.perf_counter(), time.process_time()
        run_episode(spec, sinks=sinks, realtime=False)
        for s in sinks:
            s.close()
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        counts: dict[str, int] = {}
        if client is not None:
            out, _ = client.communicate(timeout=60)
            import json

            counts = json.loads(out.strip().splitlines()[-1])
        return wall, cpu, counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--time", type=float, default=480.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--strategy", default="grid")
    ap.add_argument("--mapper", default="odom")
    args = ap.parse_args()
    world = random_world(args.seed)
    run_episode(RunSpec(world, strategy=args.strategy, mapper=args.mapper, time_s=5.0))  # warm-up
    spec = RunSpec(world, strategy=args.strategy, mapper=args.mapper, seed=args.seed,
                   time_s=args.time)  # fmt: skip
    walls: dict[str, list[float]] = {"bare": [], "recorder": [], "live": []}
    cpus: dict[str, list[float]] = {k: [] for k in walls}
    for rep in range(args.reps):
        for variant in walls:
            wall, cpu, counts = run_variant(spec, variant)
            walls[variant].append(wall)
            cpus[variant].append(cpu)
            extra = f"  client got {counts}" if counts else ""
            print(f"rep {rep + 1} {variant:8s}: {wall:6.2f} s wall, {cpu:6.2f} s cpu{extra}", flush=True)
    med = {k: statistics.median(v) for k, v in walls.items()}
    cmed = {k: statistics.median(v) for k, v in cpus.items()}
    print(f"\n{platform.node()} {os.cpu_count()} cores, python {platform.python_version()}, "
          f"load average {os.getloadavg()[0]:.1f}")  # fmt: skip
    print(f"{args.strategy}/{args.mapper}, seed {args.seed}, {args.time:.0f} s runs, "
          f"{args.reps} reps, medians (wall / cpu of this process, server thread included):")  # fmt: skip
    for k in walls:
        print(f"  {k:8s} {med[k]:6.2f} s wall  {cmed[k]:6.2f} s cpu")
    for a, b in (("recorder", "bare"), ("live", "recorder")):
        print(f"{a} vs {b}: wall {100 * (med[a] / med[b] - 1):+.1f} %, "
              f"cpu {100 * (cmed[a] / cmed[b] - 1):+.1f} %")
    print("budget: live vs recorder ≤ +10 % wall")


if __name__ == "__main__":
    main()
