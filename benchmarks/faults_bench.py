"""Faults: every preset beside the fault-free runs of the same mazes and seeds, through
`mazebot bench`; and the soak.

    .venv/bin/python benchmarks/faults_bench.py [--presets none,veer,...] [--mazes 1-20]
        [--seeds 1-3] [--chunk 5] [--jobs 2] [--time 480] [--strategy nbv] [--mapper slam]
        [--faults-set first_s=1,all_gap_s=2] [--out bench/faults]
    .venv/bin/python benchmarks/faults_bench.py --report-only --out bench/faults

One `mazebot bench` suite per preset (`config: {faults: {preset: P, ...--faults-set}}`, the
default strategy (`mazebot.plugins.DEFAULT_STRATEGY`) + slam unless told,
`--keep maps`: every run's outputs are written and checked here), run over the mazes in chunks
of `--chunk`, preset after preset within a chunk, so a sweep stopped early still covers every
preset on the same mazes. `mazebot bench` resumes: rerunning the command skips finished runs.
The soak is `--presets all --seeds 1-50 --out bench/faults-soak` (1,000 runs).

Per preset: runs, crashes (bench rows `failed`), runs with a missing output, coverage, bumps
and t95 against the fault-free runs of the same (maze, seed), violations, penetration, maps
declared lost, re-localisations accepted / tried with the worst error of an accepted one against
the truth (from each run's run.json `faults.relocalisations`), and the recovery (`measures.fault_recovery_max_s`: robot time from the end of
each isolated fault until the base moves again). Prints Markdown for docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from bench_common import parse_seeds
from mazebot.atomic import atomic_write_text
from mazebot.plugins import DEFAULT_STRATEGY

PRESETS = "none,veer,dropout,ghosts,odom-jump,stuck-bumper,kidnap,lag,all"
RUN_FILES = ("map.pgm", "map.yaml", "world.yaml", "run.json", "trajectory.csv", "summary.png")


def suite_text(preset: str, mazes: list[int], a: argparse.Namespace) -> str:
    worlds = ",".join(str(m) for m in mazes)
    extra = "".join(f", {kv.split('=')[0]}: {kv.split('=')[1]}" for kv in a.faults_set if kv)
    return (
        f"name: faults-{preset}\n"
        f"worlds:\n  - {{source: 'random:{worlds}', seeds: '{a.seeds}'}}\n"
        f"strategies: [{a.strategy}]\nmappers: [{a.mapper}]\n"
        f"time: {a.time:g}\n"
        f"config: {{faults: {{preset: {preset}{extra}}}}}\n"
    )


def bench(preset: str, mazes: list[int], a: argparse.Namespace) -> None:
    out = a.out / preset
    out.mkdir(parents=True, exist_ok=True)
    suite = out / f"faults-{preset}.yaml"
    suite.write_text(suite_text(preset, mazes, a))
    cmd = [sys.executable, "-m", "mazebot", "bench", str(suite), "--out", str(out),
           "--jobs", str(a.jobs), "--keep", "maps", "--worst", "0", "--quiet"]  # fmt: skip
    subprocess.run(cmd, check=False, env={**os.environ, "NUMBA_NUM_THREADS": "1"})


def rows_of(out: Path) -> list[dict[str, Any]]:
    f = out / "results.jsonl"
    if not f.is_file():
        return []
    rows: dict[str, dict[str, Any]] = {}
    for line in f.read_text().splitlines():
        if line.strip():
            r = json.loads(line)
            rows[r["key"]] = r  # the last row of a key wins (a retried run)
    return list(rows.values())


def outputs_missing(out: Path, n_runs: int) -> int:
    """Runs without a complete output directory (with --keep maps every run writes one)."""
    runs = out / "runs"
    complete = (
        sum(1 for d in runs.iterdir() if d.is_dir() and all((d / n).is_file() for n in RUN_FILES))
        if runs.is_dir()
        else 0
    )
    return n_runs - complete


def relocalisations(out: Path) -> tuple[int, int, float | None]:
    """(accepted, tried, worst error m of an accepted one judged against the truth) over the
    runs' run.json files."""
    ok = tried = 0
    worst: float | None = None
    runs = out / "runs"
    for f in runs.glob("*/run.json") if runs.is_dir() else []:
        for r in json.loads(f.read_text()).get("faults", {}).get("relocalisations", []):
            tried += 1
            if r["accepted"]:
                ok += 1
                if r.get("error_m") is not None:
                    worst = max(worst or 0.0, float(r["error_m"]))
    return ok, tried, worst


def _med(xs: list[float], fmt: str = ".3f") -> str:
    return format(statistics.median(xs), fmt) if xs else "—"


