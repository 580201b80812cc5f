"""Benchmark the exploration strategies: random contest mazes + the course's Gazebo worlds.

    .venv/bin/python benchmarks/strategies_bench.py [--seeds 1-20] [--time 480] [--jobs 2]
        [--strategies grid,wall,wander] [--mappers truth,odom] [--out results.json]

Every (world, strategy, mapper) is one full run (robot time `--time` s) in a process pool; the
script prints a Markdown table (median and worst over the worlds) for docs/benchmarks.md and
writes every run's measures as JSON (atomically) when `--out` is given.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import time
from multiprocessing import Pool
from pathlib import Path
from typing import Any

from bench_common import parse_seeds, shared_dir
from mazebot.atomic import atomic_write_text

ROOT = Path(__file__).resolve().parents[1]
GAZEBO = Path(os.environ.get("MAZEBOT_GAZEBO_DIR") or shared_dir() / "worlds" / "gazebo")


def run_one(job: tuple[str, int, str, str, float]) -> dict[str, Any]:
    from mazebot.cli.run import resolve_world
    from mazebot.runner import RunSpec, run_episode

    world_ref, seed, strategy, mapper, time_s = job
    world = resolve_world(None if world_ref == "random" else Path(world_ref), seed)
    t0 = time.perf_counter()
    res = run_episode(RunSpec(world, strategy=strategy, mapper=mapper, seed=seed, time_s=time_s))
    m = res.measures
    name = f"random-{seed}" if world_ref == "random" else f"{Path(world_ref).stem}@{seed}"
    return {
        "world": name,
        "seed": seed,
        "strategy": strategy,
        "mapper": mapper,
        "wall_s": time.perf_counter() - t0,
        **{k: m[k] for k in ("coverage", "t95_s", "collisions", "violations", "max_penetration_m")},
        "longest_stuck_s": m["longest_stuck_s"],
        "stuck_s": m["stuck_s"],
        "distance_m": m["distance_m"],
    }


def _fmt_t(x: float) -> str:
    return "—" if math.isinf(x) else f"{x:.0f}"


def table(rows: list[dict[str, Any]], strategies: list[str], mappers: list[str]) -> str:
    head = (
        "| strategy | mapper | runs | coverage median / worst | t95 s median / worst | "
        "collisions median / worst | violations total | penetration max m | "
        "longest stuck s median / worst | time stuck s median / worst |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for s in strategies:
        for mp in mappers:
            rs = [r for r in rows if r["strategy"] == s and r["mapper"] == mp]
            if not rs:
                continue
            cov = [r["coverage"] for r in rs]
            t95 = [math.inf if r["t95_s"] is None else r["t95_s"] for r in rs]
            col = [r["collisions"] for r in rs]
            ls = [r["longest_stuck_s"] for r in rs]
            st = [r["stuck_s"] for r in rs]
            reached = sum(1 for t in t95 if not math.isinf(t))
            lines.append(
                f"| {s} | {mp} | {len(rs)} | {statistics.median(cov):.3f} / {min(cov):.3f} | "
                f"{_fmt_t(statistics.median(t95))} / {_fmt_t(max(t95))} ({reached} reach 95%) | "
                f"{statistics.median(col):.0f} / {max(col)} | {sum(r['violations'] for r in rs)} | "
                f"{max(r['max_penetration_m'] for r in rs):.3f} | "
                f"{statistics.median(ls):.1f} / {max(ls):.1f} | "
                f"{statistics.median(st):.1f} / {max(st):.1f} |"
            )
    return head + "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="1-20", help="random-maze seeds, e.g. 1-20 or 1,4,7")
    ap.add_argument("--gazebo-seeds", default="1", help="start/noise seeds per Gazebo world")
    ap.add_argument("--time", type=float, default=480.0, help="robot time per run, s")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes")
    ap.add_argument("--strategies", default="grid,wall,wander")
    ap.add_argument("--mappers", default="truth,odom")
    ap.add_argument("--out", type=Path, default=None, help="write every run's measures (JSON)")
    a = ap.parse_args()
    strategies = a.strategies.split(",")
    mappers = a.mappers.split(",")
    worlds: list[tuple[str, int]] = [("random", s) for s in parse_seeds(a.seeds)]
    for w in sorted(GAZEBO.glob("*.world")):
        worlds += [(str(w), s) for s in parse_seeds(a.gazebo_seeds)]
    jobs = [(w, s, st, mp, a.time) for (w, s) in worlds for st in strategies for mp in mappers]
    t0 = time.perf_counter()
    with Pool(a.jobs) as pool:
        rows = pool.map(run_one, jobs, chunksize=1)
    wall = time.perf_counter() - t0
    print(
        f"{len(rows)} runs, {a.time:g} s robot time each, {a.jobs} processes, "
        f"{wall:.0f} s wall on {platform.machine()} / {os.cpu_count()} cpus, "
        f"python {platform.python_version()}\n"
    )
    print(table(rows, strategies, mappers))
    bad = [r for r in rows if r["violations"] or r["max_penetration_m"] > 1e-6]
    for r in bad:
        print(f"VIOLATION/PENETRATION: {r}")
    if a.out is not None:
        atomic_write_text(a.out, json.dumps({"wall_s": wall, "runs": rows}, indent=1))


if __name__ == "__main__":
    main()
