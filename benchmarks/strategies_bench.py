"""Benchmark the exploration strategies over world classes, against the physical lower bound.

    .venv/bin/python benchmarks/strategies_bench.py [--seeds 1-20] [--gazebo-seeds 1-3]
        [--kinds spiral,dense,corridors] [--kind-seeds 1-20] [--time 480] [--jobs 2]
        [--strategies nbv,explore_lite,grid] [--mappers slam] [--out bench/strategies]
        [--interleave]

A thin wrapper over `mazebot bench`: the options become a suite (written to
`OUT/strategies.yaml`) of random contest mazes (`random:SEEDS`), the course's Gazebo worlds
(shared/worlds/gazebo, `--gazebo-seeds` starts each) and the generator classes of
`mazebot world random --kind` (`random-KIND:KIND_SEEDS`); `mazebot bench` runs it (resumable:
rerunning skips finished runs) and writes `OUT/results.jsonl`, summary.md/.csv and the plots.
Every row carries coverage (the cells the bound counts), t95 and the lower bound (`mazebot
bound`), collisions, speed-rule violations and penetration on the true geometry, mean speed,
the share of ticks above 0.11 m/s and turning in place, whether "done" came below 0.99, and the
strategy's own step time (CPU and wall time around `step`, mean and worst). This script prints its
own table, one line per world class (median and worst over its worlds), for docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import yaml

from bench_common import shared_dir
from mazebot.atomic import atomic_write_text

GAZEBO = Path(os.environ.get("MAZEBOT_GAZEBO_DIR", shared_dir() / "worlds" / "gazebo"))


def _med_worst(xs: list[float], worst: Any = max, fmt: str = "{:.3f}") -> str:
    return f"{fmt.format(statistics.median(xs))} / {fmt.format(worst(xs))}"


def _ratio(xs: list[float]) -> str:
    """median / worst of t95 ratios (inf: 95 % not reached), '—' where none or not reached."""
    if not xs:
        return "—"
    med, worst = statistics.median(xs), max(xs)
    return " / ".join("—" if math.isinf(x) else f"{x:.1f}" for x in (med, worst))


def _step(rs: list[dict[str, Any]]) -> str:
    """The strategy's step: CPU mean / worst, wall worst in brackets (rows from before the CPU
    fields: wall only, marked so)."""
    wall = f"{max(r['step_max_ms'] for r in rs):.0f}"
    if any("step_cpu_mean_ms" not in r for r in rs):
        return f"wall {statistics.fmean(r['step_mean_ms'] for r in rs):.1f} / {wall}"
    cpu_mean = statistics.fmean(r["step_cpu_mean_ms"] for r in rs)
    return f"{cpu_mean:.1f} / {max(r['step_cpu_max_ms'] for r in rs):.0f} ({wall})"


def table(rows: list[dict[str, Any]]) -> str:
    head = (
        "| class | strategy | mapper | runs | coverage median / worst | runs ≥ 0.99 | "
        "done < 0.99 | t95/bound median / worst | t95/rule bound median / worst | "
        "collisions: runs with 0 / worst | violations / penetration max m | "
        "mean speed m/s median / worst | rule's speed on the route m/s median | "
        "ticks > 0.11 m/s median | ticks turning in place median | "
        "step ms CPU mean / worst (wall worst) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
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
        # the rule-aware figures (mazebot.eval.rule_speed; rows from before them have none)
        rule = [r.get("t95_over_rule_bound") for r in rs if "rule_bound_t95_s" in r]
        rule_r = [math.inf if x is None else x for x in rule]
        rsp = [r["rule_route_speed_mps"] for r in rs if r.get("rule_route_speed_mps") is not None]
        lines.append(
            f"| {klass} | {s} | {mp} | {len(rs)} | {_med_worst(cov, min)} | "
            f"{sum(c >= 0.99 for c in cov)} | {sum(r['done_below_099'] for r in rs)} | "
            f"{'—' if math.isinf(med) else f'{med:.1f}'} / "
            f"{'—' if math.isinf(max(ratio)) else f'{max(ratio):.1f}'} ({reached} reach 95%) | "
            f"{_ratio(rule_r)} | "
            f"{sum(c == 0 for c in col)} / {max(col)} | "
            f"{sum(r['violations'] for r in rs)} / {max(r['max_penetration_m'] for r in rs):.3f} | "
            f"{_med_worst(sp, min)} | "
            f"{f'{statistics.median(rsp):.3f}' if rsp else '—'} | "
            f"{statistics.median(r['fast_share'] for r in rs):.2f} | "
            f"{statistics.median(r.get('turn_in_place_share', 0.0) for r in rs):.2f} | "
            f"{_step(rs)} |"
        )
    return head + "\n".join(lines) + "\n"


CLASSES = {"random": "contest"}  # bench world class -> this table's class names


def suite(a: argparse.Namespace) -> dict[str, Any]:
    """The sweep as a `mazebot bench` suite (the same options as before the move). With
    `--interleave` the worlds come round-robin over the classes, seed by seed (contest 1, course
    start 1, spiral 1, ..., contest 2, ...), so a sweep cut short has covered every class."""
    gazebo = a.gazebo_seeds and sorted(GAZEBO.glob("*.world"))
    kinds = [k for k in a.kinds.split(",") if k]
    if not a.interleave:
        worlds: list[Any] = [f"random:{a.seeds}"] if a.seeds else []
        if gazebo:
            worlds.append({"source": str(GAZEBO), "seeds": a.gazebo_seeds})
        worlds += [f"random-{k}:{a.kind_seeds}" for k in kinds]
    else:
        from mazebot.bench.worlds import parse_seeds

        lists: list[list[Any]] = [
            [f"random:{i}" for i in parse_seeds(a.seeds)] if a.seeds else [],
            [{"source": str(GAZEBO), "seeds": str(i)} for i in parse_seeds(a.gazebo_seeds)]
            if gazebo
            else [],
        ] + [[f"random-{k}:{i}" for i in parse_seeds(a.kind_seeds)] for k in kinds]
        worlds = [ws[i] for i in range(max(map(len, lists))) for ws in lists if i < len(ws)]
    return {"name": "strategies", "worlds": worlds, "strategies": a.strategies.split(","),
            "mappers": a.mappers.split(","), "time": a.time}  # fmt: skip


def table_row(r: dict[str, Any]) -> dict[str, Any]:
    """A `mazebot bench` row in this table's terms."""
    klass = r["world_class"]
    klass = "course" if klass == GAZEBO.name else CLASSES.get(klass, klass.removeprefix("random-"))
    return {**r, "class": klass, "end": r.get("end_reason")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="1-20", help="random contest mazes, e.g. 1-50 or 1,4,7")
    ap.add_argument("--gazebo-seeds", default="1", help="starts per Gazebo world ('' for none)")
    ap.add_argument("--kinds", default="", help="generator classes, e.g. spiral,dense,corridors")
    ap.add_argument("--kind-seeds", default="1-20", help="seeds per generator class")
    ap.add_argument("--time", type=float, default=480.0, help="robot time per run, s")
    ap.add_argument("--report", action="store_true",
                    help="run nothing: the table of the rows OUT holds (a sweep cut short)")  # fmt: skip
    ap.add_argument("--interleave", action="store_true",
                    help="worlds round-robin over the classes (a cut-short sweep covers all)")  # fmt: skip
    ap.add_argument("--jobs", type=int, default=2, help="worker processes")
    ap.add_argument("--strategies", default="nbv,explore_lite,grid")
    ap.add_argument("--mappers", default="slam")
    ap.add_argument("--out", type=Path, default=Path("bench/strategies"),
                    help="the mazebot bench directory (results.jsonl, summary, plots); resumable")  # fmt: skip
    a = ap.parse_args()
    from mazebot.bench.results import RESULTS_NAME, ResultsFile
    from mazebot.bench.suite import build_suite
    from mazebot.bench.sweep import ordered
    from mazebot.config import MazebotConfig

    data = suite(a)
    jobs = build_suite(data, "strategies_bench", Path.cwd(), MazebotConfig()).jobs()
    a.out.mkdir(parents=True, exist_ok=True)
    suite_file = a.out / "strategies.yaml"
    if not a.report:
        atomic_write_text(suite_file, yaml.safe_dump(data, sort_keys=False))
    t0 = time.perf_counter()
    cmd = [sys.executable, "-m", "mazebot", "bench", str(suite_file), "--out", str(a.out),
           "--jobs", str(a.jobs), "--worst", "4", "--quiet"]  # fmt: skip
    if not a.report:
        p = subprocess.run(cmd, env={**os.environ, "NUMBA_NUM_THREADS": "1"}, check=False)
        if p.returncode != 0:
            raise SystemExit(p.returncode)
    wall = time.perf_counter() - t0
    rows = [table_row(r) for r in ordered(jobs, ResultsFile(a.out / RESULTS_NAME).load())]
    ok = [r for r in rows if r.get("status") == "ok"]
    print(
        f"{len(rows)} runs ({len(rows) - len(ok)} failed), {a.time:g} s robot time each, "
        f"{a.jobs} processes, {wall:.0f} s wall (this invocation; finished runs are skipped) on "
        f"{platform.machine()} / {os.cpu_count()} cpus, python {platform.python_version()}, "
        f"load {os.getloadavg()[0]:.1f}\n"
    )
    print(table(ok))
    for r in ok:
        if r["violations"] or r["max_penetration_m"] > 1e-6:
            print(f"VIOLATION/PENETRATION: {r['key']}")
    for r in rows:
        if r.get("status") != "ok":
            print(f"FAILED {r['key']}: {r.get('error')}")


if __name__ == "__main__":
    main()