def _t95(xs: list[float | None]) -> str:
    """Median t95 with unreached ones as infinite (— when fewer than half reach 95 %)."""
    if not xs:
        return "—"
    v = sorted(float("inf") if x is None else float(x) for x in xs)
    m = statistics.median(v)
    return "—" if m == float("inf") else f"{m:.0f}"


def table(out: Path, presets: list[str]) -> tuple[str, dict[str, Any]]:
    by = {p: rows_of(out / p) for p in presets}
    base = {(r["world"], r["seed"]): r for r in by.get("none", []) if r["status"] == "ok"}
    head = (
        "| preset | runs | crashes / outputs missing | coverage median / worst | fault-free "
        "same runs | bumps median / worst | fault-free | t95 s median (reached) | fault-free "
        "| violations | penetration max m | runs with a map lost | re-localised / tried (worst "
        "error m) | recovery worst s (faults judged, > 5 s) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    )
    lines, summary = [head], {}
    for p in presets:
        rs = by[p]
        ok = [r for r in rs if r["status"] == "ok"]
        same = [base[(r["world"], r["seed"])] for r in ok if (r["world"], r["seed"]) in base]
        cov, bcov = [r["coverage"] for r in ok], [r["coverage"] for r in same]
        bumps, bb = [r["collisions"] for r in ok], [r["collisions"] for r in same]
        rec = [r["fault_recovery_max_s"] for r in ok if r.get("fault_recovery_max_s") is not None]
        judged = sum(r.get("fault_recoveries", 0) for r in ok)
        late = sum(1 for x in rec if x > 5.0)
        reached = sum(1 for r in ok if r["t95_s"] is not None)
        rok, rtried, rerr = relocalisations(out / p)
        summary[p] = {"runs": len(rs), "crashes": len(rs) - len(ok), "relocalised": [rok, rtried]}
        lines.append(
            f"| {p} | {len(rs)} | {len(rs) - len(ok)} / {outputs_missing(out / p, len(rs))} "
            f"| {_med(cov)} / {min(cov, default=float('nan')):.3f} "
            f"| {_med(bcov)} / {min(bcov, default=float('nan')):.3f} "
            f"| {_med(bumps, 'g')} / {max(bumps, default=0)} "
            f"| {_med(bb, 'g')} / {max(bb, default=0)} "
            f"| {_t95([r['t95_s'] for r in ok])} ({reached}/{len(ok)}) "
            f"| {_t95([r['t95_s'] for r in same])} "
            f"| {sum(r['violations'] for r in ok)} "
            f"| {max((r['max_penetration_m'] for r in ok), default=0.0):.3f} "
            f"| {sum(1 for r in ok if r.get('maps_lost'))} "
            f"| {rok} / {rtried} ({'—' if rerr is None else format(rerr, '.3f')}) "
            f"| {max(rec, default=0.0):.1f} ({judged}, {late}) |"
        )
    return "\n".join(lines), summary


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--presets", default=PRESETS)
    ap.add_argument("--mazes", default="1-20")
    ap.add_argument("--seeds", default="1-3")
    ap.add_argument("--chunk", type=int, default=5, help="mazes per round over the presets")
    ap.add_argument("--time", type=float, default=480.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--strategy", default=DEFAULT_STRATEGY)
    ap.add_argument("--mapper", default="slam")
    ap.add_argument(
        "--faults-set", type=lambda t: t.split(","), default=[],
        help="more fields of the faults: section, e.g. first_s=1,all_gap_s=2",
    )  # fmt: skip
    ap.add_argument("--out", type=Path, default=Path("bench/faults"))
    ap.add_argument("--report-only", action="store_true")
    a = ap.parse_args()
    presets = a.presets.split(",")
    mazes = parse_seeds(a.mazes)
    t0 = time.perf_counter()
    if not a.report_only:
        for i in range(0, len(mazes), a.chunk):
            for p in presets:
                bench(p, mazes[: i + a.chunk], a)
                print(f"{p}: mazes {mazes[0]}–{mazes[min(i + a.chunk, len(mazes)) - 1]} done "
                      f"({time.perf_counter() - t0:.0f} s, load {os.getloadavg()[0]:.1f})",
                      flush=True)  # fmt: skip
    text, summary = table(a.out, presets)
    meta = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "load": os.getloadavg(), "wall_s": time.perf_counter() - t0, "args": str(vars(a))}  # fmt: skip
    a.out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(a.out / "faults_table.md", text + "\n")
    atomic_write_text(a.out / "faults_meta.json", json.dumps({**meta, **summary}, indent=1) + "\n")
    print(text)


if __name__ == "__main__":
    main()
