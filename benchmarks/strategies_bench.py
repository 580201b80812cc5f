"""Benchmark the exploration strategies over world classes, against the physical lower bound.

    .venv/bin/python benchmarks/strategies_bench.py [--seeds 1-20] [--gazebo-seeds 1-3]
        [--kinds spiral,dense,corridors] [--kind-seeds 1-20] [--time 480] [--jobs 2]
        [--strategies nbv,explore_lite,grid] [--mappers slam] [--out results.json]

Worlds: random contest mazes (`--seeds`), the course's Gazebo worlds (shared/worlds/gazebo,
`--gazebo-seeds` starts each) and the generator classes of `mazebot world random --kind`
(`--kinds`, `--kind-seeds` each). Every (world, strategy, mapper) is one full run (robot time
`--time` s) in a process pool. Per run: coverage (the cells the bound counts), t95 and the
lower bound (`mazebot bound`), collisions, speed-rule violations and penetration on the true
geometry, mean linear speed over the exploring part (until "done" or the end), the share of
ticks above 0.11 m/s and turning in place, whether "done" came below 0.99, and the strategy's
own step time (process CPU-independent wall time around `step`, mean and worst). The script
prints one Markdown table per world class (median and worst over its worlds) for
docs/benchmarks.md, and writes every run's measures as JSON (atomically) with `--out`.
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

GAZEBO = Path(os.environ.get("MAZEBOT_GAZEBO_DIR", shared_dir() / "worlds" / "gazebo"))


def _world(ref: str, seed: int) -> tuple[Any, str, str]:
    from mazebot.cli.run import resolve_world
    from mazebot.world.random_kinds import kind_world

    if ref.startswith("kind:"):
        kind = ref[5:]
        return kind_world(kind, seed), f"{kind}-{seed}", kind
    if ref == "random":
        return resolve_world(None, seed), f"random-{seed}", "contest"
    return resolve_world(Path(ref), seed), f"{Path(ref).stem}@{seed}", "course"


def run_one(job: tuple[str, int, str, str, float]) -> dict[str, Any]:
    import numpy as np

    from mazebot.eval.explorable import lower_bound
    from mazebot.eval.truth import GroundTruth
    from mazebot.runner import Episode, RunSpec, run_episode

    world_ref, seed, strategy, mapper, time_s = job
    world, name, klass = _world(world_ref, seed)
    steps: list[float] = []

    def timed(ep: Episode) -> None:
        if getattr(ep.strategy, "_timed", False):
            return
        inner = ep.strategy.step

        def step(*args: Any) -> Any:
            t0 = time.perf_counter()
            out = inner(*args)
            steps.append(time.perf_counter() - t0)
            return out

        ep.strategy.step = step  # type: ignore[method-assign]
        ep.strategy._timed = True  # type: ignore[attr-defined]

    t0 = time.perf_counter()
    res = run_episode(
        RunSpec(world, strategy=strategy, mapper=mapper, seed=seed, time_s=time_s), on_tick=timed
    )
    wall = time.perf_counter() - t0
    m = res.measures
    lb = lower_bound(GroundTruth(world, world.start).analysis)
    v = np.abs(res.trajectory[:, 12])
    w = np.abs(res.trajectory[:, 13])
    t95 = m["t95_s"]
    return {
        "world": name,
        "class": klass,
        "seed": seed,
        "strategy": strategy,
        "mapper": mapper,
        "wall_s": wall,
        "end": res.end_reason,
        "robot_time_s": res.robot_time_s,
        **{k: m[k] for k in ("coverage", "t95_s", "collisions", "violations", "max_penetration_m")},
        "bound_t95_s": lb.t95_s,
        "t95_over_bound": (t95 / lb.t95_s) if (t95 is not None and lb.t95_s > 0) else None,
        "mean_speed_mps": float(v.mean()) if len(v) else 0.0,
        "fast_share": float(np.mean(v > 0.11)) if len(v) else 0.0,
        "turn_in_place_share": float(np.mean((v < 0.02) & (w > 0.2))) if len(v) else 0.0,
        "done_below_099": res.end_reason == "done" and m["coverage"] < 0.99,
        "step_mean_ms": 1e3 * statistics.fmean(steps[1:]) if len(steps) > 1 else 0.0,
        "step_max_ms": 1e3 * max(steps[1:]) if len(steps) > 1 else 0.0,
        "distance_m": m["distance_m"],
        "ate_m": m["ate_m"],
    }


def _med_worst(xs: list[float], worst: Any = max, fmt: str = "{:.3f}") -> str:
    return f"{fmt.format(statistics.median(xs))} / {fmt.format(worst(xs))}"


def table(rows: list[dict[str, Any]]) -> str:
    head = (
        "| class | strategy | mapper | runs | coverage median / worst | runs ≥ 0.99 | "
        "done < 0.99 | t95/bound median / worst | collisions: runs with 0 / worst | "
        "violations / penetration max m | mean speed m/s median / worst | "
        "ticks > 0.11 m/s median | step ms mean / worst |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    keys = sorted({(r["class"], r["strategy"], r["mapper"]) for r in rows})
    for klass, s, mp in keys:
        rs = [r for r in rows if (r["class"], r["strategy"], r["mapper"]) == (klass, s, mp)]
        cov = [r["coverage"] for r in rs]
        ratio = [math.inf if r["t95_over_bound"] is None else r["t95_over_bound"] for r in rs]
        reached = sum(1 for x in ratio if math.isfinite(x))
        med = statistics.median(ratio)
        col = [r["collisions"] for r in rs]
        sp = [r["mean_speed_mps"] for r in rs]
        lines.append(
            f"| {klass} | {s} | {mp} | {len(rs)} | {_med_worst(cov, min)} | "
            f"{sum(c >= 0.99 for c in cov)} | {sum(r['done_below_099'] for r in rs)} | "
            f"{'—' if math.isinf(med) else f'{med:.1f}'} / "
            f"{'—' if math.isinf(max(ratio)) else f'{max(ratio):.1f}'} ({reached} reach 95%) | "
            f"{sum(c == 0 for c in col)} / {max(col)} | "
            f"{sum(r['violations'] for r in rs)} / {max(r['max_penetration_m'] for r in rs):.3f} | "
            f"{_med_worst(sp, min)} | {statistics.median(r['fast_share'] for r in rs):.2f} | "
            f"{statistics.fmean(r['step_mean_ms'] for r in rs):.1f} / "
            f"{max(r['step_max_ms'] for r in rs):.0f} |"
        )
    return head + "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="1-20", help="random contest mazes, e.g. 1-50 or 1,4,7")
    ap.add_argument("--gazebo-seeds", default="1", help="starts per Gazebo world ('' for none)")
    ap.add_argument("--kinds", default="", help="generator classes, e.g. spiral,dense,corridors")
    ap.add_argument("--kind-seeds", default="1-20", help="seeds per generator class")
    ap.add_argument("--time", type=float, default=480.0, help="robot time per run, s")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes")
    ap.add_argument("--strategies", default="nbv,explore_lite,grid")
    ap.add_argument("--mappers", default="slam")
    ap.add_argument("--out", type=Path, default=None, help="write every run's measures (JSON)")
    a = ap.parse_args()
    worlds: list[tuple[str, int]] = [("random", s) for s in parse_seeds(a.seeds)]
    for w in sorted(GAZEBO.glob("*.world")):
        worlds += [(str(w), s) for s in parse_seeds(a.gazebo_seeds)]
    for kind in filter(None, a.kinds.split(",")):
        worlds += [(f"kind:{kind}", s) for s in parse_seeds(a.kind_seeds)]
    jobs = [
        (w, s, st, mp, a.time)
        for (w, s) in worlds
        for st in a.strategies.split(",")
        for mp in a.mappers.split(",")
    ]
    t0 = time.perf_counter()
    with Pool(a.jobs) as pool:
        rows = pool.map(run_one, jobs, chunksize=1)
    wall = time.perf_counter() - t0
    print(
        f"{len(rows)} runs, {a.time:g} s robot time each, {a.jobs} processes, "
        f"{wall:.0f} s wall on {platform.machine()} / {os.cpu_count()} cpus, "
        f"python {platform.python_version()}, load {os.getloadavg()[0]:.1f}\n"
    )
    print(table(rows))
    for r in rows:
        if r["violations"] or r["max_penetration_m"] > 1e-6:
            print(f"VIOLATION/PENETRATION: {r}")
    if a.out is not None:
        atomic_write_text(a.out, json.dumps({"wall_s": wall, "runs": rows}, indent=1))


if __name__ == "__main__":
    main()
