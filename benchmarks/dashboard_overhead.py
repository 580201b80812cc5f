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
            kind = json.loads(text)["type"]
            counts[kind] = counts.get(kind, 0) + 1
            if kind == "end":
                break
    print(json.dumps(counts), flush=True)
asyncio.run(main())
"""


def run_variant(spec: RunSpec, variant: str) -> tuple[float, dict[str, int]]:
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
        t0 = time.perf_counter()
        run_episode(spec, sinks=sinks, realtime=False)
        for s in sinks:
            s.close()
        wall = time.perf_counter() - t0
        counts: dict[str, int] = {}
        if client is not None:
            out, _ = client.communicate(timeout=60)
            import json

            counts = json.loads(out.strip().splitlines()[-1])
        return wall, counts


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
    for rep in range(args.reps):
        for variant in walls:
            wall, counts = run_variant(spec, variant)
            walls[variant].append(wall)
            extra = f"  client got {counts}" if counts else ""
            print(f"rep {rep + 1} {variant:8s}: {wall:6.2f} s wall{extra}", flush=True)
    med = {k: statistics.median(v) for k, v in walls.items()}
    print(f"\n{platform.node()} {os.cpu_count()} cores, python {platform.python_version()}, "
          f"load average {os.getloadavg()[0]:.1f}")  # fmt: skip
    print(f"{args.strategy}/{args.mapper}, seed {args.seed}, {args.time:.0f} s runs, "
          f"{args.reps} reps, medians:")  # fmt: skip
    for k, v in med.items():
        print(f"  {k:8s} {v:6.2f} s")
    print(f"recorder vs bare: {100 * (med['recorder'] / med['bare'] - 1):+.1f} %")
    print(f"live vs recorder: {100 * (med['live'] / med['recorder'] - 1):+.1f} %  (budget +10 %)")


if __name__ == "__main__":
    main()
