"""`mazebot bench` throughput: 1 local worker, 2 local workers, and Ray, on the same runs.

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/bench_scaling.py [--seeds 1-20]
        [--pairs wander/odom,frontier/slam] [--time 480] [--variants local1,local2,ray2]
        [--out DIR]

Each variant runs the same sweep (random mazes `--seeds` × `--pairs`) with `mazebot bench` in
a subprocess into its own output directory, timed from start to exit (worker start-up and the
report included; `--worst 0`). `ray2` joins a private 2-CPU Ray head started beforehand
(`mazebot.bench.ray_backend.LocalHead`; its start-up is reported apart). Prints runs per hour
of each variant, the CPU time its runs got (as average cores), for Ray the CPU of the head's
daemons and idle workers during the sweep (`LocalHead.cpu_s`), the speed-ups, the load
average around each, and whether the rows (without their timing fields) are identical.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from mazebot.bench.results import ResultsFile, comparable_rows

MAZEBOT = [sys.executable, "-m", "mazebot"]


def sweep_args(a: argparse.Namespace, pair: str) -> list[str]:
    strategy, mapper = pair.split("/")
    return ["bench", "--worlds", f"random:{a.seeds}", "--strategies", strategy,
            "--mappers", mapper, "--time", f"{a.time:g}", "--worst", "0", "--quiet"]  # fmt: skip


def run_variant(a: argparse.Namespace, variant: str, out: Path) -> dict[str, float]:
    from mazebot.bench.ray_backend import LocalHead

    head = LocalHead(cpus=2) if variant.startswith("ray") else None
    try:
        env = head.env if head else dict(os.environ)
        extra = ["--ray", head.address] if head else ["--jobs", variant.removeprefix("local")]
        load0 = os.getloadavg()[0]
        head_cpu0 = head.cpu_s() if head else 0.0
        t0 = time.perf_counter()
        for pair in a.pairs.split(","):
            p = subprocess.run([*MAZEBOT, *sweep_args(a, pair), *extra, "--out", str(out)],
                               env=env, capture_output=True, text=True)  # fmt: skip
            if p.returncode != 0:
                raise SystemExit(f"{variant} {pair}: {p.stderr.strip()}")
        wall = time.perf_counter() - t0
        return {"wall_s": wall, "load_before": load0, "load_after": os.getloadavg()[0],
                "head_startup_s": head.startup_s if head else 0.0,
                "head_cpu_s": head.cpu_s() - head_cpu0 if head else 0.0}  # fmt: skip
    finally:
        if head:
            head.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="1-20")
    ap.add_argument("--pairs", default="wander/odom,frontier/slam")
    ap.add_argument("--time", type=float, default=480.0)
    ap.add_argument("--variants", default="local1,local2,ray2")
    ap.add_argument("--out", type=Path, default=None, help="keep the sweeps here")
    a = ap.parse_args()
    root = a.out or Path(tempfile.mkdtemp(prefix="bench_scaling_"))
    results: dict[str, dict[str, float]] = {}
    rows = {}
    for v in a.variants.split(","):
        results[v] = run_variant(a, v, root / v)
        rows[v] = comparable_rows(root / v / "results.jsonl")
        raw = ResultsFile(root / v / "results.jsonl").load().values()
        cpu = sum(float(x.get("cpu_s") or 0.0) for x in raw)
        r = results[v]
        print(f"{v}: {len(rows[v])} runs in {r['wall_s']:.1f} s = "
              f"{3600 * len(rows[v]) / r['wall_s']:.0f} runs/hour "
              f"(load {r['load_before']:.1f} -> {r['load_after']:.1f}"
              + (f", head start-up {r['head_startup_s']:.1f} s" if r["head_startup_s"] else "")
              + f"); runs' CPU {cpu:.0f} s = {cpu / r['wall_s']:.2f} cores on average"
              + (f"; Ray's daemons and idle workers {r['head_cpu_s']:.1f} s CPU"
                 if r["head_cpu_s"] else ""),
              flush=True)  # fmt: skip
    names = list(results)
    base = names[0]
    for v in names[1:]:
        print(f"{v} vs {base}: {results[base]['wall_s'] / results[v]['wall_s']:.2f}x runs/hour; "
              f"rows identical: {rows[v] == rows[base]}")  # fmt: skip
    if "local2" in results and "ray2" in results:
        slower = results["ray2"]["wall_s"] / results["local2"]["wall_s"] - 1
        print(f"ray2 vs local2: {100 * slower:+.1f} % wall time")
    failed = sum(r.get("status") != "ok" for rs in rows.values() for r in rs.values())
    print(f"failed runs: {failed}; sweeps in {root}; {os.cpu_count()} cpus")


if __name__ == "__main__":
    main()
